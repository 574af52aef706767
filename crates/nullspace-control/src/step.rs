//! One control step (docs/design.md section 3) and what it returns.

use nalgebra::{DVector, Isometry3};
use nullspace_kinematics::Configuration;
use nullspace_objectives::tasks::TaskTarget;
use nullspace_objectives::{ObjectiveError, StepContext};
use nullspace_solvers::{RedundancySolver, SolveReport, SolverError};

use crate::fallback::scale_into_bounds;
use crate::{ControlError, Fallback, TaskStatus, TrackingController};

/// What one control step produced.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct StepOutput<'a> {
    /// The command `v(k)` to send to the drives.
    pub command: &'a DVector<f64>,
    /// The solver's report on it (of the fallback closed form when [`fallback`](Self::fallback)
    /// is set).
    pub report: &'a SolveReport,
    /// The task error `e(k) = h_d(k) - h(k)`, one entry per task row (3 for a position task, 6
    /// for a pose task: position, then the rotation vector of `R_d R^T`); for a stack, every
    /// task's rows in priority order ([`TrackingController::task_error`] has them by task).
    pub error: &'a [f64],
    /// How each task fared, in the order the tasks were given.
    pub tasks: &'a [TaskStatus],
    /// Why the command is the controller's safe fallback instead of the solver's answer.
    pub fallback: Option<Fallback>,
}

impl TrackingController {
    /// One control step at coordinates `q` for the one tool task; `measured` is the measured
    /// tool pose `h(k)`, or `None` to use forward kinematics of `q`.
    pub fn step(
        &mut self,
        q: &[f64],
        measured: Option<&Isometry3<f64>>,
        desired_now: &Isometry3<f64>,
        desired_next: &Isometry3<f64>,
    ) -> Result<StepOutput<'_>, ControlError> {
        let target = TaskTarget {
            now: *desired_now,
            next: *desired_next,
        };
        self.step_tasks(q, measured, &[target])
    }

    /// One control step at coordinates `q` for the whole stack: `targets` holds one target
    /// per task, in the order the tasks were given; `measured_tool` replaces forward
    /// kinematics for tasks on the tool.
    pub fn step_tasks(
        &mut self,
        q: &[f64],
        measured_tool: Option<&Isometry3<f64>>,
        targets: &[TaskTarget],
    ) -> Result<StepOutput<'_>, ControlError> {
        let model = self.model.as_ref();
        // The command of the last step is this step's `v(k-1)` (acceleration limits read it).
        self.command_before_previous
            .copy_from(&self.previous_command);
        self.previous_command.copy_from(&self.command);
        let config = Configuration::compute(model, q, &mut self.data)?;
        let rows = self.stack.rows;

        // Proximities once per step, for every objective and limit that reads them.
        let primary_rows = self.stack.tasks[self.stack.by_priority()[0]].task.rows();
        let mut ctx = StepContext::new(config, self.period, primary_rows, &self.previous_command)
            .with_command_before_previous(&self.command_before_previous)
            .with_acceleration_limits(self.acceleration_limits.as_ref());
        ctx.measured_tool = measured_tool.copied();
        // Distances only when an objective or a limit reads them: a controller whose
        // self-collision guard is turned off pays nothing for the robot's pairs.
        #[cfg(feature = "collision")]
        let reads = self.proximities_read;
        #[cfg(feature = "collision")]
        let ctx = match &mut self.collision {
            Some((collision, data)) if reads => {
                data.update(collision, &config);
                ctx.with_collision(data.view(collision))
            }
            _ => ctx,
        };

        // J and b: every task's rows with its own law, b = (h_d(k+1) - W (h_d(k) - h(k)) - h(k)) / T0.
        self.stack.write(&ctx, targets, &mut self.problem)?;

        // v0 = sum_i H_i objective_i(q)
        self.problem.preferred.fill(0.0);
        for entry in &mut self.objectives {
            self.objective_velocity.fill(0.0);
            entry
                .objective
                .preferred_velocity(&ctx, &mut self.objective_velocity)?;
            // A NaN here would pass through the closed form into the command unnoticed.
            if let Some(i) = (0..self.objective_velocity.len())
                .find(|&i| !(entry.weight * self.objective_velocity[i]).is_finite())
            {
                return Err(ObjectiveError::NonFinite {
                    objective: format!("objective `{}`", entry.objective.name()),
                    field: format!(
                        "preferred velocity v0 of input `{}`",
                        model.input_names()[i]
                    ),
                    value: entry.weight * self.objective_velocity[i],
                }
                .into());
            }
            self.problem
                .preferred
                .axpy(entry.weight, &self.objective_velocity, 1.0);
        }

        // lo <= v <= hi and G v <= h: every limit tightens the box, then writes its rows.
        self.problem.lower.fill(f64::NEG_INFINITY);
        self.problem.upper.fill(f64::INFINITY);
        let mut offset = 0;
        for block in &mut self.limits {
            block.limit.tighten(
                &ctx,
                self.problem.lower.as_mut_slice(),
                self.problem.upper.as_mut_slice(),
            )?;
            let count = block.bounds.len();
            if count == 0 {
                continue;
            }
            block
                .limit
                .write_rows(&ctx, &mut block.rows, &mut block.bounds)?;
            self.problem
                .constraint_matrix
                .rows_mut(offset, count)
                .copy_from(&block.rows);
            self.problem
                .constraint_bound
                .rows_mut(offset, count)
                .copy_from(&block.bounds);
            offset += count;
        }
        // The shape was checked when it was built; a step checks what the limits wrote (the
        // tasks and objectives checked theirs), and a failed solve is looked into below.
        let rows_finite = finite(self.problem.constraint_matrix.as_slice())
            & finite(self.problem.constraint_bound.as_slice());
        if !(bounds_hold(&self.problem) && rows_finite) {
            self.problem.validate()?;
        }

        let solved = self
            .solver
            .solve_shape_validated(&self.problem, &mut self.command);
        if solved.is_err() {
            // Name the value at fault when it was non-finite data and not the solver.
            self.problem.validate()?;
        }
        let fallback = match solved {
            Ok(report) => {
                self.report = report;
                None
            }
            Err(failure) if failure.is_solver_failure() => {
                let (mut reason, iterations) = match failure {
                    SolverError::QpFailed { status, iterations } => {
                        (Fallback::Qp(status), iterations)
                    }
                    _ => (Fallback::Overflow, 0),
                };
                // Safe command: the closed form scaled into the bounds, or a stop (zero, held
                // inside the bounds) when even the closed form overflows.
                let mut report = match self.fallback.solve(&self.problem, &mut self.command) {
                    Ok(report) => report,
                    Err(SolverError::Overflow { .. }) => {
                        self.command.fill(0.0);
                        reason = Fallback::Overflow;
                        SolveReport::uncomputed()
                    }
                    Err(invalid) => return Err(invalid.into()),
                };
                scale_into_bounds(&mut self.command, &self.problem);
                // The command sent is inside the bounds; only rows may still be broken.
                report.bound_violations = 0;
                report.worst_bound_violation = 0.0;
                report.closed_form = false;
                report.iterations = iterations;
                self.report = report;
                Some(reason)
            }
            Err(other) => return Err(other.into()),
        };
        self.stack.assess(
            &self.problem,
            &self.command,
            &self.report,
            fallback.is_none(),
        );
        Ok(StepOutput {
            command: &self.command,
            report: &self.report,
            error: &self.stack.errors.as_slice()[..rows],
            tasks: &self.stack.statuses,
            fallback,
        })
    }
}

/// Whether every `lo_i <= hi_i` (false for a NaN bound).
fn bounds_hold(problem: &nullspace_solvers::VelocityProblem) -> bool {
    let (lower, upper) = (problem.lower.as_slice(), problem.upper.as_slice());
    lower
        .iter()
        .zip(upper)
        .fold(true, |ok, (&lo, &hi)| ok & (lo <= hi))
}

/// Whether every value is finite (branch-free over the whole slice: the valid case is common).
fn finite(values: &[f64]) -> bool {
    values.iter().fold(true, |ok, x| ok & x.is_finite())
}

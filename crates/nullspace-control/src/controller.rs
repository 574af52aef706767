//! The tracking controller: one control step is the data path of docs/design.md section 3.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Isometry3, Vector6};
use nullspace_kinematics::{KinematicModel, KinematicsData};
use nullspace_objectives::{Constraint, Objective, ObjectiveContext, ObjectiveError};
use nullspace_solvers::{
    MIN_WEIGHT, PseudoInverse, QpFailure, RedundancySolver, SolveReport, SolveStatus, SolverError,
    VelocityProblem,
};

use crate::bounds::scale_into_bounds;
use crate::{ControlError, StepBounds, Task};

/// What one step produced, besides the command itself ([`TrackingController::command`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// The solver's report.
    pub report: SolveReport,
    /// Task error `e(k) = h_d(k) - h(k)` (orientation rows zero for position tasks).
    pub error: Vector6<f64>,
    /// Why the solver failed, when the command is the safe fallback instead of its answer.
    pub failure: Option<QpFailure>,
}

/// A constraint with its own block of rows, so that writing it allocates nothing.
struct ConstraintBlock {
    constraint: Box<dyn Constraint>,
    rows: DMatrix<f64>,
    bounds: DVector<f64>,
}

/// An objective with its weight `H_i` in `v0 = sum_i H_i objective_i`.
struct WeightedObjective {
    weight: f64,
    objective: Box<dyn Objective>,
}

/// The paper's controller, generalised: task law (eq. 4-5), objectives in the null space, a
/// pluggable solver (eq. 7 or a QP), velocity and position-limit bounds.
///
/// Everything a step needs is allocated in [`TrackingController::new`]; [`step`](Self::step)
/// allocates nothing (given allocation-free objectives and solver).
///
/// ```
/// use std::sync::Arc;
/// use nalgebra::{Isometry3, Translation3, UnitQuaternion};
/// use nullspace_control::{Task, TaskKind, TrackingController};
/// use nullspace_kinematics::AkashaModel;
/// use nullspace_solvers::PseudoInverse;
///
/// let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
/// let mut controller = TrackingController::new(
///     Arc::new(AkashaModel::default()), task, 0.1, Box::new(PseudoInverse::default())).unwrap();
/// let target = Isometry3::from_parts(Translation3::new(0.7, 0.1, 0.4), UnitQuaternion::identity());
/// let q = [0.0, 0.0, 0.0, 0.0, 0.5, -0.5];
/// let outcome = controller.step(&q, None, &target, &target).unwrap();
/// assert_eq!(controller.command().len(), 5);
/// assert!(outcome.error.norm() > 0.0);
/// ```
pub struct TrackingController {
    model: Arc<dyn KinematicModel>,
    task: Task,
    period: f64,
    bounds: StepBounds,
    solver: Box<dyn RedundancySolver>,
    fallback: PseudoInverse,
    objectives: Vec<WeightedObjective>,
    constraints: Vec<ConstraintBlock>,
    data: KinematicsData,
    problem: VelocityProblem,
    objective_velocity: DVector<f64>,
    command: DVector<f64>,
}

impl TrackingController {
    /// A controller for `task` on `model` with period `period` (seconds) and `solver`.
    pub fn new(
        model: Arc<dyn KinematicModel>,
        task: Task,
        period: f64,
        solver: Box<dyn RedundancySolver>,
    ) -> Result<Self, ControlError> {
        if !(period > 0.0 && period.is_finite()) {
            return Err(ControlError::InvalidPeriod(period));
        }
        let (m, nv) = (task.rows(), model.nv());
        Ok(TrackingController {
            data: model.new_data(),
            problem: VelocityProblem::new(m, nv),
            objective_velocity: DVector::zeros(nv),
            command: DVector::zeros(nv),
            model,
            task,
            period,
            bounds: StepBounds::default(),
            solver,
            fallback: PseudoInverse::default(),
            objectives: Vec::new(),
            constraints: Vec::new(),
        })
    }

    /// Adds an objective with weight `H_i`.
    pub fn add_objective(
        &mut self,
        weight: f64,
        objective: Box<dyn Objective>,
    ) -> Result<(), ControlError> {
        if !weight.is_finite() {
            return Err(ControlError::InvalidParameter {
                field: "objective weight",
                value: weight,
                expected: "it must be finite",
            });
        }
        self.objectives
            .push(WeightedObjective { weight, objective });
        Ok(())
    }

    /// Adds a constraint (rows `G v <= h`; the QP enforces them, the closed form reports them).
    /// The problem grows by its `max_rows()` rows here, once.
    pub fn add_constraint(&mut self, constraint: Box<dyn Constraint>) {
        let (rows, nv) = (constraint.max_rows(), self.model.nv());
        self.constraints.push(ConstraintBlock {
            constraint,
            rows: DMatrix::zeros(rows, nv),
            bounds: DVector::zeros(rows),
        });
        let total = self.constraints.iter().map(|c| c.bounds.len()).sum();
        self.problem.set_constraint_rows(total);
    }

    /// Sets the input weights `M` of `1/2 (v - v0)^T M (v - v0)` (default ones).
    pub fn set_input_weights(&mut self, weights: &[f64]) -> Result<(), ControlError> {
        if weights.len() != self.model.nv() {
            return Err(ControlError::InvalidParameter {
                field: "input weights (count)",
                value: weights.len() as f64,
                expected: "one weight per input",
            });
        }
        if let Some(&w) = weights
            .iter()
            .find(|w| !(**w >= MIN_WEIGHT && w.is_finite()))
        {
            return Err(ControlError::InvalidParameter {
                field: "input weight",
                value: w,
                expected: "weights must be finite and at least 2.2e-308 (f64::MIN_POSITIVE), so that 1/w is finite",
            });
        }
        self.problem.weights.copy_from_slice(weights);
        Ok(())
    }

    /// Sets the gain `g` in (0, 1] that turns position limits into velocity bounds over one
    /// period: `lo_i = max(-vmax_i, g (qmin_i - q_i) / T0)`, `hi_i` likewise.
    pub fn set_position_limit_gain(&mut self, gain: f64) -> Result<(), ControlError> {
        if !(gain > 0.0 && gain <= 1.0) {
            return Err(ControlError::InvalidParameter {
                field: "position limit gain g",
                value: gain,
                expected: "it must lie in (0, 1]",
            });
        }
        self.bounds.position_gain = gain;
        Ok(())
    }

    /// Sets acceleration limits `|v_i(k) - v_i(k-1)| <= amax_i T0` (one per input; `inf` for
    /// none), for drives that cannot jump. The command before the first step is zero.
    pub fn set_acceleration_limits(&mut self, limits: &[f64]) -> Result<(), ControlError> {
        if limits.len() != self.model.nv() {
            return Err(ControlError::InvalidParameter {
                field: "acceleration limits (count)",
                value: limits.len() as f64,
                expected: "one limit per input",
            });
        }
        if let Some(&a) = limits.iter().find(|a| a.is_nan() || **a <= 0.0) {
            return Err(ControlError::InvalidParameter {
                field: "acceleration limit",
                value: a,
                expected: "limits must be positive (or inf)",
            });
        }
        self.bounds.acceleration = Some(DVector::from_column_slice(limits));
        Ok(())
    }

    /// Sets the closed form used for the safe fallback command (default damping otherwise).
    pub fn set_fallback(&mut self, fallback: PseudoInverse) {
        self.fallback = fallback;
    }

    /// The robot model.
    pub fn model(&self) -> &Arc<dyn KinematicModel> {
        &self.model
    }

    /// The task.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The control period `T0`.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The solver's name.
    pub fn solver_name(&self) -> &'static str {
        self.solver.name()
    }

    /// The command `v(k)` of the last step.
    pub fn command(&self) -> &DVector<f64> {
        &self.command
    }

    /// Kinematics at the last step's `q(k)`.
    pub fn kinematics(&self) -> &KinematicsData {
        &self.data
    }

    /// The velocity problem of the last step (with its bounds).
    pub fn problem(&self) -> &VelocityProblem {
        &self.problem
    }

    /// One control step at coordinates `q`; `measured` is the measured tool pose `h(k)`, or
    /// `None` to use forward kinematics of `q`.
    pub fn step(
        &mut self,
        q: &[f64],
        measured: Option<&Isometry3<f64>>,
        desired_now: &Isometry3<f64>,
        desired_next: &Isometry3<f64>,
    ) -> Result<StepOutcome, ControlError> {
        let model = self.model.as_ref();
        model.compute(q, &mut self.data)?;
        let actual = *measured.unwrap_or(self.data.tool());
        let rows = self.task.rows();

        // b = (h_d(k+1) - W (h_d(k) - h(k)) - h(k)) / T0, and the task rows of J.
        let b = self
            .task
            .task_velocity(&actual, desired_now, desired_next, self.period);
        self.problem.task_velocity.copy_from(&b.rows(0, rows));
        self.problem
            .jacobian
            .copy_from(&self.data.jacobian().rows(0, rows));

        // v0 = sum_i H_i objective_i(q)
        self.problem.preferred.fill(0.0);
        let ctx = ObjectiveContext {
            model,
            q,
            kinematics: &self.data,
            period: self.period,
            task_rows: rows,
        };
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
                    objective: entry.objective.name().to_string(),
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

        let mut offset = 0;
        for block in &mut self.constraints {
            block
                .constraint
                .write_rows(&ctx, &mut block.rows, &mut block.bounds)?;
            let rows = block.bounds.len();
            self.problem
                .constraint_matrix
                .rows_mut(offset, rows)
                .copy_from(&block.rows);
            self.problem
                .constraint_bound
                .rows_mut(offset, rows)
                .copy_from(&block.bounds);
            offset += rows;
        }

        // The previous command is still in `self.command`: acceleration bounds start from it.
        self.bounds.write(
            model,
            q,
            &self.command,
            self.period,
            &mut self.problem.lower,
            &mut self.problem.upper,
        );
        let (report, failure) = match self.solver.solve(&self.problem, &mut self.command) {
            Ok(report) => (report, None),
            Err(failure) if failure.is_solver_failure() => {
                let (status, iterations) = match failure {
                    SolverError::QpFailed { status, iterations } => (status, iterations),
                    _ => (QpFailure::NumericalError, 0),
                };
                // Safe command: the closed form scaled into the bounds, or a stop (zero, held
                // inside the bounds) when even the closed form overflows.
                let mut report = match self.fallback.solve(&self.problem, &mut self.command) {
                    Ok(report) => report,
                    Err(SolverError::Overflow { .. }) => {
                        self.command.fill(0.0);
                        stop_report()
                    }
                    Err(invalid) => return Err(invalid.into()),
                };
                scale_into_bounds(&mut self.command, &self.problem);
                // The command sent is inside the bounds; only rows may still be broken.
                report.bound_violations = 0;
                report.worst_bound_violation = 0.0;
                report.status = SolveStatus::Fallback;
                report.closed_form = false;
                report.iterations = iterations;
                (report, Some(status))
            }
            Err(other) => return Err(other.into()),
        };
        Ok(StepOutcome {
            report,
            error: self.task.error(desired_now, &actual),
            failure,
        })
    }
}

/// The report of a stop command sent because no solver could compute a finite one.
fn stop_report() -> SolveReport {
    SolveReport {
        status: SolveStatus::Fallback,
        iterations: 0,
        closed_form: false,
        damping: 0.0,
        min_eigenvalue: f64::NAN,
        residual_norm: f64::INFINITY,
        slack_norm: 0.0,
        bound_violations: 0,
        worst_bound_violation: 0.0,
        row_violations: 0,
        worst_row_violation: 0.0,
    }
}

//! Strict priorities solved exactly with limits: one least-squares stage per priority level,
//! each at its optimum with the levels above held at what they reached, then the preferred
//! velocity among all lexicographic optima.
//!
//! ```text
//! level k:  minimise |W_k^(1/2) (J_k v - b_k)|^2  s.t.  J_i v = t_i (i < k), limits
//!           then t_k = J_k v, the value level k reached (unique: the objective is strictly
//!           convex in J_k v)
//! last:     minimise 1/2 (v - v0)^T M (v - v0)     s.t.  J_i v = t_i (every level), limits
//! ```
//!
//! where the limits are `lo <= v <= hi` and `G v <= h`. Each stage is the primal active-set
//! least squares of [`stage`], started from the previous stage's answer (feasible for the next
//! stage by construction); the first starts from `v0` projected onto the limits (the dual active
//! set with no task rows, certified; [`QpFailure::PrimalInfeasible`] when the rows and bounds
//! cross). The last stage is strictly convex, so the command is unique: the same state and
//! targets give the same command whatever the previous steps. Unlike the slack-penalised
//! formulation (`rho`), no level trades any of its residual for the preferred velocity.
//!
//! A stage that its certificate refuses (the iteration limit, rounding) is reported as
//! [`LevelStatus::Unsolved`] in its level's report, with the value it reached held for the levels
//! below; the step's status is then [`SolveStatus::AlmostSolved`]. A hard level 1
//! (`QpSettings::hard`) whose optimum leaves a residual is [`QpFailure::PrimalInfeasible`].

mod clarabel;
mod stage;

use nalgebra::DVector;

use crate::dual_active_set::{DualActiveSet, Level};
use crate::pseudo_inverse::{bound_violations, row_violations};
use crate::report::{LevelReport, LevelReports, LevelStatus};
use crate::{
    Damping, QpFailure, QpSettings, SolveReport, SolveStatus, SolverError, VelocityProblem,
};

pub(crate) use clarabel::ExactClarabel;
pub(crate) use stage::STAGE_TOLERANCE;
use stage::{Held, Objective, Stage, StageEnd};

mod free_damping;
pub(crate) use free_damping::FreeDamping;

/// Buffers of the exact lexicographic solve (sized on the first solve of a shape).
#[derive(Debug, Clone, Default)]
pub(crate) struct ExactLevels {
    stage: Stage,
    start: DualActiveSet,
    /// The last stage is strictly convex: the dual active set solves it, on `held_problem`
    /// (the problem with every task row's target the value its level reached, all hard).
    last: DualActiveSet,
    held_problem: Option<VelocityProblem>,
    x: Vec<f64>,
    held: Vec<bool>,
    targets: Vec<f64>,
    residual: DVector<f64>,
    violated: Vec<usize>,
    row_values: DVector<f64>,
    free: FreeDamping,
    /// The damping `lambda_k^2` each level's stage carried in the last solve.
    dampings: [f64; crate::MAX_LEVELS],
}

impl ExactLevels {
    /// Solves `problem` (valid, settings valid) into `v`; `closed` is the closed-form
    /// hierarchy's report when it was computable (for the levels' projected singular values),
    /// and then `v` holds the closed form's answer; `damping_rule` is its damping rule, which a
    /// level also gets over the inputs the limits leave free ([`FreeDamping`]).
    pub(crate) fn solve(
        &mut self,
        settings: &QpSettings,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
        closed: Option<SolveReport>,
        damping_rule: Damping,
    ) -> Result<SolveReport, SolverError> {
        // `v` holds the closed form's answer (when `closed` is there): what it puts past a
        // bound is frozen for the levels' damping over their free inputs.
        self.free
            .prepare(problem, damping_rule, closed.as_ref(), v.as_slice());
        let (m, n) = problem.jacobian.shape();
        self.held.resize(m, false);
        self.held.fill(false);
        self.targets.resize(m, 0.0);
        self.x.resize(n, 0.0);
        let mut iterations = self.feasible_start(settings, problem)?;
        let mut statuses = [LevelStatus::Optimal; crate::MAX_LEVELS];
        for (k, status) in statuses.iter_mut().enumerate().take(problem.level_count()) {
            let rows = problem.level_rows(k);
            let held = Held {
                rows: &self.held,
                targets: &self.targets,
            };
            let damping = self.free.level_damping(closed.as_ref(), k);
            self.dampings[k] = damping;
            let end = self.stage.solve(
                problem,
                level_objective(problem, k, damping),
                held,
                &self.x,
                settings.max_iter,
            );
            iterations = iterations.saturating_add(self.stage.iterations);
            match end {
                StageEnd::Overflow => {
                    return Err(SolverError::Overflow {
                        what: "a priority level's least squares",
                    });
                }
                StageEnd::Uncertified => *status = LevelStatus::Unsolved,
                StageEnd::Certified => {}
            }
            self.x.copy_from_slice(&self.stage.x);
            for r in rows.clone() {
                let value: f64 = (0..n).map(|j| problem.jacobian[(r, j)] * self.x[j]).sum();
                self.targets[r] = value;
                self.held[r] = true;
            }
            if k == 0 && settings.hard && !level_met(problem, &self.x, 0) {
                return Err(SolverError::QpFailed {
                    status: QpFailure::PrimalInfeasible,
                    iterations,
                });
            }
        }
        let preferred_certified = match self.last_stage_by_dual(settings, problem) {
            Some(spent) => {
                iterations = iterations.saturating_add(spent);
                true
            }
            None => {
                // The dual method could not certify it (degenerate rows): the primal stage.
                let held = Held {
                    rows: &self.held,
                    targets: &self.targets,
                };
                let end = self.stage.solve(
                    problem,
                    Objective::Preferred,
                    held,
                    &self.x,
                    settings.max_iter,
                );
                iterations = iterations.saturating_add(self.stage.iterations);
                if end == StageEnd::Overflow {
                    return Err(SolverError::Overflow {
                        what: "the preferred velocity's least squares",
                    });
                }
                if end == StageEnd::Certified {
                    self.x.copy_from_slice(&self.stage.x);
                }
                end == StageEnd::Certified
            }
        };
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = self.x[i].clamp(problem.lower[i], problem.upper[i]);
        }
        Ok(self.report(
            problem,
            v,
            closed,
            &statuses,
            iterations,
            preferred_certified,
        ))
    }

    /// The last stage, `min 1/2 (v - v0)^T M (v - v0)` with every level held as an equality on
    /// what it reached, by the certified dual active set; its iterations, or `None` when it
    /// cannot certify an answer (then `x` is unchanged).
    fn last_stage_by_dual(
        &mut self,
        settings: &QpSettings,
        problem: &VelocityProblem,
    ) -> Option<u32> {
        let held = self.held_problem.get_or_insert_with(|| problem.clone());
        if held.jacobian.shape() != problem.jacobian.shape()
            || held.constraint_matrix.shape() != problem.constraint_matrix.shape()
        {
            *held = problem.clone();
        } else {
            held.jacobian.copy_from(&problem.jacobian);
            held.preferred.copy_from(&problem.preferred);
            held.weights.copy_from(&problem.weights);
            held.lower.copy_from(&problem.lower);
            held.upper.copy_from(&problem.upper);
            held.constraint_matrix.copy_from(&problem.constraint_matrix);
            held.constraint_bound.copy_from(&problem.constraint_bound);
        }
        held.clear_levels();
        held.task_velocity.copy_from_slice(&self.targets);
        let engine = &mut self.last;
        let rows = problem.task_rows();
        let outcome = engine.solve(
            held,
            Level::single(rows, true),
            settings.rho,
            settings.max_iter,
        );
        if outcome.is_err() || !engine.certify(held) {
            return None;
        }
        self.x.copy_from_slice(&engine.x[..problem.inputs()]);
        Some(engine.iterations)
    }

    /// `v0` projected onto the limits, into `x`: the clamp when there are no rows `G v <= h`,
    /// else the certified dual active set with no task rows.
    fn feasible_start(
        &mut self,
        settings: &QpSettings,
        problem: &VelocityProblem,
    ) -> Result<u32, SolverError> {
        if problem.constraint_bound.is_empty() {
            for (i, x) in self.x.iter_mut().enumerate() {
                *x = problem.preferred[i].clamp(problem.lower[i], problem.upper[i]);
            }
            return Ok(0);
        }
        let engine = &mut self.start;
        let outcome = engine.solve(
            problem,
            Level::single(0, false),
            settings.rho,
            settings.max_iter,
        );
        let iterations = engine.iterations;
        match outcome {
            Err(status) => Err(SolverError::QpFailed { status, iterations }),
            Ok(()) if !engine.certify(problem) => Err(SolverError::QpFailed {
                status: QpFailure::NumericalError,
                iterations,
            }),
            Ok(()) => {
                self.x.copy_from_slice(&engine.x[..problem.inputs()]);
                Ok(iterations)
            }
        }
    }

    /// Whether the rows `rows` hold exactly at `x` (to the stage tolerance).
    /// The report of `v`, another method's answer to every stage (all levels optimal).
    /// `dampings` are the `lambda_k^2` its stages carried.
    pub(crate) fn report_of(
        &mut self,
        problem: &VelocityProblem,
        v: &DVector<f64>,
        closed: Option<SolveReport>,
        iterations: u32,
        dampings: &[f64],
    ) -> SolveReport {
        let statuses = [LevelStatus::Optimal; crate::MAX_LEVELS];
        let count = dampings.len().min(crate::MAX_LEVELS);
        self.dampings[..count].copy_from_slice(&dampings[..count]);
        self.report(problem, v, closed, &statuses, iterations, true)
    }

    fn report(
        &mut self,
        problem: &VelocityProblem,
        v: &DVector<f64>,
        closed: Option<SolveReport>,
        statuses: &[LevelStatus],
        iterations: u32,
        preferred_certified: bool,
    ) -> SolveReport {
        let m = problem.task_rows();
        if self.residual.len() != m {
            self.residual = DVector::zeros(m);
        }
        self.residual.copy_from(&problem.task_velocity);
        self.residual.gemv(1.0, &problem.jacobian, v, -1.0);
        let mut levels = LevelReports::default();
        let mut all_optimal = preferred_certified;
        let mut damping: f64 = 0.0;
        for (k, &status) in statuses.iter().enumerate().take(problem.level_count()) {
            let rows = problem.level_rows(k);
            let residual = self.residual.rows(rows.start, rows.len()).norm();
            let task = problem.task_velocity.rows(rows.start, rows.len()).norm();
            let mut level = LevelReport::new(rows.len(), residual, task);
            level.projected_min_singular_value = closed
                .and_then(|c| c.levels.get(k).map(|l| l.projected_min_singular_value))
                .unwrap_or(f64::NAN);
            level.status = status;
            level.damping = self.dampings[k];
            damping = damping.max(level.damping);
            // What the level's optimum leaves of `J v = b`: the slack of the penalised form.
            level.slack_norm = residual;
            all_optimal &= status == LevelStatus::Optimal;
            levels.push(level);
        }
        let (bound_count, worst_bound) = bound_violations(problem, v, &mut self.violated);
        let rows = problem.constraint_bound.len();
        if self.row_values.len() != rows {
            self.row_values = DVector::zeros(rows);
        }
        let (row_count, worst_row) = row_violations(problem, v, &mut self.row_values);
        SolveReport {
            status: if !all_optimal {
                SolveStatus::AlmostSolved
            } else if damping > 0.0 {
                SolveStatus::Damped
            } else {
                SolveStatus::Solved
            },
            iterations,
            closed_form: false,
            damping,
            min_eigenvalue: closed.map_or(f64::NAN, |c| c.min_eigenvalue),
            residual_norm: self.residual.norm(),
            slack_norm: self.residual.norm(),
            bound_violations: bound_count,
            worst_bound_violation: worst_bound,
            row_violations: row_count,
            worst_row_violation: worst_row,
            levels,
        }
    }
}

/// The damping `lambda^2` the closed form applied at level `k` (0 without a closed form): the
/// exact stage of a level near a singularity carries the same, `+ lambda^2 |v - v0|_M^2`, so
/// that its answer stays bounded and continuous. About `v0` at every level: with no limit
/// active the levels above moved `v` from `v0` only M-orthogonally to this level's freedom, so
/// the stage's minimiser is the damped closed form's, and the point is the same whatever path
/// the stages above took.
pub(crate) fn level_damping(closed: Option<&SolveReport>, k: usize) -> f64 {
    closed
        .and_then(|c| c.levels.get(k).map(|l| l.damping))
        .filter(|d| d.is_finite() && *d > 0.0)
        .unwrap_or(0.0)
}

/// Level `k`'s stage objective: its rows, with `lambda^2 |v - v0|_M^2` when `damping` is positive.
pub(crate) fn level_objective(problem: &VelocityProblem, k: usize, damping: f64) -> Objective<'_> {
    let rows = problem.level_rows(k);
    if damping > 0.0 {
        Objective::DampedRows {
            start: rows.start,
            end: rows.end,
            damping,
            reference: problem.preferred.as_slice(),
        }
    } else {
        Objective::Rows(rows.start, rows.end)
    }
}

/// Whether `v` meets level `k` exactly: every row's residual within [`STAGE_TOLERANCE`] of
/// the row's own scale, `1 + |b| + sum_j |J_rj v_j|`.
pub(crate) fn level_met(problem: &VelocityProblem, v: &[f64], k: usize) -> bool {
    problem.level_rows(k).all(|r| {
        let b = problem.task_velocity[r];
        let (value, spread) = (0..problem.inputs()).fold((0.0, 0.0), |(sum, spread), j| {
            let term = problem.jacobian[(r, j)] * v[j];
            (sum + term, spread + term.abs())
        });
        (value - b).abs() <= STAGE_TOLERANCE * (1.0 + b.abs() + spread)
    })
}

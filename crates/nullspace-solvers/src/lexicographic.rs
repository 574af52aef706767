//! What the two hierarchical QPs share (Clarabel's `qp_levels` and the active set's
//! `active_set_levels`, which solve the same lexicographic sequence, see `qp_levels`): the
//! band the levels above are held in, the slacks each level reached, the strictness guard,
//! and the end of a solve (clamp, polish, report). Both write a level's answer the same way:
//! `x = (v, s)` with the slack of task row `r` at `x[n + r - hard_rows]`.

use nalgebra::DVector;

use crate::polish::Polisher;
use crate::pseudo_inverse::{bound_violations, row_violations};
use crate::report::{LevelReport, LevelReports, LevelStatus};
use crate::{SolveReport, SolveStatus, VelocityProblem};

/// Relative half-width of the band the slacks of the levels above may move in.
pub(crate) const BAND: f64 = 1e-7;

/// How far the levels of a solve got.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Progress {
    /// `Solved`, or `AlmostSolved` when a level was solved at reduced accuracy or dropped.
    pub(crate) status: SolveStatus,
    /// Iterations of every level.
    pub(crate) iterations: u32,
    /// Levels whose answer stands (`1..=solved_levels`).
    pub(crate) solved_levels: usize,
}

/// The state of a hierarchical solve: the slack each task row reached at its own level, the
/// answer of the last level that stands, and the report's buffers.
#[derive(Debug, Clone, Default)]
pub(crate) struct Sequence {
    /// The slack each task row reached at its own level (0 for hard rows and rows not reached).
    pub(crate) slacks: Vec<f64>,
    answer: DVector<f64>,
    violated: Vec<usize>,
    row_values: DVector<f64>,
    residual: DVector<f64>,
}

impl Sequence {
    /// Starts the levels of `problem`: no slack reached yet.
    pub(crate) fn start(&mut self, problem: &VelocityProblem) {
        self.slacks.resize(problem.task_rows(), 0.0);
        self.slacks.fill(0.0);
        if self.answer.len() != problem.inputs() {
            self.answer = DVector::zeros(problem.inputs());
        }
    }

    /// Takes `x = (v, s)`, the answer of level `k`, unless it moves a level above out of twice
    /// its band (the strictness guard: then the answer of the levels above stands, and `false`).
    pub(crate) fn accept(
        &mut self,
        problem: &VelocityProblem,
        k: usize,
        hard_rows: usize,
        x: &[f64],
    ) -> bool {
        let n = problem.inputs();
        let rows = problem.level_rows(k);
        if x.len() < n + rows.end.saturating_sub(hard_rows) {
            return false;
        }
        if k > 0 && !holds_levels_above(problem, &x[..n], &self.slacks[..rows.start]) {
            return false;
        }
        for r in rows {
            if r >= hard_rows {
                self.slacks[r] = x[n + r - hard_rows];
            }
        }
        self.answer.copy_from_slice(&x[..n]);
        true
    }

    /// Writes the answer of the last level that stands (clamped into the bounds) into `v`,
    /// polishes it when every level was solved, and reports. `closed` is the closed-form
    /// hierarchy's report when it was computable (its projected singular values and eigenvalue).
    pub(crate) fn finish(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
        closed: Option<SolveReport>,
        progress: Progress,
        polisher: &mut Polisher,
    ) -> SolveReport {
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = self.answer[i].clamp(problem.lower[i], problem.upper[i]);
        }
        let polished = progress.solved_levels == problem.level_count()
            && match polisher.polish(problem, v) {
                Some(exact) => {
                    // Within 1e-12 of the box; clamped so that every bound holds exactly.
                    for (i, vi) in v.iter_mut().enumerate() {
                        *vi = exact[i].clamp(problem.lower[i], problem.upper[i]);
                    }
                    true
                }
                None => false,
            };
        let report = self.report(problem, v, closed, progress);
        if polished {
            without_slack(report)
        } else {
            report
        }
    }

    fn report(
        &mut self,
        problem: &VelocityProblem,
        v: &DVector<f64>,
        closed: Option<SolveReport>,
        progress: Progress,
    ) -> SolveReport {
        let m = problem.task_rows();
        if self.residual.len() != m {
            self.residual = DVector::zeros(m);
        }
        self.residual.copy_from(&problem.task_velocity);
        self.residual.gemv(1.0, &problem.jacobian, v, -1.0);
        let mut levels = LevelReports::default();
        let mut slack_squared = 0.0;
        for k in 0..problem.level_count() {
            let rows = problem.level_rows(k);
            let residual = self.residual.rows(rows.start, rows.len()).norm();
            let task = problem.task_velocity.rows(rows.start, rows.len()).norm();
            let mut level = LevelReport::new(rows.len(), residual, task);
            level.projected_min_singular_value = closed
                .and_then(|c| c.levels.get(k).map(|l| l.projected_min_singular_value))
                .unwrap_or(f64::NAN);
            let slack = if k < progress.solved_levels {
                self.slacks[rows].iter().map(|s| s * s).sum::<f64>()
            } else {
                f64::NAN
            };
            slack_squared += slack;
            level.slack_norm = slack.sqrt();
            if k >= progress.solved_levels {
                level.status = LevelStatus::Unsolved;
            }
            levels.push(level);
        }
        let (bound_count, worst_bound) = bound_violations(problem, v, &mut self.violated);
        if self.row_values.len() != problem.constraint_bound.len() {
            self.row_values = DVector::zeros(problem.constraint_bound.len());
        }
        let (row_count, worst_row) = row_violations(problem, v, &mut self.row_values);
        SolveReport {
            status: progress.status,
            iterations: progress.iterations,
            closed_form: false,
            damping: 0.0,
            min_eigenvalue: closed.map_or(f64::NAN, |c| c.min_eigenvalue),
            residual_norm: self.residual.norm(),
            slack_norm: slack_squared.sqrt(),
            bound_violations: bound_count,
            worst_bound_violation: worst_bound,
            row_violations: row_count,
            worst_row_violation: worst_row,
            levels,
        }
    }
}

/// A polished answer has no slack: each level's slack is its residual.
fn without_slack(mut report: SolveReport) -> SolveReport {
    let mut total = 0.0;
    for k in 0..report.levels.len() {
        if let Some(level) = report.levels.get_mut(k) {
            level.slack_norm = level.residual_norm;
            total += level.residual_norm * level.residual_norm;
        }
    }
    report.slack_norm = f64::sqrt(total);
    report
}

/// Whether `v` keeps every task row above (one per slack in `slacks`) within twice its band of
/// the slack its level reached.
fn holds_levels_above(problem: &VelocityProblem, v: &[f64], slacks: &[f64]) -> bool {
    slacks.iter().enumerate().all(|(r, &slack)| {
        let achieved: f64 = (0..v.len()).map(|j| problem.jacobian[(r, j)] * v[j]).sum();
        let band = BAND * (1.0 + problem.task_velocity[r].abs());
        (problem.task_velocity[r] - achieved - slack).abs() <= 2.0 * band
    })
}

//! The certified dense active-set QP: the same problem as `ClarabelQp`, solved in about a
//! microsecond by a warm-started dual active-set method (with priority levels, one such solve
//! per level: `active_set_levels`).

use nalgebra::DVector;

use crate::active_set_levels::ActiveSetLevels;
use crate::dual_active_set::{DualActiveSet, Level};
use crate::exact::ExactLevels;
use crate::polish::Polisher;
use crate::pseudo_inverse::{bound_violations, row_violations};
use crate::qp::{FastPath, fast_path};
use crate::report::{LevelReport, LevelReports};
use crate::{
    ClarabelQp, Damping, PseudoInverse, QpFailure, QpFormulation, QpSettings, RedundancySolver,
    SolveReport, SolveStatus, SolverError, VelocityProblem,
};

/// Largest task slack (relative to `1 + |b|`) for which a polish is tried.
const POLISH_SLACK: f64 = 1e-3;

/// `min 1/2 (v - v0)^T M (v - v0) + rho/2 sum_r w_r s_r^2  s.t.  J v + s = b,  lo <= v <= hi,
/// G v <= h` (with `hard`: `J v = b`, no slack), solved by a dense dual active-set method
/// (Goldfarb and Idnani 1983) and certified by its KKT conditions.
///
/// Like [`ClarabelQp`] it first computes the closed form ([`PseudoInverse`]) and returns it when
/// it is undamped and breaks no bound or row (`fast_path`). Otherwise the dual method starts
/// from the unconstrained minimum `v = v0`, takes the task equalities, then the previous
/// solve's active bounds and rows (warm start: in a control loop they are usually the same,
/// and the solve is then one factorisation and no search), and adds violated constraints until
/// none is left. The Hessian `diag(M, rho W)` is diagonal in the variables `(v, s)`, so no
/// Cholesky is needed and the scaled normals stay well conditioned however large `rho` is;
/// the active normals are kept as a QR factorisation, updated column by column.
///
/// Certification: the answer is returned only if it passes a KKT check with tolerance `1e-9`
/// relative to each quantity's scale (`1 + |b| + sum |a_j x_j|` for constraints): every task
/// equality, bound and row holds, the active ones with equality, the multipliers of active
/// inequalities are non-negative, and stationarity `H x + g + A^T lambda = 0` holds per
/// component. Otherwise the solve is a [`SolverError::QpFailed`]: [`QpFailure::PrimalInfeasible`]
/// when a violated constraint is a non-negative combination of the active ones (a Farkas
/// certificate: crossed rows, or a hard task the limits forbid), [`QpFailure::MaxIterations`]
/// past the limit, [`QpFailure::NumericalError`] when the check fails.
///
/// Iterations (each one adds or drops a constraint) are limited to `max(max_iter, 3 (m + 2 n +
/// p))`; each costs `O(N k)` flops for an add and `O(N k^2)` for a drop (`N = n + m` variables,
/// `k <= N` active constraints), so a solve's worst case is fixed by the shape. Ties (most
/// violated constraint, leaving constraint) go to the lowest index, so the method is
/// deterministic; degenerate constraints (duplicate rows, equal bounds, weakly active ones)
/// are either not violated (never added) or linearly dependent on the active set (then a dual
/// step drops one, or they prove infeasibility).
///
/// Without `hard`, the answer is then polished exactly as `ClarabelQp` polishes its own: with
/// the active bounds fixed and no row near active, the closed form of the rest is the optimum
/// of the hard task when it keeps every limit and its multipliers have the right signs, which
/// removes the `O(1/rho)` slack bias. It is skipped when the slack exceeds `1e-3 (1 + |b|)`
/// (a task the limits make infeasible, where the polish cannot succeed).
///
/// Problems with several priority levels ([`VelocityProblem::set_levels`]) or non-unit task
/// weights are solved as the same lexicographic sequence as [`ClarabelQp`]'s hierarchy (one QP
/// per level, the slacks of the levels above held in a band of half-width `1e-7 (1 + |b_r|)`
/// around the slack their level reached; `hard` makes level 1 an equality), each level by the
/// same dual active set with its own warm start (that level's active set of the previous
/// solve), certified by the same KKT check. The closed-form hierarchy is the fast path, and
/// the last level's answer is polished as Clarabel's is. A level that the active set cannot
/// certify (numerical failure, iteration limit) is solved by Clarabel instead, and the levels
/// below it go on with the active set ([`clarabel_levels`](Self::clarabel_levels) counts them;
/// none in 20,000 random hierarchies); a certified infeasible level 1 is
/// [`QpFailure::PrimalInfeasible`]. The per-level reports are those of Clarabel's hierarchy;
/// `iterations` counts the adds and drops of every level (and Clarabel's iterations for a
/// level it solved).
/// Each level's iterations are limited as above, so a solve's worst case is fixed by the shape
/// and the number of levels.
///
/// Buffers are sized on the first solve of a shape (the polish step's on its first polish);
/// later solves of that shape allocate nothing, with levels too (unless a level falls back to
/// Clarabel, whose solve allocates).
///
/// ```
/// use nalgebra::DVector;
/// use nullspace_solvers::{ActiveSetQp, RedundancySolver, VelocityProblem};
/// let mut problem = VelocityProblem::new(1, 2);
/// problem.jacobian.copy_from_slice(&[1.0, 1.0]);
/// problem.task_velocity[0] = 2.0;
/// problem.upper[0] = 0.5; // the closed form would give v = (1, 1)
/// let mut v = DVector::zeros(2);
/// let report = ActiveSetQp::default().solve(&problem, &mut v).unwrap();
/// assert!(!report.closed_form);
/// assert!((v[0] - 0.5).abs() < 1e-12 && (v[1] - 1.5).abs() < 1e-12);
/// ```
pub struct ActiveSetQp {
    settings: QpSettings,
    closed_form: PseudoInverse,
    engine: DualActiveSet,
    polisher: Polisher,
    levels: ActiveSetLevels,
    exact: ExactLevels,
    violated: Vec<usize>,
    row_values: DVector<f64>,
    residual: DVector<f64>,
}

impl Default for ActiveSetQp {
    fn default() -> Self {
        ActiveSetQp::new(QpSettings::default())
    }
}

impl std::fmt::Debug for ActiveSetQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ActiveSetQp")
            .field("settings", &self.settings)
            .finish_non_exhaustive()
    }
}

impl ActiveSetQp {
    /// An active-set QP solver with `settings` (its `method` field is not read).
    pub fn new(settings: QpSettings) -> Self {
        ActiveSetQp::with_damping(settings, Damping::default())
    }

    /// An active-set QP solver whose closed-form fast path uses `damping` near singularities.
    pub fn with_damping(settings: QpSettings, damping: Damping) -> Self {
        ActiveSetQp {
            settings,
            closed_form: PseudoInverse::with_damping(damping),
            engine: DualActiveSet::default(),
            polisher: Polisher::default(),
            levels: ActiveSetLevels::default(),
            exact: ExactLevels::default(),
            violated: Vec::new(),
            row_values: DVector::zeros(0),
            residual: DVector::zeros(0),
        }
    }

    /// The settings in use.
    pub fn settings(&self) -> QpSettings {
        self.settings
    }

    /// How many priority levels of the last solve Clarabel answered because the active set
    /// could not certify them (0 for a problem without levels; see the type's documentation).
    pub fn clarabel_levels(&self) -> usize {
        self.levels.fallbacks()
    }
}

impl RedundancySolver for ActiveSetQp {
    fn name(&self) -> &'static str {
        "active-set"
    }

    fn solve(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<SolveReport, SolverError> {
        ClarabelQp::validate_settings(&self.settings)?;
        let closed = match fast_path(&mut self.closed_form, &self.settings, problem, v)? {
            FastPath::Answer(report) => return Ok(report),
            FastPath::Candidate(closed) => closed,
        };
        if self.settings.formulation == QpFormulation::Exact {
            let damping = self.closed_form.damping();
            return self
                .exact
                .solve(&self.settings, problem, v, closed, damping);
        }
        if !problem.is_single_level() {
            return self
                .levels
                .solve(&self.settings, problem, v, closed, &mut self.polisher);
        }
        let hard = self.settings.hard;
        let engine = &mut self.engine;
        let failed = |status, engine: &DualActiveSet| SolverError::QpFailed {
            status,
            iterations: engine.iterations,
        };
        engine
            .solve(
                problem,
                Level::single(problem.task_rows(), hard),
                self.settings.rho,
                self.settings.max_iter,
            )
            .map_err(|status| failed(status, engine))?;
        if !engine.certify(problem) {
            return Err(failed(QpFailure::NumericalError, engine));
        }
        let (m, n) = problem.jacobian.shape();
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = engine.x[i].clamp(problem.lower[i], problem.upper[i]);
        }
        // Polish only when the slack is small enough to be the O(1/rho) bias of a feasible
        // task: a slack above POLISH_SLACK (relative) means task multipliers rho |s| so large
        // that the closed form of the rest could not be accepted (it would be damped).
        let slack_max = engine.x[n..].iter().fold(0.0f64, |a, s| a.max(s.abs()));
        let task_max = problem.task_velocity.amax();
        let polished = !hard
            && slack_max <= POLISH_SLACK * (1.0 + task_max)
            && match self.polisher.polish(problem, v) {
                Some(exact) => {
                    v.copy_from(exact);
                    true
                }
                None => false,
            };
        let slack_norm = if hard || polished {
            0.0
        } else {
            engine.x[n..].iter().map(|s| s * s).sum::<f64>().sqrt()
        };
        if self.residual.len() != m {
            self.residual = DVector::zeros(m);
        }
        self.residual.copy_from(&problem.task_velocity);
        self.residual.gemv(1.0, &problem.jacobian, v, -1.0);
        let residual_norm = self.residual.norm();
        let (bound_count, worst_bound) = bound_violations(problem, v, &mut self.violated);
        let rows = problem.constraint_bound.len();
        if self.row_values.len() != rows {
            self.row_values = DVector::zeros(rows);
        }
        let (row_count, worst_row) = row_violations(problem, v, &mut self.row_values);
        let mut levels = LevelReports::default();
        let mut level = LevelReport::new(m, residual_norm, problem.task_velocity.norm());
        level.projected_min_singular_value = closed
            .and_then(|c| c.levels.first().map(|l| l.projected_min_singular_value))
            .unwrap_or(f64::NAN);
        level.slack_norm = slack_norm;
        levels.push(level);
        Ok(SolveReport {
            status: SolveStatus::Solved,
            iterations: engine.iterations,
            closed_form: false,
            damping: 0.0,
            min_eigenvalue: closed.map_or(f64::NAN, |c| c.min_eigenvalue),
            residual_norm,
            slack_norm,
            bound_violations: bound_count,
            worst_bound_violation: worst_bound,
            row_violations: row_count,
            worst_row_violation: worst_row,
            levels,
        })
    }
}

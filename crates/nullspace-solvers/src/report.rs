//! What a solver says about its answer.

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SolveStatus {
    /// The answer is the optimum of the problem as posed.
    Solved,
    /// The answer was damped near a singularity: `J v = b` holds only approximately.
    Damped,
    /// An iterative solver stopped at reduced accuracy (Clarabel's `AlmostSolved`).
    AlmostSolved,
}

impl SolveStatus {
    /// `solved`, `damped` or `almost-solved`, as reports write it.
    pub fn name(self) -> &'static str {
        match self {
            SolveStatus::Solved => "solved",
            SolveStatus::Damped => "damped",
            SolveStatus::AlmostSolved => "almost-solved",
        }
    }
}

/// Facts about one solve, cheap to copy (no heap): the control step stays allocation-free.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SolveReport {
    /// How the solve ended.
    pub status: SolveStatus,
    /// Iterations of an iterative solver (0 for closed forms).
    pub iterations: u32,
    /// Whether the closed form produced the answer.
    pub closed_form: bool,
    /// Damping `lambda^2` added to `J M^-1 J^T` (0 away from singularities).
    pub damping: f64,
    /// Smallest eigenvalue of `J M^-1 J^T` when it was computed (near singularities), else a
    /// certified lower bound of it; NaN when the closed form could not compute it (overflow).
    pub min_eigenvalue: f64,
    /// Norm of the task residual `J v - b`.
    pub residual_norm: f64,
    /// Norm of the task slack: what the QP left of `J v = b` (the residual for the exact
    /// levels, the slack variables for the penalised ones; 0 for the closed form).
    pub slack_norm: f64,
    /// Number of inputs outside `lo <= v <= hi` (the closed form reports, it does not clamp).
    pub bound_violations: usize,
    /// Largest amount by which an input leaves its bounds (0 when none does).
    pub worst_bound_violation: f64,
    /// Number of rows of `G v <= h` broken.
    pub row_violations: usize,
    /// Largest `G v - h` over broken rows (0 when none is).
    pub worst_row_violation: f64,
    /// Per priority level facts, level 1 first (one entry for a problem without levels).
    pub levels: LevelReports,
}

impl SolveReport {
    /// The report of a command no solver computed (a caller's stop command): solved status,
    /// no iterations, infinite residual, NaN eigenvalue, nothing broken.
    pub fn uncomputed() -> Self {
        SolveReport {
            status: SolveStatus::Solved,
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
            levels: LevelReports::default(),
        }
    }
}

/// The most priority levels a [`VelocityProblem`](crate::VelocityProblem) may have: the
/// per-level reports live inline in the [`SolveReport`], so that it stays `Copy` and a solve
/// allocates nothing.
pub const MAX_LEVELS: usize = 6;

/// A level counts as met when `|J_k v - b_k| <= LEVEL_TOLERANCE (1 + |b_k|)`.
///
/// Loose enough for the QP, whose levels hold to its interior-point tolerance and the band of
/// the levels above (see `ClarabelQp`), tight against damping, which leaves residuals orders
/// of magnitude larger.
pub const LEVEL_TOLERANCE: f64 = 1e-6;

/// Whether a priority level's answer is its optimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LevelStatus {
    /// The level is at its optimum with the levels above held: certified by its KKT
    /// conditions, or answered by the closed form.
    Optimal,
    /// No certified optimum: the level's stage stopped at the iteration limit or failed its
    /// certificate (the exact formulation; the command then holds what it reached), or it was
    /// left unsolved (the slack-penalised formulation: the answer of the levels above stands).
    Unsolved,
}

impl LevelStatus {
    /// `optimal` or `unsolved`, as summaries write it.
    pub fn name(self) -> &'static str {
        match self {
            LevelStatus::Optimal => "optimal",
            LevelStatus::Unsolved => "unsolved",
        }
    }
}

/// Facts about one priority level of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct LevelReport {
    /// Task rows in the level.
    pub rows: usize,
    /// `|J_k v - b_k|` (unweighted) for the command returned.
    pub residual_norm: f64,
    /// Whether the residual is within [`LEVEL_TOLERANCE`].
    pub met: bool,
    /// Smallest singular value of the level's weighted Jacobian `W_k^(1/2) J_k M^(-1/2)`
    /// projected into the null space of the levels above (0 when the level has more rows than
    /// that null space has dimensions). Small: a higher level took this level's freedom.
    ///
    /// For a problem without levels and task weights (the original closed form), the square
    /// root of [`SolveReport::min_eigenvalue`], a certified lower bound away from singularities.
    pub projected_min_singular_value: f64,
    /// Damping `lambda^2` the closed form used at this level (0 away from singularities).
    pub damping: f64,
    /// Norm of the level's QP slack (its residual for exact levels; 0 for the closed form and
    /// hard levels).
    pub slack_norm: f64,
    /// Whether the level is at its optimum.
    pub status: LevelStatus,
}

impl LevelReport {
    const EMPTY: LevelReport = LevelReport {
        rows: 0,
        residual_norm: 0.0,
        met: true,
        projected_min_singular_value: f64::NAN,
        damping: 0.0,
        slack_norm: 0.0,
        status: LevelStatus::Optimal,
    };

    /// A level of `rows` rows with the given facts; `met` is derived from [`LEVEL_TOLERANCE`].
    pub(crate) fn new(rows: usize, residual_norm: f64, task_norm: f64) -> Self {
        LevelReport {
            rows,
            residual_norm,
            met: residual_norm <= LEVEL_TOLERANCE * (1.0 + task_norm),
            ..LevelReport::EMPTY
        }
    }
}

/// The per-level reports of a solve: a fixed-capacity list (at most [`MAX_LEVELS`]), indexed
/// like a slice (`report.levels[0]` is level 1). Equal when the levels reported are.
#[derive(Debug, Clone, Copy)]
pub struct LevelReports {
    len: usize,
    levels: [LevelReport; MAX_LEVELS],
}

impl Default for LevelReports {
    fn default() -> Self {
        LevelReports {
            len: 0,
            levels: [LevelReport::EMPTY; MAX_LEVELS],
        }
    }
}

impl LevelReports {
    /// The levels' reports, level 1 first.
    pub fn as_slice(&self) -> &[LevelReport] {
        &self.levels[..self.len]
    }

    /// Number of levels reported.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no level is reported (a command no solver computed).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether every level was met.
    pub fn all_met(&self) -> bool {
        self.as_slice().iter().all(|level| level.met)
    }

    /// Appends a level; ignored past [`MAX_LEVELS`] (problems cannot have more).
    pub(crate) fn push(&mut self, level: LevelReport) {
        if self.len < MAX_LEVELS {
            self.levels[self.len] = level;
            self.len += 1;
        }
    }

    /// The report of level `k` (0-based), mutable.
    pub(crate) fn get_mut(&mut self, k: usize) -> Option<&mut LevelReport> {
        self.levels[..self.len].get_mut(k)
    }
}

impl PartialEq for LevelReports {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl std::ops::Deref for LevelReports {
    type Target = [LevelReport];

    fn deref(&self) -> &[LevelReport] {
        self.as_slice()
    }
}

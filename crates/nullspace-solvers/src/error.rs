//! Typed solver errors.

/// Why a solver could not produce a command.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolverError {
    /// A part of the problem has the wrong size.
    #[error("velocity problem: {what} is {found}, expected {expected}")]
    DimensionMismatch {
        /// Which part (`task velocity b`, `weights`, ...).
        what: &'static str,
        /// Expected size.
        expected: String,
        /// Size found.
        found: String,
    },
    /// A part of the problem holds NaN or an infinity where a finite number is needed.
    #[error("velocity problem: {what}[{index}] is {}; it must be finite", nullspace_fmt::Number(*.value))]
    NonFinite {
        /// Which part.
        what: &'static str,
        /// Flat index of the bad entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// An input weight is not strictly positive and finite, or so small that `1 / w` overflows.
    #[error(
        "velocity problem: weight {index} is {}; input weights must be positive and finite, and at least {MIN_WEIGHT:e} so that 1/w is finite",
        nullspace_fmt::Number(*.value)
    )]
    InvalidWeight {
        /// Input index.
        index: usize,
        /// The weight.
        value: f64,
    },
    /// A task-row weight is not strictly positive and finite (or below [`MIN_WEIGHT`]).
    #[error(
        "velocity problem: task weight {index} is {}; task weights must be positive and finite, and at least {MIN_WEIGHT:e}",
        nullspace_fmt::Number(*.value)
    )]
    InvalidTaskWeight {
        /// Task row index.
        index: usize,
        /// The weight.
        value: f64,
    },
    /// The priority levels do not partition the task rows.
    #[error("velocity problem: priority levels {levels} {problem}")]
    InvalidLevels {
        /// The rows per level, as given.
        levels: String,
        /// Which rule they break.
        problem: String,
    },
    /// A lower bound exceeds its upper bound.
    #[error(
        "velocity problem: bounds of input {index} are crossed (lower {lower} > upper {upper})"
    )]
    CrossedBounds {
        /// Input index.
        index: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A valid problem whose answer does not fit in `f64`: its numbers are so large (or the
    /// Jacobian so weak against them) that an intermediate result overflowed.
    #[error(
        "velocity problem: {what} overflows f64 (the task, Jacobian or weights span too many orders of magnitude)"
    )]
    Overflow {
        /// Which intermediate result overflowed.
        what: &'static str,
    },
    /// The QP solver stopped without a usable answer; the status says why.
    #[error("QP solver failed after {iterations} iterations: {status}")]
    QpFailed {
        /// Why Clarabel stopped.
        status: QpFailure,
        /// Interior-point iterations spent.
        iterations: u32,
    },
    /// Clarabel refused the problem data or an update of it.
    #[error("QP setup: {0}")]
    QpSetup(String),
    /// A solver setting is out of range.
    #[error("solver setting `{field}` is {}; {expected}", nullspace_fmt::Number(*.value))]
    InvalidSetting {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
}

/// The smallest input weight accepted, the smallest normal `f64` (about 2.2e-308): far enough
/// above the subnormals that `1 / w` (about 4.5e307) is finite.
pub const MIN_WEIGHT: f64 = f64::MIN_POSITIVE;

impl SolverError {
    /// Whether the solver ran and failed on a valid problem (so a fallback command makes sense),
    /// as opposed to being given an invalid problem.
    pub fn is_solver_failure(&self) -> bool {
        matches!(
            self,
            SolverError::QpFailed { .. } | SolverError::Overflow { .. }
        )
    }
}

/// Every way a Clarabel solve can end without a command (its non-solved statuses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum QpFailure {
    /// The constraints cannot all hold (hard mode with bounds that forbid the task).
    PrimalInfeasible,
    /// Primal infeasible at reduced accuracy.
    AlmostPrimalInfeasible,
    /// The objective is unbounded below (cannot happen with positive weights).
    DualInfeasible,
    /// Dual infeasible at reduced accuracy.
    AlmostDualInfeasible,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// A numerical error stopped the solver.
    NumericalError,
    /// The solver made no progress.
    InsufficientProgress,
    /// A user callback stopped the solver.
    CallbackTerminated,
    /// The solver did not run.
    Unsolved,
}

impl std::fmt::Display for QpFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let text = match self {
            QpFailure::PrimalInfeasible => {
                "primal infeasible (the bounds and rows forbid the task)"
            }
            QpFailure::AlmostPrimalInfeasible => "almost primal infeasible",
            QpFailure::DualInfeasible => "dual infeasible",
            QpFailure::AlmostDualInfeasible => "almost dual infeasible",
            QpFailure::MaxIterations => "iteration limit reached",
            QpFailure::MaxTime => "time limit reached",
            QpFailure::NumericalError => "numerical error",
            QpFailure::InsufficientProgress => "insufficient progress",
            QpFailure::CallbackTerminated => "stopped by a callback",
            QpFailure::Unsolved => "not solved",
        };
        f.write_str(text)
    }
}

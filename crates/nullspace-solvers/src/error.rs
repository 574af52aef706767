//! Typed solver errors.

/// Why a solver could not produce a command.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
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
    #[error("velocity problem: {what}[{index}] is {value}; it must be finite")]
    NonFinite {
        /// Which part.
        what: &'static str,
        /// Flat index of the bad entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// An input weight is not strictly positive.
    #[error(
        "velocity problem: weight {index} is {value}; input weights must be positive and finite"
    )]
    InvalidWeight {
        /// Input index.
        index: usize,
        /// The weight.
        value: f64,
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
}

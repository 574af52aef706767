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
    /// Norm of the task slack (0 for solvers without slack).
    pub slack_norm: f64,
    /// Number of inputs outside `lo <= v <= hi` (the closed form reports, it does not clamp).
    pub bound_violations: usize,
    /// Largest amount by which an input leaves its bounds (0 when none does).
    pub worst_bound_violation: f64,
    /// Number of rows of `G v <= h` broken.
    pub row_violations: usize,
    /// Largest `G v - h` over broken rows (0 when none is).
    pub worst_row_violation: f64,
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
        }
    }
}

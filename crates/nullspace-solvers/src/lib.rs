//! Redundancy solvers for nullspace: pure linear algebra, no robots.
//!
//! A [`VelocityProblem`] holds the task Jacobian `J`, task velocity `b`, preferred velocity
//! `v0`, input weights, bounds and inequality rows; a [`RedundancySolver`] turns it into the
//! command `v`. [`PseudoInverse`] is the paper's closed form (eq. 7) with weights and damping.

mod dense;
mod error;
mod problem;
mod pseudo_inverse;
mod report;

pub use error::SolverError;
pub use problem::VelocityProblem;
pub use pseudo_inverse::{Damping, PseudoInverse, bound_violations, row_violations};
pub use report::{SolveReport, SolveStatus};

use nalgebra::DVector;

/// Anything that resolves redundancy: closed form, QP, or a user's own solver.
///
/// `solve` writes the command into `v` (length n) and reports how it got there. Implementations
/// keep their buffers between calls so that the control step allocates nothing.
pub trait RedundancySolver: Send {
    /// Short name used in logs and on the command line.
    fn name(&self) -> &'static str;

    /// Solves `problem`, writing the command into `v`.
    fn solve(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<SolveReport, SolverError>;
}

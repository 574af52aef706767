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

/// Manipulability `w = sqrt(det(J J^T))` of an m x n Jacobian, using `gram` (m x m) as scratch.
///
/// Zero when `J` is rank deficient. Allocates only if `gram` has the wrong shape.
///
/// ```
/// use nalgebra::DMatrix;
/// let j = DMatrix::from_row_slice(2, 3, &[2.0, 0.0, 0.0, 0.0, 3.0, 0.0]);
/// let mut scratch = DMatrix::zeros(2, 2);
/// assert!((nullspace_solvers::manipulability(&j, &mut scratch) - 6.0).abs() < 1e-12);
/// ```
pub fn manipulability(jacobian: &nalgebra::DMatrix<f64>, gram: &mut nalgebra::DMatrix<f64>) -> f64 {
    let m = jacobian.nrows();
    if gram.shape() != (m, m) {
        *gram = nalgebra::DMatrix::zeros(m, m);
    }
    for i in 0..m {
        for j in 0..=i {
            let value = jacobian.row(i).dot(&jacobian.row(j));
            gram[(i, j)] = value;
            gram[(j, i)] = value;
        }
    }
    if dense::cholesky_in_place(gram) {
        (0..m).map(|i| gram[(i, i)]).product()
    } else {
        0.0
    }
}

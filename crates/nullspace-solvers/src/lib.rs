//! Redundancy solvers for nullspace: pure linear algebra, no robots.
//!
//! A [`VelocityProblem`] holds the task Jacobian `J`, task velocity `b`, preferred velocity
//! `v0`, input weights, bounds and inequality rows; a [`RedundancySolver`] turns it into the
//! command `v`. [`PseudoInverse`] is the paper's closed form (eq. 7) with weights and damping;
//! `ClarabelQp` (feature `qp`, on by default) adds bounds and inequality rows through a Clarabel
//! QP, with the closed form as its fast path.
//!
//! Strict task priorities: [`VelocityProblem::set_levels`] splits the task rows into levels
//! (level 1 highest) and [`VelocityProblem::task_weights`] weights rows within a level. The
//! closed form then resolves the levels by recursive null-space projection, the QP as a
//! lexicographic hierarchy of one QP per level (Clarabel's, or the dense active set's); [`SolveReport::levels`] holds a
//! [`LevelReport`] per level (residual, met, projected singular value, slack).
//!
//! Without the `qp` feature the crate depends on nalgebra and thiserror only: the closed form,
//! the [`dense`] kernels and [`Manipulability`] stay, and so do [`QpFailure`] and
//! [`SolverError::QpFailed`] (plain enums a controller's fallback matches on).

#![warn(missing_docs)]

#[cfg(feature = "qp")]
mod active_set;
#[cfg(feature = "qp")]
mod active_set_levels;
#[cfg(feature = "qp")]
mod clarabel_glue;
pub mod dense;
#[cfg(feature = "qp")]
mod dual_active_set;
mod error;
#[cfg(feature = "qp")]
mod exact;
mod fixed_closed_form;
mod hierarchy;
#[cfg(feature = "qp")]
mod lexicographic;
#[cfg(feature = "qp")]
mod polish;
mod problem;
mod pseudo_inverse;
#[cfg(feature = "qp")]
mod qp;
#[cfg(feature = "qp")]
mod qp_levels;
mod report;

#[cfg(feature = "qp")]
pub use active_set::ActiveSetQp;
pub use error::{MIN_WEIGHT, QpFailure, SolverError};
pub use problem::VelocityProblem;
pub use pseudo_inverse::{Damping, PseudoInverse, ROW_TOLERANCE, bound_violations, row_violations};
#[cfg(feature = "qp")]
pub use qp::{ClarabelQp, QpFormulation, QpMethod, QpSettings};
pub use report::{
    LEVEL_TOLERANCE, LevelReport, LevelReports, LevelStatus, MAX_LEVELS, SolveReport, SolveStatus,
};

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

    /// Solves `problem` as [`solve`](Self::solve) does, for a caller that checked
    /// [`VelocityProblem::validate_shape`] when it last changed the problem's sizes, levels or
    /// weights (a controller that built the problem itself), so that a step need not check them
    /// again. The values (`J`, `b`, `v0`, the bounds, `G`, `h`) may go unchecked up front by a
    /// solver that never hands back a non-finite command from non-finite data: it fails with
    /// [`SolverError::Overflow`] instead, and the caller runs [`VelocityProblem::validate`] after a
    /// failure to name the value at fault. By default the same as `solve`.
    fn solve_shape_validated(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<SolveReport, SolverError> {
        self.solve(problem, v)
    }
}

/// Manipulability `w = sqrt(det(J J^T))` of m x n Jacobians, with its own scratch space.
///
/// Zero when `J` is rank deficient. Allocates only when the row count changes.
///
/// ```
/// use nalgebra::DMatrix;
/// let j = DMatrix::from_row_slice(2, 3, &[2.0, 0.0, 0.0, 0.0, 3.0, 0.0]);
/// let mut manipulability = nullspace_solvers::Manipulability::default();
/// assert!((manipulability.compute(&j) - 6.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Default)]
pub struct Manipulability {
    gram: nalgebra::DMatrix<f64>,
    inverse_diagonal: DVector<f64>,
}

impl Manipulability {
    /// `sqrt(det(J J^T))`.
    pub fn compute(&mut self, jacobian: &nalgebra::DMatrix<f64>) -> f64 {
        let m = jacobian.nrows();
        if self.gram.shape() != (m, m) {
            self.gram = nalgebra::DMatrix::zeros(m, m);
            self.inverse_diagonal = DVector::zeros(m);
        }
        dense::weighted_gram(jacobian, None, &mut self.gram);
        // det(J J^T) is the squared product of the Cholesky pivots; a failed pivot is rank loss.
        if dense::cholesky_in_place(&mut self.gram, &mut self.inverse_diagonal) {
            self.gram.diagonal().product()
        } else {
            0.0
        }
    }
}

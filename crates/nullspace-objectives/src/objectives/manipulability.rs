//! Manipulability gradient: `v0 = k grad w(q)` with `w = sqrt(det(J J^T))`, analytic.
//!
//! The derivative of the geometric Jacobian (a kinematic Hessian) follows from its columns
//! alone. With `(v_i, w_i)` the linear and angular parts of column `i`, for the chain's
//! joints in order (base inputs count as coming first):
//!
//! ```text
//! dJ_i/dq_j = [ w_j x v_i ; w_j x w_i ]   for j <= i
//! dJ_i/dq_j = [ w_i x v_j ; 0         ]   for j >  i
//! ```
//!
//! (revolute and prismatic joints alike: a prismatic joint has `w = 0`). Then
//! `dw/dq_j = w tr((J J^T)^-1 dJ_j J^T)` over the task rows. To stay finite, and to keep
//! pushing, at singularities the measure is `w_mu = sqrt(det(J J^T + mu^2 I))` with
//! `mu^2 = 1e-6`: away from singularities it differs from `w` by a relative `~mu^2 / sigma^2`,
//! at a singularity its gradient points out of it where that of `w` does not exist. The
//! gradient is zero on base coordinates (moving or turning the whole robot leaves `w` as is).

use nalgebra::{DMatrix, DVector, Vector3};
use nullspace_solvers::dense;

use crate::{Objective, ObjectiveError, StepContext};

/// Pushes the arm joints up the manipulability gradient: `v0_j = gain * dw/dq_j`.
///
/// Scratch space is sized on the first evaluation; later ones allocate nothing.
#[derive(Debug, Clone)]
pub struct ManipulabilityGradient {
    gain: f64,
    damping: f64,
    gradient: Vec<f64>,
    jacobian: DMatrix<f64>,
    derivative: DMatrix<f64>,
    factor: DMatrix<f64>,
    inverse_diagonal: DVector<f64>,
    column: DVector<f64>,
}

impl ManipulabilityGradient {
    /// A manipulability objective with `gain` (1/s per unit of `w`-gradient).
    pub fn new(gain: f64) -> Result<Self, ObjectiveError> {
        if !gain.is_finite() {
            return Err(ObjectiveError::NonFinite {
                objective: "objective `manipulability`".into(),
                field: "gain".into(),
                value: gain,
            });
        }
        Ok(ManipulabilityGradient {
            gain,
            damping: 1e-6,
            gradient: Vec::new(),
            jacobian: DMatrix::zeros(0, 0),
            derivative: DMatrix::zeros(0, 0),
            factor: DMatrix::zeros(0, 0),
            inverse_diagonal: DVector::zeros(0),
            column: DVector::zeros(0),
        })
    }

    /// The gradient `dw/dq_j` for each arm joint, from the last evaluation.
    pub fn gradient(&self) -> &[f64] {
        &self.gradient
    }

    /// Computes `w_mu = sqrt(det(J J^T + mu^2 I))` over the task rows and writes `dw_mu/dq_j`
    /// for the arm joints into `self.gradient` (see [`ManipulabilityGradient::gradient`]).
    pub fn evaluate(&mut self, ctx: &StepContext<'_>) -> f64 {
        let full = ctx.data().jacobian();
        let (m, n) = (ctx.task_rows.min(6), full.ncols());
        let first_joint = ctx.model().base_kind().input_count();
        if self.jacobian.shape() != (m, n) {
            self.jacobian = DMatrix::zeros(m, n);
            self.derivative = DMatrix::zeros(m, n);
            self.factor = DMatrix::zeros(m, m);
            self.inverse_diagonal = DVector::zeros(m);
            self.column = DVector::zeros(m);
            self.gradient = vec![0.0; n - first_joint];
        }
        self.jacobian.copy_from(&full.rows(0, m));
        dense::weighted_gram(&self.jacobian, None, &mut self.factor);
        for i in 0..m {
            self.factor[(i, i)] += self.damping;
        }
        if !dense::cholesky_in_place(&mut self.factor, &mut self.inverse_diagonal) {
            self.gradient.iter_mut().for_each(|g| *g = 0.0);
            return 0.0;
        }
        let w = self.factor.diagonal().product();
        let column = |k: usize| -> (Vector3<f64>, Vector3<f64>) {
            let c = full.column(k);
            (
                Vector3::new(c[0], c[1], c[2]),
                Vector3::new(c[3], c[4], c[5]),
            )
        };
        for (g, j) in self.gradient.iter_mut().zip(first_joint..n) {
            let (vj, wj) = column(j);
            for i in 0..n {
                let (vi, wi) = column(i);
                let (linear, angular) = if j <= i {
                    (wj.cross(&vi), wj.cross(&wi))
                } else {
                    (wi.cross(&vj), Vector3::zeros())
                };
                for r in 0..m {
                    self.derivative[(r, i)] = if r < 3 { linear[r] } else { angular[r - 3] };
                }
            }
            // tr(A^-1 dJ J^T) = sum_k [A^-1 (dJ J^T e_k)]_k, one solve per column.
            let mut trace = 0.0;
            for k in 0..m {
                for r in 0..m {
                    self.column[r] = self.derivative.row(r).dot(&self.jacobian.row(k));
                }
                dense::cholesky_solve_in_place(
                    &self.factor,
                    &self.inverse_diagonal,
                    &mut self.column,
                );
                trace += self.column[k];
            }
            *g = w * trace;
        }
        w
    }
}

impl Objective for ManipulabilityGradient {
    fn name(&self) -> &str {
        "manipulability"
    }

    fn preferred_velocity(
        &mut self,
        ctx: &StepContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        self.evaluate(ctx);
        let first = ctx.model().base_kind().input_count();
        for (k, g) in self.gradient.iter().enumerate() {
            out[first + k] = self.gain * g;
        }
        Ok(())
    }
}

/// `kind = "manipulability"`: `v0 = gain * grad w(q)` on the arm joints.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManipulabilityConfig {
    /// Weight of the objective in the sum.
    #[serde(default = "crate::config::one")]
    pub weight: f64,
    /// Gain on the gradient.
    #[serde(default = "crate::config::one")]
    pub gain: f64,
}

impl crate::ObjectiveConfig for ManipulabilityConfig {
    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(&self, _: &crate::BuildContext<'_>) -> Result<Box<dyn Objective>, ObjectiveError> {
        Ok(Box::new(ManipulabilityGradient::new(self.gain)?))
    }
}

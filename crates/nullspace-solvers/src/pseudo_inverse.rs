//! The paper's closed form (eq. 7) with input weights and singularity-robust damping.

use nalgebra::{DMatrix, DVector};

use crate::dense::{
    cholesky_in_place, cholesky_solve_in_place, min_eigenvalue_in_place,
    min_eigenvalue_lower_bound, weighted_gram,
};
use crate::fixed_closed_form::{self, InverseWeights, MAX_FIXED_INPUTS};
use crate::hierarchy::Hierarchy;
use crate::report::{LevelReport, LevelReports};
use crate::{RedundancySolver, SolveReport, SolveStatus, SolverError, VelocityProblem};

/// Damping near singularities: `lambda^2 = lambda_max^2 (1 - sigma^2 / epsilon^2)` while the
/// smallest singular value `sigma` of `J M^-1/2` is below `epsilon`, zero above
/// (the singular-region damping of Nakamura and Chiaverini). Smooth at `sigma = epsilon`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
#[non_exhaustive]
pub struct Damping {
    /// Singular value below which damping starts (task units per unit weighted input).
    pub epsilon: f64,
    /// Damping `lambda` reached at an exact singularity.
    pub lambda_max: f64,
}

impl Default for Damping {
    fn default() -> Self {
        Damping {
            epsilon: 0.05,
            lambda_max: 0.05,
        }
    }
}

impl Damping {
    /// Damping that starts below `epsilon` and reaches `lambda_max` at a singularity.
    ///
    /// ```
    /// let damping = nullspace_solvers::Damping::new(0.05, 0.0); // none at all
    /// assert_eq!(damping.lambda_squared(0.0), 0.0);
    /// ```
    pub fn new(epsilon: f64, lambda_max: f64) -> Self {
        Damping {
            epsilon,
            lambda_max,
        }
    }

    /// `lambda^2` for the smallest eigenvalue `sigma^2` of `J M^-1 J^T`.
    pub fn lambda_squared(&self, sigma_squared: f64) -> f64 {
        let eps2 = self.epsilon * self.epsilon;
        if sigma_squared >= eps2 {
            0.0
        } else {
            self.lambda_max * self.lambda_max * (1.0 - sigma_squared.max(0.0) / eps2)
        }
    }
}

/// The weighted closed form, eq. 7 of the paper with `M = diag(weights)`:
///
/// ```text
/// v = M^-1 J^T (J M^-1 J^T)^-1 b + (I - M^-1 J^T (J M^-1 J^T)^-1 J) v0
///   = v0 + M^-1 J^T (J M^-1 J^T + lambda^2 I)^-1 (b - J v0)        (lambda = 0 away from singularities)
/// ```
///
/// the unique minimiser of `1/2 (v - v0)^T M (v - v0)` subject to `J v = b`. `J M^-1 J^T` is
/// factored by Cholesky; near singularities [`Damping`] keeps the answer finite and bounded.
/// It never clamps: the [`SolveReport`] says which bounds and rows the answer breaks.
///
/// With priority levels ([`VelocityProblem::set_levels`]) or task weights it solves the levels
/// by recursive null-space projection (Siciliano and Slotine): `v_k = v_{k-1} + (J_k
/// P_{k-1})^#_M (b_k - J_k v_{k-1})` from `v_0 = v0`, `P_{k-1}` the M-weighted projector onto
/// the null space of the levels above and `^#_M` the M-weighted pseudo-inverse, damped at
/// each level by the smallest singular value of the projected level. A level's correction
/// lies in the null space of the levels above, so lower levels (damped or not) never change
/// the task velocity of higher ones; [`SolveReport::levels`] says which levels were met.
///
/// Buffers are sized on the first solve of a shape; later solves of that shape allocate nothing.
///
/// ```
/// use nullspace_solvers::{PseudoInverse, RedundancySolver, VelocityProblem};
/// use nalgebra::DVector;
/// let mut problem = VelocityProblem::new(1, 2);
/// problem.jacobian.copy_from_slice(&[1.0, 1.0]);
/// problem.task_velocity[0] = 2.0;
/// let mut v = DVector::zeros(2);
/// PseudoInverse::default().solve(&problem, &mut v).unwrap();
/// assert!((v[0] - 1.0).abs() < 1e-12 && (v[1] - 1.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Default)]
pub struct PseudoInverse {
    damping: Damping,
    gram: DMatrix<f64>,
    factor: DMatrix<f64>,
    task_rhs: DVector<f64>,
    residual: DVector<f64>,
    inverse_column: DVector<f64>,
    inverse_diagonal: DVector<f64>,
    row_values: DVector<f64>,
    violated: Vec<usize>,
    inverse_weights: InverseWeights,
    hierarchy: Hierarchy,
}

impl PseudoInverse {
    /// A solver with the given damping.
    pub fn with_damping(damping: Damping) -> Self {
        PseudoInverse {
            damping,
            ..Default::default()
        }
    }

    /// The damping in use.
    pub fn damping(&self) -> Damping {
        self.damping
    }

    /// The task multipliers `y` of the last solve: `v = v0 + M^-1 J^T y` (damped when the report
    /// says so), the Lagrange multipliers of `J v = b`. Only for problems of one level with unit
    /// task weights; after a prioritised solve their contents are unspecified.
    pub fn task_multipliers(&self) -> &DVector<f64> {
        &self.task_rhs
    }

    /// Indices of the inputs whose bounds the last answer broke.
    pub fn violated_bounds(&self) -> &[usize] {
        &self.violated
    }

    fn resize(&mut self, m: usize, n: usize, p: usize) {
        if self.gram.shape() != (m, m) || self.violated.capacity() < n {
            self.gram = DMatrix::zeros(m, m);
            self.factor = DMatrix::zeros(m, m);
            self.task_rhs = DVector::zeros(m);
            self.residual = DVector::zeros(m);
            self.inverse_column = DVector::zeros(m);
            self.inverse_diagonal = DVector::zeros(m);
            self.violated = Vec::with_capacity(n);
        }
        if self.row_values.len() != p {
            self.row_values = DVector::zeros(p);
        }
    }

    /// Factors `J M^-1 J^T + lambda^2 I` into `self.factor`; returns `(lambda^2, sigma^2 estimate)`.
    ///
    /// Bounded: a Gram matrix that overflowed is refused before any factorisation, and the
    /// rounding guard below adds damping a bounded number of times (each try multiplies it by
    /// ten from `eps (1 + trace)`, so a finite positive semi-definite matrix is definite long
    /// before the last try).
    fn factor_gram(&mut self) -> Result<(f64, f64), SolverError> {
        let trace = self.gram.trace();
        if !trace.is_finite() {
            return Err(SolverError::Overflow {
                what: "the task Gram matrix J M^-1 J^T",
            });
        }
        self.factor.copy_from(&self.gram);
        let eps2 = self.damping.epsilon * self.damping.epsilon;
        if cholesky_in_place(&mut self.factor, &mut self.inverse_diagonal) {
            let bound = min_eigenvalue_lower_bound(
                &self.factor,
                &self.inverse_diagonal,
                &mut self.inverse_column,
            );
            if bound >= eps2 {
                return Ok((0.0, bound));
            }
        }
        // Near (or at) a singularity: the exact smallest eigenvalue sets the damping.
        self.factor.copy_from(&self.gram);
        let sigma2 = min_eigenvalue_in_place(&mut self.factor).max(0.0);
        let mut lambda2 = self.damping.lambda_squared(sigma2);
        for _ in 0..MAX_DAMPING_TRIES {
            self.factor.copy_from(&self.gram);
            for i in 0..self.factor.nrows() {
                self.factor[(i, i)] += lambda2;
            }
            if cholesky_in_place(&mut self.factor, &mut self.inverse_diagonal) {
                return Ok((lambda2, sigma2));
            }
            // Rounding left the matrix indefinite: add the least damping that makes it definite.
            lambda2 = (lambda2 * 10.0).max(f64::EPSILON * (1.0 + trace));
            if !lambda2.is_finite() {
                break;
            }
        }
        Err(SolverError::Overflow {
            what: "the damped task Gram matrix J M^-1 J^T + lambda^2 I",
        })
    }
}

/// How many times the rounding guard of `factor_gram` may raise the damping: from
/// `eps (1 + trace)` by tenfold steps, 40 tries reach `1e24 (1 + trace)`, far past any
/// eigenvalue of the matrix.
const MAX_DAMPING_TRIES: usize = 40;

impl RedundancySolver for PseudoInverse {
    fn name(&self) -> &'static str {
        "pseudo-inverse"
    }

    fn solve(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<SolveReport, SolverError> {
        problem.validate()?;
        self.solve_valid(problem, v)
    }

    /// Skips the checks of the values for one level: non-finite data makes the Gram matrix or
    /// the command non-finite, and both are refused as [`SolverError::Overflow`] (the bounds and
    /// rows are only reported on by the closed form, never used).
    fn solve_shape_validated(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<SolveReport, SolverError> {
        if !problem.is_single_level() {
            // The levels' iterations are bounded for finite data; they get it checked.
            problem.validate()?;
        }
        self.solve_valid(problem, v)
    }
}

impl PseudoInverse {
    /// [`RedundancySolver::solve`] once the problem is known valid (or single-level with a
    /// valid shape).
    fn solve_valid(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<SolveReport, SolverError> {
        let (m, n) = problem.jacobian.shape();
        if v.len() != n {
            return Err(SolverError::DimensionMismatch {
                what: "output v",
                expected: n.to_string(),
                found: v.len().to_string(),
            });
        }
        self.resize(m, n, problem.constraint_bound.len());
        if !problem.is_single_level() {
            let facts = self.hierarchy.solve(problem, self.damping, v)?;
            return Ok(self.report(
                problem,
                v,
                facts.damping,
                facts.min_eigenvalue,
                facts.residual_norm,
                facts.levels,
            ));
        }
        let (damping, min_eigenvalue) = match self.solve_fixed(problem, v) {
            Some(bound) => (0.0, bound),
            None => self.solve_general(problem, v)?,
        };
        // Finite data can still overflow (|b| near f64::MAX over a weak J): never hand back
        // an infinity or a NaN as a command.
        let (command, residual) = (v.as_slice(), self.residual.as_slice());
        let finite = |x: &[f64]| x.iter().fold(true, |ok, x| ok & x.is_finite());
        if !(finite(command) & finite(residual)) {
            return Err(SolverError::Overflow {
                what: "the command v = v0 + M^-1 J^T (J M^-1 J^T)^-1 (b - J v0)",
            });
        }
        let norm = |x: &[f64]| x.iter().map(|x| x * x).sum::<f64>().sqrt();
        let residual_norm = norm(residual);
        let mut levels = LevelReports::default();
        let task_norm = norm(problem.task_velocity.as_slice());
        let mut level = LevelReport::new(m, residual_norm, task_norm);
        level.projected_min_singular_value = min_eigenvalue.max(0.0).sqrt();
        level.damping = damping;
        levels.push(level);
        Ok(self.report(problem, v, damping, min_eigenvalue, residual_norm, levels))
    }
}

impl PseudoInverse {
    /// The fixed-size path ([`fixed_closed_form`]) for 3 and 6 task rows and at most
    /// [`MAX_FIXED_INPUTS`] inputs, away from singularities: writes `v`, the residual and the
    /// multipliers and returns the certified eigenvalue bound, or `None` to take the general path.
    fn solve_fixed(&mut self, problem: &VelocityProblem, v: &mut DVector<f64>) -> Option<f64> {
        let n = v.len();
        if n > MAX_FIXED_INPUTS {
            return None;
        }
        let eps2 = self.damping.epsilon * self.damping.epsilon;
        let inverse_weights = self.inverse_weights.of(problem.weights.as_slice());
        let (j, b, v0) = (
            problem.jacobian.as_slice(),
            problem.task_velocity.as_slice(),
            problem.preferred.as_slice(),
        );
        let (out, r) = (v.as_mut_slice(), self.residual.as_mut_slice());
        let y = self.task_rhs.as_mut_slice();
        match problem.task_rows() {
            3 => fixed_closed_form::solve::<3>(j, b, v0, inverse_weights, eps2, out, r).map(|s| {
                y.copy_from_slice(&s.multipliers);
                s.min_eigenvalue_bound
            }),
            6 => fixed_closed_form::solve::<6>(j, b, v0, inverse_weights, eps2, out, r).map(|s| {
                y.copy_from_slice(&s.multipliers);
                s.min_eigenvalue_bound
            }),
            _ => None,
        }
    }

    /// Any size, near singularities too: returns `(lambda^2, sigma^2 estimate)`.
    fn solve_general(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<(f64, f64), SolverError> {
        let (m, jacobian) = (problem.task_rows(), &problem.jacobian);
        weighted_gram(jacobian, Some(&problem.weights), &mut self.gram);
        let (damping, min_eigenvalue) = if m == 0 {
            (0.0, f64::INFINITY)
        } else {
            self.factor_gram()?
        };

        // v = v0 + M^-1 J^T (J M^-1 J^T + lambda^2 I)^-1 (b - J v0), column by column of J.
        let (j_values, b, v0, w) = (
            jacobian.as_slice(),
            problem.task_velocity.as_slice(),
            problem.preferred.as_slice(),
            problem.weights.as_slice(),
        );
        task_residual(j_values, b, v0, self.task_rhs.as_mut_slice(), m);
        cholesky_solve_in_place(&self.factor, &self.inverse_diagonal, &mut self.task_rhs);
        let (y, r, out) = (
            self.task_rhs.as_slice(),
            self.residual.as_mut_slice(),
            v.as_mut_slice(),
        );
        back_project(j_values, b, v0, w, y, out, r, m);
        Ok((damping, min_eigenvalue))
    }

    /// The report of a closed-form answer `v`, with its bound and row violations.
    fn report(
        &mut self,
        problem: &VelocityProblem,
        v: &DVector<f64>,
        damping: f64,
        min_eigenvalue: f64,
        residual_norm: f64,
        levels: LevelReports,
    ) -> SolveReport {
        let (bound_violations, worst_bound_violation) =
            bound_violations(problem, v, &mut self.violated);
        let (row_violations, worst_row_violation) =
            row_violations(problem, v, &mut self.row_values);
        SolveReport {
            status: if damping > 0.0 {
                SolveStatus::Damped
            } else {
                SolveStatus::Solved
            },
            iterations: 0,
            closed_form: true,
            damping,
            min_eigenvalue,
            residual_norm,
            slack_norm: 0.0,
            bound_violations,
            worst_bound_violation,
            row_violations,
            worst_row_violation,
            levels,
        }
    }
}

/// Counts inputs outside their bounds (writing their indices) and the worst excess.
pub fn bound_violations(
    problem: &VelocityProblem,
    v: &DVector<f64>,
    violated: &mut Vec<usize>,
) -> (usize, f64) {
    violated.clear();
    let mut worst = 0.0f64;
    for (i, ((&vi, &lo), &hi)) in v
        .as_slice()
        .iter()
        .zip(problem.lower.as_slice().iter())
        .zip(problem.upper.as_slice().iter())
        .enumerate()
    {
        let excess = (lo - vi).max(vi - hi);
        if excess > 0.0 {
            violated.push(i);
            worst = worst.max(excess);
        }
    }
    (violated.len(), worst)
}

/// Counts rows of `G v <= h` broken by more than [`ROW_TOLERANCE`] `(1 + |h|)` and the worst
/// excess; `values` receives `G v - h`.
pub fn row_violations(
    problem: &VelocityProblem,
    v: &DVector<f64>,
    values: &mut DVector<f64>,
) -> (usize, f64) {
    if problem.constraint_bound.is_empty() {
        return (0, 0.0);
    }
    values.copy_from(&problem.constraint_bound);
    values.gemv(1.0, &problem.constraint_matrix, v, -1.0);
    values
        .iter()
        .zip(problem.constraint_bound.iter())
        .filter(|&(&x, &h)| x > ROW_TOLERANCE * (1.0 + h.abs()))
        .fold((0, 0.0), |(count, worst), (&x, _)| {
            (count + 1, f64::max(worst, x))
        })
}

/// A row `g v <= h` counts as broken when `g v - h > ROW_TOLERANCE (1 + |h|)`: an answer that
/// holds a row active (the active-set QP's) sits on it up to rounding, which is not a break.
pub const ROW_TOLERANCE: f64 = 1e-9;

/// `y = b - J v0` over the column-major values of `J` (m rows).
#[inline(always)]
fn task_residual(jacobian: &[f64], b: &[f64], v0: &[f64], y: &mut [f64], m: usize) {
    y.copy_from_slice(b);
    if m == 0 {
        return;
    }
    for (column, &v0j) in jacobian.chunks_exact(m).zip(v0) {
        for i in 0..m {
            y[i] -= column[i] * v0j;
        }
    }
}

/// `v = v0 + M^-1 J^T y` and the task residual `r = J v - b`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn back_project(
    jacobian: &[f64],
    b: &[f64],
    v0: &[f64],
    w: &[f64],
    y: &[f64],
    v: &mut [f64],
    r: &mut [f64],
    m: usize,
) {
    for i in 0..m {
        r[i] = -b[i];
    }
    if m == 0 {
        v.copy_from_slice(v0);
        return;
    }
    for (j, column) in jacobian.chunks_exact(m).enumerate() {
        let mut projected = 0.0;
        for i in 0..m {
            projected += column[i] * y[i];
        }
        v[j] = v0[j] + projected / w[j];
        for i in 0..m {
            r[i] += column[i] * v[j];
        }
    }
}

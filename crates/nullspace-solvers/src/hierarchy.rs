//! Strict task priorities in closed form: recursive null-space projection (Siciliano and
//! Slotine 1991) with input weights, task-row weights and damping at every level.
//!
//! In the weighted coordinates `u = M^(1/2) v` the problem is unweighted: level `k` has the
//! rows `A_k = W_k^(1/2) J_k M^(-1/2)` and targets `c_k = W_k^(1/2) b_k`. With `u_0 = M^(1/2) v0`
//! and `Q` an orthonormal basis of the row space of the levels above (`N = I - Q Q^T`),
//!
//! ```text
//! u_k = u_{k-1} + (A_k N)^# (c_k - A_k u_{k-1}),      v = M^(-1/2) u_N,
//! ```
//!
//! which is `v_k = v_{k-1} + (J_k P_{k-1})^#_M (b_k - J_k v_{k-1})` with `P_{k-1} = M^(-1/2) N
//! M^(1/2)` the M-orthogonal projector onto the null space of levels `1..k-1`. The projected
//! rows `(A_k N)^T` are orthogonalised by one-sided Jacobi rotations, which gives their singular
//! values `sigma_i` and an orthonormal basis of their span at once; `^#` is then
//! `sum_i (.)/(sigma_i^2 + lambda_k^2)` over the directions kept, with `lambda_k` from
//! [`Damping`] at the smallest kept `sigma_i`.
//!
//! Strictness: the correction of level `k` is a combination of the columns of `(A_k N)^T`,
//! projected once more onto `N`, so it is orthogonal to every row of the levels above whatever
//! the damping at level `k`; the basis then grows by the directions level `k` used. Directions
//! whose singular value is below [`RANK_TOLERANCE`] times the level's norm are numerically
//! absent: they neither move the command nor enter the basis.

use nalgebra::DVector;

use crate::report::{LevelReport, LevelReports};
use crate::{Damping, SolverError, VelocityProblem};

/// Relative size (against `|A_k|_F`) below which a projected singular value counts as zero.
pub(crate) const RANK_TOLERANCE: f64 = 1e-10;

/// Jacobi sweeps allowed per level: quadratic convergence needs fewer than ten for the level
/// sizes of robots; the limit only bounds the work on pathological input.
const MAX_SWEEPS: usize = 60;

/// What the hierarchy found, for the solver's report.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HierarchyFacts {
    pub(crate) levels: LevelReports,
    /// Largest damping over the levels.
    pub(crate) damping: f64,
    /// Smallest squared projected singular value over the levels.
    pub(crate) min_eigenvalue: f64,
    /// `|J v - b|` over all rows.
    pub(crate) residual_norm: f64,
}

/// Buffers of the recursive solution (sized on the first solve of a shape).
#[derive(Debug, Clone, Default)]
pub(crate) struct Hierarchy {
    sqrt_weights: Vec<f64>,
    u: Vec<f64>,
    /// n x n, column-major; the first `rank` columns are an orthonormal basis of the row space
    /// of the levels done so far.
    basis: Vec<f64>,
    /// n x m_k, column-major: `(A_k N)^T`, then `(A_k N)^T V` after the rotations.
    columns: Vec<f64>,
    /// m_k x m_k: the accumulated rotations `V`.
    rotation: Vec<f64>,
    sigmas: Vec<f64>,
    residual: Vec<f64>,
    delta: Vec<f64>,
    task_residual: DVector<f64>,
    /// A factor on each input's column (how much of it the levels may use): empty for all of
    /// it.
    column_scales: Vec<f64>,
}

impl Hierarchy {
    fn resize(&mut self, m: usize, n: usize) {
        self.sqrt_weights.resize(n, 0.0);
        self.u.resize(n, 0.0);
        self.basis.resize(n * n, 0.0);
        self.columns.resize(n * m, 0.0);
        self.rotation.resize(m * m, 0.0);
        self.sigmas.resize(m, 0.0);
        self.residual.resize(m, 0.0);
        self.delta.resize(n, 0.0);
        if self.task_residual.len() != m {
            self.task_residual = DVector::zeros(m);
        }
    }

    #[cfg(feature = "qp")]
    /// [`Hierarchy::solve`] with each input's column scaled by `column_scales` (in `[0, 1]`):
    /// the levels' projected singular values and dampings over the inputs as far as they are
    /// left to the levels, e.g. by the limits.
    pub(crate) fn solve_scaled(
        &mut self,
        problem: &VelocityProblem,
        damping: Damping,
        column_scales: &[f64],
        v: &mut DVector<f64>,
    ) -> Result<HierarchyFacts, SolverError> {
        self.column_scales.clear();
        self.column_scales.extend_from_slice(column_scales);
        let facts = self.solve(problem, damping, v);
        self.column_scales.clear();
        facts
    }

    /// Writes the prioritised command into `v` (the problem is valid and `v` has length n).
    pub(crate) fn solve(
        &mut self,
        problem: &VelocityProblem,
        damping: Damping,
        v: &mut DVector<f64>,
    ) -> Result<HierarchyFacts, SolverError> {
        let (m, n) = problem.jacobian.shape();
        self.resize(m, n);
        for i in 0..n {
            self.sqrt_weights[i] = problem.weights[i].sqrt();
            self.u[i] = self.sqrt_weights[i] * problem.preferred[i];
        }
        let mut rank = 0;
        let mut facts = HierarchyFacts {
            levels: LevelReports::default(),
            damping: 0.0,
            min_eigenvalue: f64::INFINITY,
            residual_norm: 0.0,
        };
        for k in 0..problem.level_count() {
            let rows = problem.level_rows(k);
            let mk = rows.len();
            let norm = self.project_level(problem, rows, rank);
            let (columns, rotation) = (&mut self.columns[..n * mk], &mut self.rotation[..mk * mk]);
            one_sided_jacobi(columns, rotation, n, mk);
            let mut sigma_min = f64::INFINITY;
            for c in 0..mk {
                self.sigmas[c] = dot(&columns[c * n..][..n], &columns[c * n..][..n]).sqrt();
                sigma_min = sigma_min.min(self.sigmas[c]);
            }
            let tolerance = RANK_TOLERANCE * norm;
            // Damping follows the smallest direction the level uses: directions at or below
            // the tolerance are dropped, not damped, so that a level with structurally
            // dependent rows (two tasks of one level on the same frame) keeps the weighted
            // least squares of its rows instead of a uniformly damped one.
            let sigma_kept = self.sigmas[..mk]
                .iter()
                .copied()
                .filter(|&s| s > tolerance)
                .fold(f64::INFINITY, f64::min);
            let lambda2 = if sigma_kept.is_finite() {
                damping.lambda_squared(sigma_kept * sigma_kept)
            } else {
                0.0
            };
            // Correction: sum over the kept directions of column_c (V_c . r) / (sigma_c^2 + lambda^2).
            self.delta.fill(0.0);
            for c in 0..mk {
                let sigma = self.sigmas[c];
                if sigma <= tolerance {
                    continue;
                }
                let along = dot(&rotation[c * mk..][..mk], &self.residual[..mk]);
                let scale = along / (sigma * sigma + lambda2);
                axpy(scale, &columns[c * n..][..n], &mut self.delta);
            }
            project_out(&self.basis, rank, n, &mut self.delta);
            for (ui, di) in self.u.iter_mut().zip(&self.delta) {
                *ui += di;
            }
            // The directions this level used leave the null space of the levels below.
            for c in 0..mk {
                let sigma = self.sigmas[c];
                if sigma <= tolerance || rank == n {
                    continue;
                }
                let (done, free) = self.basis.split_at_mut(rank * n);
                let direction = &mut free[..n];
                for (d, x) in direction.iter_mut().zip(&columns[c * n..][..n]) {
                    *d = x / sigma;
                }
                project_out(done, rank, n, direction);
                project_out(done, rank, n, direction);
                let length = dot(direction, direction).sqrt();
                if length > 0.5 {
                    direction.iter_mut().for_each(|d| *d /= length);
                    rank += 1;
                }
            }
            let mut level = LevelReport::new(mk, 0.0, 0.0);
            level.projected_min_singular_value = if mk == 0 { f64::INFINITY } else { sigma_min };
            level.damping = lambda2;
            facts.levels.push(level);
            facts.damping = facts.damping.max(lambda2);
            facts.min_eigenvalue = facts.min_eigenvalue.min(sigma_min * sigma_min);
        }
        for i in 0..n {
            v[i] = self.u[i] / self.sqrt_weights[i];
        }
        if !v.iter().all(|x| x.is_finite()) {
            return Err(SolverError::Overflow {
                what: "the prioritised command v",
            });
        }
        self.task_residual.copy_from(&problem.task_velocity);
        self.task_residual.gemv(1.0, &problem.jacobian, v, -1.0);
        facts.residual_norm = self.task_residual.norm();
        for k in 0..problem.level_count() {
            let rows = problem.level_rows(k);
            let residual = self.task_residual.rows(rows.start, rows.len()).norm();
            let task = problem.task_velocity.rows(rows.start, rows.len()).norm();
            if let Some(level) = facts.levels.get_mut(k) {
                let fresh = LevelReport::new(rows.len(), residual, task);
                level.residual_norm = fresh.residual_norm;
                level.met = fresh.met;
            }
        }
        Ok(facts)
    }

    /// Writes `(A_k N)^T` for the rows of level k into `columns` and `c_k - A_k u` into
    /// `residual`; returns `|A_k|_F` (before projection).
    fn project_level(
        &mut self,
        problem: &VelocityProblem,
        rows: std::ops::Range<usize>,
        rank: usize,
    ) -> f64 {
        let n = problem.inputs();
        let mut frobenius = 0.0;
        for (c, r) in rows.enumerate() {
            let row_weight = problem.task_weights[r].sqrt();
            let column = &mut self.columns[c * n..][..n];
            let mut along = 0.0;
            for (j, a) in column.iter_mut().enumerate() {
                let scale = self.column_scales.get(j).copied().unwrap_or(1.0);
                *a = scale * row_weight * problem.jacobian[(r, j)] / self.sqrt_weights[j];
                along += *a * self.u[j];
                frobenius += *a * *a;
            }
            self.residual[c] = row_weight * problem.task_velocity[r] - along;
            project_out(&self.basis, rank, n, column);
            project_out(&self.basis, rank, n, column);
        }
        frobenius.sqrt()
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(scale: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += scale * xi;
    }
}

/// `x -= Q (Q^T x)` for the first `rank` columns of the n x n basis `Q`.
fn project_out(basis: &[f64], rank: usize, n: usize, x: &mut [f64]) {
    for q in basis[..rank * n].chunks_exact(n) {
        let along = dot(q, x);
        axpy(-along, q, x);
    }
}

/// One-sided Jacobi (Hestenes): rotates the n x m columns of `b` until they are mutually
/// orthogonal, accumulating the rotations in the m x m `v` (set to the identity first), so that
/// `b_out = b_in v`. The column norms are then the singular values of `b_in`.
pub(crate) fn one_sided_jacobi(b: &mut [f64], v: &mut [f64], n: usize, m: usize) {
    one_sided_jacobi_above(b, v, n, m, 0.0);
}

/// [`one_sided_jacobi`], leaving alone a pair in which a column is no longer than `floor`:
/// such a direction is numerically absent, and rotating it against the others converges
/// slowly (every sweep finds it still not orthogonal to rounding).
pub(crate) fn one_sided_jacobi_above(b: &mut [f64], v: &mut [f64], n: usize, m: usize, floor: f64) {
    let floor_squared = floor * floor;
    v.fill(0.0);
    for i in 0..m {
        v[i + i * m] = 1.0;
    }
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..m {
            for q in p + 1..m {
                let (bp, bq) = (&b[p * n..][..n], &b[q * n..][..n]);
                let (alpha, beta, gamma) = (dot(bp, bp), dot(bq, bq), dot(bp, bq));
                if gamma == 0.0
                    || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt()
                    || alpha <= floor_squared
                    || beta <= floor_squared
                {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                rotate(b, n, p, q, c, s);
                rotate(v, m, p, q, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
}

/// Columns p, q of the column-major `x` (columns of length `len`) become `c x_p - s x_q` and
/// `s x_p + c x_q`.
fn rotate(x: &mut [f64], len: usize, p: usize, q: usize, c: f64, s: f64) {
    for i in 0..len {
        let (xp, xq) = (x[p * len + i], x[q * len + i]);
        x[p * len + i] = c * xp - s * xq;
        x[q * len + i] = s * xp + c * xq;
    }
}

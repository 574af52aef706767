//! The dual active-set engine behind `ActiveSetQp` (Goldfarb and Idnani, "A numerically
//! stable dual method for solving strictly convex quadratic programs", Math. Programming 27,
//! 1983), written for the velocity QP and for each level of its lexicographic hierarchy.
//!
//! Variables `x = (v, s)` (`s`, one slack per soft task row of the [`Level`] posed); the
//! Hessian is diagonal, `D = diag(M, rho W)`, and `g = (-M v0, -rho W s*)` (`s*` the slacks the
//! levels above reached, 0 for the rows of the level itself). In the scaled variables `y =
//! D^(1/2) x` the problem is `min 1/2 |y|^2 + gt^T y` with `gt = D^(-1/2) g`, task equalities
//! `c_e^T y = b_e` and inequalities `c_i^T y <= b_i` (upper bounds, lower bounds, rows `G v <=
//! h`, the band of each slack above), each normal scaled as `c = D^(-1/2) a`. The active
//! normals `B = [c_1 .. c_k]` are kept as a QR factorisation `B = Q R` (modified Gram-Schmidt,
//! orthogonalised twice): adding a constraint appends a column (`O(N k)`), dropping one
//! re-orthogonalises the columns after it. Keeping the slacks as variables keeps `D` diagonal
//! (no Cholesky) and the scaled normals well conditioned however large `rho` is; eliminating
//! them would give the dense Hessian `M + rho J^T W J`, with condition number about `rho`.
//!
//! The method starts from the unconstrained minimum `y = -gt`, adds the task equalities (full
//! steps; a dependent equality is skipped when consistent and proves infeasibility when not),
//! then the previous solve's active inequalities (warm start; any with a negative multiplier
//! is dropped again, the most negative first), and then repeatedly adds the most violated
//! inequality (violation over the scaled normal's length, ties to the lowest index), with the
//! dual partial steps that drop an active inequality whose multiplier reaches zero (ratio test,
//! ties to the lowest slot, so the order is deterministic). Every add or drop is one iteration.
//! In exact arithmetic the dual objective increases strictly at every step with a positive
//! length, so no active set repeats; zero-length steps (degenerate constraints) are bounded by
//! the iteration limit, which ends the solve as `MaxIterations` rather than cycling.

mod constraints;

pub(crate) use constraints::Level;

use crate::lexicographic::BAND;
use crate::{QpFailure, VelocityProblem};

/// A constraint counts as violated (and is added) past `ADD_TOLERANCE * scale`, `scale = 1 +
/// |b| + sum_j |a_j x_j|`.
const ADD_TOLERANCE: f64 = 1e-10;
/// The certificate's tolerance, relative to the same scales (primal feasibility, complementarity,
/// stationarity per component, multiplier signs relative to the largest multiplier).
pub(crate) const CERTIFICATE_TOLERANCE: f64 = 1e-9;
/// A new normal is dependent on the active ones when what is left after orthogonalisation is
/// shorter than this fraction of it.
const DEPENDENT: f64 = 1e-10;

/// Buffers and warm-start state of the dual active-set method (sized per shape).
#[derive(Debug, Clone, Default)]
pub(crate) struct DualActiveSet {
    /// `(n, rows, p, hard, above)` the buffers are sized for.
    shape: (usize, usize, usize, usize, usize),
    n: usize,
    /// Task rows posed (equalities).
    m: usize,
    p: usize,
    /// Leading task rows without slack.
    hard: usize,
    /// Slacks held in a band (rows `hard..hard + nb`).
    nb: usize,
    /// Variables: `n` inputs and `m - hard` slacks.
    dim: usize,
    /// `D^(-1/2)`.
    dis: Vec<f64>,
    gt: Vec<f64>,
    y: Vec<f64>,
    /// `x = D^(-1/2) y`: the answer (`v`, then the slack).
    pub(crate) x: Vec<f64>,
    q: Vec<f64>,
    r: Vec<f64>,
    active: Vec<usize>,
    is_active: Vec<bool>,
    lam: Vec<f64>,
    c: Vec<f64>,
    h: Vec<f64>,
    w: Vec<f64>,
    step: Vec<f64>,
    u: Vec<f64>,
    row_norm: Vec<f64>,
    /// The band's centre `s*_r` and half-width `delta_r` per banded slack.
    targets: Vec<f64>,
    band: Vec<f64>,
    warm: Vec<usize>,
    /// Iterations (adds and drops) of the last solve.
    pub(crate) iterations: u32,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl DualActiveSet {
    /// Sizes the buffers for `level` of a problem with `n` inputs, `rows` task rows and `p` rows
    /// `G v <= h` (the level's counts clamped so that `hard <= above <= rows`).
    fn resize(&mut self, n: usize, rows: usize, p: usize, level: &Level<'_>) {
        let m = level.rows.min(rows);
        let hard = level.hard.min(m);
        let above = level.above.clamp(hard, m);
        let shape = (n, m, p, hard, above);
        if self.shape == shape && !self.dis.is_empty() {
            return;
        }
        self.shape = shape;
        (self.n, self.m, self.p, self.hard, self.nb) = (n, m, p, hard, above - hard);
        let dim = n + m - hard;
        self.dim = dim;
        for buffer in [&mut self.dis, &mut self.gt, &mut self.y, &mut self.x] {
            *buffer = vec![0.0; dim];
        }
        for buffer in [&mut self.c, &mut self.w] {
            *buffer = vec![0.0; dim];
        }
        for buffer in [&mut self.h, &mut self.step, &mut self.u, &mut self.lam] {
            *buffer = vec![0.0; dim + 1];
        }
        self.q = vec![0.0; dim * dim];
        self.r = vec![0.0; dim * dim];
        self.active = Vec::with_capacity(dim + 1);
        self.warm = Vec::with_capacity(dim + 1);
        self.is_active = vec![false; self.ids()];
        self.row_norm = vec![0.0; p];
        self.targets = vec![0.0; self.nb];
        self.band = vec![0.0; self.nb];
    }

    /// The iteration limit for a problem of this shape: `max(max_iter, 3 ids)`, `ids = m + 2 n +
    /// p + 2 nb` the number of constraints.
    pub(crate) fn limit(&self, max_iter: u32) -> u32 {
        max_iter.max(3 * self.ids() as u32)
    }

    fn update_x(&mut self) {
        for ((x, y), d) in self.x.iter_mut().zip(&self.y).zip(&self.dis) {
            *x = y * d;
        }
    }

    /// `h = Q_k^T c`, `w = c - Q_k h` (twice, for orthogonality); returns `(|w|, |c|)`.
    fn orthogonalize(&mut self, k: usize) -> (f64, f64) {
        let dim = self.dim;
        self.w.copy_from_slice(&self.c);
        self.h[..k].fill(0.0);
        for _ in 0..2 {
            for i in 0..k {
                let qi = &self.q[i * dim..(i + 1) * dim];
                let d = dot(qi, &self.w);
                self.h[i] += d;
                for (w, q) in self.w.iter_mut().zip(qi) {
                    *w -= d * q;
                }
            }
        }
        (dot(&self.w, &self.w).sqrt(), dot(&self.c, &self.c).sqrt())
    }

    /// Appends `w / norm` as column `k` of `Q` and `(h, norm)` as column `k` of `R`.
    fn append(&mut self, k: usize, norm: f64) {
        let dim = self.dim;
        for (q, w) in self.q[k * dim..(k + 1) * dim].iter_mut().zip(&self.w) {
            *q = w / norm;
        }
        self.r[k * dim..k * dim + k].copy_from_slice(&self.h[..k]);
        self.r[k * dim + k] = norm;
    }

    /// `step = R_k^-1 h`.
    fn dual_step(&mut self, k: usize) {
        let dim = self.dim;
        for i in (0..k).rev() {
            let mut s = self.h[i];
            for j in i + 1..k {
                s -= self.r[j * dim + i] * self.step[j];
            }
            self.step[i] = s / self.r[i * dim + i];
        }
    }

    /// The minimiser with the active constraints as equalities, and its multipliers.
    fn resolve(&mut self, problem: &VelocityProblem) {
        let (dim, k) = (self.dim, self.active.len());
        for i in 0..k {
            let b = self.rhs(problem, self.active[i]);
            let mut s = b;
            for j in 0..i {
                s -= self.r[i * dim + j] * self.u[j];
            }
            self.u[i] = s / self.r[i * dim + i];
        }
        for (y, g) in self.y.iter_mut().zip(&self.gt) {
            *y = -g;
        }
        for i in 0..k {
            let qi = &self.q[i * dim..(i + 1) * dim];
            let t = dot(qi, &self.gt) + self.u[i];
            self.h[i] = t;
            for (y, q) in self.y.iter_mut().zip(qi) {
                *y += t * q;
            }
        }
        self.dual_step(k);
        for i in 0..k {
            self.lam[i] = -self.step[i];
        }
        self.update_x();
    }

    /// Removes active slot `slot` and re-orthogonalises the columns after it.
    fn drop_slot(&mut self, problem: &VelocityProblem, slot: usize) -> Result<(), QpFailure> {
        let id = self.active.remove(slot);
        self.is_active[id] = false;
        let k = self.active.len();
        self.lam.copy_within(slot + 1..=k, slot);
        for s in slot..k {
            self.normal(problem, self.active[s]);
            let (norm, length) = self.orthogonalize(s);
            if norm <= DEPENDENT * length {
                return Err(QpFailure::NumericalError);
            }
            self.append(s, norm);
        }
        Ok(())
    }

    /// Adds constraint `id` as an active column (its normal is in `c` and orthogonalised).
    fn push(&mut self, id: usize, norm: f64, multiplier: f64) -> Result<(), QpFailure> {
        let k = self.active.len();
        if k >= self.dim {
            // More independent normals than dimensions: rounding on extreme data, not a basis.
            return Err(QpFailure::NumericalError);
        }
        self.append(k, norm);
        self.active.push(id);
        self.is_active[id] = true;
        self.lam[k] = multiplier;
        Ok(())
    }

    /// Solves `level` of `problem` (see [`Level`]); the answer is in `x`. `rho` weighs the slack.
    pub(crate) fn solve(
        &mut self,
        problem: &VelocityProblem,
        level: Level<'_>,
        rho: f64,
        max_iter: u32,
    ) -> Result<(), QpFailure> {
        let n = problem.inputs();
        let p = problem.constraint_bound.len();
        self.resize(n, problem.task_rows(), p, &level);
        let (m, hard) = (self.m, self.hard);
        self.iterations = 0;
        let limit = self.limit(max_iter);
        for j in 0..n {
            let d = problem.weights[j].sqrt();
            self.dis[j] = 1.0 / d;
            self.gt[j] = -d * problem.preferred[j];
        }
        for r in hard..m {
            let weight = rho * problem.task_weights[r];
            self.dis[n + r - hard] = 1.0 / weight.sqrt();
            self.gt[n + r - hard] = 0.0;
        }
        for t in 0..self.nb {
            let r = hard + t;
            let target = level.targets.get(r).copied().unwrap_or(0.0);
            self.targets[t] = target;
            self.band[t] = BAND * (1.0 + problem.task_velocity[r].abs());
            // g = -rho w s*, scaled by D^(-1/2) = (rho w)^(-1/2).
            self.gt[n + t] = -(rho * problem.task_weights[r]).sqrt() * target;
        }
        for row in 0..p {
            let norm2: f64 = (0..n)
                .map(|j| (problem.constraint_matrix[(row, j)] * self.dis[j]).powi(2))
                .sum();
            self.row_norm[row] = norm2.sqrt();
        }
        self.active.clear();
        self.is_active.fill(false);
        for (y, g) in self.y.iter_mut().zip(&self.gt) {
            *y = -g;
        }
        self.update_x();
        // Task equalities: full steps from the unconstrained minimum.
        for e in 0..m {
            self.normal(problem, e);
            let (norm, length) = self.orthogonalize(self.active.len());
            if norm <= DEPENDENT * length {
                // Consistent with the equalities before it, or a proof that none holds.
                self.resolve(problem);
                let (violation, scale) = self.value(problem, e);
                if violation.abs() <= ADD_TOLERANCE * scale {
                    continue;
                }
                return Err(QpFailure::PrimalInfeasible);
            }
            self.push(e, norm, 0.0)?;
        }
        // Warm start: the previous active inequalities, then drop negative multipliers.
        for index in 0..self.warm.len() {
            let id = self.warm[index];
            if id >= self.is_active.len()
                || self.is_active[id]
                || self.is_bound_infinite(problem, id)
            {
                continue;
            }
            self.normal(problem, id);
            let (norm, length) = self.orthogonalize(self.active.len());
            if norm > DEPENDENT * length {
                self.push(id, norm, 0.0)?;
            }
        }
        self.resolve(problem);
        loop {
            let worst = (0..self.active.len())
                .filter(|&s| self.active[s] >= m && self.lam[s] < 0.0)
                .min_by(|&a, &b| self.lam[a].total_cmp(&self.lam[b]));
            let Some(slot) = worst else { break };
            self.iterations += 1;
            if self.iterations > limit {
                return Err(QpFailure::MaxIterations);
            }
            self.drop_slot(problem, slot)?;
            self.resolve(problem);
        }
        let result = self.iterate(problem, limit);
        self.warm.clear();
        for &id in &self.active {
            if id >= m {
                self.warm.push(id);
            }
        }
        result
    }

    fn iterate(&mut self, problem: &VelocityProblem, limit: u32) -> Result<(), QpFailure> {
        let m = self.m;
        while let Some(id) = self.most_violated(problem) {
            let mut multiplier = 0.0;
            loop {
                self.iterations += 1;
                if self.iterations > limit {
                    return Err(QpFailure::MaxIterations);
                }
                let b = self.normal(problem, id);
                let k = self.active.len();
                let (norm, length) = self.orthogonalize(k);
                self.dual_step(k);
                let largest = self.step[..k].iter().fold(0.0f64, |a, s| a.max(s.abs()));
                let mut partial = f64::INFINITY;
                let mut leaving = None;
                for s in 0..k {
                    if self.active[s] >= m && self.step[s] > 1e-12 * largest {
                        let ratio = self.lam[s] / self.step[s];
                        if ratio < partial {
                            partial = ratio;
                            leaving = Some(s);
                        }
                    }
                }
                let dependent = norm <= DEPENDENT * length;
                let violation = dot(&self.c, &self.y) - b;
                let full = if dependent {
                    f64::INFINITY
                } else {
                    violation / (norm * norm)
                };
                if full == f64::INFINITY && leaving.is_none() {
                    // c = B step with the inequality components of step <= 0: a Farkas
                    // certificate (y = (1, -step) >= 0, A^T y = 0), valid when b^T y < 0.
                    let combined: f64 = b
                        - (0..k)
                            .map(|s| self.step[s] * self.rhs(problem, self.active[s]))
                            .sum::<f64>();
                    return Err(if combined < 0.0 {
                        QpFailure::PrimalInfeasible
                    } else {
                        QpFailure::NumericalError
                    });
                }
                let t = full.min(partial).max(0.0);
                if !dependent {
                    for (y, w) in self.y.iter_mut().zip(&self.w) {
                        *y -= t * w;
                    }
                }
                for s in 0..k {
                    self.lam[s] -= t * self.step[s];
                }
                multiplier += t;
                if full <= partial {
                    self.push(id, norm, multiplier)?;
                    self.resolve(problem);
                    for s in 0..self.active.len() {
                        if self.active[s] >= m {
                            self.lam[s] = self.lam[s].max(0.0);
                        }
                    }
                    break;
                }
                // A step that is neither full nor partial: `full` is NaN (the data overflowed).
                let Some(slot) = leaving else {
                    return Err(QpFailure::NumericalError);
                };
                self.lam[slot] = 0.0;
                self.drop_slot(problem, slot)?;
                self.update_x();
            }
        }
        self.update_x();
        Ok(())
    }
}

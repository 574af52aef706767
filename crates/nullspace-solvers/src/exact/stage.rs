//! One stage of the exact lexicographic solve: a least-squares problem with equality and
//! inequality constraints, solved by a primal active-set method from a feasible point.
//!
//! ```text
//! minimise   1/2 |A v - c|^2
//! subject to E v = f,   lo <= v <= hi,   G v <= h
//! ```
//!
//! `A` is a level's weighted rows (`W^(1/2) J_k`, `c = W^(1/2) b_k`), or `M^(1/2)` with `c =
//! M^(1/2) v0` for the last stage; `E v = f` are the rows of the levels above held at what they
//! reached. `A` may be rank deficient (a level's objective is only semidefinite in `v`), which
//! the method handles as it is: each step is the minimum-norm least-squares step in the null
//! space of the equalities and the working set, by Gram-Schmidt with column pivoting, and a direction whose
//! singular value is below [`RANK_TOLERANCE`](crate::hierarchy::RANK_TOLERANCE) times `|A|_F`
//! is numerically absent, as in the closed form.
//!
//! From a feasible `v` with the inequalities tight at it as the working set, each iteration
//! either steps towards the minimiser on the working set's face, stopping at the first
//! inequality it would break (which joins the working set), or, at that minimiser, drops the
//! working inequality of most negative multiplier (ties to the lowest id). Every iterate stays
//! feasible, the objective never increases, and the iterations are bounded. The answer is
//! certified by its KKT conditions at [`STAGE_TOLERANCE`], relative to each quantity's scale.

use crate::VelocityProblem;

/// The certificate's tolerance, relative to each quantity's scale: feasibility of every
/// constraint, stationarity of the projected gradient, signs of the multipliers.
pub(crate) const STAGE_TOLERANCE: f64 = 1e-9;

/// A normal is dependent on those before it when less than this fraction of it is left.
const DEPENDENT: f64 = 1e-10;

/// The objective of a stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Objective<'a> {
    /// The task rows `rows` of the problem, weighted: `A = W^(1/2) J_rows`, `c = W^(1/2) b_rows`.
    Rows(usize, usize),
    /// The same rows damped as the closed form damps them near a singularity: `A` gains the
    /// rows `lambda M^(1/2)` and `c` the rows `lambda M^(1/2) reference`, so the stage
    /// minimises `|W^(1/2) (J v - b)|^2 + lambda^2 |v - reference|_M^2`.
    DampedRows {
        start: usize,
        end: usize,
        /// `lambda^2`.
        damping: f64,
        reference: &'a [f64],
    },
    /// The input weights: `A = M^(1/2)`, `c = M^(1/2) v0`.
    Preferred,
}

/// How a stage ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StageEnd {
    /// At a minimiser, certified.
    Certified,
    /// The iteration limit was reached, or the certificate failed.
    Uncertified,
    /// The residual or gradient is not finite: the problem's numbers overflow its arithmetic.
    Overflow,
}

/// Buffers of the stage solver (sized per shape; a solve of a known shape allocates nothing).
#[derive(Debug, Clone, Default)]
pub(crate) struct Stage {
    n: usize,
    m: usize,
    p: usize,
    /// The objective's rows as columns (`A^T`, n x ma, column-major) and `c`.
    a_t: Vec<f64>,
    c: Vec<f64>,
    ma: usize,
    /// `|A|_F`.
    a_norm: f64,
    /// Working inequalities (ids: `0..n` upper bounds, `n..2n` lower bounds, `2n..` rows).
    working: Vec<usize>,
    is_working: Vec<bool>,
    /// Orthonormal basis of the equalities' and working normals' span (n x n, column-major;
    /// `rank` columns), the triangular factor `R` (column `j` holds normal `j`'s coefficients;
    /// n x (n + ids)), and per normal its basis column (`None`: dependent on those before).
    q: Vec<f64>,
    r: Vec<f64>,
    column_of: Vec<Option<usize>>,
    /// The normal each basis column came from.
    owner: Vec<usize>,
    rank: usize,
    /// Held rows in the factor (their task row indices and normals' lengths).
    held_count: usize,
    held_rows: Vec<usize>,
    held_lengths: Vec<f64>,
    normal: Vec<f64>,
    /// `x`, the residual `A x - c`, the step, the gradient `A^T (A x - c)`, multipliers.
    pub(crate) x: Vec<f64>,
    residual: Vec<f64>,
    step: Vec<f64>,
    gradient: Vec<f64>,
    coefficients: Vec<f64>,
    multipliers: Vec<f64>,
    /// `(A P)^T` (n x ma), its Gram matrix (ma x ma), the step's coefficients of its columns
    /// and the Cholesky pivots.
    projected: Vec<f64>,
    rotation: Vec<f64>,
    coefficients_for_rows: Vec<f64>,
    pivots: Vec<usize>,
    /// `R^T` and its triangular factor, for the least squares of dependent rows.
    tall: Vec<f64>,
    second: Vec<f64>,
    /// Iterations of the last solve.
    pub(crate) iterations: u32,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(scale: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += scale * xi;
    }
}

/// The equalities of a stage: task rows `0..rows` of the problem, held at `targets`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Held<'a> {
    /// Which task rows are held (rows of failed levels are not).
    pub(crate) rows: &'a [bool],
    /// The value `J_r v` each held row keeps.
    pub(crate) targets: &'a [f64],
}

impl Stage {
    /// Sizes the buffers for any stage of a problem with `n` inputs, `m` task rows and `p`
    /// rows `G v <= h`: once per shape, so that later solves allocate nothing.
    fn resize(&mut self, n: usize, m: usize, p: usize) {
        if (self.n, self.m, self.p) == (n, m, p) && !self.x.is_empty() {
            return;
        }
        (self.n, self.m, self.p) = (n, m, p);
        let ids = 2 * n + p;
        // A level's rows and, when damped, one row per input.
        let rows = m + n;
        let normals = m + ids;
        self.a_t = vec![0.0; n * rows];
        self.c = vec![0.0; rows];
        self.working = Vec::with_capacity(ids);
        self.is_working = vec![false; ids];
        self.q = vec![0.0; n * n];
        self.r = vec![0.0; n * normals];
        self.column_of = vec![None; normals];
        self.owner = vec![0; n];
        self.held_rows = vec![0; m];
        self.held_lengths = vec![0.0; m];
        self.normal = vec![0.0; n];
        self.x = vec![0.0; n];
        self.residual = vec![0.0; rows];
        self.step = vec![0.0; n];
        self.gradient = vec![0.0; n];
        self.coefficients = vec![0.0; n];
        self.multipliers = vec![0.0; normals];
        self.projected = vec![0.0; n * rows];
        self.rotation = vec![0.0; rows * rows];
        self.coefficients_for_rows = vec![0.0; rows];
        self.pivots = vec![0; rows];
        self.tall = vec![0.0; rows * rows];
        self.second = vec![0.0; rows * rows];
    }

    /// Solves the stage of `objective` from the feasible `start`, the rows `held` holds as
    /// equalities; the answer is in `x`. At most `max_iter` iterations (and at least a bound
    /// fixed by the shape).
    pub(crate) fn solve(
        &mut self,
        problem: &VelocityProblem,
        objective: Objective<'_>,
        held: Held<'_>,
        start: &[f64],
        max_iter: u32,
    ) -> StageEnd {
        let n = problem.inputs();
        let p = problem.constraint_bound.len();
        let ma = match objective {
            Objective::Rows(start, end) => end - start,
            Objective::DampedRows { start, end, .. } => end - start + n,
            Objective::Preferred => n,
        };
        self.resize(n, problem.task_rows(), p);
        self.ma = ma;
        self.write_objective(problem, objective);
        self.x.copy_from_slice(start);
        self.working.clear();
        self.is_working.fill(false);
        for id in 0..2 * n + p {
            let (value, bound, scale) = self.constraint(problem, id);
            if bound.is_finite() && value >= bound - STAGE_TOLERANCE * 1e-3 * scale {
                self.working.push(id);
                self.is_working[id] = true;
            }
        }
        let limit = max_iter.max(4 * (2 * n + p) as u32 + 16);
        self.iterations = 0;
        while self.iterations < limit {
            self.iterations += 1;
            self.factor(problem, held);
            self.minimum_norm_step();
            if !self
                .gradient
                .iter()
                .chain(&self.step)
                .all(|x| x.is_finite())
            {
                return StageEnd::Overflow;
            }
            let moving = self.step.iter().any(|d| *d != 0.0) && self.decreases();
            if !moving {
                match self.most_negative_multiplier(problem) {
                    Some(slot) => {
                        let id = self.working.remove(slot);
                        self.is_working[id] = false;
                        continue;
                    }
                    None => break,
                }
            }
            let (alpha, blocking) = self.ratio_test(problem);
            for (x, d) in self.x.iter_mut().zip(&self.step) {
                *x += alpha * d;
            }
            if let Some(id) = blocking {
                self.working.push(id);
                self.is_working[id] = true;
            }
        }
        self.factor(problem, held);
        if self.certify(problem, held) {
            StageEnd::Certified
        } else {
            StageEnd::Uncertified
        }
    }

    /// `A^T` (as columns) and `c` of `objective`, and `|A|_F`.
    fn write_objective(&mut self, problem: &VelocityProblem, objective: Objective<'_>) {
        let n = self.n;
        self.a_t.fill(0.0);
        match objective {
            Objective::Rows(start, end) => self.write_rows(problem, start, end),
            Objective::DampedRows {
                start,
                end,
                damping,
                reference,
            } => {
                self.write_rows(problem, start, end);
                let first = end - start;
                for (j, (&weight, &at)) in problem.weights.iter().zip(reference).enumerate() {
                    let w = (damping * weight).sqrt();
                    self.a_t[(first + j) * n + j] = w;
                    self.c[first + j] = w * at;
                }
            }
            Objective::Preferred => {
                for j in 0..n {
                    let w = problem.weights[j].sqrt();
                    self.a_t[j * n + j] = w;
                    self.c[j] = w * problem.preferred[j];
                }
            }
        }
        let used = &self.a_t[..n * self.ma];
        self.a_norm = dot(used, used).sqrt();
    }

    /// The weighted task rows `start..end` as the objective's first columns.
    fn write_rows(&mut self, problem: &VelocityProblem, start: usize, end: usize) {
        let n = self.n;
        for (col, r) in (start..end).enumerate() {
            let w = problem.task_weights[r].sqrt();
            for j in 0..n {
                self.a_t[col * n + j] = w * problem.jacobian[(r, j)];
            }
            self.c[col] = w * problem.task_velocity[r];
        }
    }

    /// Value `a^T x`, bound and scale `1 + |bound| + sum |a_j x_j|` of inequality `id`.
    fn constraint(&self, problem: &VelocityProblem, id: usize) -> (f64, f64, f64) {
        let n = self.n;
        if id < n {
            let x = self.x[id];
            (
                x,
                problem.upper[id],
                1.0 + problem.upper[id].abs() + x.abs(),
            )
        } else if id < 2 * n {
            let x = self.x[id - n];
            (
                -x,
                -problem.lower[id - n],
                1.0 + problem.lower[id - n].abs() + x.abs(),
            )
        } else {
            let row = id - 2 * n;
            let (mut value, mut spread) = (0.0, 0.0);
            for j in 0..n {
                let term = problem.constraint_matrix[(row, j)] * self.x[j];
                value += term;
                spread += term.abs();
            }
            let bound = problem.constraint_bound[row];
            (value, bound, 1.0 + bound.abs() + spread)
        }
    }

    /// Writes the normal of inequality `id` into `self.normal`.
    fn write_normal(&mut self, problem: &VelocityProblem, id: usize) {
        let n = self.n;
        self.normal.fill(0.0);
        if id < n {
            self.normal[id] = 1.0;
        } else if id < 2 * n {
            self.normal[id - n] = -1.0;
        } else {
            for j in 0..n {
                self.normal[j] = problem.constraint_matrix[(id - 2 * n, j)];
            }
        }
    }

    /// Orthonormalises `self.normal` against the basis (twice) as normal `index`.
    fn add_normal(&mut self, index: usize) {
        let n = self.n;
        let length = dot(&self.normal, &self.normal).sqrt();
        let column = &mut self.r[index * n..(index + 1) * n];
        column.fill(0.0);
        for _ in 0..2 {
            for (i, coefficient) in column.iter_mut().enumerate().take(self.rank) {
                let qi = &self.q[i * n..(i + 1) * n];
                let along = dot(qi, &self.normal);
                *coefficient += along;
                axpy(-along, qi, &mut self.normal);
            }
        }
        let left = dot(&self.normal, &self.normal).sqrt();
        if left <= DEPENDENT * length || self.rank == n {
            self.column_of[index] = None;
            return;
        }
        let k = self.rank;
        for (q, w) in self.q[k * n..(k + 1) * n].iter_mut().zip(&self.normal) {
            *q = w / left;
        }
        column[k] = left;
        self.column_of[index] = Some(k);
        self.owner[k] = index;
        self.rank += 1;
    }

    /// The basis of the held rows and the working inequalities, in that order.
    fn factor(&mut self, problem: &VelocityProblem, held: Held<'_>) {
        let n = self.n;
        self.rank = 0;
        let mut index = 0;
        for (r, _) in held.rows.iter().enumerate().filter(|(_, h)| **h) {
            for j in 0..n {
                self.normal[j] = problem.jacobian[(r, j)];
            }
            self.held_rows[index] = r;
            self.held_lengths[index] = dot(&self.normal, &self.normal).sqrt();
            self.add_normal(index);
            index += 1;
        }
        self.held_count = index;
        for slot in 0..self.working.len() {
            let id = self.working[slot];
            self.write_normal(problem, id);
            self.add_normal(index);
            index += 1;
        }
    }

    /// `x -= Q (Q^T x)`.
    fn project(&self, x: &mut [f64]) {
        let n = self.n;
        for _ in 0..2 {
            for i in 0..self.rank {
                let qi = &self.q[i * n..(i + 1) * n];
                let along = dot(qi, x);
                axpy(-along, qi, x);
            }
        }
    }

    /// The residual `A x - c`, the gradient `A^T (A x - c)`, and the minimum-norm step that
    /// minimises `|A (x + d) - c|` over `d` in the null space of the basis.
    fn minimum_norm_step(&mut self) {
        let (n, ma) = (self.n, self.ma);
        for col in 0..ma {
            let a = &self.a_t[col * n..(col + 1) * n];
            self.residual[col] = dot(a, &self.x) - self.c[col];
        }
        self.gradient.fill(0.0);
        for col in 0..ma {
            let a = &self.a_t[col * n..(col + 1) * n];
            axpy(self.residual[col], a, &mut self.gradient);
        }
        self.projected[..n * ma].copy_from_slice(&self.a_t[..n * ma]);
        let mut projected = std::mem::take(&mut self.projected);
        for col in 0..ma {
            self.project(&mut projected[col * n..(col + 1) * n]);
        }
        // d = -(A P)^+ r, the minimum-norm least-squares step: B = (A P)^T = P A^T (n x ma) by
        // Gram-Schmidt with column pivoting (twice), B Pi = Q R with R k x ma, so that
        // A P = Pi R^T Q^T; directions whose R_kk is below the rank tolerance are dropped (R is
        // not squared, unlike the normal equations).
        let tolerance = crate::hierarchy::RANK_TOLERANCE * self.a_norm;
        let rank = pivoted_gram_schmidt(
            &mut projected[..n * ma],
            &mut self.rotation[..ma * ma],
            &mut self.pivots[..ma],
            n,
            ma,
            tolerance,
        );
        // With rank k < ma the rows of A P are dependent and R is k x ma: the least squares of
        // R^T u = -Pi^T r (ma equations, k unknowns) by a second Gram-Schmidt, R^T = Q2 R2,
        // u = -R2^-1 Q2^T Pi^T r; then d = Q u.
        let (r_factor, tall) = (&self.rotation[..ma * ma], &mut self.tall[..ma * ma]);
        for j in 0..rank {
            for c in 0..ma {
                tall[j * ma + c] = r_factor[j * ma + c];
            }
        }
        let second = &mut self.second[..ma * ma];
        let rank2 = gram_schmidt(&mut tall[..rank * ma], second, ma, rank);
        let u = &mut self.coefficients_for_rows[..ma];
        for j in 0..rank2 {
            let q2 = &tall[j * ma..(j + 1) * ma];
            u[j] = -(0..ma)
                .map(|c| q2[c] * self.residual[self.pivots[c]])
                .sum::<f64>();
        }
        for j in (0..rank2).rev() {
            let mut sum = u[j];
            for l in j + 1..rank2 {
                sum -= second[j * rank + l] * u[l];
            }
            u[j] = sum / second[j * rank + j];
        }
        self.step.fill(0.0);
        for (a, ua) in u.iter().enumerate().take(rank2) {
            axpy(*ua, &projected[a * n..(a + 1) * n], &mut self.step);
        }
        self.projected = projected;
        let mut step = std::mem::take(&mut self.step);
        self.project(&mut step);
        self.step = step;
    }

    /// Whether the step lowers the objective by more than rounding: `|A d|` against the scale
    /// of the residual.
    fn decreases(&self) -> bool {
        let (n, ma) = (self.n, self.ma);
        let mut change = 0.0;
        let mut scale = 0.0;
        for col in 0..ma {
            let a = &self.a_t[col * n..(col + 1) * n];
            let ad = dot(a, &self.step);
            change += ad * ad;
            let spread: f64 = a.iter().zip(&self.x).map(|(a, x)| (a * x).abs()).sum();
            scale += (self.c[col].abs() + spread).powi(2);
        }
        change.sqrt() > 1e-13 * (1.0 + scale.sqrt())
    }

    /// The multipliers of the held rows and the working inequalities (in the factor's order)
    /// that minimise `|gradient + B lambda|`: by back substitution in the triangular factor,
    /// 0 for a normal dependent on those before it.
    fn solve_multipliers(&mut self) {
        let n = self.n;
        let normals = self.normals();
        self.multipliers[..normals].fill(0.0);
        for k in 0..self.rank {
            self.coefficients[k] = dot(&self.q[k * n..(k + 1) * n], &self.gradient);
        }
        for k in (0..self.rank).rev() {
            let j = self.owner[k];
            let mut sum = self.coefficients[k];
            for kk in k + 1..self.rank {
                let jj = self.owner[kk];
                sum += self.r[jj * n + k] * self.multipliers[jj];
            }
            self.multipliers[j] = -sum / self.r[j * n + k];
        }
    }

    /// The working slot whose inequality has the most negative multiplier (as a force: scaled
    /// by its normal's length), if one is negative beyond the tolerance.
    fn most_negative_multiplier(&mut self, problem: &VelocityProblem) -> Option<usize> {
        self.solve_multipliers();
        let held = self.held_count;
        let largest = self.largest_force(problem);
        let mut worst = None;
        let mut worst_value = -STAGE_TOLERANCE * (1.0 + largest);
        for slot in 0..self.working.len() {
            let lambda = self.force(problem, held + slot);
            if lambda < worst_value {
                worst_value = lambda;
                worst = Some(slot);
            }
        }
        worst
    }

    /// Multiplier `index` times its normal's length.
    fn force(&mut self, problem: &VelocityProblem, index: usize) -> f64 {
        let held = self.held_count;
        let lambda = self.multipliers[index];
        if index < held {
            return lambda * self.held_lengths[index];
        }
        let id = self.working[index - held];
        if id < 2 * self.n {
            return lambda;
        }
        self.write_normal(problem, id);
        lambda * dot(&self.normal, &self.normal).sqrt()
    }

    fn largest_force(&mut self, problem: &VelocityProblem) -> f64 {
        let mut largest = 0.0f64;
        for index in 0..self.normals() {
            largest = largest.max(self.force(problem, index).abs());
        }
        largest.max(dot(&self.gradient, &self.gradient).sqrt())
    }

    /// The longest step `alpha <= 1` along `step` that keeps every inequality, and the one
    /// that stops it (ties to the lowest id).
    fn ratio_test(&self, problem: &VelocityProblem) -> (f64, Option<usize>) {
        let n = self.n;
        let step_norm = dot(&self.step, &self.step).sqrt();
        let mut alpha = 1.0;
        let mut blocking = None;
        for id in 0..2 * n + self.p {
            if self.is_working[id] {
                continue;
            }
            let (value, bound, _) = self.constraint(problem, id);
            if !bound.is_finite() {
                continue;
            }
            let (rate, length) = if id < n {
                (self.step[id], 1.0)
            } else if id < 2 * n {
                (-self.step[id - n], 1.0)
            } else {
                let row = id - 2 * n;
                let (mut rate, mut length) = (0.0, 0.0);
                for j in 0..n {
                    let g = problem.constraint_matrix[(row, j)];
                    rate += g * self.step[j];
                    length += g * g;
                }
                (rate, length.sqrt())
            };
            if rate <= 1e-14 * length * step_norm {
                continue;
            }
            let reach = (bound - value).max(0.0) / rate;
            if reach < alpha {
                alpha = reach;
                blocking = Some(id);
            }
        }
        (alpha, blocking)
    }

    /// The KKT conditions at `x` on the current working set: every inequality and held row
    /// holds, the projected gradient vanishes, and the working inequalities' multipliers are
    /// non-negative, each to [`STAGE_TOLERANCE`] relative to its scale.
    fn certify(&mut self, problem: &VelocityProblem, held: Held<'_>) -> bool {
        let n = self.n;
        if !self.x.iter().all(|x| x.is_finite()) {
            return false;
        }
        for id in 0..2 * n + self.p {
            let (value, bound, scale) = self.constraint(problem, id);
            if bound.is_finite() && value > bound + STAGE_TOLERANCE * scale {
                return false;
            }
        }
        for (r, _) in held.rows.iter().enumerate().filter(|(_, h)| **h) {
            let (mut value, mut spread) = (0.0, 0.0);
            for j in 0..n {
                let term = problem.jacobian[(r, j)] * self.x[j];
                value += term;
                spread += term.abs();
            }
            let target = held.targets[r];
            if (value - target).abs() > STAGE_TOLERANCE * (1.0 + target.abs() + spread) {
                return false;
            }
        }
        self.minimum_norm_step();
        self.solve_multipliers();
        let largest = self.largest_force(problem);
        let held_count = self.held_count;
        for slot in 0..self.working.len() {
            if self.force(problem, held_count + slot) < -STAGE_TOLERANCE * (1.0 + largest) {
                return false;
            }
        }
        // Stationarity: gradient + B lambda = 0 per component.
        self.step.copy_from_slice(&self.gradient);
        let mut spread = self.gradient.iter().map(|g| g.abs()).fold(0.0f64, f64::max);
        for index in 0..self.normals() {
            let lambda = self.multipliers[index];
            if lambda == 0.0 {
                continue;
            }
            if index < held_count {
                let r = self.held_rows[index];
                for j in 0..n {
                    self.normal[j] = problem.jacobian[(r, j)];
                }
            } else {
                self.write_normal(problem, self.working[index - held_count]);
            }
            for j in 0..n {
                let term = lambda * self.normal[j];
                self.step[j] += term;
                spread = spread.max(term.abs());
            }
        }
        let worst = self.step.iter().fold(0.0f64, |a, r| a.max(r.abs()));
        worst <= STAGE_TOLERANCE * (1.0 + spread)
    }

    /// Normals in the factor: the held rows, then the working inequalities.
    fn normals(&self) -> usize {
        self.held_count + self.working.len()
    }
}

/// Orthonormalises the `k` columns (length `n`) of `b` in place by modified Gram-Schmidt (twice;
/// the columns are independent), writing the upper-triangular `R` (k x k, row-major) of
/// `B = Q R` into `r`; returns `k`, or the first column that turned out dependent.
fn gram_schmidt(b: &mut [f64], r: &mut [f64], n: usize, k: usize) -> usize {
    r[..k * k].fill(0.0);
    for j in 0..k {
        let (done, rest) = b.split_at_mut(j * n);
        let column = &mut rest[..n];
        for i in 0..j {
            let q = &done[i * n..(i + 1) * n];
            for _ in 0..2 {
                let along = dot(q, column);
                r[i * k + j] += along;
                axpy(-along, q, column);
            }
        }
        let length = dot(column, column).sqrt();
        if length.is_nan() || length <= 0.0 {
            return j;
        }
        for x in column.iter_mut() {
            *x /= length;
        }
        r[j * k + j] = length;
    }
    k
}

/// Orthonormalises the `m` columns (length `n`) of `b` in place by modified Gram-Schmidt with
/// column pivoting, each column orthogonalised twice: afterwards the first `rank` columns are
/// the orthonormal `Q`, `r` (m x m, row-major) the upper-triangular `R` of `B Pi = Q R`, and
/// `order[k]` the original column of pivot `k`. Stops at the first pivot no longer than
/// `floor`; returns the rank.
fn pivoted_gram_schmidt(
    b: &mut [f64],
    r: &mut [f64],
    order: &mut [usize],
    n: usize,
    m: usize,
    floor: f64,
) -> usize {
    for (i, o) in order.iter_mut().enumerate() {
        *o = i;
    }
    r.fill(0.0);
    for k in 0..m {
        // The longest remaining column (columns are kept in pivot order: swap it to slot k).
        let (best, length) = (k..m)
            .map(|c| {
                (
                    c,
                    dot(&b[c * n..(c + 1) * n], &b[c * n..(c + 1) * n]).sqrt(),
                )
            })
            .fold((k, -1.0), |a, x| if x.1 > a.1 { x } else { a });
        if length.is_nan() || length <= floor {
            return k;
        }
        if best != k {
            for i in 0..n {
                b.swap(k * n + i, best * n + i);
            }
            for row in 0..k {
                r.swap(row * m + k, row * m + best);
            }
            order.swap(k, best);
        }
        for x in &mut b[k * n..(k + 1) * n] {
            *x /= length;
        }
        r[k * m + k] = length;
        let (done, rest) = b.split_at_mut((k + 1) * n);
        let q = &done[k * n..];
        for c in k + 1..m {
            let column = &mut rest[(c - k - 1) * n..(c - k) * n];
            for _ in 0..2 {
                let along = dot(q, column);
                r[k * m + c] += along;
                axpy(-along, q, column);
            }
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::{dot, pivoted_gram_schmidt};

    #[test]
    fn pivoted_gram_schmidt_factors_and_finds_the_rank() {
        // Three columns in R^3, the third the sum of the first two: rank 2.
        let columns = [[1.0, 2.0, 0.0], [0.0, 1.0, 3.0], [1.0, 3.0, 3.0]];
        let mut b: Vec<f64> = columns.iter().flatten().copied().collect();
        let (mut r, mut order) = (vec![0.0; 9], vec![0; 3]);
        let rank = pivoted_gram_schmidt(&mut b, &mut r, &mut order, 3, 3, 1e-10);
        assert_eq!(rank, 2);
        // Q R reproduces every pivoted column; Q is orthonormal.
        for c in 0..3 {
            let rebuilt: Vec<f64> = (0..3)
                .map(|i| {
                    (0..=c.min(rank - 1))
                        .map(|j| b[j * 3 + i] * r[j * 3 + c])
                        .sum::<f64>()
                })
                .collect();
            let original = columns[order[c]];
            assert!(
                rebuilt
                    .iter()
                    .zip(original)
                    .all(|(x, y)| (x - y).abs() < 1e-12),
                "column {c}: {rebuilt:?} {original:?}"
            );
        }
        for k in 0..rank {
            assert!((dot(&b[k * 3..k * 3 + 3], &b[k * 3..k * 3 + 3]) - 1.0).abs() < 1e-12);
        }
        assert!(dot(&b[0..3], &b[3..6]).abs() < 1e-12);
    }
}

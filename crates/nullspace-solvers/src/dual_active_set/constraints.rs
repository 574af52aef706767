//! What one solve of the dual active set poses ([`Level`]), the constraints of that level by
//! id (normal, right-hand side, value) and the KKT certificate of an answer.
//!
//! Ids, for `m = level.rows` task rows, `n` inputs, `p` rows `G v <= h` and `nb = above -
//! hard` slacks in a band: `0..m` the task equalities `J_r v + s_r = b_r` (no `s_r` for the
//! hard rows), then the `n` upper bounds, the `n` lower bounds, the `p` rows, the `nb` upper
//! band limits `s_r <= s*_r + delta_r` and the `nb` lower ones `-s_r <= -(s*_r - delta_r)`.
//! The slack of row `r` is variable `n + r - hard`.

use super::{ADD_TOLERANCE, CERTIFICATE_TOLERANCE, DualActiveSet};
use crate::VelocityProblem;

/// Which part of a problem one solve poses: the task rows that are equalities, those without
/// slack, and the slacks held in a band around the value the levels above reached.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Level<'a> {
    /// Task rows `0..rows` are equalities (the rows of levels `1..k`).
    pub(crate) rows: usize,
    /// Rows `0..hard` have no slack (level 1 of a hard QP).
    pub(crate) hard: usize,
    /// Rows `hard..above` (the soft rows of the levels above) keep their slack within
    /// `BAND (1 + |b_r|)` of `targets[r]`, and the objective pulls it there.
    pub(crate) above: usize,
    /// The slack each row above reached, indexed by task row (read for `hard..above`).
    pub(crate) targets: &'a [f64],
}

impl Level<'static> {
    /// Every task row, no band: the one-level QP (`hard`: no slack at all).
    pub(crate) fn single(rows: usize, hard: bool) -> Self {
        let hard = if hard { rows } else { 0 };
        Level {
            rows,
            hard,
            above: hard,
            targets: &[],
        }
    }
}

impl DualActiveSet {
    /// Number of constraint ids.
    pub(super) fn ids(&self) -> usize {
        self.m + 2 * self.n + self.p + 2 * self.nb
    }

    /// First id of the upper band limits.
    fn band_start(&self) -> usize {
        self.m + 2 * self.n + self.p
    }

    /// Writes the scaled normal of constraint `id` into `c`; returns its right-hand side.
    pub(super) fn normal(&mut self, problem: &VelocityProblem, id: usize) -> f64 {
        let (n, m, hard) = (self.n, self.m, self.hard);
        self.c.fill(0.0);
        if id < m {
            for j in 0..n {
                self.c[j] = problem.jacobian[(id, j)] * self.dis[j];
            }
            if id >= hard {
                self.c[n + id - hard] = self.dis[n + id - hard];
            }
            problem.task_velocity[id]
        } else if id < m + n {
            let i = id - m;
            self.c[i] = self.dis[i];
            problem.upper[i]
        } else if id < m + 2 * n {
            let i = id - m - n;
            self.c[i] = -self.dis[i];
            -problem.lower[i]
        } else if id < self.band_start() {
            let row = id - m - 2 * n;
            for j in 0..n {
                self.c[j] = problem.constraint_matrix[(row, j)] * self.dis[j];
            }
            problem.constraint_bound[row]
        } else if id < self.band_start() + self.nb {
            let t = id - self.band_start();
            self.c[n + t] = self.dis[n + t];
            self.targets[t] + self.band[t]
        } else {
            let t = id - self.band_start() - self.nb;
            self.c[n + t] = -self.dis[n + t];
            -(self.targets[t] - self.band[t])
        }
    }

    /// The right-hand side of constraint `id`.
    pub(super) fn rhs(&self, problem: &VelocityProblem, id: usize) -> f64 {
        let (n, m) = (self.n, self.m);
        if id < m {
            problem.task_velocity[id]
        } else if id < m + n {
            problem.upper[id - m]
        } else if id < m + 2 * n {
            -problem.lower[id - m - n]
        } else if id < self.band_start() {
            problem.constraint_bound[id - m - 2 * n]
        } else if id < self.band_start() + self.nb {
            let t = id - self.band_start();
            self.targets[t] + self.band[t]
        } else {
            let t = id - self.band_start() - self.nb;
            -(self.targets[t] - self.band[t])
        }
    }

    /// `(a^T x - b, 1 + |b| + sum |a_j x_j|)` of constraint `id` at the current `x`.
    pub(super) fn value(&self, problem: &VelocityProblem, id: usize) -> (f64, f64) {
        let (n, m, hard, x) = (self.n, self.m, self.hard, &self.x);
        let b = self.rhs(problem, id);
        let (mut value, mut scale) = (0.0, 0.0);
        if id < m {
            for (j, xj) in x.iter().enumerate().take(n) {
                let term = problem.jacobian[(id, j)] * xj;
                value += term;
                scale += term.abs();
            }
            if id >= hard {
                value += x[n + id - hard];
                scale += x[n + id - hard].abs();
            }
        } else if id < m + n {
            (value, scale) = (x[id - m], x[id - m].abs());
        } else if id < m + 2 * n {
            (value, scale) = (-x[id - m - n], x[id - m - n].abs());
        } else if id < self.band_start() {
            let row = id - m - 2 * n;
            for (j, xj) in x.iter().enumerate().take(n) {
                let term = problem.constraint_matrix[(row, j)] * xj;
                value += term;
                scale += term.abs();
            }
        } else if id < self.band_start() + self.nb {
            let t = id - self.band_start();
            (value, scale) = (x[n + t], x[n + t].abs());
        } else {
            let t = id - self.band_start() - self.nb;
            (value, scale) = (-x[n + t], x[n + t].abs());
        }
        (value - b, 1.0 + b.abs() + scale)
    }

    /// Whether `id` is an infinite bound (never violated, never added).
    pub(super) fn is_bound_infinite(&self, problem: &VelocityProblem, id: usize) -> bool {
        let (n, m) = (self.n, self.m);
        (m..m + n).contains(&id) && problem.upper[id - m] == f64::INFINITY
            || (m + n..m + 2 * n).contains(&id) && problem.lower[id - m - n] == f64::NEG_INFINITY
    }

    /// The length of the scaled normal of inequality `id` (`id >= m`).
    pub(super) fn length(&self, id: usize) -> f64 {
        let (n, m) = (self.n, self.m);
        if id < m + 2 * n {
            self.dis[(id - m) % n]
        } else if id < self.band_start() {
            self.row_norm[id - m - 2 * n]
        } else {
            self.dis[n + (id - self.band_start()) % self.nb]
        }
    }

    /// The most violated inactive inequality (scaled violation, ties to the lowest index).
    pub(super) fn most_violated(&self, problem: &VelocityProblem) -> Option<usize> {
        let mut best = None;
        let mut best_value = 0.0;
        let rows = self.m + 2 * self.n..self.band_start();
        for id in self.m..self.ids() {
            if self.is_active[id] || self.is_bound_infinite(problem, id) {
                continue;
            }
            // A row with no entries (a damper's pair out of reach, `0 <= 1`) is never violated
            // when its bound holds at zero: skip its product (most rows of a large damper).
            if rows.contains(&id) {
                let row = id - rows.start;
                if self.row_norm[row] == 0.0 && problem.constraint_bound[row] >= 0.0 {
                    continue;
                }
            }
            let (violation, scale) = self.value(problem, id);
            if violation <= ADD_TOLERANCE * scale {
                continue;
            }
            let scaled = violation / self.length(id).max(f64::MIN_POSITIVE);
            if scaled > best_value {
                best_value = scaled;
                best = Some(id);
            }
        }
        best
    }

    /// Checks the KKT conditions of the answer in `x` (see [`CERTIFICATE_TOLERANCE`]).
    pub(crate) fn certify(&mut self, problem: &VelocityProblem) -> bool {
        let (m, dim) = (self.m, self.dim);
        let tolerance = CERTIFICATE_TOLERANCE;
        // Primal feasibility of every constraint; active ones hold with equality.
        for id in 0..self.ids() {
            if self.is_bound_infinite(problem, id) {
                continue;
            }
            let (violation, scale) = self.value(problem, id);
            let limit = tolerance * scale;
            let ok = if id < m || self.is_active[id] {
                violation.abs() <= limit
            } else {
                violation <= limit
            };
            if !ok || !violation.is_finite() {
                return false;
            }
        }
        // Dual signs.
        let k = self.active.len();
        let largest = self.lam[..k].iter().fold(0.0f64, |a, l| a.max(l.abs()));
        if (0..k).any(|s| self.active[s] >= m && self.lam[s] < -tolerance * (1.0 + largest)) {
            return false;
        }
        // Stationarity y + gt + B lambda = 0, per component (D^(1/2) times the original one).
        self.u[..dim].fill(0.0);
        self.h[..dim].fill(0.0);
        for s in 0..k {
            self.normal(problem, self.active[s]);
            for j in 0..dim {
                self.u[j] += self.lam[s] * self.c[j];
                self.h[j] += (self.lam[s] * self.c[j]).abs();
            }
        }
        (0..dim).all(|j| {
            let residual = self.y[j] + self.gt[j] + self.u[j];
            let scale = 1.0 + self.y[j].abs() + self.gt[j].abs() + self.h[j];
            residual.abs() <= tolerance * scale
        })
    }
}

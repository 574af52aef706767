//! What the active-set hierarchy tests share: a reproducible generator of random prioritised
//! problems, and the ways of comparing two answers of one.

#![allow(dead_code)] // Each test binary uses its part.

use nalgebra::DVector;
use nullspace_solvers::{SolveReport, VelocityProblem};

pub mod reference;

/// SplitMix64: reproducible without an RNG dependency.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn below(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next() % (hi - lo) as u64) as usize
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }
}

/// A random prioritised problem: 2-3 levels (one in ten: one weighted level) of 1-4 rows, 5-15
/// inputs, box bounds that are often active (some equal, some one-sided, some absent), random
/// input and (in a third) task weights, 0-3 rows `G v <= h` (a fifth of those crossed:
/// infeasible), and a lower row that repeats level 1's first (consistent or conflicting).
pub fn random_problem(rng: &mut Rng) -> VelocityProblem {
    let n = rng.below(5, 16);
    let count = if rng.chance(0.1) { 1 } else { rng.below(2, 4) };
    let levels: Vec<usize> = (0..count).map(|_| rng.below(1, 5)).collect();
    let m: usize = levels.iter().sum();
    let p = if rng.chance(0.5) { 0 } else { rng.below(1, 4) };
    let mut problem = VelocityProblem::new(m, n);
    for value in problem.jacobian.iter_mut() {
        *value = rng.uniform(-1.0, 1.0);
    }
    if m > 2 && rng.chance(0.15) {
        // A lower row repeating level 1's first row: consistent or conflicting.
        let row = problem.jacobian.row(0).clone_owned();
        problem.jacobian.row_mut(m - 1).copy_from(&row);
    }
    for value in problem.task_velocity.iter_mut() {
        *value = rng.uniform(-1.0, 1.0);
    }
    for value in problem.preferred.iter_mut() {
        *value = rng.uniform(-0.5, 0.5);
    }
    for value in problem.weights.iter_mut() {
        *value = rng.uniform(0.2, 5.0);
    }
    if count == 1 || rng.chance(0.3) {
        for value in problem.task_weights.iter_mut() {
            *value = rng.uniform(0.3, 3.0);
        }
    }
    for i in 0..n {
        match rng.below(0, 10) {
            0 => {} // unbounded
            1 => {
                let at = rng.uniform(-0.3, 0.3);
                problem.lower[i] = at;
                problem.upper[i] = at;
            }
            2 => problem.upper[i] = rng.uniform(0.05, 1.0),
            _ => {
                problem.lower[i] = -rng.uniform(0.05, 0.6);
                problem.upper[i] = rng.uniform(0.05, 0.6);
            }
        }
    }
    problem.set_constraint_rows(p);
    for r in 0..p {
        for j in 0..n {
            problem.constraint_matrix[(r, j)] = rng.uniform(-1.0, 1.0);
        }
        problem.constraint_bound[r] = rng.uniform(-0.2, 0.5);
    }
    if p >= 2 && rng.chance(0.2) {
        // Crossed rows: g v <= -0.1 and -g v <= -0.1 cannot both hold.
        let row = problem.constraint_matrix.row(0).clone_owned();
        problem.constraint_matrix.row_mut(1).copy_from(&(-row));
        problem.constraint_bound[0] = -0.1;
        problem.constraint_bound[1] = -0.1;
    }
    problem.set_levels(&levels).unwrap();
    problem
}

/// Polished answers report each level's slack as its residual (the slack was removed; 0 for a
/// problem of one level without task weights, which a hard task also reports).
pub fn polished(report: &SolveReport) -> bool {
    report
        .levels
        .iter()
        .all(|l| l.slack_norm == l.residual_norm || l.slack_norm == 0.0)
}

/// The levels whose answer stands (a dropped level reports a NaN slack).
pub fn reached(report: &SolveReport) -> usize {
    report
        .levels
        .iter()
        .take_while(|l| !l.slack_norm.is_nan())
        .count()
}

/// `|W_k^(1/2) (J_k x - b_k)|` of level `k`, and `|b_k|`.
pub fn level_residual(p: &VelocityProblem, k: usize, x: &DVector<f64>) -> (f64, f64) {
    let rows = p.level_rows(k);
    let squared: f64 = rows
        .clone()
        .map(|r| {
            let jx: f64 = (0..x.len()).map(|j| p.jacobian[(r, j)] * x[j]).sum();
            p.task_weights[r] * (jx - p.task_velocity[r]).powi(2)
        })
        .sum();
    let b = p.task_velocity.rows(rows.start, rows.len()).norm();
    (squared.sqrt(), b)
}

#[derive(Debug, PartialEq)]
pub enum Verdict {
    /// `v` is better at this level (the level count: closer to `v0`), the levels above tied.
    Better,
    /// Every level tied, and `v` not closer to `v0`.
    Tied,
    Worse,
}

/// `v` against `w`, lexicographically: level by level, residuals within `tolerance (1 + |b_k|)`
/// are tied; then the distance to `v0`.
pub fn lexicographic(
    p: &VelocityProblem,
    v: &DVector<f64>,
    w: &DVector<f64>,
    tolerance: f64,
) -> Verdict {
    for k in 0..p.level_count() {
        let ((ours, b), (theirs, _)) = (level_residual(p, k, v), level_residual(p, k, w));
        let tolerance = tolerance * (1.0 + b);
        if ours < theirs - tolerance {
            return Verdict::Better;
        }
        if ours > theirs + tolerance {
            return Verdict::Worse;
        }
    }
    let distance = |x: &DVector<f64>| {
        let d = x - &p.preferred;
        0.5 * d.component_mul(&p.weights).dot(&d)
    };
    if distance(v) <= distance(w) {
        Verdict::Better
    } else {
        Verdict::Tied
    }
}

/// The largest amount by which `v` breaks a bound or a row of `p` (0 when it keeps them all).
pub fn worst_violation(p: &VelocityProblem, v: &DVector<f64>) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..v.len() {
        worst = worst.max(v[i] - p.upper[i]).max(p.lower[i] - v[i]);
    }
    for r in 0..p.constraint_bound.len() {
        let gv: f64 = (0..v.len())
            .map(|j| p.constraint_matrix[(r, j)] * v[j])
            .sum();
        worst = worst.max(gv - p.constraint_bound[r]);
    }
    worst
}

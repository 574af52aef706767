//! Small dense kernels that work in caller-owned buffers (public for other crates of the workspace).
//!
//! nalgebra's decompositions take their matrix by value and drop it when they fail, so they
//! cannot be reused step after step without allocating. The task Gram matrix is at most 6 x 6,
//! and these few loops keep the control step allocation-free.

use nalgebra::{DMatrix, DVector};

/// Calls `kernel(n)` with `n` a compile-time constant for the task sizes of real robots (3 and
/// 6 rows), so that the kernel's loops are unrolled there; any other size runs the same code.
macro_rules! sized {
    ($n:expr, $kernel:expr) => {
        match $n {
            3 => $kernel(3),
            6 => $kernel(6),
            n => $kernel(n),
        }
    };
}

/// Factors the symmetric matrix `a` in place as `L L^T` (lower triangle of `a` becomes `L`)
/// and writes `1 / L_ii` into `inverse_diagonal`, so that solves multiply instead of divide.
///
/// Returns `false`, leaving `a` partly overwritten, when a pivot is not positive (the matrix is
/// not numerically positive definite).
pub fn cholesky_in_place(a: &mut DMatrix<f64>, inverse_diagonal: &mut DVector<f64>) -> bool {
    let (l, d) = (a.as_mut_slice(), inverse_diagonal.as_mut_slice());
    sized!(d.len(), |n| cholesky_kernel(l, d, n))
}

#[inline(always)]
fn cholesky_kernel(l: &mut [f64], inverse_diagonal: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut diagonal = l[j + j * n];
        for k in 0..j {
            diagonal -= l[j + k * n] * l[j + k * n];
        }
        if diagonal.is_nan() || diagonal <= 0.0 {
            return false;
        }
        let pivot = diagonal.sqrt();
        let inverse = 1.0 / pivot;
        l[j + j * n] = pivot;
        inverse_diagonal[j] = inverse;
        for i in j + 1..n {
            let mut value = l[i + j * n];
            for k in 0..j {
                value -= l[i + k * n] * l[j + k * n];
            }
            l[i + j * n] = value * inverse;
        }
    }
    true
}

/// Solves `L L^T x = x` in place with the factor and inverse diagonal of [`cholesky_in_place`].
pub fn cholesky_solve_in_place(
    l: &DMatrix<f64>,
    inverse_diagonal: &DVector<f64>,
    x: &mut DVector<f64>,
) {
    let (l, d, x) = (l.as_slice(), inverse_diagonal.as_slice(), x.as_mut_slice());
    sized!(d.len(), |n| solve_kernel(l, d, x, n))
}

#[inline(always)]
fn solve_kernel(l: &[f64], inverse_diagonal: &[f64], x: &mut [f64], n: usize) {
    for i in 0..n {
        let mut value = x[i];
        for k in 0..i {
            value -= l[i + k * n] * x[k];
        }
        x[i] = value * inverse_diagonal[i];
    }
    for i in (0..n).rev() {
        let mut value = x[i];
        for k in i + 1..n {
            value -= l[k + i * n] * x[k];
        }
        x[i] = value * inverse_diagonal[i];
    }
}

/// A lower bound of the smallest eigenvalue of `A = L L^T` from its Cholesky factor `L`.
///
/// `lambda_min(A) = 1 / |A^-1|_2 = 1 / |L^-1|_2^2 >= 1 / |L^-1|_F^2`, and since
/// `|L^-1|_F^2 <= m |L^-1|_2^2` the bound is never below `lambda_min / m`: tight enough to
/// decide cheaply that no damping is needed, whatever the spread of the other eigenvalues.
/// `L^-1` is formed column by column by forward substitution (m^3 / 6 flops), in `scratch`.
pub fn min_eigenvalue_lower_bound(
    l: &DMatrix<f64>,
    inverse_diagonal: &DVector<f64>,
    scratch: &mut DVector<f64>,
) -> f64 {
    let (l, d, x) = (
        l.as_slice(),
        inverse_diagonal.as_slice(),
        scratch.as_mut_slice(),
    );
    sized!(d.len(), |n| bound_kernel(l, d, x, n))
}

#[inline(always)]
fn bound_kernel(l: &[f64], inverse_diagonal: &[f64], scratch: &mut [f64], n: usize) -> f64 {
    let mut frobenius_squared = 0.0;
    for k in 0..n {
        // Column k of L^-1: solve L x = e_k; entries above k are zero.
        for i in k..n {
            let mut value = if i == k { 1.0 } else { 0.0 };
            for p in k..i {
                value -= l[i + p * n] * scratch[p];
            }
            scratch[i] = value * inverse_diagonal[i];
            frobenius_squared += scratch[i] * scratch[i];
        }
    }
    1.0 / frobenius_squared
}

/// Writes `J M^-1 J^T` (m x m) for the m x n matrix `J` and weights `w` (`None`: all ones).
pub fn weighted_gram(
    jacobian: &DMatrix<f64>,
    weights: Option<&DVector<f64>>,
    gram: &mut DMatrix<f64>,
) {
    let (j, g) = (jacobian.as_slice(), gram.as_mut_slice());
    let w = weights.map(|w| w.as_slice());
    sized!(jacobian.nrows(), |m| gram_kernel(j, w, g, m))
}

#[inline(always)]
fn gram_kernel(jacobian: &[f64], weights: Option<&[f64]>, g: &mut [f64], m: usize) {
    g.fill(0.0);
    if m == 0 {
        return;
    }
    for (j, column) in jacobian.chunks_exact(m).enumerate() {
        let inverse_weight = weights.map_or(1.0, |w| 1.0 / w[j]);
        // Lower triangle, column k of G: G[i, k] += J[i, j] J[k, j] / w_j for i >= k.
        for k in 0..m {
            let scaled = column[k] * inverse_weight;
            for i in k..m {
                g[i + k * m] += scaled * column[i];
            }
        }
    }
    for i in 0..m {
        for k in 0..i {
            g[k + i * m] = g[i + k * m];
        }
    }
}

/// Smallest eigenvalue of the symmetric matrix `a` by cyclic Jacobi rotations, in place.
///
/// `a` is destroyed (it ends up nearly diagonal). Converges quadratically; for the m <= 6 task
/// Gram matrices a handful of sweeps reach rounding.
pub fn min_eigenvalue_in_place(a: &mut DMatrix<f64>) -> f64 {
    let n = a.nrows();
    if n == 0 {
        return f64::INFINITY;
    }
    for _sweep in 0..50 {
        let mut off = 0.0;
        let mut scale = 0.0;
        for i in 0..n {
            scale += a[(i, i)] * a[(i, i)];
            for j in i + 1..n {
                off += a[(i, j)] * a[(i, j)];
            }
        }
        if off <= 1e-30 * scale.max(1e-300) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..n).map(|i| a[(i, i)]).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn spd(n: usize, seed: &[f64]) -> DMatrix<f64> {
        let b = DMatrix::from_iterator(n, n + 2, seed.iter().copied().cycle().take(n * (n + 2)));
        &b * b.transpose()
    }

    proptest! {
        #[test]
        fn weighted_gram_matches_nalgebra(m in 1usize..7, n in 1usize..9, seed in prop::collection::vec(-1.0..1.0f64, 64)) {
            let j = DMatrix::from_iterator(m, n, seed.iter().copied().cycle().take(m * n));
            let w = DVector::from_iterator(n, seed.iter().map(|x| 0.5 + x.abs()).cycle().take(n));
            let expected = &j * DMatrix::from_diagonal(&w.map(|x| 1.0 / x)) * j.transpose();
            let mut gram = DMatrix::zeros(m, m);
            weighted_gram(&j, Some(&w), &mut gram);
            prop_assert!((gram - expected).amax() < 1e-12);
        }

        #[test]
        fn cholesky_solves_spd_systems(n in 1usize..7, seed in prop::collection::vec(-1.0..1.0f64, 64)) {
            let a = spd(n, &seed) + DMatrix::identity(n, n) * 1e-3;
            let x_true = DVector::from_iterator(n, seed.iter().copied().skip(3).take(n));
            let mut x = &a * &x_true;
            let mut l = a.clone();
            let mut d = DVector::zeros(n);
            prop_assert!(cholesky_in_place(&mut l, &mut d));
            cholesky_solve_in_place(&l, &d, &mut x);
            prop_assert!((x - x_true).amax() < 1e-6);
        }

        #[test]
        fn jacobi_and_bound_agree_with_nalgebra(n in 1usize..7, seed in prop::collection::vec(-1.0..1.0f64, 64)) {
            let a = spd(n, &seed) + DMatrix::identity(n, n) * 1e-3;
            let expected = a.clone().symmetric_eigenvalues().min();
            let mut scratch = a.clone();
            let found = min_eigenvalue_in_place(&mut scratch);
            prop_assert!((found - expected).abs() < 1e-10 * (1.0 + expected.abs()), "{found} vs {expected}");
            let mut l = a.clone();
            let mut d = DVector::zeros(n);
            prop_assert!(cholesky_in_place(&mut l, &mut d));
            let mut scratch = DVector::zeros(n);
            let bound = min_eigenvalue_lower_bound(&l, &d, &mut scratch);
            prop_assert!(bound <= expected * (1.0 + 1e-9) && bound > 0.0);
            prop_assert!(bound >= expected / n as f64 * (1.0 - 1e-9), "bound {bound} below lambda_min / m");
        }
    }
}

//! Small dense kernels that work in caller-owned buffers.
//!
//! nalgebra's decompositions take their matrix by value and drop it when they fail, so they
//! cannot be reused step after step without allocating. The task Gram matrix is at most 6 x 6,
//! and these few loops keep the control step allocation-free.

use nalgebra::{DMatrix, DVector};

/// Factors the symmetric matrix `a` in place as `L L^T` (lower triangle of `a` becomes `L`).
///
/// Returns `false`, leaving `a` partly overwritten, when a pivot is not positive (the matrix is
/// not numerically positive definite).
pub(crate) fn cholesky_in_place(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    for j in 0..n {
        let mut diagonal = a[(j, j)];
        for k in 0..j {
            diagonal -= a[(j, k)] * a[(j, k)];
        }
        if !(diagonal > 0.0) {
            return false;
        }
        let pivot = diagonal.sqrt();
        a[(j, j)] = pivot;
        for i in j + 1..n {
            let mut value = a[(i, j)];
            for k in 0..j {
                value -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = value / pivot;
        }
    }
    true
}

/// Solves `L L^T x = x` in place with the factor left by [`cholesky_in_place`].
pub(crate) fn cholesky_solve_in_place(l: &DMatrix<f64>, x: &mut DVector<f64>) {
    let n = l.nrows();
    for i in 0..n {
        let mut value = x[i];
        for k in 0..i {
            value -= l[(i, k)] * x[k];
        }
        x[i] = value / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut value = x[i];
        for k in i + 1..n {
            value -= l[(k, i)] * x[k];
        }
        x[i] = value / l[(i, i)];
    }
}

/// A lower bound of the smallest eigenvalue of an SPD matrix from its Cholesky factor and trace.
///
/// With eigenvalues `l1 <= ... <= ln`, `det = l1 * (l2 ... ln) <= l1 * (tr / (n - 1))^(n - 1)`,
/// so `l1 >= det / (tr / (n - 1))^(n - 1)`; `det` is the squared product of the factor's diagonal.
pub(crate) fn min_eigenvalue_lower_bound(l: &DMatrix<f64>, trace: f64) -> f64 {
    let n = l.nrows();
    let det: f64 = (0..n).map(|i| l[(i, i)] * l[(i, i)]).product();
    if n <= 1 {
        return det;
    }
    let mean_rest = trace / (n - 1) as f64;
    det / mean_rest.powi(n as i32 - 1)
}

/// Smallest eigenvalue of the symmetric matrix `a` by cyclic Jacobi rotations, in place.
///
/// `a` is destroyed (it ends up nearly diagonal). Converges quadratically; for the m <= 6 task
/// Gram matrices a handful of sweeps reach rounding.
pub(crate) fn min_eigenvalue_in_place(a: &mut DMatrix<f64>) -> f64 {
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
        fn cholesky_solves_spd_systems(n in 1usize..7, seed in prop::collection::vec(-1.0..1.0f64, 64)) {
            let a = spd(n, &seed) + DMatrix::identity(n, n) * 1e-3;
            let x_true = DVector::from_iterator(n, seed.iter().copied().skip(3).take(n));
            let mut x = &a * &x_true;
            let mut l = a.clone();
            prop_assert!(cholesky_in_place(&mut l));
            cholesky_solve_in_place(&l, &mut x);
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
            prop_assert!(cholesky_in_place(&mut l));
            let bound = min_eigenvalue_lower_bound(&l, a.trace());
            prop_assert!(bound <= expected * (1.0 + 1e-9) && bound > 0.0);
        }
    }
}

//! The single-level closed form on stack arrays, for the task sizes of real robots.
//!
//! With `M` task rows known at compile time (3 for a position task, 6 for a pose) and at most
//! [`MAX_FIXED_INPUTS`] inputs, every buffer is an array on the stack, every loop over rows is
//! unrolled, and nothing is bounds-checked twice. `J M^-1 J^T` is factored as `L D L^T`
//! (unit `L`), which needs no square root: the pivots form one chain of divisions, where a
//! Cholesky factor adds a square root per pivot to it.
//!
//! Only the well-conditioned case is solved here. When the certified bound of the smallest
//! eigenvalue is below `epsilon^2` (damping may be needed) or the matrix is not numerically
//! definite, [`solve`] declines and the general path of [`PseudoInverse`] decides, with the
//! exact eigenvalue and the damping; its answer is the same minimiser.
//!
//! [`PseudoInverse`]: crate::PseudoInverse

/// The most inputs the fixed-size path takes (a mobile base and a 7-joint arm with a torso
/// have 10; two arms on a base 16).
pub const MAX_FIXED_INPUTS: usize = 16;

/// `1 / w_j` of the last weights seen, so that a step multiplies instead of dividing `n` times.
#[derive(Debug, Clone)]
pub(crate) struct InverseWeights {
    weights: [f64; MAX_FIXED_INPUTS],
    inverse: [f64; MAX_FIXED_INPUTS],
    len: usize,
}

impl Default for InverseWeights {
    fn default() -> Self {
        InverseWeights {
            weights: [f64::NAN; MAX_FIXED_INPUTS],
            inverse: [f64::NAN; MAX_FIXED_INPUTS],
            len: 0,
        }
    }
}

impl InverseWeights {
    /// `1 / w` for `weights` (at most [`MAX_FIXED_INPUTS`]), recomputed only when they changed.
    #[inline]
    pub(crate) fn of(&mut self, weights: &[f64]) -> &[f64] {
        let n = weights.len();
        if n != self.len || weights != &self.weights[..n] {
            self.weights[..n].copy_from_slice(weights);
            for (inverse, &w) in self.inverse[..n].iter_mut().zip(weights) {
                *inverse = 1.0 / w;
            }
            self.len = n;
        }
        &self.inverse[..n]
    }
}

/// What [`solve`] found: the certified lower bound of the smallest eigenvalue of
/// `J M^-1 J^T` (at least `epsilon^2`) and the task multipliers `y`.
pub(crate) struct FixedSolution<const M: usize> {
    pub(crate) min_eigenvalue_bound: f64,
    pub(crate) multipliers: [f64; M],
}

/// `v = v0 + M^-1 J^T (J M^-1 J^T)^-1 (b - J v0)` and `r = J v - b` for the column-major `M x n`
/// Jacobian `jacobian` (`n = v.len() <= MAX_FIXED_INPUTS`), when `J M^-1 J^T` is certified to
/// have no eigenvalue below `eps2`; `None` (with `v` and `r` unspecified) otherwise.
#[inline(always)]
pub(crate) fn solve<const M: usize>(
    jacobian: &[f64],
    b: &[f64],
    v0: &[f64],
    inverse_weights: &[f64],
    eps2: f64,
    v: &mut [f64],
    r: &mut [f64],
) -> Option<FixedSolution<M>> {
    let n = v.len();
    let (jacobian, v0, inverse_weights) = (&jacobian[..M * n], &v0[..n], &inverse_weights[..n]);
    let (b, r): (&[f64; M], &mut [f64; M]) = (b.try_into().ok()?, r.try_into().ok()?);

    // G = J M^-1 J^T (lower triangle) and y = b - J v0, one pass over the columns of J.
    let mut g = [[0.0; M]; M];
    let mut y = *b;
    for ((column, &inverse_weight), &v0j) in jacobian.chunks_exact(M).zip(inverse_weights).zip(v0) {
        for k in 0..M {
            let scaled = column[k] * inverse_weight;
            for i in k..M {
                g[i][k] += scaled * column[i];
            }
            y[k] -= column[k] * v0j;
        }
    }
    // Overflow in J (or a NaN) shows in the diagonal; the general path names it.
    if !(0..M).all(|i| g[i][i].is_finite()) {
        return None;
    }

    // G = L D L^T, L unit lower triangular (stored below the diagonal of `g`), D in `d`.
    let mut d = [0.0; M];
    let mut inverse_d = [0.0; M];
    for j in 0..M {
        let mut pivot = g[j][j];
        for k in 0..j {
            pivot -= g[j][k] * g[j][k] * d[k];
        }
        if pivot.is_nan() || pivot <= 0.0 {
            return None;
        }
        d[j] = pivot;
        inverse_d[j] = 1.0 / pivot;
        for i in j + 1..M {
            let mut value = g[i][j];
            for k in 0..j {
                value -= g[i][k] * g[j][k] * d[k];
            }
            g[i][j] = value * inverse_d[j];
        }
    }

    // lambda_min(G) >= 1 / |D^-1/2 L^-1|_F^2 (never below lambda_min / M): columns of L^-1 by
    // forward substitution, kept for the solve below.
    let mut l_inverse = [[0.0; M]; M];
    let mut frobenius_squared = 0.0;
    for k in 0..M {
        l_inverse[k][k] = 1.0;
        frobenius_squared += inverse_d[k];
        for i in k + 1..M {
            let mut value = 0.0;
            for p in k..i {
                value -= g[i][p] * l_inverse[p][k];
            }
            l_inverse[i][k] = value;
            frobenius_squared += value * value * inverse_d[i];
        }
    }
    let bound = 1.0 / frobenius_squared;
    // NaN too: the general path decides.
    if bound.is_nan() || bound < eps2 {
        return None;
    }

    // y <- G^-1 y = L^-T D^-1 L^-1 y.
    let mut z = [0.0; M];
    for i in 0..M {
        let mut value = 0.0;
        for k in 0..=i {
            value += l_inverse[i][k] * y[k];
        }
        z[i] = value * inverse_d[i];
    }
    for k in 0..M {
        let mut value = 0.0;
        for i in k..M {
            value += l_inverse[i][k] * z[i];
        }
        y[k] = value;
    }

    // v = v0 + M^-1 J^T y, r = J v - b.
    *r = b.map(|x| -x);
    for (j, column) in jacobian.chunks_exact(M).enumerate() {
        let mut projected = 0.0;
        for i in 0..M {
            projected += column[i] * y[i];
        }
        let vj = v0[j] + projected * inverse_weights[j];
        v[j] = vj;
        for i in 0..M {
            r[i] += column[i] * vj;
        }
    }
    Some(FixedSolution {
        min_eigenvalue_bound: bound,
        multipliers: y,
    })
}

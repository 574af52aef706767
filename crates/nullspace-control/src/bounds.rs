//! Per-step velocity bounds (docs/design.md section 3) and the safe fallback command.

use nalgebra::DVector;
use nullspace_kinematics::KinematicModel;
use nullspace_solvers::VelocityProblem;

/// How limits become the bounds `lo <= v(k) <= hi` of one step.
///
/// * velocity limits: `|v_i| <= vmax_i`;
/// * position limits over one period with gain `g` in (0, 1]:
///   `g (qmin_i - q_i) / T0 <= v_i <= g (qmax_i - q_i) / T0`, so that a straight-line move
///   over the period cannot leave the range; a joint already outside is pushed back, never
///   given crossed bounds;
/// * optional acceleration limits: `|v_i(k) - v_i(k-1)| <= amax_i T0`. Where this band misses
///   the velocity and position band, the position and velocity limits win (they protect the
///   robot; the acceleration band only smooths) and the bound nearest the band is used.
#[derive(Debug, Clone, PartialEq)]
pub struct StepBounds {
    /// Position-limit gain `g`.
    pub position_gain: f64,
    /// Largest `|dv/dt|` per input (`+inf` or `None` for none).
    pub acceleration: Option<DVector<f64>>,
}

impl Default for StepBounds {
    fn default() -> Self {
        StepBounds {
            position_gain: 1.0,
            acceleration: None,
        }
    }
}

impl StepBounds {
    /// Writes `lo` and `hi` for coordinates `q`, previous command `previous` and period `period`.
    pub fn write(
        &self,
        model: &dyn KinematicModel,
        q: &[f64],
        previous: &DVector<f64>,
        period: f64,
        lower: &mut DVector<f64>,
        upper: &mut DVector<f64>,
    ) {
        let limits = model.limits();
        let kind = model.base_kind();
        let (nqb, nvb) = (kind.coordinate_count(), kind.input_count());
        let g_over_t = self.position_gain / period;
        for i in 0..model.nv() {
            let vmax = limits.velocity[i];
            let (mut lo, mut hi) = (-vmax, vmax);
            if i >= nvb {
                let c = nqb + i - nvb;
                lo = lo
                    .max(g_over_t * (limits.position_lower[c] - q[c]))
                    .min(vmax);
                hi = hi
                    .min(g_over_t * (limits.position_upper[c] - q[c]))
                    .max(-vmax);
            }
            if let Some(acceleration) = &self.acceleration {
                let reach = acceleration[i] * period;
                let (band_lo, band_hi) = (previous[i] - reach, previous[i] + reach);
                if band_lo <= hi && band_hi >= lo {
                    lo = lo.max(band_lo);
                    hi = hi.min(band_hi);
                } else if band_hi < lo {
                    hi = lo;
                } else {
                    lo = hi;
                }
            }
            lower[i] = lo;
            upper[i] = hi;
        }
    }
}

/// The safe command when a solver fails: `v` scaled by the largest `alpha` in [0, 1] that keeps
/// it inside `[lo, hi]` and inside the rows `G v <= h` (collision dampers), so that the
/// direction is kept and the task is followed more slowly; then clamped into the box, which is
/// all that can be done when zero itself is outside it (a joint being pushed back into range).
/// Where no `alpha` keeps a row (`h < 0`: already inside a safety distance), `alpha = 0`.
pub fn scale_into_bounds(v: &mut DVector<f64>, problem: &VelocityProblem) {
    let (lower, upper) = (&problem.lower, &problem.upper);
    let zero_inside = lower
        .iter()
        .zip(upper.iter())
        .all(|(&lo, &hi)| lo <= 0.0 && 0.0 <= hi);
    let mut alpha: f64 = 1.0;
    if zero_inside {
        for ((&vi, &lo), &hi) in v.iter().zip(lower.iter()).zip(upper.iter()) {
            if vi > hi {
                alpha = alpha.min(hi / vi);
            } else if vi < lo {
                alpha = alpha.min(lo / vi);
            }
        }
    }
    for (row, &h) in problem
        .constraint_matrix
        .row_iter()
        .zip(problem.constraint_bound.iter())
    {
        let rate = row.dot(&v.transpose());
        if rate > h {
            alpha = alpha.min(if h > 0.0 { h / rate } else { 0.0 });
        }
    }
    *v *= alpha.max(0.0);
    for ((vi, &lo), &hi) in v.iter_mut().zip(lower.iter()).zip(upper.iter()) {
        *vi = if vi.is_finite() {
            vi.clamp(lo, hi)
        } else {
            0.0f64.clamp(lo, hi)
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn scaled_command_is_inside_and_parallel(v in prop::collection::vec(-5.0..5.0f64, 5), limit in 0.1..2.0f64) {
            let mut problem = VelocityProblem::new(1, 5);
            problem.lower.fill(-limit);
            problem.upper.fill(limit);
            let original = DVector::from_vec(v);
            let mut scaled = original.clone();
            scale_into_bounds(&mut scaled, &problem);
            prop_assert!(scaled.iter().all(|x| x.abs() <= limit + 1e-15));
            // Parallel: scaled = alpha * original with alpha in [0, 1].
            let alpha = scaled.norm() / original.norm().max(1e-300);
            prop_assert!(alpha <= 1.0 + 1e-12);
            prop_assert!((&original * alpha - &scaled).amax() < 1e-9);
        }
    }

    #[test]
    fn nan_commands_become_a_bounded_stop() {
        let mut v = DVector::from_vec(vec![f64::NAN, 1.0]);
        let mut problem = VelocityProblem::new(1, 2);
        problem.lower.copy_from_slice(&[-1.0, 0.5]);
        problem.upper.copy_from_slice(&[1.0, 2.0]);
        scale_into_bounds(&mut v, &problem);
        assert_eq!(v.as_slice(), &[0.0, 1.0]);
    }

    #[test]
    fn scaled_command_keeps_collision_rows() {
        let mut problem = VelocityProblem::new(1, 2);
        problem.set_constraint_rows(1);
        problem.constraint_matrix.copy_from_slice(&[1.0, 0.0]); // approach speed v0 <= 0.2
        problem.constraint_bound[0] = 0.2;
        let mut v = DVector::from_vec(vec![1.0, 0.5]);
        scale_into_bounds(&mut v, &problem);
        assert!(
            (v[0] - 0.2).abs() < 1e-12 && (v[1] - 0.1).abs() < 1e-12,
            "{v}"
        );
    }
}

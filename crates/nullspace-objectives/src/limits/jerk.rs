//! Jerk limits: `|v_i(k) - 2 v_i(k-1) + v_i(k-2)| <= jmax_i T0^2`, for drives whose
//! acceleration cannot jump either.

use nalgebra::DVector;
use serde::Deserialize;

use super::acceleration::{RateLimitConfig, braking_speed};
use super::jerk_braking::jerk_braking_speed;
use crate::{BuildContext, Limit, LimitConfig, ObjectiveError, StepContext};

/// `[limits.jerk]`: `jmax` by input name (m/s^3 or rad/s^3), replacing the robot's declared
/// jerk limits; `enabled = false` alone turns them off.
///
/// ```
/// let config: nullspace_objectives::JerkLimitConfig =
///     toml::from_str("panda_joint1 = 7500.0").unwrap();
/// assert_eq!(config.0.limits["panda_joint1"], 7500.0);
/// ```
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(transparent)]
pub struct JerkLimitConfig(pub RateLimitConfig);

impl LimitConfig for JerkLimitConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Limit>, ObjectiveError> {
        Ok(Box::new(JerkLimit::new(&self.0.per_input(ctx.robot)?)?))
    }
}

/// A band around the constant-acceleration extrapolation `2 v(k-1) - v(k-2) -+ jmax T0^2`,
/// read from [`StepContext::previous_command`] and
/// [`StepContext::command_before_previous`], with the acceleration toward a velocity limit
/// bounded by the one from which it can still be brought to zero before the limit at `jmax`
/// ([`braking_speed`] one derivative up), and on arm joints the commands from which the joint
/// can still stop before its position limits keeping its jerk and acceleration limits
/// ([`jerk_braking_speed`], with the acceleration limits in force,
/// [`StepContext::acceleration_limits`]). Where the band misses the box so far (velocity,
/// position and acceleration limits), the box wins and the bound nearest the band is used:
/// its [`tier`](Limit::tier), 2, puts it after them.
#[derive(Debug, Clone)]
pub struct JerkLimit {
    limits: DVector<f64>,
}

impl JerkLimit {
    /// Limits `jmax_i` per input (`inf` for none), each positive.
    pub fn new(limits: &[f64]) -> Result<Self, ObjectiveError> {
        Ok(JerkLimit {
            limits: super::check_rates(limits, "jerk limit")?,
        })
    }
}

impl JerkLimit {
    /// Narrows an arm joint's band to the commands from which it can still stop before its
    /// position limits with its jerk and acceleration limits kept ([`jerk_braking_speed`]), so
    /// that braking never needs a deceleration the jerk limit cannot build in time.
    fn brake_before_position_limits(
        &self,
        ctx: &StepContext<'_>,
        i: usize,
        band_lo: &mut f64,
        band_hi: &mut f64,
    ) {
        let model = ctx.model();
        let kind = model.base_kind();
        let (nqb, nvb) = (kind.coordinate_count(), kind.input_count());
        if i < nvb || *band_lo >= *band_hi {
            return;
        }
        let (c, q, limits) = (nqb + i - nvb, ctx.q(), model.limits());
        let amax = ctx
            .acceleration_limits
            .map_or(f64::INFINITY, |a| a[i])
            .min(model.limits().velocity[i] / ctx.period);
        let (j, t, v1) = (self.limits[i], ctx.period, ctx.previous_command[i]);
        let (lo, hi) = (*band_lo, *band_hi);
        let up = jerk_braking_speed(limits.position_upper[c] - q[c], v1, amax, j, t, lo, hi);
        let down = jerk_braking_speed(q[c] - limits.position_lower[c], -v1, amax, j, t, -hi, -lo);
        *band_hi = up.max(lo);
        *band_lo = (-down).min(*band_hi);
    }
}

impl Limit for JerkLimit {
    fn name(&self) -> &str {
        "jerk"
    }

    fn tier(&self) -> u8 {
        2
    }

    fn tighten(
        &mut self,
        ctx: &StepContext<'_>,
        lower: &mut [f64],
        upper: &mut [f64],
    ) -> Result<(), ObjectiveError> {
        let (t, v1, v2) = (
            ctx.period,
            ctx.previous_command,
            ctx.command_before_previous,
        );
        let model = ctx.model();
        let velocity = &model.limits().velocity;
        for i in 0..lower.len() {
            let j = self.limits[i];
            if !j.is_finite() {
                continue;
            }
            let reach = j * t * t;
            let extrapolated = 2.0 * v1[i] - v2[i];
            // The acceleration (v - v1) / T0 from which the drive can still come to a constant
            // speed before the velocity limit, its acceleration falling by j T0 per period.
            let vmax = velocity[i];
            let up = v1[i] + t * braking_speed(vmax - v1[i], j, t);
            let down = v1[i] - t * braking_speed(vmax + v1[i], j, t);
            let mut band_lo = (extrapolated - reach).max(down.min(extrapolated + reach));
            let mut band_hi = (extrapolated + reach).min(up.max(band_lo));
            self.brake_before_position_limits(ctx, i, &mut band_lo, &mut band_hi);
            super::narrow_to_band(&mut lower[i], &mut upper[i], band_lo, band_hi);
        }
        Ok(())
    }
}

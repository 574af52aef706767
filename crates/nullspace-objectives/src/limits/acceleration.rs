//! Acceleration limits: `|v_i(k) - v_i(k-1)| <= amax_i T0`, for drives that cannot jump.

use std::collections::BTreeMap;

use nalgebra::DVector;
use serde::Deserialize;

use crate::{BuildContext, Limit, LimitConfig, ObjectiveError, StepContext};

/// The table of `[limits.acceleration]` and `[limits.jerk]`: a rate limit by input name, each
/// positive and finite, replacing the robot's declared ones of that kind (inputs not named are
/// not limited); or `enabled = false` alone, which turns the robot's declared ones off (the
/// run still measures the commands against them).
#[derive(Debug, Clone, Deserialize)]
pub struct RateLimitConfig {
    /// `false`: the robot's declared limits of this kind are not held.
    #[serde(default = "crate::config::yes")]
    pub enabled: bool,
    /// The limit by input name.
    #[serde(flatten)]
    pub limits: BTreeMap<String, f64>,
}

impl Default for RateLimitConfig {
    fn default() -> Self {
        RateLimitConfig {
            enabled: true,
            limits: BTreeMap::new(),
        }
    }
}

impl RateLimitConfig {
    /// One limit per input of `robot` (`inf` where none), checked: every name an input, every
    /// value positive and finite, no names beside `enabled = false`.
    pub fn per_input(
        &self,
        robot: &dyn nullspace_kinematics::KinematicModel,
    ) -> Result<Vec<f64>, ObjectiveError> {
        let names = robot.input_names();
        let mut limits = vec![f64::INFINITY; names.len()];
        if !self.enabled {
            if let Some(name) = self.limits.keys().next() {
                return Err(ObjectiveError::Config {
                    field: name.clone(),
                    message: "is given with `enabled = false`; give limits, or turn the \
                              robot's off, not both"
                        .into(),
                });
            }
            return Ok(limits);
        }
        for (name, &a) in &self.limits {
            let field = || name.clone();
            let i = names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| ObjectiveError::Config {
                    field: field(),
                    message: format!(
                        "robot `{}` has no input `{name}` (inputs: {})",
                        robot.name(),
                        names.join(", ")
                    ),
                })?;
            if !(a > 0.0 && a.is_finite()) {
                return Err(ObjectiveError::Config {
                    field: field(),
                    message: format!(
                        "is {}; it must be positive and finite",
                        nullspace_fmt::Number(a)
                    ),
                });
            }
            limits[i] = a;
        }
        Ok(limits)
    }
}

/// `[limits.acceleration]`: `amax` by input name (m/s^2 or rad/s^2), replacing the robot's
/// declared acceleration limits; `enabled = false` alone turns them off ([`RateLimitConfig`]).
///
/// ```
/// let config: nullspace_objectives::AccelerationLimitConfig =
///     toml::from_str("u = 3.0\nw = 5.0").unwrap();
/// assert_eq!(config.0.limits["w"], 5.0);
/// let off: nullspace_objectives::AccelerationLimitConfig =
///     toml::from_str("enabled = false").unwrap();
/// assert!(!off.0.enabled);
/// ```
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(transparent)]
pub struct AccelerationLimitConfig(pub RateLimitConfig);

impl LimitConfig for AccelerationLimitConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Limit>, ObjectiveError> {
        Ok(Box::new(AccelerationLimit::new(
            &self.0.per_input(ctx.robot)?,
        )?))
    }
}

/// A band around the previous command, `v(k-1) -+ amax T0`, read from
/// [`StepContext::previous_command`], and, on arm joints, the speed from which the joint can
/// still brake before its position limits at `amax` ([`braking_speed`]). Where the band misses the box so far (which the velocity
/// and position limits set), those limits win (they protect the robot; the band only smooths)
/// and the bound nearest the band is used: its [`tier`](Limit::tier), 1, puts it after them.
#[derive(Debug, Clone)]
pub struct AccelerationLimit {
    limits: DVector<f64>,
}

impl AccelerationLimit {
    /// Limits `amax_i` per input (`inf` for none), each positive.
    pub fn new(limits: &[f64]) -> Result<Self, ObjectiveError> {
        Ok(AccelerationLimit {
            limits: super::check_rates(limits, "acceleration limit")?,
        })
    }
}

impl AccelerationLimit {
    /// Bounds each arm joint with an acceleration limit by the speed from which it can still
    /// stop before its position limits ([`braking_speed`]), so that a command the band allows
    /// now never leaves the next step without one that keeps the range.
    fn brake_before_position_limits(
        &self,
        ctx: &StepContext<'_>,
        lower: &mut [f64],
        upper: &mut [f64],
    ) {
        let model = ctx.model();
        let limits = model.limits();
        let kind = model.base_kind();
        let (nqb, nvb) = (kind.coordinate_count(), kind.input_count());
        let q = ctx.q();
        for i in nvb..lower.len() {
            let a = self.limits[i];
            if !a.is_finite() {
                continue;
            }
            let c = nqb + i - nvb;
            let (lo, hi) = (lower[i], upper[i]);
            let up = braking_speed(limits.position_upper[c] - q[c], a, ctx.period);
            let down = braking_speed(q[c] - limits.position_lower[c], a, ctx.period);
            upper[i] = hi.min(up).max(lo);
            lower[i] = lo.max(-down).min(upper[i]);
        }
    }
}

/// The largest speed `v >= 0` from which a joint `distance` short of its limit stops before it
/// in discrete time: moving at `v` for one period `T0`, then at `v - a T0`, `v - 2 a T0`, ...
/// while positive, with positions integrated as the Euler plant does (`q += T0 v`). The travel
/// `T0 ((m + 1) v - a T0 m (m + 1) / 2)`, `m = ceil(v / (a T0)) - 1`, is continuous and
/// increasing in `v`; the answer is where it equals `distance` (0 at or past the limit;
/// infinite for an infinite distance). This is the discrete-time viability bound of Del Prete,
/// "Joint position and velocity bounds in discrete-time acceleration/torque control of robot
/// manipulators" (IEEE RA-L 2018), for a velocity-controlled joint: if `v(k)` keeps to it at
/// `q(k)`, then `v(k) - a T0` keeps to it at `q(k + 1)`, so the acceleration band and the
/// position limits can always be met together.
///
/// ```
/// use nullspace_objectives::braking_speed;
/// // 1 cm from the limit at 10 rad/s^2 and 10 ms: slower than sqrt(2 a d) = 0.447 rad/s,
/// // which ignores the period spent at full speed.
/// let v = braking_speed(0.01, 10.0, 0.01);
/// assert!(v > 0.35 && v < 0.447);
/// assert_eq!(braking_speed(-0.1, 10.0, 0.01), 0.0);
/// ```
pub fn braking_speed(distance: f64, acceleration: f64, period: f64) -> f64 {
    if distance.is_nan() || distance <= 0.0 {
        return 0.0;
    }
    if !distance.is_finite() || !acceleration.is_finite() {
        return f64::INFINITY;
    }
    let step = acceleration * period;
    // With `m` further periods of braking, travel = d gives `v(m)`; the answer is the smallest
    // `m` with `v(m) <= (m + 1) a T0` (`v(m)` minus that bound decreases with `m`). The
    // continuous-time estimate sqrt(2 a d) puts it within a few of the start.
    let speed = |m: f64| distance / (period * (m + 1.0)) + step * m / 2.0;
    let fits = |m: f64| speed(m) <= (m + 1.0) * step;
    let mut m = ((2.0 * acceleration * distance).sqrt() / step)
        .floor()
        .max(0.0);
    if m >= 1e6 || m.is_nan() {
        // Millions of periods to stop (a limit too far to matter): the continuous form of
        // the same travel, `T0 (v / (a T0) + 1) v / 2 = d`.
        return 0.5 * step * ((1.0 + 8.0 * distance / (period * step)).sqrt() - 1.0);
    }
    while m > 0.0 && fits(m - 1.0) {
        m -= 1.0;
    }
    while !fits(m) {
        m += 1.0;
    }
    speed(m)
}

impl Limit for AccelerationLimit {
    fn name(&self) -> &str {
        "acceleration"
    }

    fn tier(&self) -> u8 {
        1
    }

    fn acceleration_limits(&self) -> Option<&[f64]> {
        Some(self.limits.as_slice())
    }

    fn tighten(
        &mut self,
        ctx: &StepContext<'_>,
        lower: &mut [f64],
        upper: &mut [f64],
    ) -> Result<(), ObjectiveError> {
        self.brake_before_position_limits(ctx, lower, upper);
        let previous = ctx.previous_command;
        for i in 0..lower.len() {
            let reach = self.limits[i] * ctx.period;
            let (band_lo, band_hi) = (previous[i] - reach, previous[i] + reach);
            super::narrow_to_band(&mut lower[i], &mut upper[i], band_lo, band_hi);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::braking_speed;

    /// The travel of the braking sequence from `v`, step by step as the Euler plant moves.
    fn travel(v: f64, a: f64, period: f64) -> f64 {
        let (mut speed, mut travel) = (v, 0.0);
        while speed > 0.0 {
            travel += period * speed;
            speed -= a * period;
        }
        travel
    }

    #[test]
    fn the_braking_speed_stops_exactly_at_the_limit() {
        for &(d, a, t) in &[
            (0.01, 10.0, 0.01),
            (0.3, 2.0, 0.05),
            (1e-6, 50.0, 0.1),
            (2.0, 0.5, 0.1),
            (0.05, 1e-3, 0.01),
        ] {
            let v = braking_speed(d, a, t);
            assert!(
                (travel(v, a, t) - d).abs() <= 1e-9 * (1.0 + d),
                "{d} {a} {t}: {v}"
            );
            // Any faster and the sequence overshoots.
            assert!(travel(v * (1.0 + 1e-6) + 1e-12, a, t) > d);
        }
        assert_eq!(braking_speed(0.0, 1.0, 0.1), 0.0);
        assert_eq!(braking_speed(f64::INFINITY, 1.0, 0.1), f64::INFINITY);
        let far = braking_speed(1e12, 1.0, 0.01);
        assert!(far.is_finite() && (far - (2e12f64).sqrt()).abs() < 1e-3 * far);
    }
}

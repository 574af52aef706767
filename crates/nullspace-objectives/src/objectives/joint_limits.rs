//! Joint-limit avoidance: a smooth push away from position limits that vanishes mid-range.

use nalgebra::DVector;

use crate::{Objective, ObjectiveError, StepContext};

/// Pushes each limited arm joint away from the nearer limit.
///
/// With `s = (q - mid) / half_range` (so `s = +-1` at the limits) and an activation threshold
/// `s0` in [0, 1):
///
/// ```text
/// v0_j = -gain * sign(s) * ((|s| - s0) / (1 - s0))^2    for |s| > s0,   0 otherwise
/// ```
///
/// zero (with zero slope) across the middle band `|s| <= s0`, `gain` at a limit, and still
/// growing beyond it (a joint outside its range is pushed back). Unlimited joints get nothing.
#[derive(Debug, Clone)]
pub struct JointLimitAvoidance {
    gain: f64,
    threshold: f64,
}

impl JointLimitAvoidance {
    /// `gain` in rad/s (or m/s) at a limit; `threshold` = `s0`, the half-width of the quiet band
    /// as a fraction of the half range.
    pub fn new(gain: f64, threshold: f64) -> Result<Self, ObjectiveError> {
        let invalid = |field: &str, value: f64, expected| ObjectiveError::InvalidParameter {
            objective: "joint-limits".into(),
            field: field.into(),
            value,
            expected,
        };
        if !gain.is_finite() {
            return Err(invalid("gain", gain, "it must be finite"));
        }
        if !(0.0..1.0).contains(&threshold) {
            return Err(invalid("threshold", threshold, "it must lie in [0, 1)"));
        }
        Ok(JointLimitAvoidance { gain, threshold })
    }
}

impl Objective for JointLimitAvoidance {
    fn name(&self) -> &str {
        "joint-limits"
    }

    fn preferred_velocity(
        &mut self,
        ctx: &StepContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        let limits = ctx.model().limits();
        let kind = ctx.model().base_kind();
        let (nqb, nvb) = (kind.coordinate_count(), kind.input_count());
        for c in nqb..ctx.model().nq() {
            let (lo, hi) = (limits.position_lower[c], limits.position_upper[c]);
            if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
                continue;
            }
            let s = (ctx.q()[c] - 0.5 * (lo + hi)) / (0.5 * (hi - lo));
            let excess = (s.abs() - self.threshold).max(0.0) / (1.0 - self.threshold);
            out[nvb + c - nqb] = -self.gain * s.signum() * excess * excess;
        }
        Ok(())
    }
}

/// `kind = "joint-limits"`: a smooth push away from joint position limits.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimitsConfig {
    /// Weight of the objective in the sum.
    #[serde(default = "crate::config::one")]
    pub weight: f64,
    /// Push at a limit (rad/s).
    #[serde(default = "crate::config::one")]
    pub gain: f64,
    /// Half-width of the quiet middle band, as a fraction of the half range.
    #[serde(default = "half")]
    pub threshold: f64,
}

fn half() -> f64 {
    0.5
}

impl crate::ObjectiveConfig for JointLimitsConfig {
    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(&self, _: &crate::BuildContext<'_>) -> Result<Box<dyn Objective>, ObjectiveError> {
        Ok(Box::new(JointLimitAvoidance::new(
            self.gain,
            self.threshold,
        )?))
    }
}

//! Acceleration limits: `|v_i(k) - v_i(k-1)| <= amax_i T0`, for drives that cannot jump.

use std::collections::BTreeMap;

use nalgebra::DVector;
use serde::Deserialize;

use crate::{BuildContext, Limit, LimitConfig, ObjectiveError, StepContext};

/// `[limits.acceleration]`: `amax` by input name (m/s^2 or rad/s^2); inputs not named are not
/// limited.
///
/// ```
/// let config: nullspace_objectives::AccelerationLimitConfig =
///     toml::from_str("u = 3.0\nw = 5.0").unwrap();
/// assert_eq!(config.limits["w"], 5.0);
/// ```
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(transparent)]
pub struct AccelerationLimitConfig {
    /// `amax` by input name, each positive and finite.
    pub limits: BTreeMap<String, f64>,
}

impl LimitConfig for AccelerationLimitConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Limit>, ObjectiveError> {
        let robot = ctx.robot;
        let names = robot.input_names();
        let mut limits = vec![f64::INFINITY; names.len()];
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
        Ok(Box::new(AccelerationLimit::new(&limits)?))
    }
}

/// A band around the previous command, `v(k-1) -+ amax T0`, read from
/// [`StepContext::previous_command`]. Where the band misses the box so far (which the velocity
/// and position limits set), those limits win (they protect the robot; the band only smooths)
/// and the bound nearest the band is used. Add it after them.
#[derive(Debug, Clone)]
pub struct AccelerationLimit {
    limits: DVector<f64>,
}

impl AccelerationLimit {
    /// Limits `amax_i` per input (`inf` for none), each positive.
    pub fn new(limits: &[f64]) -> Result<Self, ObjectiveError> {
        if let Some(&a) = limits.iter().find(|a| a.is_nan() || **a <= 0.0) {
            return Err(ObjectiveError::InvalidParameter {
                objective: "acceleration limit".into(),
                field: "acceleration limit".into(),
                value: a,
                expected: "limits must be positive (or inf)",
            });
        }
        Ok(AccelerationLimit {
            limits: DVector::from_column_slice(limits),
        })
    }
}

impl Limit for AccelerationLimit {
    fn name(&self) -> &str {
        "acceleration"
    }

    fn tighten(
        &mut self,
        ctx: &StepContext<'_>,
        lower: &mut [f64],
        upper: &mut [f64],
    ) -> Result<(), ObjectiveError> {
        let previous = ctx.previous_command;
        for i in 0..lower.len() {
            let reach = self.limits[i] * ctx.period;
            let (band_lo, band_hi) = (previous[i] - reach, previous[i] + reach);
            let (lo, hi) = (lower[i], upper[i]);
            if band_lo <= hi && band_hi >= lo {
                lower[i] = lo.max(band_lo);
                upper[i] = hi.min(band_hi);
            } else if band_hi < lo {
                upper[i] = lo;
            } else {
                lower[i] = hi;
            }
        }
        Ok(())
    }
}

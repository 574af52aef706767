//! Limits: everything the QP enforces, as one trait. A limit tightens the box `lo <= v <= hi`
//! and/or writes rows `G v <= h`; the closed form reports what its answer breaks.

mod acceleration;
#[cfg(feature = "collision")]
mod collision_damper;
mod jerk;
mod jerk_braking;
mod position;
#[cfg(feature = "collision")]
mod self_damper;
mod velocity;
mod wheel_speed;

pub use acceleration::{
    AccelerationLimit, AccelerationLimitConfig, RateLimitConfig, braking_speed,
};
#[cfg(feature = "collision")]
pub use collision_damper::{CollisionDamper, CollisionDamperConfig};
pub use jerk::{JerkLimit, JerkLimitConfig};
pub use jerk_braking::jerk_braking_speed;
pub use position::{PositionLimit, PositionLimitConfig};
#[cfg(feature = "collision")]
pub use self_damper::{
    DEFAULT_SELF_COLLISION_DISTANCES, DEFAULT_SELF_COLLISION_GAIN, SELF_DAMPER_MANIFOLD_ROWS,
    SelfCollisionDamper, SelfCollisionDamperConfig,
};
pub use velocity::VelocityLimit;
pub use wheel_speed::{WheelSpeedLimit, WheelSpeedLimitConfig};

use nalgebra::{DMatrix, DVector};

// The registry: one line per limit kind a scenario's `[limits]` table can configure, in the
// order they are built (a kind that needs a feature says so with its `#[cfg]`). The velocity
// limit comes from the robot model and needs no entry.
crate::config::limit_registry! {
    "position" => position: PositionLimitConfig,
    "acceleration" => acceleration: AccelerationLimitConfig,
    "jerk" => jerk: JerkLimitConfig,
    "wheel-speed" => wheel_speed: WheelSpeedLimitConfig,
    #[cfg(feature = "collision")]
    "collision-damper" => collision_damper: CollisionDamperConfig,
    #[cfg(feature = "collision")]
    "self-collision-damper" => self_collision_damper: SelfCollisionDamperConfig,
}

use crate::{ObjectiveError, StepContext};

/// Narrows `lower..=upper` (one input's box so far) to the band `band_lo..=band_hi` of a limit
/// of a higher [`tier`](Limit::tier): where the band misses the box, the box wins and the
/// bound nearest the band is used.
pub(crate) fn narrow_to_band(lower: &mut f64, upper: &mut f64, band_lo: f64, band_hi: f64) {
    let (lo, hi) = (*lower, *upper);
    if band_lo <= hi && band_hi >= lo {
        *lower = lo.max(band_lo);
        *upper = hi.min(band_hi);
    } else if band_hi < lo {
        *upper = lo;
    } else {
        *lower = hi;
    }
}

/// Checks per-input rate limits (`inf` for none): each positive; `what` names them in errors.
pub(crate) fn check_rates(limits: &[f64], what: &str) -> Result<DVector<f64>, ObjectiveError> {
    if let Some(&r) = limits.iter().find(|r| r.is_nan() || **r <= 0.0) {
        return Err(ObjectiveError::InvalidParameter {
            objective: what.into(),
            field: what.into(),
            value: r,
            expected: "limits must be positive (or inf)",
        });
    }
    Ok(DVector::from_column_slice(limits))
}

/// A limit on the inputs of one step.
///
/// The controller starts each step from the unbounded box and lets every limit tighten it in
/// turn ([`tighten`](Self::tighten)), then lets every limit write its own block of
/// [`rows`](Self::rows) rows ([`write_rows`](Self::write_rows)). A limit keeps any scratch
/// space it needs, so that a step allocates nothing. Rows a limit does not need in a step must
/// be written inactive (`0 <= 1`), so that the problem keeps its shape.
pub trait Limit: Send {
    /// A short name for logs and errors.
    fn name(&self) -> &str;

    /// Which tier of the box this limit tightens: 0 (the default) for a limit that protects
    /// the robot (velocity, position, wheel speeds, rows), higher for a band that only smooths
    /// and gives way to every lower tier where they conflict (1 the acceleration band, 2 the
    /// jerk band). The controller tightens the box tier by tier, in the order limits were
    /// added within a tier.
    fn tier(&self) -> u8 {
        0
    }

    /// The acceleration limits this limit holds (one per input, `inf` for none), published so
    /// that a band of a higher tier (the jerk band) brakes within them
    /// ([`StepContext::acceleration_limits`]).
    fn acceleration_limits(&self) -> Option<&[f64]> {
        None
    }

    /// How far (m) this limit needs collision proximities, if it reads them.
    fn collision_reach(&self) -> Option<f64> {
        None
    }

    /// Tightens the box `lower <= v <= upper` (one entry per input).
    fn tighten(
        &mut self,
        ctx: &StepContext<'_>,
        lower: &mut [f64],
        upper: &mut [f64],
    ) -> Result<(), ObjectiveError> {
        let _ = (ctx, lower, upper);
        Ok(())
    }

    /// The number of rows of `G v <= h` it writes (0 for a box-only limit).
    fn rows(&self) -> usize {
        0
    }

    /// Writes its rows: `g` is `rows() x nv`, `h` has `rows()` entries.
    fn write_rows(
        &mut self,
        ctx: &StepContext<'_>,
        g: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        let _ = (ctx, g, h);
        Ok(())
    }
}

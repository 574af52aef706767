//! Velocity limits: `|v_i| <= vmax_i`.

use crate::{Limit, ObjectiveError, StepContext};

/// Every input within its velocity limit, `-vmax_i <= v_i <= vmax_i`, from the model's
/// [`Limits::velocity`](nullspace_kinematics::Limits::velocity) (`inf` where unlimited).
#[derive(Debug, Clone, Copy, Default)]
pub struct VelocityLimit;

impl Limit for VelocityLimit {
    fn name(&self) -> &str {
        "velocity"
    }

    fn tighten(
        &mut self,
        ctx: &StepContext<'_>,
        lower: &mut [f64],
        upper: &mut [f64],
    ) -> Result<(), ObjectiveError> {
        let velocity = &ctx.model().limits().velocity;
        for ((lo, hi), &vmax) in lower.iter_mut().zip(upper.iter_mut()).zip(velocity.iter()) {
            *lo = lo.max(-vmax);
            *hi = hi.min(vmax);
        }
        Ok(())
    }
}

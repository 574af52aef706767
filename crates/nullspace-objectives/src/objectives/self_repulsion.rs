//! Self-repulsion: every self-collision pair closer than the influence distance is pushed
//! apart through the Jacobians of both closest points, `v0 = sum (J_b - J_a)^T n f(d)`.

use nalgebra::{DVector, Matrix6xX};

use crate::{CollisionModel, Distances, Objective, ObjectiveError, StepContext};

/// Repulsion between the robot's own bodies: the closest points `a`, `b` of a pair at
/// distance `d < d_i` get the relative velocity `gain * strength(d)` apart along the normal
/// `n` (from `a` to `b`), mapped into inputs by both point Jacobians:
/// `v0 += gain * strength(d) * (J_b - J_a)^T n`.
pub struct SelfRepulsion {
    distances: Distances,
    gain: f64,
    jacobians: [Matrix6xX<f64>; 2],
}

impl SelfRepulsion {
    /// A repulsion of the self-collision pairs of `collision` with `gain` (m/s at the safety
    /// distance).
    pub fn new(
        collision: &CollisionModel,
        distances: Distances,
        gain: f64,
    ) -> Result<Self, ObjectiveError> {
        distances.validate("self-repulsion")?;
        if !gain.is_finite() {
            return Err(ObjectiveError::NonFinite {
                objective: "objective `self-repulsion`".into(),
                field: "gain".into(),
                value: gain,
            });
        }
        let nv = collision.nv();
        Ok(SelfRepulsion {
            jacobians: [Matrix6xX::zeros(nv), Matrix6xX::zeros(nv)],
            distances,
            gain,
        })
    }
}

impl Objective for SelfRepulsion {
    fn name(&self) -> &str {
        "self-repulsion"
    }

    fn collision_reach(&self) -> Option<f64> {
        Some(self.distances.influence)
    }

    fn preferred_velocity(
        &mut self,
        ctx: &StepContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        let collision = ctx.require_collision("self-repulsion")?;
        for p in collision.self_within(self.distances.influence) {
            let push = self.gain * self.distances.strength(p.distance);
            collision.self_approach_rates(ctx.config(), p, &mut self.jacobians, |i, rate| {
                out[i] -= push * rate
            });
        }
        Ok(())
    }
}

/// `kind = "self-repulsion"`: repulsion between the robot's own bodies (its self-collision
/// pairs; the robot's manifest must turn self-collision on).
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelfRepulsionConfig {
    /// Weight of the objective in the sum.
    #[serde(default = "crate::config::one")]
    pub weight: f64,
    /// Relative push (m/s) at the safety distance.
    #[serde(default = "crate::config::one")]
    pub gain: f64,
    /// Distance (m) below which a pair is felt.
    pub influence_distance: f64,
    /// Distance (m) to keep.
    #[serde(default)]
    pub safety_distance: f64,
}

impl crate::ObjectiveConfig for SelfRepulsionConfig {
    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(&self, ctx: &crate::BuildContext<'_>) -> Result<Box<dyn Objective>, ObjectiveError> {
        let distances = Distances {
            influence: self.influence_distance,
            safety: self.safety_distance,
        };
        Ok(Box::new(SelfRepulsion::new(
            ctx.self_collision()?,
            distances,
            self.gain,
        )?))
    }
}

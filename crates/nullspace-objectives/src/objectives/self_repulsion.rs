//! Self-repulsion: every self-collision pair closer than the influence distance is pushed
//! apart through the Jacobians of both closest points, `v0 = sum (J_b - J_a)^T n f(d)`.

use nalgebra::{DVector, Matrix6xX};

use super::repulsion::{DEFAULT_WITNESS_SPREAD, default_witness_spread, validate_witness_spread};
use crate::{CollisionModel, Distances, Objective, ObjectiveError, StepContext, WitnessScratch};

/// Repulsion between the robot's own bodies: the witness points `a`, `b` of a pair at
/// distance `d < d_i` get the relative velocity `gain * strength(d)` apart along the normal
/// `n` (from `a` to `b`), mapped into inputs by both point Jacobians:
/// `v0 += gain * strength(d) * (J_b - J_a)^T n`. The witnesses are the closest points spread
/// over the pair's contact manifold ([`WitnessScratch`]).
pub struct SelfRepulsion {
    distances: Distances,
    gain: f64,
    witness_spread: f64,
    witness: WitnessScratch,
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
            witness_spread: DEFAULT_WITNESS_SPREAD,
            witness: WitnessScratch::default(),
        })
    }

    /// The repulsion with witness spread `spread` (m; 0 pushes at the closest points).
    pub fn with_witness_spread(mut self, spread: f64) -> Result<Self, ObjectiveError> {
        validate_witness_spread("self-repulsion", spread)?;
        self.witness_spread = spread;
        Ok(self)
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
            let p = collision.self_spread_witness(
                ctx.config(),
                p,
                self.witness_spread,
                &mut self.witness,
            );
            collision.self_approach_rates(ctx.config(), &p, &mut self.jacobians, |i, rate| {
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
    /// Spread (m) of the witness points over the contact manifold; 0 pushes at the closest
    /// points.
    #[serde(default = "default_witness_spread")]
    pub witness_spread: f64,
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
        Ok(Box::new(
            SelfRepulsion::new(ctx.self_collision()?, distances, self.gain)?
                .with_witness_spread(self.witness_spread)?,
        ))
    }
}

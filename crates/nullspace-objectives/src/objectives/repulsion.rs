//! Body repulsion: every robot body near an obstacle is pushed away through the Jacobian of
//! its closest point, `v0 = sum J_c^T (-n) f(d)`.

use nalgebra::{DVector, Matrix6xX};

use crate::{CollisionModel, Objective, ObjectiveError, StepContext, WitnessScratch};

/// Default spread (m) of a repulsion's witness ([`WitnessScratch`]): manifold points within
/// about a centimetre of the closest distance share the push.
pub const DEFAULT_WITNESS_SPREAD: f64 = 0.01;

/// Checks a witness spread: finite and at least 0 (0 pushes at the closest points).
pub(crate) fn validate_witness_spread(objective: &str, spread: f64) -> Result<(), ObjectiveError> {
    if spread >= 0.0 && spread.is_finite() {
        Ok(())
    } else {
        Err(ObjectiveError::InvalidParameter {
            objective: objective.into(),
            field: "witness_spread".into(),
            value: spread,
            expected: "it must be finite and at least 0 (0 pushes at the closest points)",
        })
    }
}

/// Influence and safety distances of a repulsion or damper, with their check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distances {
    /// Below this distance (m) the obstacle is felt.
    pub influence: f64,
    /// The distance (m) to keep.
    pub safety: f64,
}

impl Distances {
    /// Checks `0 <= safety < influence`, naming `objective` in the error.
    pub fn validate(&self, objective: &str) -> Result<(), ObjectiveError> {
        if self.safety >= 0.0 && self.influence > self.safety && self.influence.is_finite() {
            Ok(())
        } else {
            Err(ObjectiveError::InvalidParameter {
                objective: objective.into(),
                field: "influence_distance / safety_distance".into(),
                value: self.influence,
                expected: "it needs 0 <= safety_distance < influence_distance (finite)",
            })
        }
    }

    /// The velocity damper's bound on the approach rate, `xi (d - d_s) / (d_i - d_s)`: `xi` at
    /// the influence distance, 0 at the safety distance, negative (move apart) inside it.
    pub fn damper_bound(&self, distance: f64, xi: f64) -> f64 {
        xi * (distance - self.safety) / (self.influence - self.safety)
    }

    /// Checks a damper's approach-speed gain `xi`: positive and finite, naming `objective`.
    pub fn validate_damper_gain(objective: &str, xi: f64) -> Result<(), ObjectiveError> {
        if xi > 0.0 && xi.is_finite() {
            Ok(())
        } else {
            Err(ObjectiveError::InvalidParameter {
                objective: objective.into(),
                field: "gain".into(),
                value: xi,
                expected: "it must be positive and finite",
            })
        }
    }

    /// `((d_i - d) / (d_i - d_s))^2` for `d < d_i`, 0 beyond: 1 at the safety distance,
    /// growing inside it, with zero slope where the obstacle stops being felt.
    pub fn strength(&self, distance: f64) -> f64 {
        let x = ((self.influence - distance) / (self.influence - self.safety)).max(0.0);
        x * x
    }
}

/// Repulsion of every collision body: a body at distance `d < d_i` from an obstacle gets the
/// velocity `gain * strength(d)` away from it at its witness point `c`, mapped into inputs by
/// the transpose of the point's Jacobian: `v0 += gain * strength(d) * J_c^T (-n)`. The witness
/// is the closest point spread over the pair's contact manifold ([`WitnessScratch`]), so that
/// the push slides instead of jumping as flat faces turn parallel.
pub struct BodyRepulsion {
    distances: Distances,
    gain: f64,
    witness_spread: f64,
    witness: WitnessScratch,
    jacobian: Matrix6xX<f64>,
}

impl BodyRepulsion {
    /// A repulsion of the bodies of `collision` with `gain` (m/s at the safety distance).
    pub fn new(
        collision: &CollisionModel,
        distances: Distances,
        gain: f64,
    ) -> Result<Self, ObjectiveError> {
        distances.validate("body-repulsion")?;
        if !gain.is_finite() {
            return Err(ObjectiveError::NonFinite {
                objective: "objective `body-repulsion`".into(),
                field: "gain".into(),
                value: gain,
            });
        }
        Ok(BodyRepulsion {
            jacobian: Matrix6xX::zeros(collision.nv()),
            distances,
            gain,
            witness_spread: DEFAULT_WITNESS_SPREAD,
            witness: WitnessScratch::default(),
        })
    }

    /// The repulsion with witness spread `spread` (m; 0 pushes at the closest points, as
    /// before the spread existed).
    pub fn with_witness_spread(mut self, spread: f64) -> Result<Self, ObjectiveError> {
        validate_witness_spread("body-repulsion", spread)?;
        self.witness_spread = spread;
        Ok(self)
    }
}

impl Objective for BodyRepulsion {
    fn name(&self) -> &str {
        "body-repulsion"
    }

    fn collision_reach(&self) -> Option<f64> {
        Some(self.distances.influence)
    }

    fn preferred_velocity(
        &mut self,
        ctx: &StepContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        let collision = ctx.require_collision("body-repulsion")?;
        for p in collision.within(self.distances.influence) {
            // Away from the obstacle: the opposite of its approach rate, scaled by the strength.
            let push = self.gain * self.distances.strength(p.distance);
            let p =
                collision.spread_witness(ctx.config(), p, self.witness_spread, &mut self.witness);
            collision.approach_rates(ctx.config(), &p, &mut self.jacobian, |i, rate| {
                out[i] -= push * rate
            });
        }
        Ok(())
    }
}

/// `kind = "body-repulsion"`: repulsion of every robot body through its closest point.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyRepulsionConfig {
    /// Weight of the objective in the sum.
    #[serde(default = "crate::config::one")]
    pub weight: f64,
    /// Push (m/s) at the safety distance.
    #[serde(default = "crate::config::one")]
    pub gain: f64,
    /// Distance (m) below which obstacles are felt.
    pub influence_distance: f64,
    /// Distance (m) to keep.
    #[serde(default)]
    pub safety_distance: f64,
    /// Spread (m) of the witness point over the contact manifold; 0 pushes at the closest
    /// points.
    #[serde(default = "default_witness_spread")]
    pub witness_spread: f64,
}

pub(crate) fn default_witness_spread() -> f64 {
    DEFAULT_WITNESS_SPREAD
}

impl crate::ObjectiveConfig for BodyRepulsionConfig {
    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(&self, ctx: &crate::BuildContext<'_>) -> Result<Box<dyn Objective>, ObjectiveError> {
        let distances = Distances {
            influence: self.influence_distance,
            safety: self.safety_distance,
        };
        Ok(Box::new(
            BodyRepulsion::new(ctx.collision()?, distances, self.gain)?
                .with_witness_spread(self.witness_spread)?,
        ))
    }
}

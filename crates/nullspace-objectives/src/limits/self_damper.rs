//! The velocity damper between the robot's own bodies: rows that keep every self-collision
//! pair apart.

use nalgebra::{DMatrix, DVector, Matrix6xX};

use crate::config::as_field;
use crate::{
    BuildContext, CollisionDamperConfig, CollisionModel, Distances, Limit, LimitConfig,
    ObjectiveError, StepContext,
};

/// `[limits.self-collision-damper]`: the damper's distances and gain, the fields and defaults
/// of [`CollisionDamperConfig`] (0.3 m, 0.02 m, 0.5 m/s); the robot's manifest must turn
/// self-collision on.
///
/// ```
/// let config: nullspace_objectives::SelfCollisionDamperConfig =
///     toml::from_str("influence_distance = 0.1").unwrap();
/// assert_eq!((config.0.influence_distance, config.0.safety_distance), (0.1, 0.02));
/// ```
#[derive(Debug, Clone, Default, serde::Deserialize)]
#[serde(transparent)]
pub struct SelfCollisionDamperConfig(pub CollisionDamperConfig);

impl LimitConfig for SelfCollisionDamperConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Limit>, ObjectiveError> {
        let model = ctx.self_collision().map_err(|e| as_field(e, ""))?;
        let config = &self.0;
        let distances = Distances {
            influence: config.influence_distance,
            safety: config.safety_distance,
        };
        let damper = SelfCollisionDamper::new(model, distances, config.gain).map_err(|e| {
            let field = if matches!(&e, ObjectiveError::InvalidParameter { field, .. } if field == "gain") {
                "gain"
            } else {
                "influence_distance"
            };
            as_field(e, field)
        })?;
        Ok(Box::new(damper))
    }
}

/// One row per self-collision pair within the influence distance `d_i`:
///
/// ```text
/// n^T (J_a - J_b) v <= xi (d - d_s) / (d_i - d_s)
/// ```
///
/// with `n` the unit normal from body `a` towards body `b` and `J_a`, `J_b` the Jacobians of
/// their closest points: the distance `d` between two moving bodies may shrink at most at
/// `xi` m/s, ever more slowly as it nears the safety distance `d_s`, where it may not shrink
/// at all. Pairs farther than `d_i` get an inactive row (one row per pair, always).
pub struct SelfCollisionDamper {
    pairs: usize,
    distances: Distances,
    gain: f64,
    jacobians: [Matrix6xX<f64>; 2],
}

impl SelfCollisionDamper {
    /// A damper over the self-collision pairs of `model` with approach-speed gain `xi` (m/s).
    pub fn new(
        model: &CollisionModel,
        distances: Distances,
        gain: f64,
    ) -> Result<Self, ObjectiveError> {
        distances.validate("self-collision constraint")?;
        Distances::validate_damper_gain("self-collision constraint", gain)?;
        let nv = model.nv();
        Ok(SelfCollisionDamper {
            pairs: model.self_pairs().pairs().len(),
            jacobians: [Matrix6xX::zeros(nv), Matrix6xX::zeros(nv)],
            distances,
            gain,
        })
    }
}

impl Limit for SelfCollisionDamper {
    fn name(&self) -> &str {
        "self-collision"
    }

    fn collision_reach(&self) -> Option<f64> {
        Some(self.distances.influence)
    }

    fn rows(&self) -> usize {
        self.pairs
    }

    fn write_rows(
        &mut self,
        ctx: &StepContext<'_>,
        g: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        g.fill(0.0);
        h.fill(1.0);
        let collision = ctx.require_collision("self-collision constraint")?;
        for p in collision.self_within(self.distances.influence) {
            let row = p.pair;
            if row >= self.pairs {
                continue;
            }
            collision.self_approach_rates(ctx.config(), p, &mut self.jacobians, |i, rate| {
                g[(row, i)] = rate
            });
            h[row] = self.distances.damper_bound(p.distance, self.gain);
        }
        Ok(())
    }
}

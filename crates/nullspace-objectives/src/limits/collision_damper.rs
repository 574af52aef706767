//! The velocity damper of NEO and mink: rows that keep every body away from every obstacle.

use nalgebra::{DMatrix, DVector, Matrix6xX};
use serde::Deserialize;

use crate::config::as_field;
use crate::{
    BuildContext, CollisionModel, Distances, Limit, LimitConfig, ObjectiveError, StepContext,
};

/// `[limits.collision-damper]`: the damper's distances and gain (defaults 0.3 m, 0.02 m,
/// 0.5 m/s); it needs obstacles in the scenario.
///
/// ```
/// let config: nullspace_objectives::CollisionDamperConfig =
///     toml::from_str("influence_distance = 0.4").unwrap();
/// assert_eq!((config.influence_distance, config.safety_distance), (0.4, 0.02));
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CollisionDamperConfig {
    /// Distance (m) below which a pair gets an active row.
    pub influence_distance: f64,
    /// Distance (m) that may not be crossed.
    pub safety_distance: f64,
    /// Largest approach speed `xi` (m/s).
    pub gain: f64,
}

impl Default for CollisionDamperConfig {
    fn default() -> Self {
        CollisionDamperConfig {
            influence_distance: 0.3,
            safety_distance: 0.02,
            gain: 0.5,
        }
    }
}

impl LimitConfig for CollisionDamperConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Limit>, ObjectiveError> {
        let model = ctx.collision.ok_or_else(|| ObjectiveError::Config {
            field: String::new(),
            message: "needs [[obstacles]] in the scenario".into(),
        })?;
        let distances = Distances {
            influence: self.influence_distance,
            safety: self.safety_distance,
        };
        let damper = CollisionDamper::new(model, distances, self.gain).map_err(|e| {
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

/// One row per body-obstacle pair within the influence distance `d_i`:
///
/// ```text
/// n^T J_c v <= xi (d - d_s) / (d_i - d_s)
/// ```
///
/// with `n` the unit normal from the robot body towards the obstacle and `J_c` the Jacobian of
/// the body's closest point: the distance may shrink at most at `xi` m/s, ever more slowly as it
/// nears the safety distance `d_s`, where it may not shrink at all. Pairs farther than `d_i`
/// get an inactive row, so the problem keeps one row per pair.
pub struct CollisionDamper {
    pairs: usize,
    obstacles: usize,
    distances: Distances,
    gain: f64,
    jacobian: Matrix6xX<f64>,
}

impl CollisionDamper {
    /// A damper over the pairs of `model` with approach-speed gain `xi` (m/s).
    pub fn new(
        model: &CollisionModel,
        distances: Distances,
        gain: f64,
    ) -> Result<Self, ObjectiveError> {
        distances.validate("collision constraint")?;
        Distances::validate_damper_gain("collision constraint", gain)?;
        Ok(CollisionDamper {
            pairs: model.pairs(),
            obstacles: model.obstacles().len(),
            jacobian: Matrix6xX::zeros(model.nv()),
            distances,
            gain,
        })
    }
}

impl Limit for CollisionDamper {
    fn name(&self) -> &str {
        "collision"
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
        let collision = ctx.require_collision("collision constraint")?;
        for p in collision.within(self.distances.influence) {
            let row = p.body * self.obstacles + p.obstacle;
            collision.approach_rates(ctx.config(), p, &mut self.jacobian, |i, rate| {
                g[(row, i)] = rate
            });
            h[row] = self.distances.damper_bound(p.distance, self.gain);
        }
        Ok(())
    }
}

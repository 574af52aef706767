//! The velocity damper of NEO and mink: rows that keep every body away from every obstacle.

use nalgebra::{DMatrix, DVector, Matrix6xX};

use crate::{CollisionModel, Distances, Limit, ObjectiveError, StepContext};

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
        if !(gain > 0.0 && gain.is_finite()) {
            return Err(ObjectiveError::InvalidParameter {
                objective: "collision constraint".into(),
                field: "gain".into(),
                value: gain,
                expected: "it must be positive and finite",
            });
        }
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
            h[row] = self.gain * (p.distance - self.distances.safety)
                / (self.distances.influence - self.distances.safety);
        }
        Ok(())
    }
}

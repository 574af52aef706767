//! Constraints: rows `G v <= h` that the QP enforces and the closed form reports.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Matrix6xX};
use nullspace_kinematics::KinematicModel;

use crate::repulsion::Distances;
use crate::{CollisionScene, ObjectiveContext, ObjectiveError, Proximity};

/// A source of inequality rows on the inputs.
///
/// It owns `max_rows()` rows of `G v <= h`; rows it does not need in a step must be written as
/// inactive (`0 <= 1`), so that the problem keeps its shape and the QP solver can be reused.
pub trait Constraint: Send {
    /// A short name for logs.
    fn name(&self) -> &str;

    /// The most rows it ever writes.
    fn max_rows(&self) -> usize;

    /// Writes its rows: `g` is `max_rows() x nv`, `h` has `max_rows()` entries.
    fn write_rows(
        &mut self,
        ctx: &ObjectiveContext<'_>,
        g: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError>;
}

/// The velocity damper of NEO and mink for every body-obstacle pair within `d_i`:
///
/// ```text
/// n^T J_c v <= xi (d - d_s) / (d_i - d_s)
/// ```
///
/// with `n` the unit normal from the robot body towards the obstacle and `J_c` the Jacobian of
/// the body's closest point: the distance may shrink at most at `xi` m/s, ever more slowly as it
/// nears the safety distance `d_s`, where it may not shrink at all.
pub struct CollisionDamper {
    scene: Arc<CollisionScene>,
    distances: Distances,
    gain: f64,
    proximities: Vec<Proximity>,
    jacobian: Matrix6xX<f64>,
}

impl CollisionDamper {
    /// A damper over `scene` with approach-speed gain `xi` (m/s).
    pub fn new(
        scene: Arc<CollisionScene>,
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
        let nv = scene.robot().input_names().len();
        Ok(CollisionDamper {
            proximities: Vec::with_capacity(scene.pairs()),
            jacobian: Matrix6xX::zeros(nv),
            scene,
            distances,
            gain,
        })
    }
}

impl Constraint for CollisionDamper {
    fn name(&self) -> &str {
        "collision"
    }

    fn max_rows(&self) -> usize {
        self.scene.pairs()
    }

    fn write_rows(
        &mut self,
        ctx: &ObjectiveContext<'_>,
        g: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        g.fill(0.0);
        h.fill(1.0);
        self.scene.proximities(
            ctx.kinematics,
            ctx.q,
            self.distances.influence,
            &mut self.proximities,
        );
        let obstacles = self.scene.obstacles().len();
        for p in &self.proximities {
            let row = p.body * obstacles + p.obstacle;
            self.scene
                .approach_rates(ctx.kinematics, ctx.q, p, &mut self.jacobian, |i, rate| {
                    g[(row, i)] = rate
                });
            h[row] = self.gain * (p.distance - self.distances.safety)
                / (self.distances.influence - self.distances.safety);
        }
        Ok(())
    }
}

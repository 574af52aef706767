//! `[[objectives]]`, `[[obstacles]]` and `[collision]`: secondary objectives and constraints.

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use nullspace_control::TrackingController;
use nullspace_objectives::{
    BuildContext, CollisionDamper, CollisionModel, Distances, ObjectiveError, Obstacle,
    ObstacleShape,
};

use super::values::{constant, finite};
use super::{ObstacleSpec, Scenario};
use crate::ScenarioError;

impl Scenario {
    /// The obstacles of the scenario, as objectives see them.
    pub fn obstacles(&self) -> Vec<Obstacle> {
        self.spec
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, spec)| {
                let default_name = || format!("obstacle {i}");
                match spec {
                    ObstacleSpec::Cylinder {
                        name,
                        position,
                        radius,
                        height,
                    } => Obstacle::vertical_cylinder(
                        name.clone().unwrap_or_else(default_name),
                        position[0],
                        position[1],
                        *radius,
                        *height,
                    ),
                    ObstacleSpec::Sphere {
                        name,
                        center,
                        radius,
                    } => Obstacle {
                        name: name.clone().unwrap_or_else(default_name),
                        shape: ObstacleShape::Sphere { radius: *radius },
                        pose: Isometry3::translation(center[0], center[1], center[2]),
                    },
                    ObstacleSpec::Box {
                        name,
                        center,
                        size,
                        rpy,
                    } => Obstacle {
                        name: name.clone().unwrap_or_else(default_name),
                        shape: ObstacleShape::Box {
                            size: Vector3::from(*size),
                        },
                        pose: Isometry3::from_parts(
                            Translation3::new(center[0], center[1], center[2]),
                            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                        ),
                    },
                }
            })
            .collect()
    }

    /// Adds every objective and the collision constraint to `controller`; returns the collision
    /// scene when one was built (for the clearance monitor).
    pub(super) fn add_objectives(
        &self,
        controller: &mut TrackingController,
    ) -> Result<Option<Arc<CollisionModel>>, ScenarioError> {
        let path = self.path.as_path();
        let needs_scene = !self.spec.obstacles.is_empty() || self.spec.collision.enabled;
        let scene = if needs_scene {
            let model = Arc::new(
                CollisionModel::new(self.robot.as_ref(), self.obstacles())
                    .map_err(|e| ScenarioError::field(path, "obstacles", e))?,
            );
            controller
                .set_collision_model(model.clone())
                .map_err(|e| ScenarioError::field(path, "obstacles", e))?;
            Some(model)
        } else {
            None
        };
        let scene_for = |field: &str| {
            scene.clone().ok_or_else(|| {
                ScenarioError::field(path, field, "needs [[obstacles]] in the scenario")
            })
        };
        let evaluate = |text: &str| constant(text, "objective");
        let build = BuildContext {
            robot: self.robot.as_ref(),
            collision: scene.as_deref(),
            constant: &evaluate,
        };
        for (index, spec) in self.spec.objectives.iter().enumerate() {
            let field = format!("objectives[{index}]");
            let named = |e: ObjectiveError| match e {
                ObjectiveError::Config {
                    field: sub,
                    message,
                } => ScenarioError::field(path, format!("{field}.{sub}"), message),
                other => ScenarioError::field(path, &field, other),
            };
            let config = spec.config();
            let objective = config.build(&build).map_err(named)?;
            finite(path, &format!("{field}.weight"), config.weight())?;
            controller
                .add_objective(config.weight(), objective)
                .map_err(|e| ScenarioError::field(path, &field, e))?;
        }
        let collision = &self.spec.collision;
        if collision.enabled {
            let distances = Distances {
                influence: collision.influence_distance,
                safety: collision.safety_distance,
            };
            let damper =
                CollisionDamper::new(scene_for("collision")?.as_ref(), distances, collision.gain)
                    .map_err(|e| ScenarioError::field(path, "collision", e))?;
            controller
                .add_limit(Box::new(damper))
                .map_err(|e| ScenarioError::field(path, "collision", e))?;
        }
        Ok(scene)
    }
}

//! `[[objectives]]`, `[[obstacles]]` and `[collision]`: secondary objectives and constraints.

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use nullspace_control::TrackingController;
use nullspace_objectives::{
    BodyRepulsion, CollisionDamper, CollisionModel, Distances, JointLimitAvoidance,
    ManipulabilityGradient, Objective, Obstacle, ObstacleShape, PlatformAvoidance, Posture,
};

use super::values::{finite, scalar};
use super::{ObjectiveSpec, ObstacleSpec, Scenario};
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
        for (index, objective) in self.spec.objectives.iter().enumerate() {
            let field = format!("objectives[{index}]");
            let named =
                |e: nullspace_objectives::ObjectiveError| ScenarioError::field(path, &field, e);
            let (weight, built): (f64, Box<dyn Objective>) = match objective {
                ObjectiveSpec::Posture {
                    weight,
                    targets,
                    gains,
                } => {
                    let mut resolved = Vec::new();
                    for (coordinate, target) in targets {
                        let target =
                            scalar(path, &format!("{field}.targets.{coordinate}"), target)?;
                        let gain = gains.get(coordinate).copied().unwrap_or(1.0);
                        finite(path, &format!("{field}.gains.{coordinate}"), gain)?;
                        resolved.push((coordinate.as_str(), target, gain));
                    }
                    if let Some(name) = gains.keys().find(|k| !targets.contains_key(*k)) {
                        return Err(ScenarioError::field(
                            path,
                            format!("{field}.gains.{name}"),
                            "has a gain but no target",
                        ));
                    }
                    (
                        *weight,
                        Box::new(Posture::new(self.robot.as_ref(), &resolved).map_err(named)?),
                    )
                }
                ObjectiveSpec::Manipulability { weight, gain } => (
                    *weight,
                    Box::new(ManipulabilityGradient::new(*gain).map_err(named)?),
                ),
                ObjectiveSpec::JointLimits {
                    weight,
                    gain,
                    threshold,
                } => (
                    *weight,
                    Box::new(JointLimitAvoidance::new(*gain, *threshold).map_err(named)?),
                ),
                ObjectiveSpec::PlatformAvoidance {
                    weight,
                    linear_gain,
                    angular_gain,
                    influence_distance,
                    safety_distance,
                } => {
                    let distances = Distances {
                        influence: *influence_distance,
                        safety: *safety_distance,
                    };
                    let objective = PlatformAvoidance::new(
                        self.robot.as_ref(),
                        scene_for(&field)?.as_ref(),
                        distances,
                        *linear_gain,
                        *angular_gain,
                    )
                    .map_err(named)?;
                    (*weight, Box::new(objective))
                }
                ObjectiveSpec::BodyRepulsion {
                    weight,
                    gain,
                    influence_distance,
                    safety_distance,
                } => {
                    let distances = Distances {
                        influence: *influence_distance,
                        safety: *safety_distance,
                    };
                    (
                        *weight,
                        Box::new(
                            BodyRepulsion::new(scene_for(&field)?.as_ref(), distances, *gain)
                                .map_err(named)?,
                        ),
                    )
                }
            };
            finite(path, &format!("{field}.weight"), weight)?;
            controller
                .add_objective(weight, built)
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

//! `[[objectives]]`, `[[obstacles]]` and `[limits]`: secondary objectives and limits, each
//! entry built by its own config type (the registries of `nullspace-objectives`).

use std::path::Path;
use std::sync::Arc;

use nullspace_control::TrackingController;
use nullspace_kinematics::KinematicModel;
use nullspace_objectives::{BuildContext, CollisionModel, ObjectiveError, Obstacle};

use super::Scenario;
use super::values::{constant, finite};
use crate::ScenarioError;

impl Scenario {
    /// The obstacles of the scenario, as objectives see them.
    pub fn obstacles(&self) -> Vec<Obstacle> {
        let entries = self.spec.obstacles.iter().enumerate();
        entries.map(|(i, config)| config.obstacle(i)).collect()
    }

    /// Adds every objective and every `[limits.<kind>]` limit to `controller`; returns the
    /// collision scene when one was built (for the clearance monitor).
    pub(super) fn add_objectives(
        &self,
        controller: &mut TrackingController,
    ) -> Result<Option<Arc<CollisionModel>>, ScenarioError> {
        let path = self.path.as_path();
        // Obstacles, or the robot's own bodies when its manifest turns self-collision on.
        let scene = if !self.spec.obstacles.is_empty() || self.robot.self_collision().is_some() {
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
        let evaluate = |text: &str| constant(text, "objective");
        let build = BuildContext {
            robot: self.robot.as_ref(),
            collision: scene.as_deref(),
            constant: &evaluate,
        };
        for (index, spec) in self.spec.objectives.iter().enumerate() {
            let field = format!("objectives[{index}]");
            let config = spec.config();
            let objective = config
                .build(&build)
                .map_err(|e| config_error(path, &field, e))?;
            finite(path, &format!("{field}.weight"), config.weight())?;
            controller
                .add_objective(config.weight(), objective)
                .map_err(|e| ScenarioError::field(path, &field, e))?;
        }
        for (kind, config) in self.spec.limits.entries() {
            let field = format!("limits.{kind}");
            let limit = config
                .build(&build)
                .map_err(|e| config_error(path, &field, e))?;
            controller
                .set_limit(limit)
                .map_err(|e| ScenarioError::field(path, &field, e))?;
        }
        Ok(scene)
    }
}

/// An objective's or limit's build error, on `entry` (`objectives[2]`, `limits.position`) or
/// on the field within it that it names.
fn config_error(path: &Path, entry: &str, e: ObjectiveError) -> ScenarioError {
    match e {
        ObjectiveError::Config { field, message } if !field.is_empty() => {
            ScenarioError::field(path, format!("{entry}.{field}"), message)
        }
        ObjectiveError::Config { message, .. } => ScenarioError::field(path, entry, message),
        other => ScenarioError::field(path, entry, other),
    }
}

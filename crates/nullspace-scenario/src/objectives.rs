//! `[[objectives]]`, `[[obstacles]]` and `[limits]`: secondary objectives and limits, each
//! entry built by its own config type (the registries of `nullspace-objectives`).

use std::path::Path;
use std::sync::Arc;

use nullspace_control::TrackingController;
use nullspace_kinematics::KinematicModel;
use nullspace_kinematics::{MeshPoints, MeshProblem};
use nullspace_objectives::{
    BuildContext, CollisionModel, ObjectiveError, Obstacle, ObstacleConfig,
};

use super::Scenario;
use super::values::{constant, finite};
use crate::ScenarioError;

impl Scenario {
    /// The obstacles of the scenario, as objectives see them (mesh files were read by
    /// [`Scenario::load`]).
    pub fn obstacles(&self) -> Vec<Obstacle> {
        self.obstacles.clone()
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

/// The obstacles of `entries`, a `mesh` entry's file read relative to the folder of the
/// scenario at `path`; an error names `obstacles[i].file` (or `.scale`) and the mesh path.
pub(super) fn read_obstacles(
    path: &Path,
    entries: &[ObstacleConfig],
) -> Result<Vec<Obstacle>, ScenarioError> {
    let folder = path.parent().unwrap_or_else(|| Path::new("."));
    let read = |index: usize, file: &Path, scale: [f64; 3]| {
        let mesh_path = folder.join(file);
        let field = |key: &str| format!("obstacles[{index}].{key}");
        match nullspace_kinematics::check_regular_file(&mesh_path) {
            Err(nullspace_kinematics::FileError::NotFound { .. }) => {
                return Err(ScenarioError::field(
                    path,
                    field("file"),
                    format!("no such mesh file {}", mesh_path.display()),
                ));
            }
            Err(other) => return Err(ScenarioError::field(path, field("file"), other)),
            Ok(()) => {}
        }
        let mesh = MeshPoints::read(&mesh_path, scale).map_err(|problem| {
            // Every problem but the scale's names the mesh file already.
            match problem {
                MeshProblem::OutOfRange { .. } => {
                    ScenarioError::field(path, field("scale"), problem)
                }
                MeshProblem::InvalidScale { .. } => ScenarioError::field(
                    path,
                    field("scale"),
                    format!("mesh {}: {problem}", mesh_path.display()),
                ),
                _ => ScenarioError::field(path, field("file"), problem),
            }
        })?;
        Ok(mesh)
    };
    let obstacles: Vec<Obstacle> = entries
        .iter()
        .enumerate()
        .map(|(i, config)| config.obstacle(i, |file, scale| read(i, file, scale)))
        .collect::<Result<_, _>>()?;
    // A mesh without volume or points is caught here, naming the entry, not at the first run.
    for (i, obstacle) in obstacles.iter().enumerate() {
        if entries[i].mesh_file().is_some() {
            obstacle
                .check()
                .map_err(|e| ScenarioError::field(path, format!("obstacles[{i}].file"), e))?;
        }
    }
    Ok(obstacles)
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

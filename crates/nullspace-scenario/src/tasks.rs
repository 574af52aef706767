//! `[task]` (the paper's one tool task) or `[[tasks]]` (a stack with priorities): the
//! controller a scenario describes and the trajectory each task follows.

use std::sync::Arc;

use nullspace_control::{ControlError, StackEntry, Task, TaskKind, TrackingController};
use nullspace_kinematics::KinematicModel;
use nullspace_objectives::tasks::TaskSpec;
use nullspace_objectives::{BuildContext, ObjectiveError};
use nullspace_sim::{TargetFrame, Trajectory};
use nullspace_solvers::RedundancySolver;

use super::values::{constant, finite};
use super::{Scenario, StackTaskSpec, Targets, TaskWeight};
use crate::ScenarioError;

/// A controller and one trajectory per task (in the order given; `None` for a task whose
/// targets are in its config).
type Controlled = (TrackingController, Vec<Option<Box<dyn Trajectory>>>);

impl Scenario {
    /// The controller of `[task]` or `[[tasks]]`, with the model's default limits.
    pub(super) fn controller(
        &self,
        solver: Box<dyn RedundancySolver>,
    ) -> Result<Controlled, ScenarioError> {
        let path = self.path.as_path();
        match (&self.spec.task, self.spec.tasks.is_empty()) {
            (Some(_), false) => Err(ScenarioError::field(
                path,
                "tasks",
                "give either [task] (one tool task) or [[tasks]] (a stack), not both",
            )),
            (None, true) => Err(ScenarioError::field(
                path,
                "task",
                "missing: give [task] (one tool task) or [[tasks]] (a stack with priorities)",
            )),
            (Some(task), true) => {
                let kind = match task.kind.as_str() {
                    "position" => TaskKind::Position,
                    "pose" => TaskKind::Pose,
                    other => {
                        return Err(ScenarioError::field(
                            path,
                            "task.kind",
                            format!("unknown task kind `{other}` (known: position, pose)"),
                        ));
                    }
                };
                let tool = Task::new(kind, &task.gains)
                    .map_err(|e| ScenarioError::field(path, "task.gains", e))?;
                let model: Arc<dyn KinematicModel> = self.robot.clone();
                let controller = TrackingController::new(model, tool, self.spec.period, solver)
                    .map_err(|e| match e {
                        ControlError::InvalidPeriod(_) => ScenarioError::field(path, "period", e),
                        other => ScenarioError::field(path, "task.kind", other),
                    })?;
                let axes: &[&str] = match kind {
                    TaskKind::Position => &["x", "y", "z"],
                    TaskKind::Pose => &["x", "y", "z", "roll", "pitch", "yaw"],
                };
                let trajectory =
                    self.trajectory(&task.trajectory, "task.trajectory", kind.name(), axes)?;
                Ok((controller, vec![Some(trajectory)]))
            }
            (None, false) => self.stack(solver),
        }
    }

    fn stack(&self, solver: Box<dyn RedundancySolver>) -> Result<Controlled, ScenarioError> {
        let path = self.path.as_path();
        let evaluate = |text: &str| constant(text, "task");
        let build = BuildContext {
            robot: self.robot.as_ref(),
            collision: None,
            constant: &evaluate,
        };
        let mut entries = Vec::with_capacity(self.spec.tasks.len());
        let mut trajectories = Vec::with_capacity(self.spec.tasks.len());
        for (i, entry) in self.spec.tasks.iter().enumerate() {
            let field = format!("tasks[{i}]");
            let config = entry.task.config();
            let task = match entry.frame_of_reference {
                TargetFrame::Base => self.build_in_base(&entry.task, &entry.name, &build),
                _ => config.build(&entry.name, &build),
            }
            .map_err(|e| entry_error(path, &field, e))?;
            let weight_field = format!("{field}.weight");
            let (weight, row_weights) = match &entry.weight {
                TaskWeight::One(w) => (finite(path, &weight_field, *w)?, Vec::new()),
                TaskWeight::PerRow(w) => {
                    for (r, &x) in w.iter().enumerate() {
                        finite(path, &format!("{weight_field}[{r}]"), x)?;
                    }
                    (1.0, w.clone())
                }
            };
            let axes = config.trajectory_axes();
            if self.targets == Targets::PerStep {
                if entry.trajectory.is_some() {
                    return Err(ScenarioError::field(
                        path,
                        format!("{field}.trajectory"),
                        "a controller takes its targets with each step; remove the trajectory",
                    ));
                }
                trajectories.push(None);
            } else {
                trajectories.push(self.entry_trajectory(entry, &field, axes, task.kind())?);
            }
            entries.push(
                StackEntry::new(task, entry.priority)
                    .weighted(weight)
                    .with_row_weights(row_weights),
            );
        }
        let model: Arc<dyn KinematicModel> = self.robot.clone();
        let controller = TrackingController::with_tasks(model, entries, self.spec.period, solver)
            .map_err(|e| match &e {
            ControlError::InvalidTask { index, .. } => {
                ScenarioError::field(path, format!("tasks[{index}]"), &e)
            }
            ControlError::InvalidPeriod(_) => ScenarioError::field(path, "period", e),
            _ => ScenarioError::field(path, "tasks", e),
        })?;
        Ok((controller, trajectories))
    }

    /// The trajectory of `[[tasks]]` entry `field`, which kinds with trajectory axes need and
    /// the others refuse.
    fn entry_trajectory(
        &self,
        entry: &StackTaskSpec,
        field: &str,
        axes: &[&'static str],
        kind: &str,
    ) -> Result<Option<Box<dyn Trajectory>>, ScenarioError> {
        let path = self.path.as_path();
        Ok(match (&entry.trajectory, axes.is_empty()) {
            (Some(_), true) => {
                return Err(ScenarioError::field(
                    path,
                    format!("{field}.trajectory"),
                    format!("a `{kind}` task takes no trajectory (its targets are in its entry)"),
                ));
            }
            (None, false) => {
                return Err(ScenarioError::field(
                    path,
                    format!("{field}.trajectory"),
                    format!("missing: a `{kind}` task follows {}", axes.join(", ")),
                ));
            }
            (None, true) => None,
            (Some(spec), false) => Some(self.trajectory(
                spec,
                &format!("{field}.trajectory"),
                entry.task.config_kind(),
                axes,
            )?),
        })
    }
}

impl Scenario {
    /// A frame task whose target is written in the base frame: the task of its link in the
    /// base link, so that the base's own motion does not move the target away from the law
    /// (`Scenario::target_frames` has refused the other kinds).
    fn build_in_base(
        &self,
        task: &TaskSpec,
        name: &str,
        build: &BuildContext<'_>,
    ) -> Result<Box<dyn nullspace_objectives::tasks::Task>, ObjectiveError> {
        let base = &self.robot.chain().base_link;
        match task {
            TaskSpec::Position(config) => config.build_in(name, build, base),
            TaskSpec::Orientation(config) => config.build_in(name, build, base),
            TaskSpec::Pose(config) => config.build_in(name, build, base),
            other => other.config().build(name, build),
        }
    }
}

/// A task's build error, on `entry` (`tasks[2]`) or on the field within it that it names.
fn entry_error(path: &std::path::Path, entry: &str, e: ObjectiveError) -> ScenarioError {
    match e {
        ObjectiveError::Config { field, message } if !field.is_empty() => {
            ScenarioError::field(path, format!("{entry}.{field}"), message)
        }
        other => ScenarioError::field(path, entry, other),
    }
}

//! The scenario file as written: the serde types of every table and field.

use std::collections::BTreeMap;
use std::path::PathBuf;

use nullspace_sim::Actuator;
use nullspace_solvers::{Damping, QpSettings};
use serde::Deserialize;

use nullspace_objectives::de::{Form, NumberOr, number_or};
pub use nullspace_objectives::{LimitSpecs, ObjectiveSpec, ObstacleConfig, Scalar};

/// The scenario file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Scenario name (default: the file stem).
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Robot manifest (`robot.toml`) or bare URDF, relative to the scenario file.
    pub robot: PathBuf,
    /// Tip link: required for a bare URDF robot, replaces the manifest's for a `robot.toml`.
    pub tip_link: Option<String>,
    /// Base link: default the URDF root for a bare URDF, replaces the manifest's for a `robot.toml`.
    pub base_link: Option<String>,
    /// Run length in seconds.
    pub duration: f64,
    /// Control period `T0` in seconds.
    pub period: f64,
    /// Most control steps `duration / period` may come to (default
    /// [`DEFAULT_MAX_STEPS`](nullspace_sim::DEFAULT_MAX_STEPS)); every step is logged in memory.
    #[serde(default = "default_max_steps")]
    pub max_steps: usize,
    /// `design`, `euler` or `exact`.
    #[serde(default = "default_plant")]
    pub plant: String,
    /// `pseudo-inverse`.
    #[serde(default = "default_solver")]
    pub solver: String,
    /// The paper's one tool task (`[task]`); or give `[[tasks]]`.
    pub task: Option<TaskSpec>,
    /// A stack of tasks with priorities (`[[tasks]]`); or give `[task]`.
    #[serde(default)]
    pub tasks: Vec<StackTaskSpec>,
    /// Initial state.
    pub initial: InitialSpec,
    /// Secondary objectives.
    #[serde(default)]
    pub objectives: Vec<ObjectiveSpec>,
    /// Static obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleConfig>,
    /// Moved to `[limits.collision-damper]`; present only to say so.
    #[serde(default)]
    pub collision: Option<toml::Value>,
    /// `[limits.<kind>]`: limits beyond the robot's velocity and position limits, or their
    /// settings.
    #[serde(default)]
    pub limits: LimitSpecs,
    /// Actuator model between command and plant.
    #[serde(default)]
    pub actuator: Actuator,
    /// Faults injected by the simulation (docs/faults.md); absent: none.
    pub faults: Option<super::FaultsSpec>,
    /// Input weights `M` by input name (default 1).
    #[serde(default)]
    pub input_weights: BTreeMap<String, f64>,
    /// Settings of the pseudo-inverse solver.
    #[serde(default)]
    pub pseudo_inverse: Damping,
    /// Settings of the QP solver.
    #[serde(default)]
    pub qp: QpSettings,
}

fn default_max_steps() -> usize {
    nullspace_sim::DEFAULT_MAX_STEPS
}

fn default_plant() -> String {
    "exact".into()
}

fn default_solver() -> String {
    "pseudo-inverse".into()
}

/// `[task]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// `position` (3 rows) or `pose` (6 rows).
    pub kind: String,
    /// Diagonal of `W`: one value, or one per row, each in (0, 1).
    pub gains: Vec<f64>,
    /// The desired trajectory.
    pub trajectory: TrajectorySpec,
    /// The frame the trajectory is written in: `world` (default), `odometry` or `base`.
    #[serde(default)]
    pub frame_of_reference: nullspace_sim::TargetFrame,
}

/// One `[[tasks]]` entry: its name, priority, weight and trajectory, and its kind with the
/// kind's own fields (`nullspace_objectives::tasks::TaskSpec`, one config type per kind).
#[derive(Debug, Clone, Deserialize)]
pub struct StackTaskSpec {
    /// Its name (unique; columns `e.<name>.<axis>`, keys of `summary.json`'s `tasks`).
    pub name: String,
    /// Its priority level, 1 (highest) and up (default 1).
    #[serde(default = "default_priority")]
    pub priority: usize,
    /// Its weight among the tasks of its level: one value, or one per row (default 1).
    #[serde(default)]
    pub weight: TaskWeight,
    /// Its desired trajectory, for kinds that follow one.
    pub trajectory: Option<TrajectorySpec>,
    /// The frame the trajectory is written in: `world` (default), `odometry` or `base`.
    #[serde(default)]
    pub frame_of_reference: nullspace_sim::TargetFrame,
    /// `kind` and the kind's fields (`frame`, `relative_to`, `gains`, `axes`, `toward`,
    /// `targets`).
    #[serde(flatten)]
    pub task: nullspace_objectives::tasks::TaskSpec,
}

fn default_priority() -> usize {
    1
}

/// A task's `weight`: one value for the task, or one per row (after `axes`).
#[derive(Debug, Clone, PartialEq)]
pub enum TaskWeight {
    /// The same weight on every row.
    One(f64),
    /// One weight per row.
    PerRow(Vec<f64>),
}

impl<'de> Deserialize<'de> for TaskWeight {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let form = number_or(
            deserializer,
            Form::Array,
            "a number, or an array of numbers (one per row)",
        )?;
        Ok(match form {
            NumberOr::Number(w) => TaskWeight::One(w),
            NumberOr::Other(w) => TaskWeight::PerRow(w),
        })
    }
}

impl Default for TaskWeight {
    fn default() -> Self {
        TaskWeight::One(1.0)
    }
}

/// `[task.trajectory]`: per-axis expressions of `t`, or waypoints.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// `x(t)`.
    pub x: Option<Scalar>,
    /// `y(t)`.
    pub y: Option<Scalar>,
    /// `z(t)`.
    pub z: Option<Scalar>,
    /// `roll(t)` (pose tasks).
    pub roll: Option<Scalar>,
    /// `pitch(t)`.
    pub pitch: Option<Scalar>,
    /// `yaw(t)`.
    pub yaw: Option<Scalar>,
    /// Timed waypoints instead of expressions.
    pub waypoints: Option<Vec<WaypointSpec>>,
}

/// One waypoint.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointSpec {
    /// Time in seconds.
    pub t: f64,
    /// Position.
    pub position: [Scalar; 3],
    /// Orientation (roll, pitch, yaw), for pose tasks.
    pub rpy: Option<[Scalar; 3]>,
}

/// `[initial]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Coordinates in the robot's order (numbers or expressions).
    pub q: Vec<Scalar>,
}

#[cfg(test)]
mod tests {
    use nullspace_solvers::{QpMethod, QpSettings};

    #[test]
    fn qp_method_reads_kebab_case() {
        let settings: QpSettings = toml::from_str("method = \"active-set\"").unwrap();
        assert_eq!(settings.method, QpMethod::ActiveSet);
        let settings: QpSettings = toml::from_str("method = \"clarabel\"").unwrap();
        assert_eq!(settings.method, QpMethod::Clarabel);
        assert_eq!(QpSettings::default().method, QpMethod::ActiveSet);
        assert!(toml::from_str::<QpSettings>("method = \"simplex\"").is_err());
    }
}

//! Scenario files: robot, timing, plant, solver, task, initial state and objectives in TOML.
//!
//! See `docs/scenario-format.md` for the full format; `robots/akasha/experiment1.toml` is the
//! reference example.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;
use nullspace_control::{
    Actuator, ControlError, ExpressionTrajectory, PlantKind, Simulation, Task, TaskKind,
    TrackingController, Trajectory, Waypoint, WaypointTrajectory, evaluate_constant,
};
use nullspace_kinematics::{KinematicModel, Robot};
use nullspace_objectives::Posture;
use nullspace_solvers::{Damping, PseudoInverse, RedundancySolver};
use serde::Deserialize;

use crate::{CliError, overrides};

/// A number, or an expression string such as `"-29*pi/36"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum Scalar {
    /// A plain number.
    Number(f64),
    /// An expression (constants `pi`, `tau`).
    Expression(String),
}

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
    /// `design`, `euler` or `exact`.
    #[serde(default = "default_plant")]
    pub plant: String,
    /// `pseudo-inverse`.
    #[serde(default = "default_solver")]
    pub solver: String,
    /// The tracking task.
    pub task: TaskSpec,
    /// Initial state.
    pub initial: InitialSpec,
    /// Secondary objectives.
    #[serde(default)]
    pub objectives: Vec<ObjectiveSpec>,
    /// Limit handling.
    #[serde(default)]
    pub limits: LimitSpec,
    /// Actuator model between command and plant.
    #[serde(default)]
    pub actuator: ActuatorSpec,
    /// Input weights `M` by input name (default 1).
    #[serde(default)]
    pub input_weights: BTreeMap<String, f64>,
    /// Settings of the pseudo-inverse solver.
    #[serde(default)]
    pub pseudo_inverse: PseudoInverseSpec,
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

/// `[[objectives]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ObjectiveSpec {
    /// `v0 = H (q_d - q)` on the named coordinates.
    Posture {
        /// Weight of the objective in the sum.
        #[serde(default = "one")]
        weight: f64,
        /// Desired values by coordinate name.
        targets: BTreeMap<String, Scalar>,
        /// Gains `H_i` by coordinate name (default 1).
        #[serde(default)]
        gains: BTreeMap<String, f64>,
    },
}

fn one() -> f64 {
    1.0
}

/// `[limits]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitSpec {
    /// Gain `g` in (0, 1] turning position limits into velocity bounds.
    #[serde(default = "one")]
    pub position_gain: f64,
}

impl Default for LimitSpec {
    fn default() -> Self {
        LimitSpec { position_gain: 1.0 }
    }
}

/// `[actuator]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Clip commands at the velocity limits before the plant.
    #[serde(default)]
    pub saturate: bool,
    /// First-order lag time constant in seconds.
    pub time_constant: Option<f64>,
}

/// `[pseudo_inverse]`; absent fields keep their defaults.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PseudoInverseSpec {
    /// Singular value below which damping starts.
    pub epsilon: f64,
    /// Damping at an exact singularity.
    pub lambda_max: f64,
}

impl Default for PseudoInverseSpec {
    fn default() -> Self {
        let d = Damping::default();
        PseudoInverseSpec {
            epsilon: d.epsilon,
            lambda_max: d.lambda_max,
        }
    }
}

/// A scenario read, overridden and validated, with its robot loaded.
pub struct Scenario {
    /// Where it was read from.
    pub path: PathBuf,
    /// Its name.
    pub name: String,
    /// The file contents after overrides.
    pub spec: ScenarioFile,
    /// The robot.
    pub robot: Arc<Robot>,
    /// Initial coordinates.
    pub q0: Vec<f64>,
    /// Plant kind.
    pub plant: PlantKind,
}

/// Solvers known to the command line.
pub const SOLVERS: &str = "pseudo-inverse";

impl Scenario {
    /// Reads `path`, applies `--set` overrides, and validates everything that can be checked
    /// before running (the robot is loaded).
    pub fn load(path: &Path, sets: &[String]) -> Result<Self, CliError> {
        let text = std::fs::read_to_string(path).map_err(|source| CliError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut table: toml::Table = toml::from_str(&text).map_err(|e| CliError::Toml {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        for assignment in sets {
            overrides::apply(&mut table, assignment)?;
        }
        let spec: ScenarioFile = serde_path_to_error::deserialize(toml::Value::Table(table))
            .map_err(|e| {
                let field = e.path().to_string();
                // toml repeats the path on a second line; the first line says it all.
                let message = e.inner().to_string();
                let message = message.lines().next().unwrap_or_default().to_string();
                CliError::field(
                    path,
                    if field == "." {
                        "(top level)".to_string()
                    } else {
                        field
                    },
                    message,
                )
            })?;
        let name = spec.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into())
        });
        positive_finite(path, "period", spec.period)?;
        if !(spec.duration >= 0.0 && spec.duration.is_finite()) {
            return Err(CliError::field(
                path,
                "duration",
                format!(
                    "is {}; it must be a finite, non-negative number of seconds",
                    spec.duration
                ),
            ));
        }
        let plant =
            PlantKind::from_name(&spec.plant).map_err(|e| CliError::field(path, "plant", e))?;
        if spec.solver != "pseudo-inverse" && spec.solver != "pinv" {
            return Err(CliError::field(
                path,
                "solver",
                format!("unknown solver `{}` (known: {SOLVERS})", spec.solver),
            ));
        }
        let folder = path.parent().unwrap_or_else(|| Path::new("."));
        let robot_path = folder.join(&spec.robot);
        let robot = Arc::new(nullspace_kinematics::load_robot(
            &robot_path,
            spec.base_link.as_deref(),
            spec.tip_link.as_deref(),
        )?);
        let q0 = initial_state(path, &spec, robot.as_ref())?;
        Ok(Scenario {
            path: path.to_path_buf(),
            name,
            spec,
            robot,
            q0,
            plant,
        })
    }

    /// Builds the simulation this scenario describes.
    pub fn simulation(&self) -> Result<Simulation, CliError> {
        let path = self.path.as_path();
        let spec = &self.spec;
        let model: Arc<dyn KinematicModel> = self.robot.clone();
        let kind = match spec.task.kind.as_str() {
            "position" => TaskKind::Position,
            "pose" => TaskKind::Pose,
            other => {
                return Err(CliError::field(
                    path,
                    "task.kind",
                    format!("unknown task kind `{other}` (known: position, pose)"),
                ));
            }
        };
        if kind.rows() > model.nv() {
            return Err(CliError::field(
                path,
                "task.kind",
                format!(
                    "a {} task has {} rows but robot `{}` has only {} inputs ({}): it cannot be tracked",
                    kind.name(),
                    kind.rows(),
                    model.name(),
                    model.nv(),
                    model.input_names().join(", ")
                ),
            ));
        }
        let task = Task::new(kind, &spec.task.gains)
            .map_err(|e| CliError::field(path, "task.gains", e))?;
        let solver = self.solver()?;
        let mut controller = TrackingController::new(model.clone(), task, spec.period, solver)
            .map_err(|e| CliError::field(path, "period", e))?;
        controller
            .set_position_limit_gain(spec.limits.position_gain)
            .map_err(|e| CliError::field(path, "limits.position_gain", e))?;
        if !spec.input_weights.is_empty() {
            let mut weights = vec![1.0; model.nv()];
            for (name, &w) in &spec.input_weights {
                let field = format!("input_weights.{name}");
                let i = model
                    .input_names()
                    .iter()
                    .position(|n| n == name)
                    .ok_or_else(|| {
                        CliError::field(
                            path,
                            &field,
                            format!(
                                "robot `{}` has no input `{name}` (inputs: {})",
                                model.name(),
                                model.input_names().join(", ")
                            ),
                        )
                    })?;
                positive_finite(path, &field, w)?;
                weights[i] = w;
            }
            controller
                .set_input_weights(&weights)
                .map_err(|e| CliError::field(path, "input_weights", e))?;
        }
        for (index, objective) in spec.objectives.iter().enumerate() {
            let ObjectiveSpec::Posture {
                weight,
                targets,
                gains,
            } = objective;
            let field = format!("objectives[{index}]");
            finite(path, &format!("{field}.weight"), *weight)?;
            let mut resolved = Vec::new();
            for (coordinate, target) in targets {
                let target = scalar(path, &format!("{field}.targets.{coordinate}"), target)?;
                let gain = gains.get(coordinate).copied().unwrap_or(1.0);
                finite(path, &format!("{field}.gains.{coordinate}"), gain)?;
                resolved.push((coordinate.as_str(), target, gain));
            }
            if let Some(name) = gains.keys().find(|k| !targets.contains_key(*k)) {
                return Err(CliError::field(
                    path,
                    format!("{field}.gains.{name}"),
                    "has a gain but no target",
                ));
            }
            let posture = Posture::new(model.as_ref(), &resolved)
                .map_err(|e| CliError::field(path, &field, e))?;
            controller
                .add_objective(*weight, Box::new(posture))
                .map_err(|e| CliError::field(path, &field, e))?;
        }
        let trajectory = self.trajectory(kind)?;
        let actuator = Actuator {
            saturate: spec.actuator.saturate,
            time_constant: spec.actuator.time_constant,
        };
        Simulation::new(
            controller,
            trajectory,
            self.plant,
            actuator,
            &self.q0,
            spec.duration,
        )
        .map_err(|source| CliError::control(path, source))
    }

    fn solver(&self) -> Result<Box<dyn RedundancySolver>, CliError> {
        let settings = &self.spec.pseudo_inverse;
        positive_finite(&self.path, "pseudo_inverse.epsilon", settings.epsilon)?;
        positive_finite(&self.path, "pseudo_inverse.lambda_max", settings.lambda_max)?;
        Ok(Box::new(PseudoInverse::with_damping(Damping {
            epsilon: settings.epsilon,
            lambda_max: settings.lambda_max,
        })))
    }

    fn trajectory(&self, kind: TaskKind) -> Result<Box<dyn Trajectory>, CliError> {
        let path = self.path.as_path();
        let spec = &self.spec.task.trajectory;
        let field = "task.trajectory";
        let control = |e: ControlError| CliError::field(path, field, e);
        if let Some(waypoints) = &spec.waypoints {
            if [
                &spec.x,
                &spec.y,
                &spec.z,
                &spec.roll,
                &spec.pitch,
                &spec.yaw,
            ]
            .iter()
            .any(|a| a.is_some())
            {
                return Err(CliError::field(
                    path,
                    field,
                    "give either axis expressions or waypoints, not both",
                ));
            }
            let mut points = Vec::with_capacity(waypoints.len());
            for (i, w) in waypoints.iter().enumerate() {
                let f = format!("{field}.waypoints[{i}]");
                let position = scalars(path, &format!("{f}.position"), &w.position)?;
                let rpy = w
                    .rpy
                    .as_ref()
                    .map(|r| scalars(path, &format!("{f}.rpy"), r))
                    .transpose()?;
                points.push(Waypoint {
                    time: w.t,
                    position: Vector3::from(position),
                    rpy,
                });
            }
            let trajectory = WaypointTrajectory::new(&points).map_err(control)?;
            if kind == TaskKind::Pose && !trajectory.has_orientation() {
                return Err(CliError::field(
                    path,
                    field,
                    "a pose task needs `rpy` on every waypoint",
                ));
            }
            if kind == TaskKind::Position && trajectory.has_orientation() {
                return Err(CliError::field(
                    path,
                    field,
                    "waypoint `rpy` is only used by pose tasks (task.kind = \"pose\")",
                ));
            }
            return Ok(Box::new(trajectory));
        }
        let axis = |name: &str, value: &Option<Scalar>| -> Result<String, CliError> {
            match value {
                Some(Scalar::Number(x)) => {
                    finite(path, &format!("{field}.{name}"), *x)?;
                    Ok(format!("{x}"))
                }
                Some(Scalar::Expression(e)) => Ok(e.clone()),
                None => Err(CliError::field(
                    path,
                    format!("{field}.{name}"),
                    "missing (give x, y and z, or waypoints)",
                )),
            }
        };
        let position = [
            axis("x", &spec.x)?,
            axis("y", &spec.y)?,
            axis("z", &spec.z)?,
        ];
        let position = [
            position[0].as_str(),
            position[1].as_str(),
            position[2].as_str(),
        ];
        match kind {
            TaskKind::Position => {
                if spec.roll.is_some() || spec.pitch.is_some() || spec.yaw.is_some() {
                    return Err(CliError::field(
                        path,
                        field,
                        "roll, pitch and yaw are only used by pose tasks (task.kind = \"pose\")",
                    ));
                }
                Ok(Box::new(
                    ExpressionTrajectory::position(position).map_err(control)?,
                ))
            }
            TaskKind::Pose => {
                let rpy = [
                    axis("roll", &spec.roll)?,
                    axis("pitch", &spec.pitch)?,
                    axis("yaw", &spec.yaw)?,
                ];
                let rpy = [rpy[0].as_str(), rpy[1].as_str(), rpy[2].as_str()];
                Ok(Box::new(
                    ExpressionTrajectory::pose(position, rpy).map_err(control)?,
                ))
            }
        }
    }
}

fn initial_state(
    path: &Path,
    spec: &ScenarioFile,
    robot: &dyn KinematicModel,
) -> Result<Vec<f64>, CliError> {
    let names = robot.coordinate_names();
    if spec.initial.q.len() != names.len() {
        return Err(CliError::field(
            path,
            "initial.q",
            format!(
                "has {} values but robot `{}` has {} coordinates ({})",
                spec.initial.q.len(),
                robot.name(),
                names.len(),
                names.join(", ")
            ),
        ));
    }
    spec.initial
        .q
        .iter()
        .zip(names)
        .map(|(value, name)| scalar(path, &format!("initial.q ({name})"), value))
        .collect()
}

/// Evaluates a number or constant expression, requiring a finite result.
pub fn scalar(path: &Path, field: &str, value: &Scalar) -> Result<f64, CliError> {
    let x = match value {
        Scalar::Number(x) => *x,
        Scalar::Expression(e) => {
            evaluate_constant(e, field).map_err(|err| CliError::field(path, field, err))?
        }
    };
    finite(path, field, x)
}

fn scalars(path: &Path, field: &str, values: &[Scalar; 3]) -> Result<[f64; 3], CliError> {
    Ok([
        scalar(path, field, &values[0])?,
        scalar(path, field, &values[1])?,
        scalar(path, field, &values[2])?,
    ])
}

fn finite(path: &Path, field: &str, x: f64) -> Result<f64, CliError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(CliError::field(
            path,
            field,
            format!("is {x}; it must be a finite number"),
        ))
    }
}

fn positive_finite(path: &Path, field: &str, x: f64) -> Result<f64, CliError> {
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(CliError::field(
            path,
            field,
            format!("is {x}; it must be a positive, finite number"),
        ))
    }
}

//! Scenario files as a library: robot, timing, plant, solver, task, initial state, objectives,
//! obstacles, limits and faults in TOML, read ([`Scenario::load`], with `--set`-style
//! overrides), validated with errors that name the file and field ([`ScenarioError`]),
//! assembled into a controller and simulation ([`Scenario::simulation`]) and run
//! ([`Scenario::run`]: the summary of `summary.json` and the log of `trajectory.csv`). The
//! command line keeps arguments, files and printing.
//!
//! ```
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/akasha/experiment1.toml");
//! let scenario = nullspace_scenario::Scenario::load(path.as_ref(), &["duration=1".into()]).unwrap();
//! let (summary, log) = scenario.run(|_, _| {}).unwrap();
//! assert_eq!(summary.steps, 10);
//! assert_eq!(log.rows(), 11);
//! ```
//!
//! See `docs/scenario-format.md` for the full format; `robots/akasha/experiment1.toml` is the
//! reference example.

#![warn(missing_docs)]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nullspace_control::ControlError;
use nullspace_control::TrackingController;
use nullspace_kinematics::{KinematicModel, MAX_TEXT_BYTES, Robot};
use nullspace_sim::{PlantKind, SimError, Simulation, TargetFrame, Trajectory, step_count};
use nullspace_solvers::{ClarabelQp, PseudoInverse, RedundancySolver, SolverError};

mod error;
mod faults;
mod objectives;
pub mod overrides;
mod run;
mod shape;
mod spec;
pub mod sweep;
mod tasks;
mod trajectory;
mod values;

pub use error::ScenarioError;
pub use faults::{FaultsSpec, PerAxis, PerName, Slip};
pub use run::Summary;
pub use shape::MAX_MAGNITUDE;
pub use spec::*;
pub use values::{constant, scalar};
use values::{initial_state, input_index, positive_finite};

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
    /// Solver kind.
    pub solver: SolverKind,
    /// The obstacles, their mesh files read.
    obstacles: Vec<nullspace_objectives::Obstacle>,
    /// Where the tasks' targets come from.
    targets: Targets,
    /// The file's contents as read.
    text: String,
}

/// Where a scenario's tasks take their targets from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Targets {
    /// From the trajectories of the file (`[task.trajectory]`, `[tasks.trajectory]`).
    Trajectories,
    /// From the program, at every step: the tasks have no trajectories.
    PerStep,
}

/// The solvers a scenario can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverKind {
    /// The closed form (`pseudo-inverse`, or `pinv`).
    PseudoInverse,
    /// The Clarabel QP (`qp`).
    Qp,
}

impl SolverKind {
    /// Every name, for messages.
    pub const NAMES: &'static str = "pseudo-inverse (or pinv), qp";

    /// The solver called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "pseudo-inverse" | "pinv" => Some(SolverKind::PseudoInverse),
            "qp" => Some(SolverKind::Qp),
            _ => None,
        }
    }

    /// The name summaries and folders use.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::PseudoInverse => "pseudo-inverse",
            SolverKind::Qp => "qp",
        }
    }
}

impl Scenario {
    /// Reads `path`, applies `--set` overrides, and validates everything that can be checked
    /// before running (the robot is loaded).
    pub fn load(path: &Path, sets: &[String]) -> Result<Self, ScenarioError> {
        let text = nullspace_kinematics::read_text(path, MAX_TEXT_BYTES, "a scenario")?;
        let mut table: toml::Table = toml::from_str(&text).map_err(|e| ScenarioError::Toml {
            path: path.to_path_buf(),
            message: nullspace_fmt::parse_error_at(&text, e.span().map(|s| s.start), e.message()),
        })?;
        for assignment in sets {
            overrides::apply(&mut table, assignment)?;
        }
        let spec = spec_from_value(path, toml::Value::Table(table))?;
        let folder = path.parent().unwrap_or_else(|| Path::new("."));
        let robot_path = folder.join(&spec.robot);
        let robot = Arc::new(nullspace_kinematics::load_robot(
            &robot_path,
            spec.base_link.as_deref(),
            spec.tip_link.as_deref(),
        )?);
        let mut scenario = Self::from_parts(path, spec, robot, Targets::Trajectories)?;
        scenario.text = text;
        Ok(scenario)
    }

    /// The scenario file's contents as read, before overrides (empty for a scenario built
    /// with [`Scenario::from_parts`]).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// A scenario from its contents and a robot already loaded, checked as [`Scenario::load`]
    /// checks a file; `path` names it in errors (and is the folder of its mesh obstacles). With
    /// [`Targets::PerStep`] its tasks take no trajectories: the program that drives the
    /// controller gives every target ([`Scenario::assemble`]), as the Python bindings do.
    pub fn from_parts(
        path: &Path,
        spec: ScenarioFile,
        robot: Arc<Robot>,
        targets: Targets,
    ) -> Result<Self, ScenarioError> {
        if spec.collision.is_some() {
            return Err(ScenarioError::field(
                path,
                "collision",
                "the table moved to [limits.collision-damper] (the same keys, without `enabled`)",
            ));
        }
        let name = spec.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into())
        });
        check_folder_name(&name).map_err(|message| {
            let field = if spec.name.is_some() {
                "name"
            } else {
                "(file name)"
            };
            ScenarioError::field(path, field, format!("`{name}` {message}"))
        })?;
        // The library checks period, duration and step count once; the field names the part.
        step_count(spec.duration, spec.period, spec.max_steps).map_err(|e| {
            let field = match &e {
                SimError::Control(c) if matches!(**c, ControlError::InvalidPeriod(_)) => "period",
                _ => "duration",
            };
            ScenarioError::field(path, field, e)
        })?;
        let plant = PlantKind::from_name(&spec.plant)
            .map_err(|e| ScenarioError::field(path, "plant", e))?;
        let solver = SolverKind::from_name(&spec.solver).ok_or_else(|| {
            ScenarioError::field(
                path,
                "solver",
                format!(
                    "unknown solver `{}` (known: {})",
                    spec.solver,
                    SolverKind::NAMES
                ),
            )
        })?;
        let q0 = initial_state(path, &spec, robot.as_ref())?;
        let obstacles = objectives::read_obstacles(path, &spec.obstacles)?;
        Ok(Scenario {
            path: path.to_path_buf(),
            name,
            spec,
            robot,
            q0,
            plant,
            solver,
            obstacles,
            targets,
            text: String::new(),
        })
    }

    /// Builds the simulation this scenario describes.
    pub fn simulation(&self) -> Result<Simulation, ScenarioError> {
        let path = self.path.as_path();
        let spec = &self.spec;
        let Assembled {
            controller,
            trajectories,
            frames,
            collision,
        } = self.assemble()?;
        let model: Arc<dyn KinematicModel> = self.robot.clone();
        let mut simulation = Simulation::with_tasks(
            controller,
            trajectories,
            self.plant,
            spec.actuator,
            &self.q0,
            spec.duration,
            spec.max_steps,
        )
        .map_err(|source| ScenarioError::simulation(path, source))?;
        simulation
            .set_target_frames(frames)
            .map_err(|source| ScenarioError::simulation(path, source))?;
        if let Some(scene) = collision.filter(|s| s.has_pairs()) {
            simulation.monitor_clearance(scene);
        }
        if let Some(spec) = &spec.faults {
            let faults = faults::faults(path, spec, model.as_ref(), self.spec.period)?;
            simulation
                .inject_faults(faults)
                .map_err(|e| faults::field_error(path, e))?;
        }
        Ok(simulation)
    }

    /// The controller this scenario describes (solver, fallback, input weights, tasks,
    /// objectives, obstacles and limits), each task's trajectory and its frame: what
    /// [`Scenario::simulation`] runs, for a program that drives another plant.
    pub fn assemble(&self) -> Result<Assembled, ScenarioError> {
        let path = self.path.as_path();
        let spec = &self.spec;
        let model: Arc<dyn KinematicModel> = self.robot.clone();
        let solver = self.solver()?;
        let (mut controller, trajectories) = self.controller(solver)?;
        controller.set_fallback(self.fallback());
        if !spec.input_weights.is_empty() {
            let mut weights = vec![1.0; model.nv()];
            for (name, &w) in &spec.input_weights {
                let field = format!("input_weights.{name}");
                let i = input_index(path, &field, model.as_ref(), name)?;
                weights[i] = w;
            }
            controller
                .set_input_weights(&weights)
                .map_err(|e| match &e {
                    ControlError::InvalidWeight { input, .. } => {
                        ScenarioError::field(path, format!("input_weights.{input}"), &e)
                    }
                    _ => ScenarioError::field(path, "input_weights", &e),
                })?;
        }
        let collision = self.add_objectives(&mut controller)?;
        let frames = self.target_frames()?;
        Ok(Assembled {
            controller,
            trajectories,
            frames,
            collision,
        })
    }

    /// The frame of each task's trajectory, in the order of the tasks. A base task cannot
    /// follow a target in the base frame (it would chase itself), and a task without a
    /// trajectory has no frame to set.
    fn target_frames(&self) -> Result<Vec<TargetFrame>, ScenarioError> {
        if let Some(task) = &self.spec.task {
            if task.frame_of_reference == TargetFrame::Base {
                return Err(ScenarioError::field(
                    &self.path,
                    "task.frame_of_reference",
                    "`base` needs the task as one entry of [[tasks]], where it is tracked in \
                     the base link; [task] follows a path in the world or odometry frame",
                ));
            }
            return Ok(vec![task.frame_of_reference]);
        }
        self.spec
            .tasks
            .iter()
            .enumerate()
            .map(|(i, task)| {
                let frame = task.frame_of_reference;
                let kind = task.task.config_kind();
                let problem = if frame == TargetFrame::World {
                    None
                } else if self.targets == Targets::PerStep && frame == TargetFrame::Odometry {
                    Some(
                        "a controller's targets come with each step: give them in the world, \
                         or in the base link with `base`"
                            .to_string(),
                    )
                } else if task.trajectory.is_none() && self.targets == Targets::Trajectories {
                    Some(format!("a `{kind}` task has no trajectory to place"))
                } else if kind == "relative_pose" {
                    Some(format!(
                        "a `{kind}` task's target is already in its `relative_to` frame; \
                         leave `frame_of_reference` at `world`"
                    ))
                } else if frame == TargetFrame::Base
                    && !matches!(kind, "position" | "orientation" | "pose")
                {
                    Some(format!(
                        "a `{kind}` task cannot follow a target in the base frame (only \
                         `position`, `orientation` and `pose` can); use `world` or `odometry`"
                    ))
                } else {
                    None
                };
                match problem {
                    Some(message) => Err(ScenarioError::field(
                        &self.path,
                        format!("tasks[{i}].frame_of_reference"),
                        message,
                    )),
                    None => Ok(frame),
                }
            })
            .collect()
    }

    fn solver(&self) -> Result<Box<dyn RedundancySolver>, ScenarioError> {
        let damping = self.spec.pseudo_inverse;
        positive_finite(&self.path, "pseudo_inverse.epsilon", damping.epsilon)?;
        positive_finite(&self.path, "pseudo_inverse.lambda_max", damping.lambda_max)?;
        if self.solver == SolverKind::PseudoInverse {
            return Ok(Box::new(PseudoInverse::with_damping(damping)));
        }
        // [qp] is only read when the QP runs.
        let settings = self.spec.qp;
        if let Err(SolverError::InvalidSetting {
            field,
            value,
            expected,
        }) = ClarabelQp::validate_settings(&settings)
        {
            return Err(ScenarioError::field(
                &self.path,
                format!("qp.{field}"),
                format!("is {}; {expected}", nullspace_fmt::Number(value)),
            ));
        }
        // `qp.method` picks the dense active set (the default) or Clarabel.
        Ok(settings.method.solver(settings, damping))
    }

    /// The closed form with the scenario's damping, for the controller's safe fallback.
    fn fallback(&self) -> PseudoInverse {
        PseudoInverse::with_damping(self.spec.pseudo_inverse)
    }
}

/// What [`Scenario::assemble`] builds.
pub struct Assembled {
    /// The controller, with its objectives and limits.
    pub controller: TrackingController,
    /// One trajectory per task, in the order of the tasks (`None` for a task whose targets are
    /// in its config, and for every task of a [`Targets::PerStep`] scenario).
    pub trajectories: Vec<Option<Box<dyn Trajectory>>>,
    /// The frame each task's trajectory is written in.
    pub frames: Vec<TargetFrame>,
    /// The collision scene, when the scenario has obstacles or the robot self-collision.
    pub collision: Option<Arc<nullspace_objectives::CollisionModel>>,
}

/// Keys that moved, and where to: refused with a pointer to their new place.
const MOVED: [(&str, &str); 1] = [(
    "limits.position_gain",
    "`[limits.position] gain = ...` (the same value)",
)];

/// Scenario contents from a TOML (or JSON) value, an error naming `path` and the field.
pub fn spec_from_value(path: &Path, value: toml::Value) -> Result<ScenarioFile, ScenarioError> {
    for (old, new) in MOVED {
        let mut at = Some(&value);
        for key in old.split('.') {
            at = at.and_then(|v| v.get(key));
        }
        if at.is_some() {
            return Err(ScenarioError::field(path, old, format!("moved to {new}")));
        }
    }
    shape::check(path, &value)?;
    serde_path_to_error::deserialize(value).map_err(|e| {
        let field = e.path().to_string();
        // toml repeats the path on a second line; the first line says it all.
        let message = e.inner().to_string();
        let mut message = message.lines().next().unwrap_or_default().to_string();
        // A [[tasks]] entry's own fields are flattened around its kind's: serde lists only the
        // kind's in an unknown field's message.
        if is_task_entry(&field)
            && let Some((head, expected)) = message.split_once(", expected ")
            && head.starts_with("unknown field")
        {
            let kind: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
            let all: Vec<String> = STACK_FIELDS
                .iter()
                .chain(&kind)
                .map(|f| format!("`{f}`"))
                .collect();
            message = format!("{head}, expected one of {}", all.join(", "));
        }
        let message = nullspace_fmt::plain_message(&message);
        ScenarioError::field(
            path,
            if field == "." {
                "(top level)".to_string()
            } else {
                field
            },
            message,
        )
    })
}

/// The fields of every `[[tasks]]` entry, besides its kind's own.
const STACK_FIELDS: [&str; 6] = [
    "name",
    "kind",
    "priority",
    "weight",
    "trajectory",
    "frame_of_reference",
];

/// Whether `field` is a `[[tasks]]` entry (`tasks[3]`).
fn is_task_entry(field: &str) -> bool {
    field
        .strip_prefix("tasks[")
        .and_then(|rest| rest.strip_suffix(']'))
        .is_some_and(|index| index.parse::<usize>().is_ok())
}

/// Whether `name` can be an output folder's name under `out/`: one plain path component.
fn check_folder_name(name: &str) -> Result<(), &'static str> {
    if name.trim().is_empty() {
        Err("is empty; a scenario name becomes its output folder")
    } else if name.contains(['/', '\\', '\0']) {
        Err("contains a path separator; a scenario name becomes one output folder")
    } else if name.starts_with('.') {
        Err("starts with `.` (`..` would leave the output folder, `.x` would hide it)")
    } else if name.chars().any(char::is_control) {
        Err("contains a control character")
    } else {
        Ok(())
    }
}

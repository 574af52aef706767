//! `nullspace.Controller`: the tracking controller, built once from the same data as a
//! scenario's sections, stepped from numpy.

use std::path::Path;
use std::sync::Arc;

use nalgebra::Isometry3;
use nullspace_control::TrackingController;
use nullspace_kinematics::KinematicModel;
use nullspace_objectives::tasks::TaskTarget;
use nullspace_scenario::{Scenario, Targets, spec_from_value};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::convert::{read_vector, target_of};
use crate::errors::{ConfigError, config_error, control_error};
use crate::report::PyStepReport;
use crate::robot::{PyRobot, check_length};

/// A measured tool pose: a 4 x 4 rigid transform (an array or nested lists).
fn measured_pose(value: &Bound<'_, PyAny>) -> PyResult<Isometry3<f64>> {
    let array = value
        .py()
        .import("numpy")?
        .call_method1("asarray", (value, "float64"))?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape != [4, 4] {
        return Err(PyValueError::new_err(format!(
            "measured_tool: expected a 4 x 4 pose, not an array of shape {shape:?}"
        )));
    }
    Ok(target_of(&array, || "measured_tool".to_string())?.0)
}

/// Whether some entry of `tasks` (dicts as `[[tasks]]` entries) is on the tool: a frame task
/// without `frame`. `None` when they cannot be read as dicts (the build reports that).
fn tasks_on_tool(tasks: &Bound<'_, PyAny>) -> Option<bool> {
    let mut any = false;
    for entry in tasks.try_iter().ok()? {
        let entry = entry.ok()?;
        let kind: String = entry.get_item("kind").ok()?.extract().ok()?;
        let has_frame = entry.get_item("frame").is_ok();
        any |= !has_frame && matches!(kind.as_str(), "position" | "orientation" | "pose");
    }
    Some(any)
}

/// Whether task `i` takes its targets from its config (a posture, a heading toward a link), so
/// that `None` is its target (as `Scenario.targets(t)` gives it).
fn takes_no_target(controller: &TrackingController, i: usize) -> bool {
    controller
        .stacked_task(i)
        .is_some_and(|(task, _)| !task.follows_target())
}

/// What errors of a controller's configuration are labelled with (in place of a file name).
const LABEL: &str = "Controller";

/// The tracking controller: tasks with priorities, objectives in their null space, limits and
/// a solver, built once; `step_command(..., out=)` allocates nothing on the Rust side. It belongs
/// to the thread that made it (PyO3 refuses a call from another one).
#[pyclass(name = "Controller", module = "nullspace", unsendable)]
pub struct PyController {
    controller: TrackingController,
    robot: Py<PyRobot>,
    names: Vec<String>,
    /// Reused by every step: one target per task.
    targets: Vec<TaskTarget>,
    /// Reused by every step: the coordinates.
    q: Vec<f64>,
    /// Whether some task is on the tool (no `frame`), the frame a measured tool pose stands for;
    /// `None` when not known (a scenario's controller).
    tool_task: Option<bool>,
}

impl PyController {
    /// A controller assembled by the scenario code (`Scenario::assemble`).
    pub fn from_controller(controller: TrackingController, robot: Py<PyRobot>) -> Self {
        let names = (0..controller.task_count())
            .map(|i| {
                controller
                    .stacked_task(i)
                    .map_or_else(String::new, |(t, _)| t.name().to_string())
            })
            .collect::<Vec<_>>();
        PyController {
            targets: vec![TaskTarget::fixed(Isometry3::identity()); names.len()],
            controller,
            robot,
            names,
            q: Vec::new(),
            tool_task: None,
        }
    }

    /// Reads `targets` (one per task; one array for a single task) into the reused buffer.
    fn read_targets(&mut self, targets: &Bound<'_, PyAny>) -> PyResult<()> {
        let count = self.names.len();
        let names = &self.names;
        let what = |i: usize| move || format!("target of task `{}`", names[i]);
        // Lists and tuples first: asking a list for `__array_interface__` raises (and formats)
        // an AttributeError, which costs more than the rest of the call.
        let sequence = targets.is_instance_of::<PyList>() || targets.is_instance_of::<PyTuple>();
        if !sequence
            && (targets.cast::<PyArrayDyn<f64>>().is_ok()
                || targets.hasattr("__array_interface__")?)
        {
            if count != 1 {
                return Err(PyValueError::new_err(format!(
                    "targets: one array is the target of a controller with one task; this one \
                     has {count} ({}): give a list",
                    names.join(", ")
                )));
            }
            let (now, next) = target_of(targets, what(0))?;
            self.targets[0] = TaskTarget { now, next };
            return Ok(());
        }
        let mut given = 0;
        let mut read = |i: usize, item: &Bound<'_, PyAny>| -> PyResult<()> {
            given += 1;
            if i < count {
                self.targets[i] = if item.is_none() {
                    if !takes_no_target(&self.controller, i) {
                        return Err(PyValueError::new_err(format!(
                            "targets: task `{}` follows a target; None is for a task whose \
                             targets are in its config (a posture, a heading toward a link)",
                            names[i]
                        )));
                    }
                    TaskTarget::fixed(Isometry3::identity())
                } else {
                    let (now, next) = target_of(item, what(i))?;
                    TaskTarget { now, next }
                };
            }
            Ok(())
        };
        // Lists and tuples are read in place; any other iterable through the iterator protocol.
        if let Ok(list) = targets.cast::<PyList>() {
            for (i, item) in list.iter().enumerate() {
                read(i, &item)?;
            }
        } else if let Ok(tuple) = targets.cast::<PyTuple>() {
            for (i, item) in tuple.iter().enumerate() {
                read(i, &item)?;
            }
        } else {
            for (i, item) in targets.try_iter()?.enumerate() {
                read(i, &item?)?;
            }
        }
        if given != count && !(given == 0 && self.all_targets_in_config()) {
            return Err(PyValueError::new_err(format!(
                "targets: {given} given for {count} tasks ({}); give one per task, None for a \
                 task whose targets are in its config",
                self.names.join(", ")
            )));
        }
        Ok(())
    }

    /// Whether no task follows a target of the step (posture tasks only).
    fn all_targets_in_config(&self) -> bool {
        (0..self.names.len()).all(|i| takes_no_target(&self.controller, i))
    }

    /// Reads `q` into the reused buffer and checks its length.
    fn read_q(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        read_vector(q, &mut self.q, "q")?;
        let robot = &self.robot.get().robot;
        check_length(
            robot,
            "q",
            self.q.len(),
            robot.nq(),
            robot.coordinate_names(),
        )
    }

    /// One step into the controller's own command, and its report when asked for.
    fn run_step(
        &mut self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        targets: &Bound<'_, PyAny>,
        measured_tool: Option<&Bound<'_, PyAny>>,
        report: bool,
    ) -> PyResult<Option<Py<PyStepReport>>> {
        self.read_targets(targets)?;
        self.read_q(q)?;
        let measured = match measured_tool {
            Some(pose) if !pose.is_none() => {
                if self.tool_task == Some(false) {
                    return Err(PyValueError::new_err(
                        "measured_tool: no task is on the tool; a task on the tool has no \
                         `frame` (one naming the tip link is a task on that link)",
                    ));
                }
                Some(measured_pose(pose)?)
            }
            _ => None,
        };
        let output = self
            .controller
            .step_tasks(&self.q, measured.as_ref(), &self.targets)
            .map_err(control_error)?;
        if !report {
            return Ok(None);
        }
        let (solve, fallback, error) = (*output.report, output.fallback, output.error.to_vec());
        let report = PyStepReport::of(py, &self.controller, &solve, fallback, &error, &self.names)?;
        Ok(Some(Py::new(py, report)?))
    }

    /// The command, written into `out` when given (length nv, float64, contiguous).
    fn command<'py>(
        &self,
        py: Python<'py>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let command = self.controller.command().as_slice();
        match out {
            None => Ok(PyArray1::from_slice(py, command)),
            Some(out) => {
                let out = out.cast_into::<PyArray1<f64>>().map_err(|_| {
                    PyValueError::new_err(format!(
                        "out must be a 1-D float64 array of length {} (one value per input)",
                        command.len()
                    ))
                })?;
                if out.len() != command.len() {
                    return Err(PyValueError::new_err(format!(
                        "out has {} values; the command has {} (one per input)",
                        out.len(),
                        command.len()
                    )));
                }
                {
                    let mut write = out.try_readwrite()?;
                    let slice = write.as_slice_mut().map_err(|_| {
                        PyValueError::new_err("out must be a contiguous float64 array")
                    })?;
                    slice.copy_from_slice(command);
                }
                Ok(out)
            }
        }
    }
}

#[pymethods]
impl PyController {
    /// Builds the controller; every argument but `robot` and `period` takes the same data as
    /// the same section of a scenario file (docs/scenario-format.md).
    #[new]
    #[pyo3(signature = (robot, tasks, *, period, solver="pseudo-inverse", objectives=None, obstacles=None, limits=None, qp=None, pseudo_inverse=None, input_weights=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        robot: Py<PyRobot>,
        tasks: Bound<'_, PyAny>,
        period: f64,
        solver: &str,
        objectives: Option<Bound<'_, PyAny>>,
        obstacles: Option<Bound<'_, PyAny>>,
        limits: Option<Bound<'_, PyAny>>,
        qp: Option<Bound<'_, PyAny>>,
        pseudo_inverse: Option<Bound<'_, PyAny>>,
        input_weights: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        if !(period.is_finite() && period > 0.0) {
            return Err(ConfigError::new_err(format!(
                "{LABEL}: field `period`: is {period}; give a positive, finite control period in \
                 seconds"
            )));
        }
        let tool_task = tasks_on_tool(&tasks);
        let model = robot.get().robot.clone();
        let spec = PyDict::new(py);
        // The parts of a scenario a controller has no use for get neutral values: one step of
        // duration, the robot already loaded, zeros as the initial state.
        spec.set_item("robot", model.name())?;
        spec.set_item("period", period)?;
        spec.set_item("duration", period)?;
        spec.set_item("solver", solver)?;
        let initial = PyDict::new(py);
        initial.set_item("q", vec![0.0; model.nq()])?;
        spec.set_item("initial", initial)?;
        spec.set_item("tasks", tasks)?;
        for (key, value) in [
            ("objectives", objectives),
            ("obstacles", obstacles),
            ("limits", limits),
            ("qp", qp),
            ("pseudo_inverse", pseudo_inverse),
            ("input_weights", input_weights),
        ] {
            if let Some(value) = value.filter(|v| !v.is_none()) {
                spec.set_item(key, value)?;
            }
        }
        let json = py.import("json")?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("allow_nan", false)?;
        kwargs.set_item(
            "default",
            py.eval(
                c"lambda o: o.tolist() if hasattr(o, 'tolist') else str(o)",
                None,
                None,
            )?,
        )?;
        let text: String = json
            .call_method("dumps", (spec,), Some(&kwargs))
            .map_err(|e| {
                ConfigError::new_err(format!(
                    "{LABEL}: a value cannot be read ({e}); every number must be finite"
                ))
            })?
            .extract()?;
        let value: toml::Value = serde_json::from_str(&text).map_err(|e| {
            ConfigError::new_err(format!(
                "{LABEL}: {e} (null values cannot be given; leave the key out)"
            ))
        })?;
        let label = Path::new(LABEL);
        let scenario = spec_from_value(label, value)
            .and_then(|spec| {
                Scenario::from_parts(label, spec, Arc::clone(&model), Targets::PerStep)
            })
            .map_err(config_error)?;
        let assembled = scenario.assemble().map_err(config_error)?;
        let mut controller = Self::from_controller(assembled.controller, robot);
        controller.tool_task = tool_task;
        Ok(controller)
    }

    /// The robot the controller steps.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<PyRobot> {
        self.robot.clone_ref(py)
    }

    /// The control period `T0` in seconds.
    #[getter]
    fn period(&self) -> f64 {
        self.controller.period()
    }

    /// The solver's name (`pseudo-inverse`, `active-set` or `clarabel`).
    #[getter]
    fn solver(&self) -> &'static str {
        self.controller.solver_name()
    }

    /// The tasks' names, in the order `step` takes their targets.
    #[getter]
    fn task_names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// Each task's kind (`position`, `pose`, `posture`, ...), in the order of `task_names`.
    #[getter]
    fn task_kinds(&self) -> Vec<&'static str> {
        (0..self.names.len())
            .map(|i| {
                self.controller
                    .stacked_task(i)
                    .map_or("", |(task, _)| task.kind())
            })
            .collect()
    }

    /// Number of inputs, the length of the command.
    #[getter]
    fn nv(&self) -> usize {
        self.controller.model().nv()
    }

    /// One control step at `q`: one target per task; `measured_tool`, a measured 4 x 4 pose of
    /// the tool, replaces forward kinematics for tasks on the tool (those without a `frame`). Returns the command `v(k)`
    /// (written into `out` when given) and the report.
    #[pyo3(signature = (q, targets=None, *, measured_tool=None, out=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        q: Bound<'py, PyAny>,
        targets: Option<Bound<'py, PyAny>>,
        measured_tool: Option<Bound<'py, PyAny>>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Py<PyStepReport>)> {
        let targets = targets.unwrap_or_else(|| PyList::empty(py).into_any());
        let report = self.run_step(py, &q, &targets, measured_tool.as_ref(), true)?;
        let report = report.ok_or_else(|| PyValueError::new_err("no report was made"))?;
        Ok((self.command(py, out)?, report))
    }

    /// `step` without building the report (the loop's fast path).
    #[pyo3(signature = (q, targets=None, *, measured_tool=None, out=None))]
    fn step_command<'py>(
        &mut self,
        py: Python<'py>,
        q: Bound<'py, PyAny>,
        targets: Option<Bound<'py, PyAny>>,
        measured_tool: Option<Bound<'py, PyAny>>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let targets = targets.unwrap_or_else(|| PyList::empty(py).into_any());
        self.run_step(py, &q, &targets, measured_tool.as_ref(), false)?;
        self.command(py, out)
    }

    /// Sets the command history the acceleration and jerk limits read, as if the inputs had
    /// been held at `command` for the last two steps: the velocities the robot measured when
    /// the controller takes over, or zeros to start again from rest.
    fn set_command_history(&mut self, command: Bound<'_, PyAny>) -> PyResult<()> {
        let mut values = Vec::new();
        read_vector(&command, &mut values, "command")?;
        let robot = self.robot.get();
        check_length(
            &robot.robot,
            "command",
            values.len(),
            robot.robot.nv(),
            robot.robot.input_names(),
        )?;
        self.controller
            .set_command_history(&values)
            .map_err(control_error)
    }

    /// Runs `steps` control steps at `q` with `targets` inside Rust, timing each: the
    /// durations in nanoseconds, to compare with the same step called from Python (the
    /// overhead of the call). The controller's state moves on as after `steps` calls.
    #[pyo3(signature = (q, targets=None, steps=10000))]
    fn bench_step(
        &mut self,
        py: Python<'_>,
        q: Bound<'_, PyAny>,
        targets: Option<Bound<'_, PyAny>>,
        steps: usize,
    ) -> PyResult<Vec<f64>> {
        let targets = targets.unwrap_or_else(|| PyList::empty(py).into_any());
        self.read_targets(&targets)?;
        self.read_q(&q)?;
        let mut durations = Vec::with_capacity(steps);
        for _ in 0..steps {
            let started = std::time::Instant::now();
            let output = self
                .controller
                .step_tasks(&self.q, None, &self.targets)
                .map_err(control_error)?;
            std::hint::black_box(output.command);
            durations.push(started.elapsed().as_nanos() as f64);
        }
        Ok(durations)
    }

    fn __repr__(&self) -> String {
        format!(
            "Controller(robot={:?}, tasks={:?}, solver={:?}, period={})",
            self.controller.model().name(),
            self.names,
            self.controller.solver_name(),
            self.controller.period()
        )
    }
}

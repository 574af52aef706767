//! `nullspace.Scenario` and `RunResult`: a scenario file read, run as `nullspace run` runs it,
//! or assembled into a controller and targets for another plant (a physics engine).

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::Isometry3;
use nullspace_scenario::Scenario;
use nullspace_sim::{TargetFrame, Trajectory};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::controller::PyController;
use crate::convert::pose_pair_array;
use crate::errors::{ScenarioError, scenario_error};
use crate::robot::PyRobot;

/// A scenario file read, overridden and validated, its robot loaded.
#[pyclass(name = "Scenario", module = "nullspace", frozen)]
pub struct PyScenario {
    scenario: Scenario,
    robot: Py<PyRobot>,
    trajectories: Vec<Option<Box<dyn Trajectory>>>,
    frames: Vec<TargetFrame>,
    /// The base pose at the start of the run (odometry targets are placed by it).
    start: Isometry3<f64>,
}

#[pymethods]
impl PyScenario {
    /// Reads `path` with `--set`-style overrides (`"task.gains=[0.8,0.8,0.8]"`).
    #[staticmethod]
    #[pyo3(signature = (path, sets=Vec::new()))]
    fn load(py: Python<'_>, path: PathBuf, sets: Vec<String>) -> PyResult<Self> {
        let (scenario, assembled) = py
            .detach(|| {
                let scenario = Scenario::load(&path, &sets)?;
                let assembled = scenario.assemble()?;
                Ok((scenario, assembled))
            })
            .map_err(scenario_error)?;
        let start = TargetFrame::base_pose(scenario.robot.as_ref(), &scenario.q0);
        let folder = path.parent().unwrap_or_else(|| std::path::Path::new("."));
        let robot = PyRobot::loaded(
            Arc::clone(&scenario.robot),
            &folder.join(&scenario.spec.robot),
        );
        let robot = Py::new(py, robot)?;
        Ok(PyScenario {
            robot,
            trajectories: assembled.trajectories,
            frames: assembled.frames,
            start,
            scenario,
        })
    }

    /// The scenario's name (its output folder under `out/`).
    #[getter]
    fn name(&self) -> &str {
        &self.scenario.name
    }

    /// The file it was read from.
    #[getter]
    fn path(&self) -> String {
        self.scenario.path.display().to_string()
    }

    /// Its robot.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<PyRobot> {
        self.robot.clone_ref(py)
    }

    /// The initial coordinates.
    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.scenario.q0)
    }

    /// The control period `T0` in seconds.
    #[getter]
    fn period(&self) -> f64 {
        self.scenario.spec.period
    }

    /// The simulated duration in seconds.
    #[getter]
    fn duration(&self) -> f64 {
        self.scenario.spec.duration
    }

    /// `pseudo-inverse` or `qp`.
    #[getter]
    fn solver(&self) -> &'static str {
        self.scenario.solver.name()
    }

    /// The plant the simulation integrates (`exact`, `euler`, ...).
    #[getter]
    fn plant(&self) -> &'static str {
        self.scenario.plant.name()
    }

    /// The controller this scenario describes, for driving another plant.
    fn controller(&self, py: Python<'_>) -> PyResult<PyController> {
        let assembled = self.scenario.assemble().map_err(scenario_error)?;
        Ok(PyController::from_controller(
            assembled.controller,
            self.robot.clone_ref(py),
        ))
    }

    /// Every task's target at time `t`, `(h_d(t), h_d(t + T0))` as a (2, 4, 4) array placed as
    /// the scenario's simulation places it (None for a task without a trajectory).
    fn targets<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Vec<Option<Bound<'py, PyAny>>>> {
        let period = self.scenario.spec.period;
        self.trajectories
            .iter()
            .zip(&self.frames)
            .map(|(trajectory, frame)| {
                let Some(trajectory) = trajectory else {
                    return Ok(None);
                };
                let sample = |t: f64| {
                    trajectory
                        .sample(t)
                        .map(|target| frame.for_law(&target, &self.start))
                        .map_err(|e| {
                            ScenarioError::new_err(format!("{}: {e}", self.scenario.path.display()))
                        })
                };
                let (now, next) = (sample(t)?, sample(t + period)?);
                Ok(Some(pose_pair_array(py, &now, &next).into_any()))
            })
            .collect()
    }

    /// Simulates the scenario (what `nullspace run` does, without writing files).
    fn run(&self, py: Python<'_>) -> PyResult<PyRunResult> {
        let (summary_json, trajectory_csv) = py
            .detach(|| {
                let (summary, log) = self.scenario.run(|_, _| {})?;
                let mut json =
                    serde_json::to_string_pretty(&summary).expect("a summary serialises");
                json.push('\n');
                let mut csv = Vec::new();
                log.write_csv(&mut csv)
                    .expect("writing to memory cannot fail");
                Ok((json, String::from_utf8_lossy(&csv).into_owned()))
            })
            .map_err(scenario_error)?;
        Ok(PyRunResult {
            summary_json,
            trajectory_csv,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, path={:?})",
            self.scenario.name,
            self.path()
        )
    }
}

/// One simulated run of a scenario: what `nullspace run` writes.
#[pyclass(name = "RunResult", module = "nullspace", frozen)]
pub struct PyRunResult {
    summary_json: String,
    trajectory_csv: String,
}

#[pymethods]
impl PyRunResult {
    /// The body of `summary.json`.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.summary_json.as_str(),))
    }

    /// `summary.json`, byte for byte as `nullspace run` writes it.
    #[getter]
    fn summary_json(&self) -> &str {
        &self.summary_json
    }

    /// `trajectory.csv` by column: one float64 array per column, in the file's order.
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        // Read as CSV: a column named after a joint `a,b` is quoted.
        let mut reader = csv::Reader::from_reader(self.trajectory_csv.as_bytes());
        let header: Vec<String> = reader
            .headers()
            .map(|h| h.iter().map(str::to_string).collect())
            .unwrap_or_default();
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
        for record in reader.records().flatten() {
            for (column, cell) in columns.iter_mut().zip(record.iter()) {
                column.push(cell.trim().parse().unwrap_or(f64::NAN));
            }
        }
        let dict = PyDict::new(py);
        for (name, column) in header.iter().zip(columns) {
            dict.set_item(name, column.into_pyarray(py))?;
        }
        Ok(dict)
    }

    /// `trajectory.csv`, byte for byte as `nullspace run` writes it.
    #[getter]
    fn trajectory_csv(&self) -> &str {
        &self.trajectory_csv
    }
}

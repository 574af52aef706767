//! `StepReport` and `TaskReport`: what one control step said, as a snapshot Python can keep.

use nullspace_control::{Fallback, TrackingController};
use nullspace_solvers::SolveReport;
use numpy::PyArray1;
use pyo3::prelude::*;

/// How one task fared in a step.
#[pyclass(name = "TaskReport", module = "nullspace", frozen)]
pub struct PyTaskReport {
    /// The task's name.
    #[pyo3(get)]
    name: String,
    /// Its priority level (1 is the highest).
    #[pyo3(get)]
    priority: usize,
    error: Vec<f64>,
    /// `|h_d(k) - h(k)|`, the norm of its error.
    #[pyo3(get)]
    error_norm: f64,
    /// `|J v - b|` of the task for the command returned (0 when the command meets it).
    #[pyo3(get)]
    residual: f64,
    /// Whether the residual is within the solvers' tolerance.
    #[pyo3(get)]
    satisfied: bool,
    /// Whether its priority level is at its optimum: `"optimal"` (certified, or the closed
    /// form) or `"unsolved"` (no certified optimum: the levels above it stand).
    #[pyo3(get)]
    level_status: &'static str,
}

#[pymethods]
impl PyTaskReport {
    /// `h_d(k) - h(k)`, one entry per row of the task.
    #[getter]
    fn error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.error)
    }

    fn __repr__(&self) -> String {
        format!(
            "TaskReport(name={:?}, priority={}, error_norm={:.3e}, residual={:.3e}, satisfied={}, \
             level_status={:?})",
            self.name,
            self.priority,
            self.error_norm,
            self.residual,
            if self.satisfied { "True" } else { "False" },
            self.level_status
        )
    }
}

/// What the solver said about one step.
#[pyclass(name = "StepReport", module = "nullspace", frozen)]
pub struct PyStepReport {
    /// The solver that computed the command.
    #[pyo3(get)]
    solver: &'static str,
    /// How the solve ended: `"solved"`, `"damped"` (near a singularity) or `"almost-solved"`
    /// (a level without a certified optimum, or an iterative solver at reduced accuracy).
    #[pyo3(get)]
    status: &'static str,
    /// Whether the closed form produced the answer (no limit active).
    #[pyo3(get)]
    closed_form: bool,
    /// Iterations of an iterative solver (0 for the closed form).
    #[pyo3(get)]
    iterations: u32,
    /// Damping `lambda^2` the closed form added near a singularity (0 away from one).
    #[pyo3(get)]
    damping: f64,
    /// Why the command is the safe fallback, or None.
    #[pyo3(get)]
    fallback: Option<String>,
    /// Inputs outside their bounds (the closed form reports, it does not clamp).
    #[pyo3(get)]
    bound_violations: usize,
    /// Largest amount by which an input leaves its bounds.
    #[pyo3(get)]
    worst_bound_violation: f64,
    /// Rows `G v <= h` (collision dampers) broken.
    #[pyo3(get)]
    row_violations: usize,
    /// Largest `G v - h` over broken rows.
    #[pyo3(get)]
    worst_row_violation: f64,
    error: Vec<f64>,
    tasks: Vec<Py<PyTaskReport>>,
}

impl PyStepReport {
    /// The report of the controller's last step.
    pub fn of(
        py: Python<'_>,
        controller: &TrackingController,
        report: &SolveReport,
        fallback: Option<Fallback>,
        error: &[f64],
        names: &[String],
    ) -> PyResult<Self> {
        let tasks = controller
            .task_statuses()
            .iter()
            .enumerate()
            .map(|(i, status)| {
                Py::new(
                    py,
                    PyTaskReport {
                        name: names[i].clone(),
                        priority: status.priority,
                        error: controller.task_error(i).to_vec(),
                        error_norm: status.error_norm,
                        residual: status.residual_norm,
                        satisfied: status.met,
                        level_status: status.level_status.name(),
                    },
                )
            })
            .collect::<PyResult<_>>()?;
        Ok(PyStepReport {
            solver: controller.solver_name(),
            status: report.status.name(),
            closed_form: report.closed_form,
            iterations: report.iterations,
            damping: report.damping,
            fallback: fallback.map(|f| f.to_string()),
            bound_violations: report.bound_violations,
            worst_bound_violation: report.worst_bound_violation,
            row_violations: report.row_violations,
            worst_row_violation: report.worst_row_violation,
            error: error.to_vec(),
            tasks,
        })
    }
}

#[pymethods]
impl PyStepReport {
    /// Every task's error rows, in priority order.
    #[getter]
    fn error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.error)
    }

    /// One report per task, in the order the tasks were given.
    #[getter]
    fn tasks(&self, py: Python<'_>) -> Vec<Py<PyTaskReport>> {
        self.tasks.iter().map(|t| t.clone_ref(py)).collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "StepReport(solver={:?}, closed_form={}, iterations={}, fallback={:?}, tasks={})",
            self.solver,
            if self.closed_form { "True" } else { "False" },
            self.iterations,
            self.fallback,
            self.tasks.len()
        )
    }
}

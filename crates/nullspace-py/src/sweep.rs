//! The pieces of a sweep that a cluster distributes: the grid's points, the table's header,
//! and one point's row, each computed by the same code as `nullspace sweep`'s `sweep.csv`.

use std::path::PathBuf;

use nullspace_scenario::Scenario;
use nullspace_scenario::sweep::{Axis, assignments, csv_header, csv_row, parse_grid, points};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::scenario_error;

fn axes(grid: &[String]) -> PyResult<Vec<Axis>> {
    parse_grid(grid).map_err(|e| PyValueError::new_err(format!("grid: {e}")))
}

/// The `--set` assignments of every point of `grid` (`KEY=V1;V2;...` each, as `nullspace
/// sweep --grid` takes them), the first key varying slowest.
#[pyfunction]
pub fn sweep_points(grid: Vec<String>) -> PyResult<Vec<Vec<String>>> {
    let axes = axes(&grid)?;
    Ok(points(&axes)
        .iter()
        .map(|point| assignments(&[], &axes, point))
        .collect())
}

/// The header line of `sweep.csv` for `grid`.
#[pyfunction]
pub fn sweep_header(grid: Vec<String>) -> PyResult<String> {
    Ok(csv_header(&axes(&grid)?))
}

/// Runs point `index` of `grid` on `scenario` (after the overrides `sets`) and returns its
/// line of `sweep.csv`.
#[pyfunction]
#[pyo3(signature = (scenario, grid, index, sets=Vec::new()))]
pub fn sweep_row(
    py: Python<'_>,
    scenario: PathBuf,
    grid: Vec<String>,
    index: usize,
    sets: Vec<String>,
) -> PyResult<String> {
    let axes = axes(&grid)?;
    let grid_points = points(&axes);
    let count = grid_points.len();
    let point = grid_points.get(index).ok_or_else(|| {
        PyValueError::new_err(format!(
            "point {index} is outside the grid of {count} points"
        ))
    })?;
    let values: Vec<String> = axes
        .iter()
        .zip(point)
        .map(|(a, &i)| a.values[i].clone())
        .collect();
    let sets = assignments(&sets, &axes, point);
    let summary = py
        .detach(|| Scenario::load(&scenario, &sets)?.run(|_, _| {}))
        .map_err(scenario_error)?
        .0;
    Ok(csv_row(index, count, &values, &summary))
}

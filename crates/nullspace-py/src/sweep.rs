//! The pieces of a sweep that a cluster distributes: the grid's points, the table's header,
//! and one point's row, each computed by the same code as `nullspace sweep`'s `sweep.csv`.

use std::path::PathBuf;

use nullspace_scenario::Scenario;
use nullspace_scenario::sweep::{
    Axis, assignments, csv_header, csv_row, parse_grid, point, point_count,
};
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
    let count = point_count(&axes);
    if count > MAX_LISTED_POINTS {
        return Err(PyValueError::new_err(format!(
            "grid: {} points, more than the {MAX_LISTED_POINTS} a sweep lists",
            if count == usize::MAX {
                "too many".to_string()
            } else {
                count.to_string()
            }
        )));
    }
    Ok((0..count)
        .filter_map(|i| point(&axes, i))
        .map(|point| assignments(&[], &axes, &point))
        .collect())
}

/// The most points [`sweep_points`] lists.
const MAX_LISTED_POINTS: usize = 1_000_000;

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
    let count = point_count(&axes);
    let point = point(&axes, index).ok_or_else(|| {
        PyValueError::new_err(format!(
            "point {index} is outside the grid of {count} points"
        ))
    })?;
    let point = point.as_slice();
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

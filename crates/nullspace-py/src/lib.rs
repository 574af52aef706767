//! Python bindings of nullspace (PyO3): the native module `nullspace._core`, which the pure
//! Python package `nullspace` (under `python/`) re-exports.
//!
//! The bindings mirror the library: `Robot` (`robot.rs`) is the immutable model (forward
//! kinematics, Jacobians, manipulability as numpy arrays), `Controller` (`controller.rs`) the
//! tracking controller with its tasks, objectives, limits and solver, built from the same data
//! as a scenario file's sections and stepped from numpy without allocating on the Rust side,
//! and `Scenario` (`scenario.rs`) a scenario file run as `nullspace run` runs it. Every Rust
//! error becomes a Python exception (a subclass of `NullspaceError`) carrying its message.

use pyo3::prelude::*;

mod controller;
mod convert;
mod errors;
mod joint;
mod report;
mod robot;
mod scenario;
mod sweep;

/// The native module; `python/nullspace/__init__.py` re-exports it.
#[pymodule]
#[pyo3(name = "_core")]
fn core_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("NullspaceError", py.get_type::<errors::NullspaceError>())?;
    m.add("RobotError", py.get_type::<errors::RobotError>())?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("ConfigError", py.get_type::<errors::ConfigError>())?;
    m.add("ControlError", py.get_type::<errors::ControlError>())?;
    m.add_class::<joint::PyJoint>()?;
    m.add_class::<robot::PyRobot>()?;
    m.add_class::<report::PyTaskReport>()?;
    m.add_class::<report::PyStepReport>()?;
    m.add_class::<controller::PyController>()?;
    m.add_class::<scenario::PyRunResult>()?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_function(wrap_pyfunction!(sweep::sweep_points, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_header, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_row, m)?)?;
    Ok(())
}

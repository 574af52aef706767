//! The Python exceptions, one per kind of failure, and the mapping of the Rust errors onto them.

use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::PyException;

create_exception!(
    nullspace,
    NullspaceError,
    PyException,
    "Base class of every error raised by nullspace; the message is the Rust error's."
);
create_exception!(
    nullspace,
    RobotError,
    NullspaceError,
    "A robot (manifest, URDF, mesh) could not be loaded, a link or frame is unknown, or its \
     kinematics were asked at invalid coordinates."
);
create_exception!(
    nullspace,
    ScenarioError,
    NullspaceError,
    "A scenario could not be read, validated or run; the message names the file and field."
);
create_exception!(
    nullspace,
    ConfigError,
    NullspaceError,
    "A controller's tasks, objectives, limits or solver settings are invalid; the message \
     names the field."
);
create_exception!(
    nullspace,
    ControlError,
    NullspaceError,
    "A control step failed: a non-finite value in q or in what a task, objective or limit \
     computed (the message names it). Wrong lengths and shapes are ValueErrors."
);

/// A robot's loading or kinematics error.
pub fn robot_error(e: nullspace_kinematics::KinematicsError) -> PyErr {
    RobotError::new_err(nullspace_fmt::cap_lines(&e.to_string()))
}

/// A scenario's error; the robot's own errors stay robot errors.
pub fn scenario_error(e: nullspace_scenario::ScenarioError) -> PyErr {
    match e {
        nullspace_scenario::ScenarioError::Robot(robot) => {
            RobotError::new_err(nullspace_fmt::cap_lines(&robot.to_string()))
        }
        other => ScenarioError::new_err(nullspace_fmt::cap_lines(&other.to_string())),
    }
}

/// A controller's configuration error (built through the scenario code, labelled `Controller`).
pub fn config_error(e: nullspace_scenario::ScenarioError) -> PyErr {
    match e {
        nullspace_scenario::ScenarioError::Robot(robot) => {
            RobotError::new_err(nullspace_fmt::cap_lines(&robot.to_string()))
        }
        other => ConfigError::new_err(nullspace_fmt::cap_lines(&other.to_string())),
    }
}

/// A control step's error.
pub fn control_error(e: nullspace_control::ControlError) -> PyErr {
    ControlError::new_err(nullspace_fmt::cap_lines(&e.to_string()))
}

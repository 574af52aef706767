//! Numbers, expressions and names in scenario files, checked with the field they come from.

use std::path::Path;

use nullspace_kinematics::KinematicModel;
use nullspace_sim::SimError;
use nullspace_sim::evaluate_constant;

use super::{Scalar, ScenarioFile};
use crate::ScenarioError;

/// The index of input `name`, or an error naming the field and listing the inputs.
pub(super) fn input_index(
    path: &Path,
    field: &str,
    model: &dyn KinematicModel,
    name: &str,
) -> Result<usize, ScenarioError> {
    model
        .input_names()
        .iter()
        .position(|n| n == name)
        .ok_or_else(|| {
            ScenarioError::field(
                path,
                field,
                format!(
                    "robot `{}` has no input `{name}` (inputs: {})",
                    model.name(),
                    model.input_names().join(", ")
                ),
            )
        })
}

pub(super) fn initial_state(
    path: &Path,
    spec: &ScenarioFile,
    robot: &dyn KinematicModel,
) -> Result<Vec<f64>, ScenarioError> {
    let names = robot.coordinate_names();
    if spec.initial.q.len() != names.len() {
        return Err(ScenarioError::field(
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
pub fn scalar(path: &Path, field: &str, value: &Scalar) -> Result<f64, ScenarioError> {
    let x = match value {
        Scalar::Number(x) => *x,
        Scalar::Expression(e) => {
            constant(e, field).map_err(|message| ScenarioError::field(path, field, message))?
        }
    };
    finite(path, field, x)
}

/// A constant expression's value, or what is wrong with it (without the field, which the
/// caller names in its own way).
pub fn constant(text: &str, field: &str) -> Result<f64, String> {
    evaluate_constant(text, field).map_err(|err| match err {
        SimError::Expression { message, .. } => message,
        other => other.to_string(),
    })
}

pub(super) fn scalars(
    path: &Path,
    field: &str,
    values: &[Scalar; 3],
) -> Result<[f64; 3], ScenarioError> {
    Ok([
        scalar(path, field, &values[0])?,
        scalar(path, field, &values[1])?,
        scalar(path, field, &values[2])?,
    ])
}

pub(super) fn finite(path: &Path, field: &str, x: f64) -> Result<f64, ScenarioError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ScenarioError::field(
            path,
            field,
            format!(
                "is {}; it must be a finite number",
                nullspace_fmt::Number(x)
            ),
        ))
    }
}

pub(super) fn positive_finite(path: &Path, field: &str, x: f64) -> Result<f64, ScenarioError> {
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(ScenarioError::field(
            path,
            field,
            format!(
                "is {}; it must be a positive, finite number",
                nullspace_fmt::Number(x)
            ),
        ))
    }
}

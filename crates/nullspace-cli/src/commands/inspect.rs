//! `nullspace inspect`: where a robot's tool is, and its Jacobian.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::DMatrix;
use nullspace_kinematics::{KinematicModel, Robot, load_robot};
use serde_json::json;

use crate::CliError;
use crate::scenario::constant;

/// Loads a robot from a manifest or a bare URDF.
pub fn robot(path: &Path, base: Option<&str>, tip: Option<&str>) -> Result<Robot, CliError> {
    Ok(load_robot(path, base, tip)?)
}

/// Parses `--q "c1,c2,..."` (numbers, `1e-05` included, or constant expressions such as
/// `2*pi/3`); zeros when absent. An empty slot (`0,,1`) is an error, not a dropped value.
pub fn parse_configuration(robot: &Robot, q: Option<&str>) -> Result<Vec<f64>, CliError> {
    let Some(text) = q else {
        return Ok(vec![0.0; robot.nq()]);
    };
    let option = |message: String| CliError::Option {
        option: "--q",
        message,
    };
    let values: Vec<&str> = text.split(',').map(str::trim).collect();
    if values.len() != robot.nq() {
        return Err(option(format!(
            "has {} values but robot `{}` has {} coordinates ({})",
            values.len(),
            robot.name(),
            robot.nq(),
            robot.coordinate_names().join(", ")
        )));
    }
    values
        .iter()
        .zip(robot.coordinate_names())
        .enumerate()
        .map(|(i, (value, name))| {
            if value.is_empty() {
                return Err(option(format!(
                    "value {} (coordinate `{name}`) is empty",
                    i + 1
                )));
            }
            constant(value, name)
                .map_err(|message| option(format!("coordinate `{name}`: {message}")))
        })
        .collect()
}

/// `nullspace inspect ... --json`: the JSON object of docs/design.md section 6.
pub fn inspect_json(robot: &Robot, q: &[f64]) -> Result<serde_json::Value, CliError> {
    let mut data = robot.new_data();
    robot.compute(q, &mut data)?;
    let tool = data.tool();
    let rotation = tool.rotation.to_rotation_matrix();
    let r = rotation.matrix();
    let jacobian = data.jacobian();
    let rows = 3;
    let position_rows = DMatrix::from_fn(rows, robot.nv(), |i, j| jacobian[(i, j)]);
    Ok(json!({
        "robot": robot.name(),
        "coordinates": robot.coordinate_names(),
        "inputs": robot.input_names(),
        "q": q,
        "position": [tool.translation.x, tool.translation.y, tool.translation.z],
        "rotation": (0..3).map(|i| (0..3).map(|j| r[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "jacobian": (0..6).map(|i| (0..robot.nv()).map(|j| jacobian[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "manipulability": nullspace_solvers::Manipulability::default().compute(&position_rows),
    }))
}

/// `nullspace inspect` without `--json`: the same facts for a person.
pub fn inspect_text(robot: &Robot, q: &[f64]) -> Result<String, CliError> {
    let value = inspect_json(robot, q)?;
    let mut out = String::new();
    let _ = writeln!(out, "robot {}", robot.name());
    for (name, qi) in robot.coordinate_names().iter().zip(q) {
        let _ = writeln!(out, "  {name:>12} = {}", nullspace_fmt::Fixed(*qi, 6));
    }
    let p = &value["position"];
    let _ = writeln!(
        out,
        "tool position  [{}, {}, {}] m",
        nullspace_fmt::Fixed(p[0].as_f64().unwrap_or(f64::NAN), 6),
        nullspace_fmt::Fixed(p[1].as_f64().unwrap_or(f64::NAN), 6),
        nullspace_fmt::Fixed(p[2].as_f64().unwrap_or(f64::NAN), 6)
    );
    let _ = writeln!(
        out,
        "manipulability (position rows) {}",
        nullspace_fmt::Fixed(value["manipulability"].as_f64().unwrap_or(f64::NAN), 6)
    );
    let _ = writeln!(
        out,
        "jacobian (rows vx vy vz wx wy wz; columns {})",
        robot.input_names().join(" ")
    );
    if let Some(rows) = value["jacobian"].as_array() {
        for row in rows {
            let cells: Vec<String> = row
                .as_array()
                .into_iter()
                .flatten()
                .map(|x| {
                    format!(
                        "{:>9}",
                        nullspace_fmt::Fixed(x.as_f64().unwrap_or(f64::NAN), 4).to_string()
                    )
                })
                .collect();
            let _ = writeln!(out, "  {}", cells.join(" "));
        }
    }
    Ok(out)
}

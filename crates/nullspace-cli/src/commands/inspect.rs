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

/// `nullspace inspect --pairs --json`: every kept self-collision pair's distance at `q`, with
/// its links, bodies, closest points and normal (docs/scenario-format.md).
pub fn pairs_json(robot: &Robot, q: &[f64]) -> Result<serde_json::Value, CliError> {
    if robot.self_collision().is_none() {
        return Err(CliError::Option {
            option: "--pairs",
            message: format!(
                "robot `{}` has self-collision off: give its manifest an SRDF ([collision] \
                 srdf), self_exclude or self_collision = true",
                robot.name()
            ),
        });
    }
    let collision = nullspace_objectives::CollisionModel::new(robot, Vec::new()).map_err(|e| {
        CliError::Option {
            option: "--pairs",
            message: e.to_string(),
        }
    })?;
    let pairs = collision
        .pair_distances(robot, q)
        .map_err(|e| CliError::Option {
            option: "--q",
            message: e.to_string(),
        })?;
    let point = |p: &nalgebra::Vector3<f64>| [p.x, p.y, p.z];
    Ok(json!({
        "robot": robot.name(),
        "coordinates": robot.coordinate_names(),
        "q": q,
        "pairs": pairs.iter().map(|p| json!({
            "links": p.links,
            "bodies": p.bodies,
            "distance": p.distance,
            "points": [point(&p.points[0]), point(&p.points[1])],
            "normal": point(&p.normal),
        })).collect::<Vec<_>>(),
    }))
}

/// `nullspace inspect --pairs`: the same pairs for a person, closest first.
pub fn pairs_text(value: &serde_json::Value) -> String {
    let mut out = String::new();
    let empty = Vec::new();
    let pairs = value["pairs"].as_array().unwrap_or(&empty);
    let mut rows: Vec<(String, f64, String)> = pairs
        .iter()
        .map(|p| {
            let links = format!(
                "{} - {}",
                p["links"][0].as_str().unwrap_or("?"),
                p["links"][1].as_str().unwrap_or("?")
            );
            let point = |k: usize| {
                let c: Vec<String> = (0..3)
                    .map(|i| {
                        nullspace_fmt::Fixed(p["points"][k][i].as_f64().unwrap_or(f64::NAN), 4)
                            .to_string()
                    })
                    .collect();
                format!("[{}]", c.join(", "))
            };
            (
                links,
                p["distance"].as_f64().unwrap_or(f64::NAN),
                format!("{} {}", point(0), point(1)),
            )
        })
        .collect();
    rows.sort_by(|a, b| a.1.total_cmp(&b.1));
    let width = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    let _ = writeln!(
        out,
        "self-collision pairs of {} ({}), closest first: distance (m), closest points (m, world)",
        value["robot"].as_str().unwrap_or("?"),
        rows.len()
    );
    for (links, distance, points) in rows {
        let _ = writeln!(
            out,
            "  {links:<width$}  {:>8}  {points}",
            nullspace_fmt::Fixed(distance, 4).to_string()
        );
    }
    out
}

//! What the scenario's TOML must look like before serde reads it: the checks serde cannot make.
//!
//! - Every number lies within [`MAX_MAGNITUDE`] (infinities aside, which the fields that take
//!   them check): a gain, weight, noise or offset of 1e308 is accepted by its type and then
//!   overflows the controller's arithmetic in the middle of a run.
//! - A table is a table: serde reads a struct from an array by field position as readily as
//!   from a table (`task = ["position", [0.9], {...}]`).
//! - A TOML date is not a number (`1979-05-27` would be read as the expression 1979 - 5 - 27).

use std::path::Path;

use toml::Value;

use crate::ScenarioError;

/// The largest magnitude of a number in a scenario (positions, gains, weights, noise, ...).
pub const MAX_MAGNITUDE: f64 = 1e12;

/// Whole-number fields that may be larger (counts and seeds).
const COUNTS: [&str; 4] = ["max_steps", "faults.seed", "faults.delay", "qp.max_iter"];

/// The fields that are tables (`*`: every key or element).
const TABLES: [&str; 15] = [
    "task",
    "task.trajectory",
    "task.trajectory.waypoints.*",
    "initial",
    "actuator",
    "pseudo_inverse",
    "qp",
    "faults",
    "limits",
    "limits.*",
    "input_weights",
    "tasks.*",
    "tasks.*.trajectory",
    "objectives.*",
    "obstacles.*",
];

/// Checks `value` (the whole scenario); errors name the field.
pub(crate) fn check(path: &Path, value: &Value) -> Result<(), ScenarioError> {
    walk(path, value, &mut Vec::new())
}

fn walk(path: &Path, value: &Value, at: &mut Vec<String>) -> Result<(), ScenarioError> {
    let field = || dotted(at);
    if let Some(pattern) = TABLES.iter().find(|p| matches(p, at))
        && !value.is_table()
    {
        let _ = pattern;
        return Err(ScenarioError::field(
            path,
            field(),
            format!("is {}; expected a table", kind(value)),
        ));
    }
    match value {
        Value::Float(x)
            if x.is_finite() && x.abs() > MAX_MAGNITUDE && !COUNTS.contains(&field().as_str()) =>
        {
            Err(too_large(path, field(), *x))
        }
        Value::Integer(i)
            if (*i as f64).abs() > MAX_MAGNITUDE && !COUNTS.contains(&field().as_str()) =>
        {
            Err(too_large(path, field(), *i as f64))
        }
        Value::Datetime(d) => Err(ScenarioError::field(
            path,
            field(),
            format!("is the date {d}; write a number (TOML reads 1979-05-27 as a date)"),
        )),
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                at.push(i.to_string());
                walk(path, item, at)?;
                at.pop();
            }
            Ok(())
        }
        Value::Table(table) => {
            for (key, item) in table {
                at.push(key.clone());
                walk(path, item, at)?;
                at.pop();
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

fn too_large(path: &Path, field: String, x: f64) -> ScenarioError {
    ScenarioError::field(
        path,
        field,
        format!(
            "is {}; numbers in a scenario lie within +-{} (a value this large overflows the \
             controller's arithmetic)",
            nullspace_fmt::Number(x),
            nullspace_fmt::Number(MAX_MAGNITUDE)
        ),
    )
}

/// Whether the field at `at` matches `pattern` (`*` matches any one key).
fn matches(pattern: &str, at: &[String]) -> bool {
    let parts: Vec<&str> = pattern.split('.').collect();
    parts.len() == at.len() && parts.iter().zip(at).all(|(p, a)| *p == "*" || p == a)
}

/// `tasks[1].trajectory`: the path as serde_path_to_error writes it.
fn dotted(at: &[String]) -> String {
    let mut out = String::new();
    for part in at {
        if part.parse::<usize>().is_ok() {
            out.push_str(&format!("[{part}]"));
        } else {
            if !out.is_empty() {
                out.push('.');
            }
            out.push_str(part);
        }
    }
    if out.is_empty() {
        "(top level)".into()
    } else {
        out
    }
}

fn kind(value: &Value) -> &'static str {
    match value {
        Value::String(_) => "a string",
        Value::Integer(_) | Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_text(text: &str) -> Result<(), String> {
        let value = Value::Table(toml::from_str(text).unwrap());
        check(Path::new("s.toml"), &value).map_err(|e| e.to_string())
    }

    #[test]
    fn numbers_tables_and_dates() {
        assert!(
            check_text(
                "period = 0.1\nmax_steps = 10000000000000\n[faults]\nseed = 9000000000000000000"
            )
            .is_ok()
        );
        let err = check_text("[[objectives]]\nweight = 1e308").unwrap_err();
        assert!(err.contains("`objectives[0].weight`: is 1e308"), "{err}");
        let err = check_text("task = [\"position\", [0.9]]").unwrap_err();
        assert!(
            err.contains("`task`: is an array; expected a table"),
            "{err}"
        );
        let err = check_text("[initial]\nq = [1979-05-27, 0]").unwrap_err();
        assert!(
            err.contains("`initial.q[0]`: is the date 1979-05-27"),
            "{err}"
        );
        assert!(check_text("[qp]\ntime_limit = inf").is_ok());
    }
}

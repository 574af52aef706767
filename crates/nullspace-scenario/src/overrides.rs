//! `--set KEY=VALUE`: override any scenario field by its dotted path before it is read.

use toml::{Table, Value};

use crate::ScenarioError;

/// The most characters of an assignment its errors quote.
const SHOWN: usize = 120;

/// The most parts a `--set` key may have (the deepest scenario field has six).
pub const MAX_KEY_DEPTH: usize = 16;

/// Applies `key.path=value` to `table`. The value is read as TOML (`0.05`, `[0.8,0.8,0.8]`,
/// `"exact"`, `{ q2 = 1.0 }`), or taken as a bare string when it is not valid TOML (`exact`).
/// Array elements are addressed by index (`objectives.0.weight`). New keys may be created in
/// existing tables; whether they are valid is decided when the scenario is read.
pub fn apply(table: &mut Table, assignment: &str) -> Result<(), ScenarioError> {
    // The assignment is echoed in every message: at most its first characters.
    let shown: String = match assignment.char_indices().nth(SHOWN) {
        Some((end, _)) => format!("{}...", &assignment[..end]),
        None => assignment.to_string(),
    };
    let fail = |message: String| ScenarioError::Override {
        assignment: shown.clone(),
        message,
    };
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| fail("expected KEY=VALUE, e.g. --set task.gains=[0.8,0.8,0.8]".into()))?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(fail(format!("`{key}` is not a dotted field path")));
    }
    if key.split('.').count() > MAX_KEY_DEPTH {
        return Err(fail(format!(
            "the key has {} parts; a scenario field is at most {MAX_KEY_DEPTH} deep",
            key.split('.').count()
        )));
    }
    let value = parse_value(raw.trim());
    let segments: Vec<&str> = key.split('.').collect();
    let (last, parents) = segments.split_last().expect("non-empty key");
    // Work on a copy so that a failed override leaves the scenario unchanged.
    let mut root = Value::Table(table.clone());
    let mut current = &mut root;
    let mut walked = String::new();
    for segment in parents {
        let parent = walked.clone();
        walked = if walked.is_empty() {
            segment.to_string()
        } else {
            format!("{walked}.{segment}")
        };
        current = match current {
            Value::Table(t) => t
                .entry(segment.to_string())
                .or_insert_with(|| Value::Table(Table::new())),
            Value::Array(a) => segment
                .parse::<usize>()
                .ok()
                .and_then(|i| a.get_mut(i))
                .ok_or_else(|| fail(format!("`{segment}` is not a valid index of `{parent}`")))?,
            _ => return Err(fail(format!("`{parent}` is a value, not a table"))),
        };
    }
    match current {
        Value::Table(t) => {
            t.insert(last.to_string(), value);
        }
        Value::Array(a) => {
            let slot = last
                .parse::<usize>()
                .ok()
                .and_then(|i| a.get_mut(i))
                .ok_or_else(|| fail(format!("`{last}` is not a valid index of `{walked}`")))?;
            *slot = value;
        }
        _ => return Err(fail(format!("`{walked}` is a value, not a table"))),
    }
    if let Value::Table(t) = root {
        *table = t;
    }
    Ok(())
}

fn parse_value(raw: &str) -> Value {
    match toml::from_str::<Table>(&format!("value = {raw}")) {
        Ok(mut t) => t
            .remove("value")
            .unwrap_or_else(|| Value::String(raw.to_string())),
        Err(_) => Value::String(raw.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Table {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn sets_nested_fields_arrays_and_strings() {
        let mut t =
            table("period = 0.1\n[task]\ngains = [0.9, 0.9, 0.9]\n[[objectives]]\nweight = 1.0\n");
        apply(&mut t, "task.gains=[0.8,0.8,0.8]").unwrap();
        apply(&mut t, "period=0.05").unwrap();
        apply(&mut t, "plant=exact").unwrap();
        apply(&mut t, "objectives.0.weight=0").unwrap();
        assert_eq!(
            t["task"]["gains"].as_array().unwrap()[0].as_float(),
            Some(0.8)
        );
        assert_eq!(t["period"].as_float(), Some(0.05));
        assert_eq!(t["plant"].as_str(), Some("exact"));
        assert_eq!(t["objectives"][0]["weight"].as_integer(), Some(0));
    }

    #[test]
    fn bad_paths_are_errors_and_leave_the_table_unchanged() {
        let mut t = table("period = 0.1\n");
        let before = t.clone();
        assert!(apply(&mut t, "period.x=1").is_err());
        assert!(apply(&mut t, "noequals").is_err());
        assert!(apply(&mut t, "a..b=1").is_err());
        assert_eq!(t, before);
    }
}

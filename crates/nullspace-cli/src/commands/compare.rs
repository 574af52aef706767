//! `nullspace compare`: one scenario, several solvers, a side-by-side table.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::commands::run::{RunOptions, RunResult, Summary, files, simulate, tasks_by_priority};
use crate::scenario::SolverKind;
use crate::{CliError, output};

/// Options of `nullspace compare`.
#[derive(Debug, Clone, Default)]
pub struct CompareOptions {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Output folder (default `out/<scenario>-compare`).
    pub out: Option<PathBuf>,
    /// Solvers to compare (default: pseudo-inverse and qp).
    pub solvers: Vec<String>,
    /// Plant override.
    pub plant: Option<String>,
    /// `--set` overrides, applied to every run.
    pub sets: Vec<String>,
    /// Skip figures and report.html (`--no-plots`).
    pub no_plots: bool,
}

/// One row of the table: a label, a unit and the metric it shows, read from the typed summary.
struct Row {
    label: &'static str,
    unit: &'static str,
    value: fn(&Summary) -> Cell,
}

/// A value of the table, by kind (how it is printed and written to `comparison.json`).
#[derive(Debug, Clone, Copy)]
enum Cell {
    /// A measured value (`None`: not applicable, such as clearance without obstacles).
    Real(Option<f64>),
    /// A count of steps or samples.
    Count(usize),
    /// A fraction shown as a percentage.
    Share(f64),
}

impl Cell {
    fn text(self) -> String {
        match self {
            Cell::Real(None) => "—".into(),
            Cell::Count(n) => n.to_string(),
            Cell::Share(x) => format!("{:.0}%", 100.0 * x),
            Cell::Real(Some(0.0)) => "0".into(),
            Cell::Real(Some(x)) if !x.is_finite() => x.to_string(),
            Cell::Real(Some(x)) if x.abs() >= 1e9 => nullspace_fmt::Significant(x, 5).to_string(),
            Cell::Real(Some(x)) if x.abs() >= 100.0 => format!("{x:.1}"),
            Cell::Real(Some(x)) if x.abs() >= 0.01 => format!("{x:.4}"),
            Cell::Real(Some(x)) => format!("{x:.3e}"),
        }
    }

    fn json(self) -> Value {
        match self {
            Cell::Real(None) => Value::Null,
            Cell::Count(n) => json!(n),
            Cell::Share(x) | Cell::Real(Some(x)) if x.is_finite() => json!(x),
            Cell::Share(x) | Cell::Real(Some(x)) => json!(x.to_string()),
        }
    }
}

const ROWS: &[Row] = &[
    Row {
        label: "tracking error max",
        unit: "m",
        value: |s| Cell::Real(Some(s.metrics.tracking_error.max)),
    },
    Row {
        label: "tracking error rms",
        unit: "m",
        value: |s| Cell::Real(Some(s.metrics.tracking_error.rms)),
    },
    Row {
        label: "tracking error final",
        unit: "m",
        value: |s| Cell::Real(Some(s.metrics.tracking_error.r#final)),
    },
    Row {
        label: "tracking error after settling",
        unit: "m",
        value: |s| Cell::Real(s.metrics.tracking_error.max_after_settling),
    },
    Row {
        label: "position limit violations",
        unit: "samples",
        value: |s| Cell::Count(s.metrics.limits.position_violations),
    },
    Row {
        label: "worst position violation",
        unit: "m or rad",
        value: |s| Cell::Real(Some(s.metrics.limits.max_position_violation)),
    },
    Row {
        label: "velocity limit violations",
        unit: "samples",
        value: |s| Cell::Count(s.metrics.limits.velocity_violations),
    },
    Row {
        label: "worst velocity violation",
        unit: "m/s or rad/s",
        value: |s| Cell::Real(Some(s.metrics.limits.max_velocity_violation)),
    },
    Row {
        label: "command reversals",
        unit: "steps",
        value: |s| Cell::Count(s.metrics.smoothness.worst.reversals),
    },
    Row {
        label: "command oscillations",
        unit: "steps",
        value: |s| Cell::Count(s.metrics.smoothness.worst.oscillations),
    },
    Row {
        label: "acceleration max (worst input)",
        unit: "m/s^2 or rad/s^2",
        value: |s| Cell::Real(Some(s.metrics.smoothness.worst.max_acceleration.value)),
    },
    Row {
        label: "acceleration max over its limit",
        unit: "",
        value: |s| Cell::Real(s.metrics.smoothness.worst.max_acceleration_share),
    },
    Row {
        label: "jerk max over its limit",
        unit: "",
        value: |s| Cell::Real(s.metrics.smoothness.worst.max_jerk_share),
    },
    Row {
        label: "jerk rms (worst input)",
        unit: "m/s^3 or rad/s^3",
        value: |s| Cell::Real(Some(s.metrics.smoothness.worst.rms_jerk.value)),
    },
    Row {
        label: "manipulability min",
        unit: "",
        value: |s| Cell::Real(Some(s.metrics.manipulability.min)),
    },
    Row {
        label: "manipulability mean",
        unit: "",
        value: |s| Cell::Real(Some(s.metrics.manipulability.mean)),
    },
    Row {
        label: "clearance min",
        unit: "m",
        value: |s| Cell::Real(s.metrics.clearance.min),
    },
    Row {
        label: "self clearance min",
        unit: "m",
        value: |s| Cell::Real(s.metrics.self_clearance.min),
    },
    Row {
        label: "self penetration",
        unit: "samples",
        value: |s| Cell::Count(s.metrics.self_clearance.penetrations),
    },
    Row {
        label: "collision rows broken",
        unit: "steps",
        value: |s| Cell::Count(s.metrics.row_violation_steps),
    },
    Row {
        label: "step time median",
        unit: "us",
        value: |s| Cell::Real(Some(s.metrics.solve_time_us.median)),
    },
    Row {
        label: "step time p99",
        unit: "us",
        value: |s| Cell::Real(Some(s.metrics.solve_time_us.p99)),
    },
    Row {
        label: "step time max",
        unit: "us",
        value: |s| Cell::Real(Some(s.metrics.solve_time_us.max)),
    },
    Row {
        label: "closed-form share",
        unit: "",
        value: |s| Cell::Share(s.metrics.closed_form_share),
    },
    Row {
        label: "task relaxed (slack) steps",
        unit: "steps",
        value: |s| Cell::Count(s.metrics.task_relaxation.steps),
    },
    Row {
        label: "fallback steps",
        unit: "steps",
        value: |s| Cell::Count(s.metrics.fallback_steps),
    },
];

/// One row as filled in for a comparison: the fixed rows of `ROWS`, then, for a stack, two
/// rows per task (its error after settling and its met share).
struct Filled {
    label: String,
    unit: String,
    /// The task a per-task row is about.
    task: Option<String>,
    /// One value per run.
    cells: Vec<Cell>,
}

/// The rows of the comparison, read from the typed summaries. The tasks are those of the first
/// run (all runs are of one scenario), in priority order; a run without one shows `—`.
fn filled_rows(summaries: &[(String, &Summary)]) -> Vec<Filled> {
    let mut rows: Vec<Filled> = ROWS
        .iter()
        .map(|row| Filled {
            label: row.label.to_string(),
            unit: row.unit.to_string(),
            task: None,
            cells: summaries.iter().map(|(_, s)| (row.value)(s)).collect(),
        })
        .collect();
    // Self-collision and acceleration limits are rare: their rows only when a run has them.
    rows.retain(|r| {
        !matches!(
            r.label.as_str(),
            "self clearance min" | "acceleration max over its limit"
        ) || r.cells.iter().any(|c| !matches!(c, Cell::Real(None)))
    });
    let Some((_, first)) = summaries.first() else {
        return rows;
    };
    for (name, task) in tasks_by_priority(&first.metrics) {
        let of = |s: &Summary| s.metrics.tasks.as_ref().and_then(|t| t.get(name)).cloned();
        let prefix = format!("task {name} (priority {})", task.priority);
        rows.push(Filled {
            label: format!("{prefix} error after settling"),
            unit: nullspace_sim::task_error_unit(&task.kind).to_string(),
            task: Some(name.to_string()),
            cells: summaries
                .iter()
                .map(|(_, s)| Cell::Real(of(s).and_then(|t| t.error.max_after_settling)))
                .collect(),
        });
        rows.push(Filled {
            label: format!("{prefix} met share"),
            unit: String::new(),
            task: Some(name.to_string()),
            cells: summaries
                .iter()
                .map(|(_, s)| of(s).map_or(Cell::Real(None), |t| Cell::Share(t.met_share)))
                .collect(),
        });
    }
    rows
}

/// The comparison as a Markdown table (also what is printed).
pub fn table(summaries: &[(String, &Summary)]) -> String {
    let (header, rows) = table_cells(summaries);
    let mut out = String::new();
    let _ = writeln!(out, "| {} |", header.join(" | "));
    let _ = writeln!(out, "|---|---|{}", "---:|".repeat(header.len() - 2));
    for row in rows {
        let _ = writeln!(out, "| {} |", row.join(" | "));
    }
    out
}

/// The side-by-side table as header cells and rows of cells (metric, unit, one per run).
pub fn table_cells(summaries: &[(String, &Summary)]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut header = vec!["metric".to_string(), "unit".to_string()];
    header.extend(summaries.iter().map(|(n, _)| n.clone()));
    let rows = filled_rows(summaries)
        .into_iter()
        .map(|row| {
            let mut cells = vec![row.label, row.unit];
            cells.extend(row.cells.into_iter().map(Cell::text));
            cells
        })
        .collect();
    (header, rows)
}

/// `comparison.json`'s `table`: `{ metric, unit, values }` per row, and `task` on the rows of
/// a stack's task.
fn table_json(summaries: &[(String, &Summary)]) -> Vec<Value> {
    filled_rows(summaries)
        .into_iter()
        .map(|row| {
            let values: serde_json::Map<_, _> = summaries
                .iter()
                .zip(&row.cells)
                .map(|((n, _), cell)| (n.clone(), cell.json()))
                .collect();
            let mut entry = json!({ "metric": row.label, "unit": row.unit, "values": values });
            if let Some(task) = row.task {
                entry["task"] = json!(task);
            }
            entry
        })
        .collect()
}

/// Runs every solver, then writes all folders, `comparison.json` and `comparison.md` at once.
pub fn compare(options: &CompareOptions) -> Result<String, CliError> {
    let requested = if options.solvers.is_empty() {
        vec!["pseudo-inverse".to_string(), "qp".to_string()]
    } else {
        options.solvers.clone()
    };
    // One folder per solver, named as the summary names it (`pinv` is `pseudo-inverse`).
    let mut solvers: Vec<String> = Vec::with_capacity(requested.len());
    for name in requested {
        let Some(kind) = SolverKind::from_name(name.trim()) else {
            return Err(CliError::Option {
                option: "--solvers",
                message: format!(
                    "`{}` is not a solver; give names separated by commas, from: {}",
                    name.trim(),
                    SolverKind::NAMES
                ),
            });
        };
        let canonical = kind.name().to_string();
        if solvers.contains(&canonical) {
            return Err(CliError::Option {
                option: "--solvers",
                message: format!("`{canonical}` is listed twice"),
            });
        }
        solvers.push(canonical);
    }
    let mut results: Vec<(String, RunResult)> = Vec::with_capacity(solvers.len());
    for solver in &solvers {
        let run = RunOptions {
            scenario: options.scenario.clone(),
            out: None,
            solver: Some(solver.clone()),
            plant: options.plant.clone(),
            sets: options.sets.clone(),
            no_plots: true,
        };
        results.push((solver.clone(), simulate(&run)?));
    }
    let scenario = results[0].1.summary.scenario.clone();
    let summaries: Vec<(String, &Summary)> = results
        .iter()
        .map(|(name, r)| (name.clone(), &r.summary))
        .collect();
    let markdown = table(&summaries);
    let comparison = json!({
        "scenario": scenario,
        "scenario_file": options.scenario.display().to_string(),
        "solvers": solvers,
        "summaries": summaries.iter().map(|(n, s)| (n.clone(), serde_json::to_value(s).unwrap_or(Value::Null))).collect::<serde_json::Map<_, _>>(),
        "table": table_json(&summaries),
    });
    let mut all = Vec::new();
    for (name, result) in &results {
        all.extend(files(result, Path::new(name)));
    }
    let mut json_bytes = serde_json::to_vec_pretty(&comparison).unwrap_or_default();
    json_bytes.push(b'\n');
    all.push(("comparison.json".into(), json_bytes));
    let document = format!("# {scenario}: {}\n\n{markdown}", solvers.join(" vs "));
    all.push(("comparison.md".into(), document.into_bytes()));
    if !options.no_plots {
        let title = format!("{scenario} — {}", solvers.join(" vs "));
        let runs: Vec<(&str, &RunResult)> = results.iter().map(|(n, r)| (n.as_str(), r)).collect();
        all.extend(crate::commands::report::files(
            &title,
            &runs,
            Path::new(""),
        )?);
    }
    let dir = options
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{scenario}-compare")));
    output::write_all(&dir, &all)?;
    Ok(format!(
        "{scenario} — {}\n\n{markdown}\nwrote {} (one folder per solver, comparison.json, comparison.md)\n",
        solvers.join(" vs "),
        dir.display()
    ))
}

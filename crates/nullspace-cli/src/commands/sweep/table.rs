//! The sweep's table (`sweep.csv`, `sweep.md`) and its figure (`sweep.svg`, `sweep.png`).

use std::collections::BTreeMap;
use std::path::Path;

use nullspace_report::plot::{Legend, Panel, Plot2d, Series};

use super::{Axis, COLUMNS, Point, folder};
use crate::CliError;

fn number(x: Option<f64>) -> String {
    match x {
        None => "—".into(),
        Some(0.0) => "0".into(),
        Some(x) if x.fract() == 0.0 && x.abs() < 1e9 => format!("{x:.0}"),
        Some(x) if x.abs() >= 1e9 => nullspace_fmt::Significant(x, 5).to_string(),
        Some(x) if x.abs() >= 100.0 => format!("{x:.1}"),
        Some(x) if x.abs() >= 0.01 => format!("{x:.4}"),
        Some(x) => format!("{x:.3e}"),
    }
}

/// `sweep.md`: the scenario, the grid and the table, one row per point.
pub fn markdown(scenario: &Path, axes: &[Axis], points: &[Point]) -> String {
    let mut out = format!(
        "# Sweep of {}\n\n{} points: {}. The last column is wall-clock time and differs \
         between runs; every other column is the same whatever `--jobs` is.\n\n",
        scenario.display(),
        points.len(),
        axes.iter()
            .map(|a| format!("`{}` ({} values)", a.key, a.values.len()))
            .collect::<Vec<_>>()
            .join(" x ")
    );
    let cell = |t: &str| t.replace('|', "\\|");
    let mut header = vec!["point".to_string()];
    header.extend(axes.iter().map(|a| format!("`{}`", a.key)));
    header.extend(COLUMNS.iter().map(|c| c.header.to_string()));
    out += &format!("| {} |\n", header.join(" | "));
    out += &format!("|{}\n", "---|".repeat(header.len()));
    for (i, point) in points.iter().enumerate() {
        let mut row = vec![folder(i, points.len())];
        row.extend(point.values.iter().map(|v| format!("`{}`", cell(v))));
        row.extend(COLUMNS.iter().map(|c| {
            let v = (c.value)(&point.summary);
            if c.name == "closed_form_share" {
                v.map_or("—".into(), |x| format!("{:.0}%", 100.0 * x))
            } else {
                number(v)
            }
        }));
        out += &format!("| {} |\n", row.join(" | "));
    }
    out
}

/// A grid value as a number for the x axis: the value itself, the first number of an array,
/// or else its position among the key's values.
fn abscissa(axis: &Axis, index: usize) -> f64 {
    let text = &axis.values[index];
    let parsed = toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"));
    let first = |v: &toml::Value| match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(n) => Some(*n as f64),
        _ => None,
    };
    let x = match &parsed {
        Some(toml::Value::Array(a)) => a.first().and_then(first),
        Some(v) => first(v),
        None => None,
    };
    x.unwrap_or(index as f64)
}

/// The most lines drawn one per combination of the other keys; beyond, their range is drawn.
const MAX_LINES: usize = 8;

/// The tracking error rms against the first key: one line per combination of the other keys
/// (up to eight), else the smallest, median and largest over them.
pub fn figure(
    name: &str,
    axes: &[Axis],
    points: &[Point],
) -> Result<nullspace_report::Figure, CliError> {
    let first = &axes[0];
    let metric = |p: &Point| p.summary.metrics.tracking_error.rms;
    // Points in index order: the first key varies slowest, so each group is in x order.
    let mut groups: BTreeMap<Vec<usize>, Vec<(f64, f64)>> = BTreeMap::new();
    for (i, point) in points.iter().enumerate() {
        let index = position(axes, i);
        let x = abscissa(first, index[0]);
        groups
            .entry(index[1..].to_vec())
            .or_default()
            .push((x, metric(point)));
    }
    let series: Vec<Series> = if groups.len() <= MAX_LINES {
        groups
            .iter()
            .enumerate()
            .map(|(c, (rest, line))| {
                let label = axes[1..]
                    .iter()
                    .zip(rest)
                    .map(|(a, &v)| format!("{}={}", a.key, a.values[v]))
                    .collect::<Vec<_>>()
                    .join(", ");
                Series {
                    label: if label.is_empty() {
                        "tracking error rms".into()
                    } else {
                        label
                    },
                    points: line.clone(),
                    color: c,
                    dashed: false,
                }
            })
            .collect()
    } else {
        let mut by_x: Vec<(f64, Vec<f64>)> = Vec::new();
        for (i, point) in points.iter().enumerate() {
            let x = abscissa(first, position(axes, i)[0]);
            match by_x.last_mut() {
                Some((last, ys)) if *last == x => ys.push(metric(point)),
                _ => by_x.push((x, vec![metric(point)])),
            }
        }
        for (_, ys) in &mut by_x {
            ys.sort_by(f64::total_cmp);
        }
        let pick = |label: &str, color: usize, at: fn(&[f64]) -> f64| Series {
            label: format!("{label} over the other keys"),
            points: by_x.iter().map(|(x, ys)| (*x, at(ys))).collect(),
            color,
            dashed: color != 0,
        };
        vec![
            pick("median", 0, |ys| ys[(ys.len() - 1) / 2]),
            pick("smallest", 1, |ys| ys[0]),
            pick("largest", 2, |ys| ys[ys.len() - 1]),
        ]
    };
    let plot = Plot2d {
        title: format!("{name}: tracking error rms against {}", first.key),
        x_label: first.key.clone(),
        y_label: "tracking error rms (m)".into(),
        series,
        markers: true,
        dashed_legend: true,
        // Under the plot: a corner box covered the largest points.
        legend: Legend::Below,
        ..Plot2d::default()
    };
    Ok(nullspace_report::render_panels(
        "sweep",
        plot.title.clone(),
        &[Panel::Flat(plot)],
    )?)
}

/// The value index per axis of point `i` (the first axis varying slowest).
fn position(axes: &[Axis], mut i: usize) -> Vec<usize> {
    let mut index = vec![0; axes.len()];
    for (slot, axis) in index.iter_mut().zip(axes).rev() {
        *slot = i % axis.values.len();
        i /= axis.values.len();
    }
    index
}

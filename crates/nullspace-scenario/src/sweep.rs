//! Sweeps: a grid of `--set` overrides, its points, and the table of their runs
//! (`sweep.csv`). `nullspace sweep` runs the points on threads, the Python package on a Dask
//! cluster; both build the same table from these functions.

use crate::Summary;

/// One key of the grid and its values, as written (TOML, or a bare string).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axis {
    /// A `--set` field path, such as `task.gains`.
    pub key: String,
    /// Its values.
    pub values: Vec<String>,
}

/// Why a grid cannot be swept (the command line reports it as an error of `--grid`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct GridError(pub String);

fn grid_error(message: String) -> GridError {
    GridError(message)
}

/// Splits a list of values at `;`, and at `,` outside brackets, braces and quotes: so
/// `[0.8,0.8];[0.9,0.9]` and `[0.8,0.8],[0.9,0.9]` are both two values.
pub fn split_values(text: &str) -> Vec<String> {
    let (mut values, mut current) = (Vec::new(), String::new());
    let (mut depth, mut quote) = (0i32, None);
    for c in text.chars() {
        match (quote, c) {
            (Some(q), _) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, ';') => {
                values.push(std::mem::take(&mut current));
                continue;
            }
            (None, ',') if depth <= 0 => {
                values.push(std::mem::take(&mut current));
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    values.push(current);
    values.into_iter().map(|v| v.trim().to_string()).collect()
}

/// Parses one `--grid KEY=V1;V2;...`.
pub fn parse_axis(text: &str) -> Result<Axis, GridError> {
    let (key, values) = text.split_once('=').ok_or_else(|| {
        grid_error(format!(
            "`{text}`: expected KEY=V1;V2;..., e.g. --grid \"task.gains=[0.8];[0.9]\""
        ))
    })?;
    let key = key.trim().to_string();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(grid_error(format!("`{key}` is not a dotted field path")));
    }
    let values = split_values(values);
    if let Some(i) = values.iter().position(String::is_empty) {
        return Err(grid_error(format!("`{key}`: value {} is empty", i + 1)));
    }
    Ok(Axis { key, values })
}

/// How many points the grid has (the product of its axes' lengths), saturating at
/// `usize::MAX`.
pub fn point_count(axes: &[Axis]) -> usize {
    axes.iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .unwrap_or(usize::MAX)
}

/// Point `index` of the grid: one value index per axis, the first axis varying slowest;
/// `None` past the last point.
pub fn point(axes: &[Axis], index: usize) -> Option<Vec<usize>> {
    if index >= point_count(axes) {
        return None;
    }
    let mut rest = index;
    let mut point = vec![0; axes.len()];
    for (slot, axis) in point.iter_mut().zip(axes).rev() {
        *slot = rest % axis.values.len();
        rest /= axis.values.len();
    }
    Some(point)
}

/// Every point of the grid, in index order ([`point`]); the caller bounds the grid's size
/// ([`point_count`]) first.
pub fn points(axes: &[Axis]) -> Vec<Vec<usize>> {
    (0..point_count(axes))
        .map_while(|i| point(axes, i))
        .collect()
}

/// Every key of a grid (`KEY=V1;V2;...` each), refused when empty or when a key repeats.
pub fn parse_grid(grid: &[String]) -> Result<Vec<Axis>, GridError> {
    if grid.is_empty() {
        return Err(grid_error(
            "give at least one --grid KEY=V1;V2;... (e.g. --grid \"task.gains=[0.8];[0.9]\")"
                .into(),
        ));
    }
    let axes = grid
        .iter()
        .map(|g| parse_axis(g))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, axis) in axes.iter().enumerate() {
        if axes[..i].iter().any(|a| a.key == axis.key) {
            return Err(grid_error(format!("`{}` is given twice", axis.key)));
        }
    }
    Ok(axes)
}

/// The `--set` assignments of point `point` (one value index per axis), after `sets`.
pub fn assignments(sets: &[String], axes: &[Axis], point: &[usize]) -> Vec<String> {
    let mut all = sets.to_vec();
    all.extend(
        axes.iter()
            .zip(point)
            .map(|(a, &i)| format!("{}={}", a.key, a.values[i])),
    );
    all
}

/// The name of point `index`'s folder among `count` points.
pub fn folder(index: usize, count: usize) -> String {
    let width = count.saturating_sub(1).to_string().len().max(3);
    format!("point-{index:0width$}")
}

/// A metric column: its CSV name, its Markdown header and its value (`None`: not defined,
/// such as the error after settling of a run shorter than the settling time).
pub struct Column {
    /// Name in `sweep.csv`.
    pub name: &'static str,
    /// Header in `sweep.md`.
    pub header: &'static str,
    /// The value of a run.
    pub value: fn(&Summary) -> Option<f64>,
    /// Whether it is a wall-clock timing (differs between runs, and with `--jobs`).
    pub timing: bool,
}

/// The metric columns, after `point`, `folder` and the grid keys.
pub const COLUMNS: &[Column] = &[
    Column {
        name: "tracking_error_max",
        header: "error max (m)",
        value: |s| Some(s.metrics.tracking_error.max),
        timing: false,
    },
    Column {
        name: "tracking_error_rms",
        header: "error rms (m)",
        value: |s| Some(s.metrics.tracking_error.rms),
        timing: false,
    },
    Column {
        name: "tracking_error_final",
        header: "error final (m)",
        value: |s| Some(s.metrics.tracking_error.r#final),
        timing: false,
    },
    Column {
        name: "tracking_error_max_after_settling",
        header: "error after settling (m)",
        value: |s| s.metrics.tracking_error.max_after_settling,
        timing: false,
    },
    Column {
        name: "position_violations",
        header: "position violations",
        value: |s| Some(s.metrics.limits.position_violations as f64),
        timing: false,
    },
    Column {
        name: "velocity_violations",
        header: "velocity violations",
        value: |s| Some(s.metrics.limits.velocity_violations as f64),
        timing: false,
    },
    Column {
        name: "reversals",
        header: "reversals",
        value: |s| Some(s.metrics.smoothness.worst.reversals as f64),
        timing: false,
    },
    Column {
        name: "oscillations",
        header: "oscillations",
        value: |s| Some(s.metrics.smoothness.worst.oscillations as f64),
        timing: false,
    },
    Column {
        name: "max_acceleration",
        header: "acceleration max",
        value: |s| Some(s.metrics.smoothness.worst.max_acceleration.value),
        timing: false,
    },
    Column {
        name: "rms_jerk",
        header: "jerk rms",
        value: |s| Some(s.metrics.smoothness.worst.rms_jerk.value),
        timing: false,
    },
    Column {
        name: "closed_form_share",
        header: "closed form",
        value: |s| Some(s.metrics.closed_form_share),
        timing: false,
    },
    Column {
        name: "step_time_median_us",
        header: "step median (us)",
        value: |s| Some(s.metrics.solve_time_us.median),
        timing: true,
    },
];

/// `sweep.csv`: `point,folder,<keys>,<metrics>`, one row per point in index order; numbers as
/// `summary.json` has them (shortest round-trip decimals), empty when not defined.
pub fn csv<'a>(
    axes: &[Axis],
    points: impl ExactSizeIterator<Item = (&'a [String], &'a Summary)>,
) -> String {
    let count = points.len();
    let mut out = csv_header(axes);
    for (i, (values, summary)) in points.enumerate() {
        out += &csv_row(i, count, values, summary);
    }
    out
}

/// One CSV line (with its line break), fields quoted where they need it.
fn csv_line(fields: impl IntoIterator<Item = String>) -> String {
    let mut out = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    let fields: Vec<String> = fields.into_iter().collect();
    // Writing to memory cannot fail.
    let _ = out.write_record(&fields);
    String::from_utf8(out.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// The header line of `sweep.csv` (with its line break).
pub fn csv_header(axes: &[Axis]) -> String {
    let mut header = vec!["point".to_string(), "folder".to_string()];
    header.extend(axes.iter().map(|a| a.key.clone()));
    header.extend(COLUMNS.iter().map(|c| c.name.to_string()));
    csv_line(header)
}

/// Line `index` of `sweep.csv` among `count` points (with its line break): the point's grid
/// `values` and the metrics of its run.
pub fn csv_row(index: usize, count: usize, values: &[String], summary: &Summary) -> String {
    let mut row = vec![index.to_string(), folder(index, count)];
    row.extend(values.iter().cloned());
    row.extend(COLUMNS.iter().map(|c| {
        (c.value)(summary).map_or(String::new(), |v| nullspace_fmt::Number(v).to_string())
    }));
    csv_line(row)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_split_at_semicolons_and_at_commas_outside_brackets() {
        let two = ["[0.8,0.8]", "[0.9,0.9]"].map(String::from).to_vec();
        assert_eq!(split_values("[0.8,0.8];[0.9,0.9]"), two);
        assert_eq!(split_values("[0.8,0.8], [0.9,0.9]"), two);
        assert_eq!(split_values("0.1,0.2;0.3"), ["0.1", "0.2", "0.3"]);
        assert_eq!(split_values(r#""a,b";{ q2 = 1.0, q3 = 2.0 }"#).len(), 2);
        let axis = parse_axis("objectives.0.weight=0.5;1").unwrap();
        assert_eq!(axis.key, "objectives.0.weight");
        assert!(parse_axis("period").is_err());
        assert!(parse_axis("period=0.1;;0.2").is_err());
        assert!(parse_axis("a..b=1").is_err());
    }

    #[test]
    fn points_vary_the_first_key_slowest_and_folders_sort() {
        let axes = [parse_axis("a=1;2").unwrap(), parse_axis("b=1;2;3").unwrap()];
        let grid = points(&axes);
        assert_eq!(grid.len(), 6);
        assert_eq!(grid[1], [0, 1]);
        assert_eq!(grid[3], [1, 0]);
        assert_eq!(folder(7, 1000), "point-007");
        assert_eq!(point(&axes, 5), Some(vec![1, 2]));
        assert_eq!(point(&axes, 6), None);
        let huge: Vec<Axis> = (0..50).map(|_| parse_axis("a=1;2;3").unwrap()).collect();
        assert_eq!(point_count(&huge), usize::MAX);
        assert_eq!(folder(7, 1001), "point-0007");
    }
}

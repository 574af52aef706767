//! `nullspace sweep`: every combination of a grid of `--set` overrides, run in parallel.
//!
//! Point `i` of the grid is one run of the scenario with one value of every key (the first
//! key varies slowest). The points run on a rayon pool of `--jobs` threads; their results are
//! kept by index, so the table is the same whatever the number of jobs (its timing column
//! aside). The output folder is written all or nothing ([`crate::output::write_all`]): one
//! folder per point (`summary.json`, `trajectory.csv`, with `--plots` the figures and
//! `report.html`), `sweep.csv`, `sweep.md` and the figure `sweep.svg` / `sweep.png`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use crate::commands::run::{self, Summary};
use crate::scenario::Scenario;
use crate::{CliError, output};

mod table;

pub use table::{COLUMNS, Column, csv, markdown};

/// Options of `nullspace sweep`.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    /// Scenario file.
    pub scenario: PathBuf,
    /// `KEY=V1;V2;...` (or `KEY=V1,V2,...` with commas outside brackets), one per key.
    pub grid: Vec<String>,
    /// `--set` overrides applied to every point.
    pub sets: Vec<String>,
    /// Output folder (default `out/<scenario name>-sweep`).
    pub out: Option<PathBuf>,
    /// Threads (default: the available cores).
    pub jobs: Option<usize>,
    /// Also write each point's figures and `report.html`.
    pub plots: bool,
}

/// One key of the grid and its values, as written (TOML, or a bare string).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axis {
    /// A `--set` field path, such as `task.gains`.
    pub key: String,
    /// Its values.
    pub values: Vec<String>,
}

fn grid_error(message: String) -> CliError {
    CliError::Option {
        option: "--grid",
        message,
    }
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
pub fn parse_axis(text: &str) -> Result<Axis, CliError> {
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

/// Every point of the grid: one value index per axis, the first axis varying slowest.
pub fn points(axes: &[Axis]) -> Vec<Vec<usize>> {
    let mut points = vec![Vec::new()];
    for axis in axes {
        points = points
            .into_iter()
            .flat_map(|p| {
                (0..axis.values.len()).map(move |i| {
                    let mut p = p.clone();
                    p.push(i);
                    p
                })
            })
            .collect();
    }
    points
}

/// One point's result: its grid values, its summary and its files (under `point-NNN/`).
pub struct Point {
    /// The grid values, one per axis.
    pub values: Vec<String>,
    /// The run's summary.
    pub summary: Summary,
    files: Vec<(PathBuf, Vec<u8>)>,
}

/// The name of point `index`'s folder among `count` points.
pub fn folder(index: usize, count: usize) -> String {
    let width = count.saturating_sub(1).to_string().len().max(3);
    format!("point-{index:0width$}")
}

fn run_point(
    options: &SweepOptions,
    axes: &[Axis],
    point: &[usize],
    prefix: &Path,
) -> Result<Point, CliError> {
    let values: Vec<String> = axes
        .iter()
        .zip(point)
        .map(|(a, &i)| a.values[i].clone())
        .collect();
    let mut sets = options.sets.clone();
    sets.extend(
        axes.iter()
            .zip(&values)
            .map(|(a, v)| format!("{}={v}", a.key)),
    );
    let scenario = Scenario::load(&options.scenario, &sets)?;
    crate::warnings::print(&scenario.robot);
    let (summary, log) = scenario.run(|_, _| {})?;
    let result = run::result(&scenario, &sets, summary, log);
    let mut files = run::files(&result, prefix);
    if options.plots {
        let title = format!(
            "{} — {}",
            result.summary.scenario,
            sets[options.sets.len()..].join(" ")
        );
        files.extend(crate::commands::report::files(
            &title,
            &[(result.summary.solver.as_str(), &result)],
            prefix,
        )?);
    }
    Ok(Point {
        values,
        summary: result.summary,
        files,
    })
}

/// `nullspace sweep`: run every point, write the folder, print where and how fast.
pub fn sweep(options: &SweepOptions) -> Result<String, CliError> {
    if options.grid.is_empty() {
        return Err(grid_error(
            "give at least one --grid KEY=V1;V2;... (e.g. --grid \"task.gains=[0.8];[0.9]\")"
                .into(),
        ));
    }
    let axes = options
        .grid
        .iter()
        .map(|g| parse_axis(g))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, axis) in axes.iter().enumerate() {
        if axes[..i].iter().any(|a| a.key == axis.key) {
            return Err(grid_error(format!("`{}` is given twice", axis.key)));
        }
    }
    let jobs = match options.jobs {
        Some(0) => {
            return Err(CliError::Option {
                option: "--jobs",
                message: "is 0; give at least one thread".into(),
            });
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, usize::from),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| CliError::Option {
            option: "--jobs",
            message: e.to_string(),
        })?;
    let grid = points(&axes);
    let count = grid.len();
    let started = Instant::now();
    let results: Vec<Result<Point, CliError>> = pool.install(|| {
        grid.par_iter()
            .enumerate()
            .map(|(i, point)| {
                let prefix = PathBuf::from(folder(i, count));
                run_point(options, &axes, point, &prefix)
            })
            .collect()
    });
    let elapsed = started.elapsed().as_secs_f64();
    let mut done = Vec::with_capacity(count);
    for (i, result) in results.into_iter().enumerate() {
        match result {
            Ok(point) => done.push(point),
            Err(source) => {
                let values = axes
                    .iter()
                    .zip(&grid[i])
                    .map(|(a, &v)| format!("{}={}", a.key, a.values[v]))
                    .collect::<Vec<_>>()
                    .join(" ");
                return Err(CliError::Sweep {
                    point: i,
                    values,
                    source: Box::new(source),
                });
            }
        }
    }
    let name = done[0].summary.scenario.clone();
    let dir = options
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{name}-sweep")));
    let steps: usize = done.iter().map(|p| p.summary.steps + 1).sum();
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    files.push(("sweep.csv".into(), csv(&axes, &done).into_bytes()));
    let md = markdown(&options.scenario, &axes, &done);
    files.push(("sweep.md".into(), md.into_bytes()));
    let figure = table::figure(&name, &axes, &done)?;
    files.push(("sweep.svg".into(), figure.svg.into_bytes()));
    files.push(("sweep.png".into(), figure.png));
    for point in &mut done {
        files.append(&mut point.files);
    }
    let writing = Instant::now();
    output::write_all(&dir, &files)?;
    let written = writing.elapsed().as_secs_f64();
    let keys: Vec<String> = axes
        .iter()
        .map(|a| format!("{} ({})", a.key, a.values.len()))
        .collect();
    Ok(format!(
        "{name}: swept {count} points over {} with {jobs} job{} in {elapsed:.2} s: {:.1} runs/s, \
         {:.0} control steps/s ({:.0} per job)\nwrote {} in {written:.2} s ({count} point \
         folders, sweep.csv, sweep.md, sweep.svg, sweep.png)\n",
        keys.join(" x "),
        if jobs == 1 { "" } else { "s" },
        count as f64 / elapsed,
        steps as f64 / elapsed,
        steps as f64 / elapsed / jobs as f64,
        dir.display()
    ))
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
        assert_eq!(folder(7, 1001), "point-0007");
    }
}

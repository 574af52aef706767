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

pub use nullspace_scenario::sweep::{
    Axis, COLUMNS, Column, GridError, csv, folder, parse_axis, point, point_count, points,
    split_values,
};
pub use table::markdown;

fn grid_error(e: GridError) -> CliError {
    CliError::Option {
        option: "--grid",
        message: e.0,
    }
}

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
    /// The most points the grid may have (default [`DEFAULT_MAX_POINTS`]).
    pub max_points: Option<usize>,
}

/// The most points a sweep runs unless `--max-points` says more: each point is a run, and
/// every point's files are held in memory until the sweep's folder is written.
pub const DEFAULT_MAX_POINTS: usize = 1000;

/// About what a point's figures and `report.html` take in memory with `--plots`.
const PLOT_BYTES: u64 = 4 << 20;

/// One point's result: its grid values, its summary and its files (under `point-NNN/`).
pub struct Point {
    /// The grid values, one per axis.
    pub values: Vec<String>,
    /// The run's summary.
    pub summary: Summary,
    files: Vec<(PathBuf, Vec<u8>)>,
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
    let sets = nullspace_scenario::sweep::assignments(&options.sets, axes, point);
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

/// A point's grid values, `KEY=VALUE` joined by spaces.
fn point_values(axes: &[Axis], point: &[usize]) -> String {
    axes.iter()
        .zip(point)
        .map(|(a, &v)| format!("{}={}", a.key, a.values[v]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Refuses a grid of more points than `--max-points`, or whose files would not fit in memory
/// (estimated from the first point's run length), saying how large it is.
fn check_size(options: &SweepOptions, axes: &[Axis], count: usize) -> Result<(), CliError> {
    let shape: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
    let total = if count == usize::MAX {
        "too many".to_string()
    } else {
        count.to_string()
    };
    let size = match shape.as_slice() {
        [_] => format!("{total} points"),
        _ => format!("{} = {total} points", shape.join(" x ")),
    };
    let max = options.max_points.unwrap_or(DEFAULT_MAX_POINTS);
    if count > max {
        return Err(CliError::Option {
            option: "--grid",
            message: format!(
                "the grid has {size}, more than --max-points {max}; each point is a run and a \
                 folder, held in memory until the sweep is written: raise --max-points to run it"
            ),
        });
    }
    let first = point(axes, 0).unwrap_or_default();
    let sets = nullspace_scenario::sweep::assignments(&options.sets, axes, &first);
    let scenario = Scenario::load(&options.scenario, &sets).map_err(|e| CliError::Sweep {
        point: 0,
        values: point_values(axes, &first),
        source: Box::new(e.into()),
    })?;
    let robot: &dyn nullspace_kinematics::KinematicModel = scenario.robot.as_ref();
    let (nq, nv) = (robot.nq(), robot.nv());
    let task_rows = 6 * scenario.spec.tasks.len().max(1) + nq;
    // Every point's run length, from its overrides of the file (a point whose overrides fail
    // fails when it runs); each point's files are held until the folder is written.
    let text = nullspace_kinematics::read_text(
        &options.scenario,
        nullspace_kinematics::MAX_TEXT_BYTES,
        "a scenario",
    )
    .map_err(nullspace_kinematics::KinematicsError::from)?;
    let table: toml::Table = toml::from_str(&text).unwrap_or_default();
    let (mut bytes, mut longest) = (0u64, 0usize);
    for i in 0..count {
        let sets = nullspace_scenario::sweep::assignments(
            &options.sets,
            axes,
            &point(axes, i).unwrap_or_default(),
        );
        let mut point_table = table.clone();
        if sets
            .iter()
            .any(|s| nullspace_scenario::overrides::apply(&mut point_table, s).is_err())
        {
            continue;
        }
        let number = |key: &str, default: f64| {
            point_table.get(key).map_or(Some(default), |v| {
                v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
            })
        };
        let (Some(duration), Some(period), Some(max_steps)) = (
            number("duration", 0.0),
            number("period", 1.0),
            number("max_steps", nullspace_sim::DEFAULT_MAX_STEPS as f64),
        ) else {
            continue;
        };
        let Ok(steps) = nullspace_sim::step_count(duration, period, max_steps as usize) else {
            continue;
        };
        longest = longest.max(steps);
        let mut point_bytes = nullspace_sim::SimulationLog::memory_estimate(
            nq,
            nv,
            task_rows,
            steps.saturating_add(1),
        );
        if options.plots {
            // The figures and report.html (three.js inlined) of a point.
            point_bytes = point_bytes.saturating_add(PLOT_BYTES);
        }
        bytes = bytes.saturating_add(point_bytes);
    }
    let steps = longest;
    if bytes > nullspace_sim::MAX_LOG_BYTES {
        return Err(CliError::Option {
            option: "--grid",
            message: format!(
                "the grid has {size} of up to {steps} steps: their files would take about {} GiB \
                 in memory until the sweep is written, more than the {} GiB a run may use; \
                 sweep fewer points or shorter runs",
                nullspace_fmt::Significant(bytes as f64 / f64::from(1u32 << 30), 3),
                nullspace_sim::MAX_LOG_BYTES >> 30
            ),
        });
    }
    Ok(())
}

/// `nullspace sweep`: run every point, write the folder, print where and how fast.
pub fn sweep(options: &SweepOptions) -> Result<String, CliError> {
    let axes = nullspace_scenario::sweep::parse_grid(&options.grid).map_err(grid_error)?;
    let count = point_count(&axes);
    check_size(options, &axes, count)?;
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let jobs = match options.jobs {
        Some(0) => {
            return Err(CliError::Option {
                option: "--jobs",
                message: "is 0; give at least one thread".into(),
            });
        }
        // More threads than cores only share the cores (and their memory).
        Some(n) if n > cores => {
            eprintln!("note: --jobs {n} is more than the {cores} cores here; using {cores}");
            cores
        }
        Some(n) => n,
        None => cores,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| CliError::Option {
            option: "--jobs",
            message: e.to_string(),
        })?;
    let grid = points(&axes);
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
                return Err(CliError::Sweep {
                    point: i,
                    values: point_values(&axes, &grid[i]),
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
    let table = csv(
        &axes,
        done.iter().map(|p| (p.values.as_slice(), &p.summary)),
    );
    files.push(("sweep.csv".into(), table.into_bytes()));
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

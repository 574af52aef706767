//! `nullspace bench`: how long the user's own control step takes, to pick a control rate.
//!
//! Given a scenario, the scenario's controller is built as `run` builds it, the simulation is
//! run once to record the states the controller saw and the targets it was given, and then
//! every step of that run is timed again on those states, pass after pass (a fresh controller
//! per pass, so each pass repeats the run's own commands), for about `--seconds` per solver.
//! The QP's steps are split by the report's `closed_form`: answered by the fast path or by
//! the QP method (active set by default, or Clarabel). Given a robot, forward kinematics with the Jacobian and a closed-form position
//! step are timed at a seeded set of random configurations within the limits.
//!
//! Timing uses [`std::time::Instant`] around each call; the figures are reported, never
//! checked against anything.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Translation3};
use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{KinematicModel, Robot};
use nullspace_objectives::tasks::TaskTarget;
use nullspace_solvers::PseudoInverse;
use serde_json::{Value, json};

use crate::CliError;
use crate::scenario::{Scenario, SolverKind};

/// Options of `nullspace bench`.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// A scenario file, a `robot.toml` manifest or a URDF.
    pub target: PathBuf,
    /// Base link of a robot (as for `inspect`).
    pub base: Option<String>,
    /// Tip link of a robot (as for `inspect`).
    pub tip: Option<String>,
    /// `--set` overrides of a scenario.
    pub sets: Vec<String>,
    /// About how long each solver (scenario) or case (robot) is timed, in seconds.
    pub seconds: f64,
    /// Print one JSON object instead of the table.
    pub json: bool,
}

/// Configurations a robot is timed at (seeded, the same on every run).
pub const ROBOT_STATES: usize = 1000;
const SEED: u64 = 0x6e75_6c6c_7370_6163;

/// The longest `--seconds` a case may be timed for.
pub const MAX_SECONDS: f64 = 3600.0;

/// The timing figures of one case, in microseconds.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// What was timed.
    pub name: String,
    /// Timed calls.
    pub count: usize,
    /// Median, 99th percentile and largest time (`None` without samples).
    pub stats: Option<(f64, f64, f64)>,
}

impl Case {
    fn new(name: impl Into<String>, mut samples: Vec<f64>) -> Self {
        samples.sort_by(f64::total_cmp);
        let n = samples.len();
        let stats = (n > 0).then(|| {
            let median = samples[(n - 1) / 2];
            let p99 = samples[((0.99 * n as f64).ceil() as usize).clamp(1, n) - 1];
            (median, p99, samples[n - 1])
        });
        Case {
            name: name.into(),
            count: n,
            stats,
        }
    }

    fn json(&self) -> Value {
        let (median, p99, max) = match self.stats {
            Some((a, b, c)) => (json!(a), json!(b), json!(c)),
            None => (Value::Null, Value::Null, Value::Null),
        };
        json!({"name": self.name, "count": self.count, "median_us": median, "p99_us": p99, "max_us": max})
    }
}

fn failed(e: impl std::fmt::Display) -> CliError {
    CliError::Bench(e.to_string())
}

/// Whether `path` is a scenario (a TOML file naming a `robot`) rather than a robot.
fn is_scenario(path: &Path) -> Result<bool, CliError> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
    {
        return Ok(false);
    }
    let text =
        nullspace_kinematics::read_text(path, nullspace_kinematics::MAX_TEXT_BYTES, "a scenario")
            .map_err(nullspace_kinematics::KinematicsError::from)?;
    Ok(toml::from_str::<toml::Table>(&text).is_ok_and(|t| t.contains_key("robot")))
}

/// `nullspace bench`: the table, or one JSON object with `--json`.
pub fn bench(options: &BenchOptions) -> Result<String, CliError> {
    if !(options.seconds > 0.0 && options.seconds <= MAX_SECONDS) {
        return Err(CliError::Option {
            option: "--seconds",
            message: format!(
                "is {}; give a positive number of seconds, at most {MAX_SECONDS} (an hour per case)",
                nullspace_fmt::Number(options.seconds)
            ),
        });
    }
    let budget = Duration::from_secs_f64(options.seconds);
    let (header, cases) = if is_scenario(&options.target)? {
        if options.base.is_some() || options.tip.is_some() {
            return Err(CliError::Option {
                option: "--base/--tip",
                message: "are for a robot; a scenario names its own links".into(),
            });
        }
        bench_scenario(&options.target, &options.sets, budget)?
    } else {
        if !options.sets.is_empty() {
            return Err(CliError::Option {
                option: "--set",
                message: "is for a scenario, not a robot".into(),
            });
        }
        let robot = crate::commands::inspect::robot(
            &options.target,
            options.base.as_deref(),
            options.tip.as_deref(),
        )?;
        crate::warnings::print(&robot);
        bench_robot(robot, budget)?
    };
    let build = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    let mut header = header;
    header["target"] = json!(options.target.display().to_string());
    if options.json {
        let mut value = header;
        value["build"] = json!(build);
        value["seconds"] = json!(options.seconds);
        value["cases"] = cases.iter().map(Case::json).collect();
        return Ok(format!(
            "{}\n",
            serde_json::to_string_pretty(&value).unwrap_or_default()
        ));
    }
    Ok(table(&header, &cases, build))
}

fn table(header: &Value, cases: &[Case], build: &str) -> String {
    let mut out = format!(
        "bench {} ({} `{}`, {}), {build} build\n",
        header["target"].as_str().unwrap_or_default(),
        header["kind"].as_str().unwrap_or_default(),
        header["name"].as_str().unwrap_or_default(),
        header["states"].as_str().unwrap_or_default(),
    );
    if build == "debug" {
        out += "  (a debug build is far slower: time with `cargo run --release -p nullspace-cli -- bench ...`)\n";
    }
    out += &format!(
        "  {:<32} {:>9} {:>11} {:>11} {:>11}\n",
        "case", "count", "median us", "p99 us", "max us"
    );
    for case in cases {
        let cells = match case.stats {
            Some((m, p, x)) => [m, p, x].map(|v| format!("{v:.2}")),
            None => ["—", "—", "—"].map(String::from),
        };
        out += &format!(
            "  {:<32} {:>9} {:>11} {:>11} {:>11}\n",
            case.name, case.count, cells[0], cells[1], cells[2]
        );
    }
    if let Some(period) = header["period_us"].as_f64() {
        let worst = cases
            .iter()
            .filter_map(|c| c.stats.map(|s| s.1))
            .fold(0.0, f64::max);
        out += &format!(
            "  T0 = {} us: the slowest p99 is {}% of the period\n",
            nullspace_fmt::Fixed(period, 0),
            nullspace_fmt::Fixed(100.0 * worst / period, 2)
        );
    }
    out
}

/// The scenario's steps, timed along its own run, once per solver.
fn bench_scenario(
    path: &Path,
    sets: &[String],
    budget: Duration,
) -> Result<(Value, Vec<Case>), CliError> {
    let mut cases = Vec::new();
    let mut header = json!({"kind": "scenario"});
    for solver in [SolverKind::PseudoInverse, SolverKind::Qp] {
        let mut sets = sets.to_vec();
        sets.push(format!("solver={:?}", solver.name()));
        let scenario = Scenario::load(path, &sets)?;
        crate::warnings::print(&scenario.robot);
        let (summary, log) = scenario.run(|_, _| {})?;
        let (mut controller, trajectories) = scenario.simulation()?.into_parts();
        let period = scenario.spec.period;
        let sample = |t: f64| -> Result<Vec<Isometry3<f64>>, CliError> {
            trajectories
                .iter()
                .map(|tr| match tr {
                    Some(tr) => tr.sample(t).map_err(failed),
                    None => Ok(Isometry3::identity()),
                })
                .collect()
        };
        let mut targets = Vec::with_capacity(log.rows());
        for k in 0..log.rows() {
            let (now, next) = (sample(k as f64 * period)?, sample((k + 1) as f64 * period)?);
            let step: Vec<TaskTarget> = now
                .into_iter()
                .zip(next)
                .map(|(now, next)| TaskTarget { now, next })
                .collect();
            targets.push(step);
        }
        let states: Vec<&[f64]> = (0..log.rows()).map(|k| log.measured_q_row(k)).collect();
        let (mut fast, mut slow) = (Vec::new(), Vec::new());
        let started = Instant::now();
        let mut passes = 0;
        while passes == 0 || started.elapsed() < budget {
            if passes > 0 {
                controller = scenario.simulation()?.into_parts().0;
            }
            for (q, target) in states.iter().zip(&targets) {
                let t = Instant::now();
                let out = controller.step_tasks(q, None, target).map_err(failed)?;
                let us = t.elapsed().as_secs_f64() * 1e6;
                if out.report.closed_form && out.fallback.is_none() {
                    fast.push(us);
                } else {
                    slow.push(us);
                }
            }
            passes += 1;
        }
        header["name"] = json!(summary.scenario);
        header["period_us"] = json!(period * 1e6);
        header["states"] = json!(format!(
            "{} steps of its own run, T0 = {} s",
            log.rows(),
            nullspace_fmt::Number(period)
        ));
        match solver {
            SolverKind::PseudoInverse => {
                fast.extend(slow);
                cases.push(Case::new(solver.name(), fast));
            }
            SolverKind::Qp => {
                let all = fast.iter().chain(&slow).copied().collect();
                cases.push(Case::new("qp (every step)", all));
                cases.push(Case::new("qp: fast path (closed form)", fast));
                cases.push(Case::new("qp: QP (a limit active)", slow));
            }
        }
    }
    Ok((header, cases))
}

/// A splitmix64 stream: seeded, portable, enough for spreading configurations.
struct Stream(u64);

impl Stream {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `ROBOT_STATES` configurations, each coordinate uniform within its limits (within
/// `[-pi, pi]` where a side is unlimited).
pub fn random_states(robot: &dyn KinematicModel) -> Vec<Vec<f64>> {
    let limits = robot.limits();
    let mut stream = Stream(SEED);
    (0..ROBOT_STATES)
        .map(|_| {
            (0..robot.nq())
                .map(|i| {
                    let lo = limits.position_lower[i];
                    let hi = limits.position_upper[i];
                    let (lo, hi) = match (lo.is_finite(), hi.is_finite()) {
                        (true, true) => (lo, hi),
                        (true, false) => (lo, lo + std::f64::consts::TAU),
                        (false, true) => (hi - std::f64::consts::TAU, hi),
                        (false, false) => (-std::f64::consts::PI, std::f64::consts::PI),
                    };
                    lo + (hi - lo) * stream.unit()
                })
                .collect()
        })
        .collect()
}

/// Repeats `call` over every state until `budget` is spent (one pass at least).
fn time_passes(
    states: usize,
    budget: Duration,
    mut call: impl FnMut(usize) -> Result<(), CliError>,
) -> Result<Vec<f64>, CliError> {
    let mut samples = Vec::new();
    let started = Instant::now();
    while samples.is_empty() || started.elapsed() < budget {
        for i in 0..states {
            let t = Instant::now();
            call(i)?;
            samples.push(t.elapsed().as_secs_f64() * 1e6);
        }
    }
    Ok(samples)
}

/// FK with the Jacobian, and a closed-form position step, at random configurations.
fn bench_robot(robot: Robot, budget: Duration) -> Result<(Value, Vec<Case>), CliError> {
    let robot = Arc::new(robot);
    let states = random_states(robot.as_ref());
    let mut data = robot.new_data();
    let fk = time_passes(states.len(), budget, |i| {
        robot.compute(&states[i], &mut data).map_err(CliError::from)
    })?;
    // Targets 1 cm beside the tool (then 1.1 cm), computed outside the timing.
    let mut targets = Vec::with_capacity(states.len());
    for q in &states {
        robot.compute(q, &mut data)?;
        let tool = *data.tool();
        let beside = |d: f64| Translation3::new(d, 0.0, 0.0) * tool;
        targets.push((beside(0.01), beside(0.011)));
    }
    let task = Task::new(TaskKind::Position, &[0.9, 0.9, 0.9]).map_err(failed)?;
    let model: Arc<dyn KinematicModel> = robot.clone();
    let solver = Box::new(PseudoInverse::default());
    let mut controller = TrackingController::new(model, task, 0.01, solver).map_err(failed)?;
    let step = time_passes(states.len(), budget, |i| {
        let (now, next) = &targets[i];
        controller
            .step(&states[i], None, now, next)
            .map(|_| ())
            .map_err(failed)
    })?;
    let header = json!({
        "kind": "robot",
        "name": robot.name(),
        "states": format!("{} random configurations within the limits, seeded", states.len()),
    });
    Ok((
        header,
        vec![
            Case::new("fk + jacobian", fk),
            Case::new("position step (pseudo-inverse)", step),
        ],
    ))
}

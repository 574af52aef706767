//! `nullspace run`: one scenario, one solver, one plant; `summary.json` and `trajectory.csv`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nullspace_kinematics::Robot;
use nullspace_objectives::Obstacle;
use nullspace_sim::{Metrics, PlantKind, SimulationLog, TaskMetrics};

use crate::scenario::Scenario;
use crate::{CliError, output};
use nullspace_fmt::{Fixed, Number, Significant};

/// An error figure with three significant digits, in scientific form below 1e-3 (`4.42e-6`),
/// so that a small error reads as what it is rather than as `0.0000`.
struct Small(f64);

impl std::fmt::Display for Small {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x != 0.0 && x.is_finite() && x.abs() < 1e-3 {
            write!(f, "{x:.2e}")
        } else {
            write!(f, "{}", Significant(x, 3))
        }
    }
}

/// Options of `nullspace run`.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Output folder (default `out/<scenario name>`).
    pub out: Option<PathBuf>,
    /// Solver override.
    pub solver: Option<String>,
    /// Plant override.
    pub plant: Option<String>,
    /// `--set KEY=VALUE` overrides.
    pub sets: Vec<String>,
    /// Skip figures and report.html (`--no-plots`).
    pub no_plots: bool,
}

pub use nullspace_scenario::Summary;

/// The result of a run, before or after it is written.
pub struct RunResult {
    /// The summary.
    pub summary: Summary,
    /// The log.
    pub log: SimulationLog,
    /// The robot.
    pub robot: Arc<Robot>,
    /// The scenario's obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The scenario file's text after overrides are noted.
    pub scenario_text: String,
    /// The safety distance of `[limits.self-collision-damper]`, or the default guard's.
    pub self_safety_distance: Option<f64>,
    /// The safety distance of `[limits.collision-damper]`, when the scenario has one.
    pub safety_distance: Option<f64>,
}

/// Runs a scenario in memory.
pub fn simulate(options: &RunOptions) -> Result<RunResult, CliError> {
    let mut sets = options.sets.clone();
    if let Some(solver) = &options.solver {
        if nullspace_scenario::SolverKind::from_name(solver).is_none() {
            return Err(CliError::Option {
                option: "--solver",
                message: format!(
                    "`{solver}` is not a solver (known: {})",
                    nullspace_scenario::SolverKind::NAMES
                ),
            });
        }
        sets.push(format!("solver={solver:?}"));
    }
    if let Some(plant) = &options.plant {
        PlantKind::from_name(plant).map_err(|e| CliError::Option {
            option: "--plant",
            message: e.to_string(),
        })?;
        sets.push(format!("plant={plant:?}"));
    }
    let scenario = Scenario::load(&options.scenario, &sets)?;
    crate::warnings::print(&scenario.robot);
    let (summary, log) = scenario.run(progress_bar())?;
    Ok(result(&scenario, &sets, summary, log))
}

/// A run's result: its summary and log with the scenario's robot, obstacles and text (the file
/// with the overrides noted at its end).
pub fn result(
    scenario: &Scenario,
    sets: &[String],
    summary: Summary,
    log: SimulationLog,
) -> RunResult {
    let mut scenario_text = scenario.text().to_string();
    for assignment in sets {
        scenario_text.push_str(&format!("\n# --set {assignment}"));
    }
    RunResult {
        summary,
        log,
        robot: scenario.robot.clone(),
        obstacles: scenario.obstacles(),
        scenario_text,
        // The scenario's damper, or the guard a robot with self-collision gets by default.
        self_safety_distance: match &scenario.spec.limits.self_collision_damper {
            Some(config) => config.enabled.then_some(config.safety_distance),
            None => nullspace_kinematics::KinematicModel::self_collision(scenario.robot.as_ref())
                .map(|_| nullspace_objectives::DEFAULT_SELF_COLLISION_DISTANCES.safety),
        },
        safety_distance: scenario
            .spec
            .limits
            .collision_damper
            .as_ref()
            .map(|config| config.safety_distance),
    }
}

/// A progress callback that shows a bar (on a terminal only) once a run has taken a second.
fn progress_bar() -> impl FnMut(usize, usize) {
    let started = std::time::Instant::now();
    let mut bar: Option<indicatif::ProgressBar> = None;
    move |k, steps| {
        if bar.is_none() && started.elapsed().as_secs_f64() > 1.0 && k < steps {
            let b = indicatif::ProgressBar::new(steps as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {eta} left")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            bar = Some(b);
        }
        if let Some(b) = &bar {
            b.set_position(k as u64);
            if k >= steps {
                b.finish_and_clear();
            }
        }
    }
}

/// The files of one run, `summary.json` and `trajectory.csv`, under folder `prefix`.
pub fn files(result: &RunResult, prefix: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut json = serde_json::to_vec_pretty(&result.summary).expect("summary serialises");
    json.push(b'\n');
    let mut csv = Vec::new();
    result
        .log
        .write_csv(&mut csv)
        .expect("writing to memory cannot fail");
    vec![
        (prefix.join("summary.json"), json),
        (prefix.join("trajectory.csv"), csv),
    ]
}

/// Writes `summary.json` and `trajectory.csv` into `dir`, all or nothing.
pub fn write(result: &RunResult, dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    output::write_all(dir, &files(result, Path::new("")))
}

/// `nullspace run`: simulate, write, print the human summary.
pub fn run(options: &RunOptions) -> Result<String, CliError> {
    let result = simulate(options)?;
    let dir = options
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&result.summary.scenario));
    let mut all = files(&result, Path::new(""));
    if !options.no_plots {
        let title = format!("{} — {}", result.summary.scenario, result.summary.solver);
        all.extend(crate::commands::report::files(
            &title,
            &[(result.summary.solver.as_str(), &result)],
            Path::new(""),
        )?);
    }
    let written = output::write_all(&dir, &all)?;
    let mut text = human_summary(&result.summary);
    let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    text.push_str(&format!("wrote {}\n", names.join(", ")));
    Ok(text)
}

fn settled(stats: &nullspace_sim::ErrorStats, unit: &str) -> String {
    match stats.max_after_settling {
        Some(max) => format!(
            "max after {} s {} {unit}",
            Fixed(stats.settle_time, 1),
            Small(max)
        ),
        None => format!(
            "(run shorter than the {} s settling time)",
            Fixed(stats.settle_time, 1)
        ),
    }
}

/// The tasks of a stack by priority (then name), as `summary.json`'s `tasks` holds them;
/// empty for the one tool task of `[task]`.
pub fn tasks_by_priority(m: &Metrics) -> Vec<(&str, &TaskMetrics)> {
    let mut tasks: Vec<(&str, &TaskMetrics)> = m
        .tasks
        .iter()
        .flatten()
        .map(|(name, task)| (name.as_str(), task))
        .collect();
    tasks.sort_by_key(|(name, task)| (task.priority, *name));
    tasks
}

/// One line per task of a stack, in priority order: its error norm (max, final, max after
/// settling, in its units) and the share of steps on which it was met.
fn task_lines(m: &Metrics) -> String {
    let mut out = String::new();
    for (name, task) in tasks_by_priority(m) {
        let unit = match nullspace_sim::task_error_unit(&task.kind) {
            mixed if mixed.contains(' ') => format!("({mixed})"),
            unit => unit.to_string(),
        };
        let e = &task.error;
        out += &format!(
            "  task {name:<11} priority {}, {}: error max {} {unit}   final {} {unit}   {}   met {:.0}%\n",
            task.priority,
            task.kind,
            Small(e.max),
            Small(e.r#final),
            settled(e, &unit),
            100.0 * task.met_share
        );
    }
    out
}

/// The short summary printed by `run`.
pub fn human_summary(s: &Summary) -> String {
    let m = &s.metrics;
    let e = &m.tracking_error;
    let l = &m.limits;
    let by = |map: &std::collections::BTreeMap<String, usize>| {
        if map.is_empty() {
            String::new()
        } else {
            let parts: Vec<String> = map.iter().map(|(k, v)| format!("{k} {v}")).collect();
            format!(" [{}]", parts.join(", "))
        }
    };
    // A stack says so, with its tasks' kinds and levels; a single task its kind.
    let task = match &m.tasks {
        Some(tasks) if tasks.len() > 1 => {
            let levels = tasks.values().map(|t| t.priority).max().unwrap_or(1);
            let kinds: Vec<String> = tasks_by_priority(m)
                .into_iter()
                .map(|(name, t)| format!("{name} ({}, level {})", t.kind, t.priority))
                .collect();
            format!(
                "stack of {} tasks on {levels} level{}: {}",
                tasks.len(),
                if levels == 1 { "" } else { "s" },
                kinds.join(", ")
            )
        }
        _ => format!("{} task", s.task),
    };
    let mut out = format!(
        "{} — robot {}, solver {}, plant {}, {task}, T0 = {} s, {} steps ({} s)\n",
        s.scenario,
        s.robot,
        s.solver,
        s.plant,
        Number(s.period),
        s.steps,
        Number(s.duration)
    );
    out += &format!(
        "  tracking error   max {} m   rms {} m   final {} m   {}\n",
        Small(e.max),
        Small(e.rms),
        Small(e.r#final),
        settled(e, "m")
    );
    if let Some(o) = &m.orientation_error {
        out += &format!(
            "  orientation err  max {} rad   rms {} rad   final {} rad   {}\n",
            Small(o.max),
            Small(o.rms),
            Small(o.r#final),
            settled(o, "rad")
        );
    }
    out += &task_lines(m);
    out += &format!(
        "  position limits  {} violations, worst {}{}\n",
        l.position_violations,
        Fixed(l.max_position_violation, 4),
        by(&l.position_violations_by_coordinate)
    );
    out += &format!(
        "  velocity limits  {} violations, worst {}{}\n",
        l.velocity_violations,
        Fixed(l.max_velocity_violation, 4),
        by(&l.velocity_violations_by_input)
    );
    if let Some(clearance) = m.clearance.min {
        out += &format!(
            "  clearance        min {} m, collision rows broken on {} steps\n",
            Fixed(clearance, 4),
            m.row_violation_steps
        );
    }
    if let Some(clearance) = m.self_clearance.min {
        let pair = m
            .self_clearance
            .pair
            .as_ref()
            .map_or(String::new(), |[a, b]| format!(" ({a} / {b})"));
        out += &format!(
            "  self clearance   min {} m{pair}, {} samples in penetration\n",
            Fixed(clearance, 4),
            m.self_clearance.penetrations
        );
    }
    if let Some(wheels) = &m.wheel_speed {
        let limit = wheels
            .limit
            .map_or(String::new(), |l| format!(" (limit {} rad/s)", Number(l)));
        out += &format!(
            "  wheel speeds     max {} rad/s{limit}, {} steps over\n",
            Fixed(wheels.max, 3),
            wheels.violations
        );
    }
    if let Some(accelerations) = &m.acceleration {
        out += &acceleration_line(accelerations);
    }
    out += &smoothness_line(&m.smoothness.worst);
    out += &format!(
        "  manipulability   min {}   mean {}\n",
        Fixed(m.manipulability.min, 5),
        Fixed(m.manipulability.mean, 5)
    );
    out += &format!(
        "  solver           closed form on {:.0}% of steps, damped on {}, step bounds broken on {}\n",
        100.0 * m.closed_form_share,
        m.damped_steps,
        m.bound_violation_steps
    );
    if let Some(f) = &m.faults {
        out += &format!(
            "  faults           seed {}, {} cycles dropped, measured h off by up to {} m, plant clock {} s\n",
            f.settings.seed,
            f.dropped_cycles,
            Fixed(f.max_measurement_error, 4),
            Fixed(f.plant_duration, 3)
        );
    }
    out += &format!(
        "  step time        median {:.2} us   p99 {:.2} us   max {:.2} us\n",
        m.solve_time_us.median, m.solve_time_us.p99, m.solve_time_us.max
    );
    if m.unsolved_level_steps > 0 {
        out += &format!(
            "  UNSOLVED         a priority level had no certified optimum on {} of {} steps: the levels above it stand there\n",
            m.unsolved_level_steps,
            s.steps + 1
        );
    }
    if m.fallback_steps > 0 {
        out += &format!(
            "  FALLBACK         the solver failed on {} of {} steps: those commands are the safe fallback (the closed form scaled into the bounds, or a stop)\n",
            m.fallback_steps,
            s.steps + 1
        );
    }
    if !m.robot_moved {
        out +=
            "  MOTION           the robot never moved: every coordinate kept its initial value\n";
    }
    out
}

/// The printed summary's acceleration line: the base's inputs and every input over its limit,
/// then how close the others came to theirs (a 17-input robot stays on one line).
fn acceleration_line(
    accelerations: &std::collections::BTreeMap<String, nullspace_sim::AccelerationStats>,
) -> String {
    const BASE: [&str; 4] = ["u", "vx", "vy", "w"];
    let shown = |input: &str, a: &nullspace_sim::AccelerationStats| {
        BASE.contains(&input) || a.violations > 0
    };
    let part = |input: &str, a: &nullspace_sim::AccelerationStats| {
        format!(
            "{input} {} {} (limit {}, {} over)",
            Fixed(a.max, 3),
            input_rate_unit(input),
            Number(a.limit),
            a.violations
        )
    };
    let mut parts: Vec<String> = BASE
        .iter()
        .filter_map(|b| accelerations.get(*b).map(|a| part(b, a)))
        .collect();
    parts.extend(
        accelerations
            .iter()
            .filter(|(input, a)| !BASE.contains(&input.as_str()) && shown(input, a))
            .map(|(input, a)| part(input, a)),
    );
    let rest: Vec<(&String, f64)> = accelerations
        .iter()
        .filter(|(input, a)| !shown(input, a))
        .map(|(input, a)| (input, a.max / a.limit))
        .collect();
    let most = rest.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    match most {
        Some((input, share)) if parts.is_empty() => format!(
            "  acceleration     all {} inputs within their limits (at most {:.0}%, {input})\n",
            rest.len(),
            100.0 * share
        ),
        Some((input, share)) => format!(
            "  acceleration     max {}, and {} more within their limits (at most {:.0}%, {input})\n",
            parts.join(", "),
            rest.len(),
            100.0 * share
        ),
        None => format!("  acceleration     max {}\n", parts.join(", ")),
    }
}

/// The printed summary's smoothness line (docs/motion.md): counts with the input that has
/// most, then the worst input's acceleration, RMS jerk and roughness.
fn smoothness_line(w: &nullspace_sim::RunSmoothness) -> String {
    let count = |n: usize, what: &str, most: &Option<(String, usize)>| match most {
        Some((input, k)) if n > *k => format!("{n} {what} ({input} {k})"),
        Some((input, _)) => format!("{n} {what} ({input})"),
        None => format!("{n} {what}"),
    };
    let named =
        |figure: &nullspace_sim::Worst, unit: &dyn Fn(&str) -> String, digits: usize| match &figure
            .input
        {
            Some(input) => format!("{} {} ({input})", Fixed(figure.value, digits), unit(input)),
            None => "-".to_string(),
        };
    let acceleration = named(
        &w.max_acceleration,
        &|input| input_rate_unit(input).to_string(),
        3,
    );
    let share = w.max_acceleration_share.map_or(String::new(), |s| {
        format!(", {:.0}% of its limit at most", 100.0 * s)
    });
    let jerk = named(
        &w.rms_jerk,
        &|input| input_rate_unit(input).replace("s^2", "s^3"),
        1,
    );
    let jerk_share = w.max_jerk_share.map_or(String::new(), |s| {
        format!(", jerk max {:.0}% of its limit", 100.0 * s)
    });
    let roughness = match &w.roughness.input {
        Some(input) => format!("{} ({input})", Fixed(w.roughness.value, 3)),
        None => "-".to_string(),
    };
    format!(
        "  smoothness       {}, {}, acceleration max {acceleration}{share}, jerk rms max {jerk}{jerk_share}, roughness max {roughness}\n",
        count(w.reversals, "reversals", &w.most_reversals),
        count(w.oscillations, "oscillations", &w.most_oscillations),
    )
}

/// The unit of an input's acceleration: the base's turn rate `w` in rad/s^2, its speeds
/// `u`, `vx`, `vy` in m/s^2; a joint's rate is left unnamed (`/s^2` of its own unit).
fn input_rate_unit(input: &str) -> &'static str {
    match input {
        "u" | "vx" | "vy" => "m/s^2",
        "w" => "rad/s^2",
        _ => "/s^2",
    }
}

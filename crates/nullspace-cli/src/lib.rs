//! The `nullspace` command line as a library: argument parsing and the subcommands, so that
//! tests and other tools can call them without spawning a process.

#![warn(missing_docs)]

pub mod commands;
mod error;
pub mod output;
pub mod warnings;

/// Scenario files, now the `nullspace-scenario` library; re-exported for the CLI's callers.
pub use nullspace_scenario as scenario;

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};

pub use error::CliError;

/// Redundancy resolution for mobile manipulators: run, compare, sweep, bench, inspect and check.
#[derive(Debug, Parser)]
#[command(name = "nullspace", version, about)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// What `run` and `compare` share: the scenario, its overrides and where to write.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// Scenario file (default: robots/akasha/experiment1.toml).
    pub scenario: Option<PathBuf>,
    /// Output folder (default: `out/<scenario name>`, with `-compare` for compare).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Plant: design, euler or exact.
    #[arg(long)]
    pub plant: Option<String>,
    /// Override a scenario field by its dotted path, e.g. --set task.gains=[0.8,0.8,0.8].
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Write no figures and no report.html (batch use).
    #[arg(long)]
    pub no_plots: bool,
}

/// What `inspect` and `check` share: the robot and its chain.
#[derive(Debug, Args)]
pub struct RobotArgs {
    /// A robot.toml manifest or a bare .urdf.
    pub robot: PathBuf,
    /// Base link (bare URDF: default the root link; manifest: replaces its base link).
    #[arg(long)]
    pub base: Option<String>,
    /// Tip link (required for a bare URDF; replaces a manifest's tip link).
    #[arg(long)]
    pub tip: Option<String>,
}

impl RobotArgs {
    fn load(&self) -> Result<nullspace_kinematics::Robot, CliError> {
        let robot =
            commands::inspect::robot(&self.robot, self.base.as_deref(), self.tip.as_deref())?;
        warnings::print(&robot);
        Ok(robot)
    }
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario; write summary.json, trajectory.csv, figures and report.html
    /// (default: AKASHA experiment 1).
    Run {
        /// Scenario, overrides, output.
        #[command(flatten)]
        args: ScenarioArgs,
        /// Solver: pseudo-inverse or qp.
        #[arg(long)]
        solver: Option<String>,
    },
    /// Run a scenario once per solver; write one folder each, comparison.json, comparison.md
    /// and one report with the solvers overlaid.
    Compare {
        /// Scenario, overrides, output.
        #[command(flatten)]
        args: ScenarioArgs,
        /// Solvers, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "pseudo-inverse,qp")]
        solvers: Vec<String>,
    },
    /// Forward kinematics, Jacobian and manipulability of a robot at a configuration.
    Inspect {
        /// The robot and its chain.
        #[command(flatten)]
        robot: RobotArgs,
        /// Coordinates, comma separated (numbers or expressions such as 2*pi/3); default zeros.
        #[arg(long, allow_hyphen_values = true)]
        q: Option<String>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// The distance of every kept self-collision pair instead (with the closest points
        /// and the pair's links; the robot must have self-collision on).
        #[arg(long)]
        pairs: bool,
    },
    /// Load a robot and print its chain, coordinates, inputs, limits and collision bodies, or
    /// why it cannot load; skipped mesh shapes are warnings on standard error.
    Check {
        /// The robot and its chain.
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Write an SRDF for a robot without one, as MoveIt's setup assistant does: every pair of
    /// links with collision bodies over seeded random configurations, pairs adjacent, in
    /// collision at the default configuration, always (95% of samples) or never in collision
    /// written as <disable_collisions> with their reason; the same robot, samples and seed
    /// give the same file.
    Srdf {
        /// The robot and its chain.
        #[command(flatten)]
        robot: RobotArgs,
        /// The SRDF file to write (written whole or not at all).
        #[arg(long)]
        out: PathBuf,
        /// Configurations sampled.
        #[arg(long, default_value_t = 10_000)]
        samples: usize,
        /// Seed of the samples.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Time your own control step, to pick a control rate: median, p99 and max per case.
    ///
    /// A scenario: its controller, built as `run` builds it, is timed step by step along the
    /// scenario's own run (recorded once, then replayed for about --seconds per solver), for
    /// the pseudo-inverse and the QP; the QP's steps are split into those its closed-form fast
    /// path answered and those Clarabel solved. A robot (robot.toml or a URDF with
    /// --base/--tip): forward kinematics with the Jacobian, and a closed-form position step, at
    /// 1000 seeded random configurations within the limits.
    ///
    /// Measure a release build (`cargo run --release -p nullspace-cli -- bench ...`): a debug
    /// build is far slower (tens of times).
    Bench {
        /// A scenario file, a robot.toml manifest or a bare .urdf.
        target: PathBuf,
        /// Base link of a robot (as for inspect).
        #[arg(long)]
        base: Option<String>,
        /// Tip link of a robot (as for inspect).
        #[arg(long)]
        tip: Option<String>,
        /// Override a scenario field, as for run.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// About how long each solver (scenario) or case (robot) is timed, in seconds (at
        /// most 3600).
        #[arg(long, default_value_t = 3.0)]
        seconds: f64,
        /// Print one JSON object with the same figures.
        #[arg(long)]
        json: bool,
    },
    /// Run every combination of a grid of overrides in parallel; write one folder per point,
    /// sweep.csv, sweep.md and sweep.svg/.png.
    ///
    /// Each --grid is a --set field path and its values separated by `;` (or by commas outside
    /// brackets): --grid "task.gains=[0.8];[0.9]" --grid "period=0.05;0.1". The table has one
    /// row per point in grid order (the first key varying slowest) and is the same whatever
    /// --jobs is, its step-time column aside. A failing point fails the sweep, naming it, and
    /// writes nothing.
    Sweep {
        /// Scenario file.
        scenario: PathBuf,
        /// KEY=V1;V2;... (repeat for more keys).
        #[arg(long, value_name = "KEY=V1;V2;...", required = true)]
        grid: Vec<String>,
        /// Override a scenario field for every point, as for run.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Output folder (default: `out/<scenario name>-sweep`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Threads (default, and at most: the available cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Also write each point's figures and report.html.
        #[arg(long)]
        plots: bool,
        /// The most points the grid may have (default 1000).
        #[arg(long)]
        max_points: Option<usize>,
    },
}

/// Where `nullspace run` looks for the default scenario.
pub fn default_scenario() -> PathBuf {
    let relative = Path::new("robots/akasha/experiment1.toml");
    if relative.exists() {
        return relative.to_path_buf();
    }
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(relative)
}

/// Runs a parsed command line and returns what to print on standard output.
pub fn execute(cli: Cli) -> Result<String, CliError> {
    match cli.command {
        Command::Run { args, solver } => commands::run::run(&commands::run::RunOptions {
            scenario: args.scenario.unwrap_or_else(default_scenario),
            out: args.out,
            solver,
            plant: args.plant,
            sets: args.sets,
            no_plots: args.no_plots,
        }),
        Command::Compare { args, solvers } => {
            commands::compare::compare(&commands::compare::CompareOptions {
                scenario: args.scenario.unwrap_or_else(default_scenario),
                out: args.out,
                solvers,
                plant: args.plant,
                sets: args.sets,
                no_plots: args.no_plots,
            })
        }
        Command::Inspect {
            robot,
            q,
            json,
            pairs,
        } => {
            let robot = robot.load()?;
            let q = commands::inspect::parse_configuration(&robot, q.as_deref())?;
            if pairs {
                let value = commands::inspect::pairs_json(&robot, &q)?;
                return Ok(if json {
                    format!(
                        "{}\n",
                        serde_json::to_string_pretty(&value).unwrap_or_default()
                    )
                } else {
                    commands::inspect::pairs_text(&value)
                });
            }
            if json {
                let value = commands::inspect::inspect_json(&robot, &q)?;
                Ok(format!(
                    "{}\n",
                    serde_json::to_string_pretty(&value).unwrap_or_default()
                ))
            } else {
                commands::inspect::inspect_text(&robot, &q)
            }
        }
        Command::Check { robot } => commands::check::check_text(&robot.load()?),
        Command::Srdf {
            robot,
            out,
            samples,
            seed,
        } => commands::srdf::write_srdf(&robot.load()?, &robot.robot, &out, samples, seed),
        Command::Bench {
            target,
            base,
            tip,
            sets,
            seconds,
            json,
        } => commands::bench::bench(&commands::bench::BenchOptions {
            target,
            base,
            tip,
            sets,
            seconds,
            json,
        }),
        Command::Sweep {
            scenario,
            grid,
            sets,
            out,
            jobs,
            plots,
            max_points,
        } => commands::sweep::sweep(&commands::sweep::SweepOptions {
            scenario,
            grid,
            sets,
            out,
            jobs,
            plots,
            max_points,
        }),
    }
}

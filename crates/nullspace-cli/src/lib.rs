//! The `nullspace` command line as a library: argument parsing and the subcommands, so that
//! tests and other tools can call them without spawning a process.

#![warn(missing_docs)]

pub mod commands;
mod error;
pub mod output;
pub mod overrides;
pub mod scenario;

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};

pub use error::CliError;

/// Redundancy resolution for mobile manipulators: run, inspect and check.
#[derive(Debug, Parser)]
#[command(name = "nullspace", version, about)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario; write summary.json and trajectory.csv (default: AKASHA experiment 1).
    Run {
        /// Scenario file (default: robots/akasha/experiment1.toml).
        scenario: Option<PathBuf>,
        /// Output folder (default: `out/<scenario name>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Solver: pseudo-inverse or qp.
        #[arg(long)]
        solver: Option<String>,
        /// Plant: design, euler or exact.
        #[arg(long)]
        plant: Option<String>,
        /// Override a scenario field by its dotted path, e.g. --set task.gains=[0.8,0.8,0.8].
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Write no figures and no report.html (batch use).
        #[arg(long)]
        no_plots: bool,
    },
    /// Run a scenario once per solver; write one folder each, comparison.json and comparison.md.
    Compare {
        /// Scenario file (default: robots/akasha/experiment1.toml).
        scenario: Option<PathBuf>,
        /// Output folder (default: `out/<scenario name>-compare`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Solvers, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "pseudo-inverse,qp")]
        solvers: Vec<String>,
        /// Plant: design, euler or exact.
        #[arg(long)]
        plant: Option<String>,
        /// Override a scenario field by its dotted path, for every run.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Write no figures and no report.html (batch use).
        #[arg(long)]
        no_plots: bool,
    },
    /// Forward kinematics, Jacobian and manipulability of a robot at a configuration.
    Inspect {
        /// A robot.toml manifest or a bare .urdf.
        robot: PathBuf,
        /// Base link (bare URDF: default the root link; manifest: replaces its base link).
        #[arg(long)]
        base: Option<String>,
        /// Tip link (required for a bare URDF; replaces a manifest's tip link).
        #[arg(long)]
        tip: Option<String>,
        /// Coordinates, comma separated (numbers or expressions such as 2*pi/3); default zeros.
        #[arg(long, allow_hyphen_values = true)]
        q: Option<String>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Load a robot and print its chain, coordinates, inputs and limits, or why it cannot load.
    Check {
        /// A robot.toml manifest or a bare .urdf.
        robot: PathBuf,
        /// Base link (bare URDF: default the root link; manifest: replaces its base link).
        #[arg(long)]
        base: Option<String>,
        /// Tip link (required for a bare URDF; replaces a manifest's tip link).
        #[arg(long)]
        tip: Option<String>,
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
        Command::Run {
            scenario,
            out,
            solver,
            plant,
            sets,
            no_plots,
        } => {
            let options = commands::run::RunOptions {
                scenario: scenario.unwrap_or_else(default_scenario),
                out,
                solver,
                plant,
                sets,
                no_plots,
            };
            commands::run::run(&options)
        }
        Command::Compare {
            scenario,
            out,
            solvers,
            plant,
            sets,
            no_plots,
        } => {
            let options = commands::compare::CompareOptions {
                scenario: scenario.unwrap_or_else(default_scenario),
                out,
                solvers,
                plant,
                sets,
                no_plots,
            };
            commands::compare::compare(&options)
        }
        Command::Inspect {
            robot,
            base,
            tip,
            q,
            json,
        } => {
            let robot = commands::inspect::robot(&robot, base.as_deref(), tip.as_deref())?;
            let q = commands::inspect::parse_configuration(&robot, q.as_deref())?;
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
        Command::Check { robot, base, tip } => {
            let robot = commands::inspect::robot(&robot, base.as_deref(), tip.as_deref())?;
            Ok(commands::inspect::check_text(&robot))
        }
    }
}

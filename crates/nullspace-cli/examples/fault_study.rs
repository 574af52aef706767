//! Experiment 1's settled tracking error against measurement noise on `h` and the rate of
//! dropped control cycles, for both solvers (docs/faults.md).
//!
//! ```sh
//! cargo run --release -p nullspace-cli --example fault_study            # writes docs/figures/
//! cargo run --release -p nullspace-cli --example fault_study -- OUT_DIR
//! ```
//!
//! Every cell runs `robots/akasha/experiment1.toml` (30 s, exact plant) through the same path
//! as `nullspace run` with `--set faults.h_noise=.. --set faults.drop_rate=.. --set
//! faults.seed=..` (and `qp.time_limit=inf`, so that no cell depends on the machine's speed), reads `tracking_error.max_after_settling` from the summary, and averages
//! it over the seeds. Prints the Markdown table and writes `fault_study.md`, `.svg` and `.png`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nullspace_cli::CliError;
use nullspace_cli::commands::run::{RunOptions, simulate};
use nullspace_report::plot::{Legend, Panel, Plot2d, Series};

const NOISE_MM: [f64; 5] = [0.0, 1.0, 2.0, 5.0, 10.0];
const DROP_RATES: [f64; 4] = [0.0, 0.1, 0.2, 0.4];
const SOLVERS: [&str; 2] = ["pseudo-inverse", "qp"];
const SEEDS: [u64; 5] = [1, 2, 3, 4, 5];

fn settled_error_mm(solver: &str, noise_mm: f64, drop_rate: f64) -> Result<f64, CliError> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut total = 0.0;
    for seed in SEEDS {
        let options = RunOptions {
            scenario: root.join("robots/akasha/experiment1.toml"),
            solver: Some(solver.to_string()),
            sets: vec![
                format!("faults.seed={seed}"),
                format!("faults.h_noise={}", noise_mm / 1000.0),
                format!("faults.drop_rate={drop_rate}"),
                // No wall-clock limit: the table must not depend on the build or the machine.
                "qp.time_limit=inf".to_string(),
            ],
            no_plots: true,
            ..RunOptions::default()
        };
        let result = simulate(&options)?;
        let settled = result.summary.metrics.tracking_error.max_after_settling;
        total += settled.unwrap_or(f64::NAN) * 1000.0;
    }
    Ok(total / SEEDS.len() as f64)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/figures"));
    // errors[solver][drop][noise], mm
    let mut errors = vec![vec![vec![0.0; NOISE_MM.len()]; DROP_RATES.len()]; SOLVERS.len()];
    for (s, solver) in SOLVERS.iter().enumerate() {
        for (d, &rate) in DROP_RATES.iter().enumerate() {
            for (n, &noise) in NOISE_MM.iter().enumerate() {
                errors[s][d][n] = settled_error_mm(solver, noise, rate)?;
            }
        }
    }

    let mut table = String::from("| noise on h (mm) |");
    for solver in SOLVERS {
        for rate in DROP_RATES {
            write!(table, " {solver}, drop {rate} |")?;
        }
    }
    table.push_str("\n|---:|");
    table.push_str(&"---:|".repeat(SOLVERS.len() * DROP_RATES.len()));
    for (n, noise) in NOISE_MM.iter().enumerate() {
        write!(table, "\n| {noise} |")?;
        for per_solver in &errors {
            for per_rate in per_solver {
                write!(table, " {:.2} |", per_rate[n])?;
            }
        }
    }
    table.push('\n');
    println!("{table}");

    let top = errors
        .iter()
        .flatten()
        .flatten()
        .copied()
        .fold(0.0, f64::max);
    let panels: Vec<Panel> = SOLVERS
        .iter()
        .enumerate()
        .map(|(s, solver)| {
            let series = DROP_RATES
                .iter()
                .enumerate()
                .map(|(d, rate)| Series {
                    label: format!("{solver}, drop rate {rate}"),
                    points: NOISE_MM
                        .iter()
                        .copied()
                        .zip(errors[s][d].iter().copied())
                        .collect(),
                    color: d,
                    dashed: s == 1,
                })
                .collect();
            Panel::Flat(Plot2d {
                title: format!(
                    "{solver}: experiment 1, settled error (mean of {} seeds)",
                    SEEDS.len()
                ),
                x_label: "measurement noise on h, standard deviation per axis (mm)".into(),
                y_label: "max tracking error after settling (mm)".into(),
                series,
                legend: Legend::UpperLeft,
                markers: true,
                // Headroom above the data for the legend box.
                y_range: Some((0.0, top * 1.45)),
                ..Plot2d::default()
            })
        })
        .collect();
    let figure = nullspace_report::render_panels(
        "fault_study",
        "Experiment 1: settled error against noise and dropped cycles".into(),
        &panels,
    )?;
    std::fs::create_dir_all(&out)?;
    std::fs::write(out.join("fault_study.md"), &table)?;
    std::fs::write(out.join("fault_study.svg"), &figure.svg)?;
    std::fs::write(out.join("fault_study.png"), &figure.png)?;
    let out = out.canonicalize().unwrap_or(out);
    println!("wrote {}", out.join("fault_study.{md,svg,png}").display());
    Ok(())
}

//! The figures of a run or a comparison, built from logs: what to plot, not how.

mod accelerations;
mod joints;
mod strobe;

use nullspace_control::TaskKind;
use nullspace_sim::SimulationLog;

use crate::ReportInput;
use crate::plot::{Legend, Panel, Plot2d, Series};

/// A figure before rendering: file stem, title, the task it shows, panels.
pub struct FigureSpec {
    /// File stem (`strobe_top` gives `strobe_top.svg` and `strobe_top.png`).
    pub name: String,
    /// Caption.
    pub title: String,
    /// The stacked task a per-task figure shows (`None` for the run's figures).
    pub task: Option<String>,
    /// Panels, stacked.
    pub panels: Vec<Panel>,
}

/// Palette colour of the desired tool path (green): no run takes it.
pub(crate) const DESIRED: usize = 2;

/// Palette colour of run `r` in the stroboscopic and joint figures: blue, orange, purple,
/// brown, pink, cyan (never the desired path's green nor the red of samples beyond a limit).
pub(crate) fn run_color(r: usize) -> usize {
    const RUNS: [usize; 6] = [0, 3, 4, 5, 6, 7];
    RUNS[r % RUNS.len()]
}

/// A time series of `value(k)`; runs after the first are dashed.
fn time_series(
    log: &SimulationLog,
    run: usize,
    color: usize,
    value: impl Fn(usize) -> f64,
) -> Series {
    Series {
        label: String::new(),
        points: (0..log.rows()).map(|k| (log.time[k], value(k))).collect(),
        color,
        dashed: run > 0,
    }
}

fn labelled(mut series: Series, name: &str, run_label: &str, runs: usize) -> Series {
    series.label = if runs > 1 {
        format!("{name} ({run_label})")
    } else {
        name.to_string()
    };
    series
}

/// Every figure of `input`.
pub fn specs(input: &ReportInput<'_>) -> Vec<FigureSpec> {
    let runs = input.runs.len();
    let first = &input.runs[0].log;
    let mut figures = Vec::new();

    // 1. Stroboscopic views (the paper's Fig. 2, 6 and 7).
    figures.extend(strobe::strobe_figures(input));

    // 2. Tracking errors per axis (Fig. 3 and 8).
    let mut position = Plot2d {
        title: "Tracking error e = h_d - h".into(),
        x_label: "t [s]".into(),
        legend: Legend::Below,
        y_label: "error [m]".into(),
        ..Default::default()
    };
    let mut orientation = Plot2d {
        title: "Orientation error log(R_d R^T)".into(),
        x_label: "t [s]".into(),
        legend: Legend::Below,
        y_label: "error [rad]".into(),
        ..Default::default()
    };
    for (r, run) in input.runs.iter().enumerate() {
        for (axis, name) in ["e.x", "e.y", "e.z"].iter().enumerate() {
            position.series.push(labelled(
                time_series(run.log, r, axis, |k| run.log.error[k][axis]),
                name,
                run.label,
                runs,
            ));
            orientation.series.push(labelled(
                time_series(run.log, r, axis, |k| run.log.error[k][3 + axis]),
                ["e.rx", "e.ry", "e.rz"][axis],
                run.label,
                runs,
            ));
        }
    }
    let mut panels = vec![Panel::Flat(position)];
    if first.task == TaskKind::Pose {
        panels.push(Panel::Flat(orientation));
    }
    figures.push(FigureSpec {
        name: "tracking_errors".into(),
        task: None,
        title: "Tracking errors per axis".into(),
        panels,
    });

    // 3. Platform commands (Fig. 4), 4. arm joint rates (Fig. 5) and positions, with their
    // limits: one plot per joint.
    figures.extend(joints::joint_figures(input));
    figures.push(accelerations::acceleration_figure(input));

    // 5. Manipulability, clearance and solve time.
    let mut manipulability = Plot2d {
        title: "Manipulability sqrt(det(J J^T))".into(),
        x_label: "t [s]".into(),
        legend: Legend::Below,
        y_label: "w".into(),
        ..Default::default()
    };
    let mut clearance = Plot2d {
        title: "Clearance to obstacles".into(),
        x_label: "t [s]".into(),
        legend: Legend::Below,
        y_label: "distance [m]".into(),
        ..Default::default()
    };
    let mut timing = Plot2d {
        title: "Control step time".into(),
        x_label: "t [s]".into(),
        legend: Legend::Below,
        y_label: "time [us]".into(),
        ..Default::default()
    };
    for (r, run) in input.runs.iter().enumerate() {
        manipulability.series.push(labelled(
            time_series(run.log, r, run_color(r), |k| run.log.manipulability[k]),
            "w",
            run.label,
            runs,
        ));
        if !run.log.clearance.is_empty() {
            clearance.series.push(labelled(
                time_series(run.log, r, run_color(r), |k| run.log.clearance[k]),
                "clearance",
                run.label,
                runs,
            ));
        }
        // The self clearance (between the robot's own bodies), in colours after the runs'.
        if run.log.self_clearance.len() == run.log.rows() && run.log.rows() > 0 {
            clearance.series.push(labelled(
                time_series(run.log, r, run_color(runs + r), |k| {
                    run.log.self_clearance[k].0
                }),
                "self clearance",
                run.label,
                runs,
            ));
        }
        timing.series.push(labelled(
            time_series(run.log, r, run_color(r), |k| run.log.solve_us[k]),
            "step",
            run.label,
            runs,
        ));
    }
    let mut panels = vec![Panel::Flat(manipulability)];
    if !clearance.series.is_empty() {
        let has_self = input
            .runs
            .iter()
            .any(|run| !run.log.self_clearance.is_empty());
        let has_obstacles = input.runs.iter().any(|run| !run.log.clearance.is_empty());
        clearance.title = match (has_obstacles, has_self) {
            (true, true) => "Clearance to obstacles and self clearance".into(),
            (false, true) => "Self clearance".into(),
            _ => clearance.title,
        };
        clearance.limits.push((0.0, "contact".into()));
        if let Some(d) = input.safety_distance.filter(|_| has_obstacles) {
            clearance.limits.push((d, format!("safety distance {d} m")));
        }
        if let Some(d) = input.self_safety_distance.filter(|_| has_self) {
            clearance
                .limits
                .push((d, format!("self safety distance {d} m")));
        }
        panels.push(Panel::Flat(clearance));
    }
    figures.push(FigureSpec {
        name: "manipulability_clearance".into(),
        task: None,
        title: "Manipulability and clearance".into(),
        panels,
    });
    figures.push(FigureSpec {
        name: "solve_time".into(),
        task: None,
        title: "Control step time per step".into(),
        panels: vec![Panel::Flat(timing)],
    });
    figures.extend(crate::tasks::task_figures(input));
    figures
}

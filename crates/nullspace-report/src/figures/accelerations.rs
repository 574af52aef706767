//! `accelerations`: the commanded acceleration `(v(k) - v(k-1)) / T0` of every input against
//! its acceleration limit, one plot per input, the steps where a command reverses the one
//! before marked red (docs/motion.md): what a drive asked to follow the commands would feel.

use nullspace_sim::{LIMIT_TOLERANCE, SimulationLog, reversal_steps};

use super::joints::{Quantity, base_input_unit, limit_note, unit, window};
use super::{FigureSpec, run_color};
use crate::ReportInput;
use crate::plot::{Grid, Panel, Plot2d, Series, grid_shape};

/// The acceleration unit of an input whose rate is in `rate_unit` (`rad/s` -> `rad/s^2`).
fn acceleration_unit(rate_unit: &str) -> String {
    format!("{rate_unit}^2")
}

/// `(v_i(k) - v_i(k-1)) / T0` at every row, from rest.
fn accelerations(log: &SimulationLog, i: usize) -> Vec<(f64, f64)> {
    (0..log.rows())
        .map(|k| {
            let before = if k == 0 { 0.0 } else { log.v_row(k - 1)[i] };
            (log.time[k], (log.v_row(k)[i] - before) / log.period)
        })
        .filter(|p| p.1.is_finite())
        .collect()
}

/// The plot of input `i` over every run.
fn cell(input: &ReportInput<'_>, i: usize, rate_unit: &str) -> Plot2d {
    let model = input.model;
    let name = &model.input_names()[i];
    let velocity_limit = model.limits().velocity[i];
    let runs = input.runs.len();
    let mut plot = Plot2d {
        title: format!("{name} [{}]", acceleration_unit(rate_unit)),
        marks_label: "reversal".into(),
        ..Default::default()
    };
    let limit = input
        .runs
        .first()
        .and_then(|run| run.log.acceleration_limits.as_ref())
        .and_then(|a| a.get(i).copied())
        .unwrap_or(f64::INFINITY);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut beyond = 0;
    for (r, run) in input.runs.iter().enumerate() {
        let log = run.log;
        let points = accelerations(log, i);
        for &(_, a) in &points {
            (lo, hi) = (lo.min(a), hi.max(a));
            beyond += usize::from(a.abs() > limit * (1.0 + LIMIT_TOLERANCE));
        }
        let commands: Vec<f64> = (0..log.rows()).map(|k| log.v_row(k)[i]).collect();
        for k in reversal_steps(&commands, velocity_limit) {
            let a = (commands[k] - commands[k - 1]) / log.period;
            plot.marks.push((log.time[k], a));
        }
        plot.series.push(Series {
            label: if runs > 1 {
                run.label.to_string()
            } else {
                "acceleration".into()
            },
            points,
            color: run_color(r),
            dashed: r > 0,
        });
    }
    let bounds = [-limit, limit];
    let (range, shown) = window(lo, hi, &bounds);
    plot.y_range = Some(range);
    for (&bound, &show) in bounds.iter().zip(&shown) {
        if show {
            plot.limits.push((bound, "limit".into()));
        }
    }
    let mut note = limit_note(-limit, limit, [shown[0], shown[1]], beyond);
    if !plot.marks.is_empty() {
        note.push_str(&format!(", {} reversals", plot.marks.len()));
    }
    plot.note = note;
    plot
}

/// The `accelerations` figure: the base's inputs first, then the arm's joints.
pub(super) fn acceleration_figure(input: &ReportInput<'_>) -> FigureSpec {
    let model = input.model;
    let base = model.base_kind();
    let nvb = base.input_count();
    let n = model.nv();
    let (_, columns) = grid_shape(n);
    let cells = (0..n)
        .map(|i| {
            let rate_unit = if i < nvb {
                base_input_unit(base, i)
            } else {
                unit(input.arm.kind(i - nvb), Quantity::Rate)
            };
            let mut plot = cell(input, i, rate_unit);
            if i + columns >= n {
                plot.x_label = "t [s]".into();
            }
            plot
        })
        .collect();
    FigureSpec {
        name: "accelerations".into(),
        task: None,
        title: "Commanded accelerations".into(),
        panels: vec![Panel::Grid(Grid {
            title: "Commanded accelerations (v(k) - v(k-1)) / T0, their limits and reversals"
                .into(),
            cells,
        })],
    }
}

//! The figures of a stack of tasks: one error figure per task, its axes as separate series.

use nullspace_sim::{SimulationLog, task_axis_unit};

use crate::ReportInput;
use crate::figures::FigureSpec;
use crate::plot::{Legend, Panel, Plot2d, Series};

/// The indices of a log's tasks by priority, then name (the order of the printed summary and
/// of the comparison table).
fn by_priority(log: &SimulationLog) -> Vec<usize> {
    let mut order: Vec<usize> = (0..log.tasks.len()).collect();
    order.sort_by(|&a, &b| {
        let (a, b) = (&log.tasks[a], &log.tasks[b]);
        (a.priority, &a.name).cmp(&(b.priority, &b.name))
    });
    order
}

/// A file stem for task `name`: `task_<name>_error`, with every character but ASCII letters,
/// digits, `-` and `_` replaced by `_`, and a number appended should two names meet.
fn stem(name: &str, taken: &[String]) -> String {
    let safe: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let mut stem = format!("task_{safe}_error");
    let mut n = 2;
    while taken.contains(&stem) {
        stem = format!("task_{safe}_{n}_error");
        n += 1;
    }
    stem
}

/// One figure per task of a stack (none for the one tool task of `[task]`): its error
/// `e = h_d - h` per axis over time, one panel per unit (a pose has a panel in m and one in
/// rad), every run overlaid (runs after the first dashed).
pub fn task_figures(input: &ReportInput<'_>) -> Vec<FigureSpec> {
    let first = input.runs[0].log;
    let runs = input.runs.len();
    let mut taken: Vec<String> = Vec::new();
    let mut figures = Vec::new();
    for i in by_priority(first) {
        let task = &first.tasks[i];
        let mut units: Vec<&'static str> = Vec::new();
        for axis in &task.axes {
            let unit = task_axis_unit(&task.kind, axis);
            if !units.contains(&unit) {
                units.push(unit);
            }
        }
        let heading = format!(
            "Task {} (priority {}, {})",
            task.name, task.priority, task.kind
        );
        let panels = units
            .iter()
            .map(|&unit| {
                let mut plot = Plot2d {
                    title: panel_title(&heading, &task.kind, unit, units.len()),
                    x_label: "t [s]".into(),
                    y_label: format!("error [{unit}]"),
                    dashed_legend: true,
                    ..Default::default()
                };
                for (r, run) in input.runs.iter().enumerate() {
                    // The same task in every run (one scenario); skip a run that lacks it.
                    let Some(j) = run.log.tasks.iter().position(|t| t.name == task.name) else {
                        continue;
                    };
                    let axes = run.log.tasks[j].axes.iter().enumerate();
                    let in_panel =
                        axes.filter(|(_, axis)| task_axis_unit(&task.kind, axis) == unit);
                    for (c, (a, axis)) in in_panel.enumerate() {
                        let label = if runs > 1 {
                            format!("e.{}.{axis} ({})", task.name, run.label)
                        } else {
                            format!("e.{}.{axis}", task.name)
                        };
                        plot.series.push(Series {
                            label,
                            points: (0..run.log.rows())
                                .map(|k| (run.log.time[k], run.log.task_error(k, j)[a]))
                                .collect(),
                            // One axis: a colour per run; several: a colour per axis, the
                            // same for `x` and `rx` as in `tracking_errors`.
                            color: if task.axes.len() == 1 {
                                crate::figures::run_color(r)
                            } else {
                                c
                            },
                            dashed: r > 0,
                        });
                    }
                }
                place_legend(&mut plot);
                Panel::Flat(plot)
            })
            .collect();
        let name = stem(&task.name, &taken);
        taken.push(name.clone());
        figures.push(FigureSpec {
            name,
            title: format!("{heading}: error per axis"),
            task: Some(task.name.clone()),
            panels,
        });
    }
    figures
}

/// A panel's title: the task, and which error it shows when a pose splits into a panel in m
/// and one in rad.
fn panel_title(heading: &str, kind: &str, unit: &str, panels: usize) -> String {
    match (panels, unit) {
        (1, _) => format!("{heading}: error h_d - h"),
        (_, "m") => format!("{heading}: position error p_d - p"),
        (_, "rad") if kind != "posture" => {
            format!("{heading}: orientation error log(R_d R^T)")
        }
        _ => format!("{heading}: error h_d - h ({unit})"),
    }
}

/// Plot area of a panel in pixels, roughly (960 x 420 less the caption, tick labels, margins).
const PLOT_PIXELS: (f64, f64) = (880.0, 330.0);

/// Puts the legend where no line runs: upper right, else lower right, else upper right with
/// headroom added above the data for it. The legend's size is estimated from its entries (DejaVu
/// Sans at 12 px: about 6 px per character and 16 px per line).
fn place_legend(plot: &mut Plot2d) {
    let points = || plot.series.iter().flat_map(|s| s.points.iter().copied());
    let finite = |v: &f64| v.is_finite();
    let (x0, x1) = bounds(points().map(|p| p.0).filter(finite));
    let (lo, hi) = bounds(points().map(|p| p.1).filter(finite));
    let pad = ((hi - lo) * 0.05).max(1e-9);
    let (y0, y1) = (lo - pad, hi + pad);
    let longest = plot
        .series
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    let width = ((6 * longest + 50) as f64 / PLOT_PIXELS.0).min(1.0);
    let height = ((16 * plot.series.len() + 24) as f64 / PLOT_PIXELS.1).min(0.8);
    let from = x1 - width * (x1 - x0);
    let free = |bottom: f64, top: f64| !points().any(|(x, y)| x >= from && y >= bottom && y <= top);
    let band = height * (y1 - y0);
    if free(y1 - band, y1) {
        plot.legend = Legend::UpperRight;
    } else if free(y0, y0 + band) {
        plot.legend = Legend::LowerRight;
    } else {
        plot.legend = Legend::UpperRight;
        plot.y_range = Some((y0, y0 + (y1 - y0) / (1.0 - height)));
    }
}

/// Smallest and largest value (`(-1, 1)` without any).
fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo.is_finite() {
        (lo, hi)
    } else {
        (-1.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::stem;

    #[test]
    fn stems_are_file_names_and_distinct() {
        assert_eq!(stem("tool", &[]), "task_tool_error");
        assert_eq!(stem("left arm/tip", &[]), "task_left_arm_tip_error");
        let taken = vec!["task_a_b_error".to_string()];
        assert_eq!(stem("a b", &taken), "task_a_b_2_error");
    }
}

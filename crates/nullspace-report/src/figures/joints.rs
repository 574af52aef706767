//! Platform commands, arm joint rates and positions as small multiples: one plot per joint in
//! its own unit (m and m/s for prismatic joints, rad and rad/s for revolute ones), its own
//! limits drawn on it, samples beyond a limit marked red, one legend row for all.

use nullspace_kinematics::{BaseKind, JointKind};
use nullspace_sim::{LIMIT_TOLERANCE, SimulationLog};

use super::{FigureSpec, run_color};
use crate::ReportInput;
use crate::plot::{Grid, Panel, Plot2d, Series, grid_shape};

/// What a joint figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Quantity {
    /// Joint positions.
    Position,
    /// Joint rates (velocity commands).
    Rate,
}

/// The unit of `quantity` for a joint of `kind`: `rad`, `rad/s`, `m`, `m/s`.
pub(crate) fn unit(kind: JointKind, quantity: Quantity) -> &'static str {
    match (kind, quantity) {
        (JointKind::Revolute, Quantity::Position) => "rad",
        (JointKind::Revolute, Quantity::Rate) => "rad/s",
        (JointKind::Prismatic, Quantity::Position) => "m",
        (JointKind::Prismatic, Quantity::Rate) => "m/s",
    }
}

/// The unit of base input `input` of a `base`: the turn rate is the last input (rad/s), the
/// others are speeds (m/s).
pub(crate) fn base_input_unit(base: BaseKind, input: usize) -> &'static str {
    if input + 1 == base.input_count() {
        "rad/s"
    } else {
        "m/s"
    }
}

/// One plot of the grid: a coordinate or an input, its unit and limits.
struct Channel {
    name: String,
    unit: &'static str,
    /// Lower and upper limit (infinite: none).
    lower: f64,
    upper: f64,
    /// Where its samples come from.
    source: Source,
}

/// The log values a channel plots.
#[derive(Clone, Copy)]
enum Source {
    /// `q_i`.
    Position(usize),
    /// `v_i`.
    Command(usize),
    /// The left (false) or right (true) wheel speed of a differential drive.
    Wheel(bool),
}

/// Limits farther than this from zero are not limits worth drawing (URDF placeholders).
const UNLIMITED: f64 = 1e6;
/// A limit is drawn when the data keep at least this share of the axis with it.
const DATA_SHARE: f64 = 0.25;
/// The smallest window in the joint's unit (rad, m, rad/s, m/s): a joint that barely moves
/// reads as flat, not as rounding noise blown up.
const MIN_WINDOW: f64 = 0.02;

/// The y window of data spanning `lo..hi` with `bounds`: each bound is taken in (nearest
/// first) while the data keep a quarter of the axis; says which bounds are shown.
pub(crate) fn window(lo: f64, hi: f64, bounds: &[f64]) -> ((f64, f64), Vec<bool>) {
    let (mut a, mut b) = if lo.is_finite() && hi.is_finite() && lo <= hi {
        (lo, hi)
    } else {
        (-1.0, 1.0)
    };
    let data = (b - a).max(MIN_WINDOW);
    let mut order: Vec<usize> = (0..bounds.len())
        .filter(|&i| bounds[i].is_finite() && bounds[i].abs() < UNLIMITED)
        .collect();
    let distance = |v: f64| (a - v).max(v - b).max(0.0);
    order.sort_by(|&i, &j| distance(bounds[i]).total_cmp(&distance(bounds[j])));
    let mut shown = vec![false; bounds.len()];
    for i in order {
        let (na, nb) = (a.min(bounds[i]), b.max(bounds[i]));
        if data >= DATA_SHARE * (nb - na) {
            (a, b) = (na, nb);
            shown[i] = true;
        }
    }
    let centre = 0.5 * (a + b);
    let half = 0.5 * (b - a).max(data) * 1.08;
    ((centre - half, centre + half), shown)
}

/// A limit's value with three significant digits, trailing zeros dropped (an exponent for
/// magnitudes a plot's note cannot spell out).
fn short(v: f64) -> String {
    if v != 0.0 && !(1e-9..1e9).contains(&v.abs()) {
        return nullspace_fmt::Significant(v, 3).to_string();
    }
    let digits = (2 - v.abs().max(1e-12).log10().floor() as i32).clamp(0, 9) as usize;
    let text = format!("{v:.digits$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if text == "-0" { "0".into() } else { text }
}

/// The grey line under a plot's title: its limits (those off the plot's scale said so), and
/// how many samples lie beyond them.
pub(super) fn limit_note(lower: f64, upper: f64, shown: [bool; 2], beyond: usize) -> String {
    // A bound too far out to draw is still a limit once samples lie beyond it.
    let usable = |b: f64| b.is_finite() && (b.abs() < UNLIMITED || beyond > 0);
    let said = |v: f64, show: bool| {
        if show {
            short(v)
        } else {
            format!("{} off scale", short(v))
        }
    };
    let symmetric = (lower + upper).abs() <= 1e-12 * upper.abs() && shown[0] == shown[1];
    let mut note = match (usable(lower), usable(upper)) {
        (false, false) => "no limit".to_string(),
        (true, true) if symmetric => format!("limit \u{b1}{}", said(upper, shown[1])),
        (true, true) => format!(
            "limits {} / {}",
            said(lower, shown[0]),
            said(upper, shown[1])
        ),
        (true, false) => format!("lower limit {}", said(lower, shown[0])),
        (false, true) => format!("upper limit {}", said(upper, shown[1])),
    };
    if beyond > 0 {
        note.push_str(&format!(", {beyond} samples beyond"));
    }
    note
}

/// The plot of `channel` over every run.
fn cell(input: &ReportInput<'_>, channel: &Channel, quantity: &str) -> Plot2d {
    let runs = input.runs.len();
    let value = |log: &SimulationLog, k: usize| match channel.source {
        Source::Position(i) => log.q_row(k)[i],
        Source::Command(i) => log.v_row(k)[i],
        Source::Wheel(right) => log.wheels.as_ref().map_or(f64::NAN, |drive| {
            let (l, r) = log.wheel_speeds(drive, k);
            if right { r } else { l }
        }),
    };
    let mut plot = Plot2d {
        title: format!("{} [{}]", channel.name, channel.unit),
        marks_label: "beyond its limit".into(),
        ..Default::default()
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (r, run) in input.runs.iter().enumerate() {
        let log = run.log;
        let points: Vec<(f64, f64)> = (0..log.rows())
            .map(|k| (log.time[k], value(log, k)))
            .filter(|p| p.1.is_finite())
            .collect();
        for &(t, v) in &points {
            (lo, hi) = (lo.min(v), hi.max(v));
            if v < channel.lower - LIMIT_TOLERANCE || v > channel.upper + LIMIT_TOLERANCE {
                plot.marks.push((t, v));
            }
        }
        plot.series.push(Series {
            label: if runs > 1 {
                run.label.to_string()
            } else {
                quantity.to_string()
            },
            points,
            color: run_color(r),
            dashed: r > 0,
        });
    }
    let bounds = [channel.lower, channel.upper];
    let (range, shown) = window(lo, hi, &bounds);
    plot.y_range = Some(range);
    for (&bound, &show) in bounds.iter().zip(&shown) {
        if show {
            plot.limits.push((bound, "limit".into()));
        }
    }
    plot.note = limit_note(
        channel.lower,
        channel.upper,
        [shown[0], shown[1]],
        plot.marks.len(),
    );
    plot
}

/// A grid of `channels`, `t [s]` under the bottom plot of each column.
fn grid(input: &ReportInput<'_>, title: &str, channels: &[Channel], quantity: &str) -> Grid {
    let (_, columns) = grid_shape(channels.len());
    let n = channels.len();
    let cells = channels
        .iter()
        .enumerate()
        .map(|(i, channel)| {
            let mut plot = cell(input, channel, quantity);
            if i + columns >= n {
                plot.x_label = "t [s]".into();
            }
            plot
        })
        .collect();
    Grid {
        title: title.into(),
        cells,
    }
}

/// `platform_commands` (mobile bases only), `joint_rates` and `joint_positions`.
pub(super) fn joint_figures(input: &ReportInput<'_>) -> Vec<FigureSpec> {
    let model = input.model;
    let base = model.base_kind();
    let (nqb, nvb) = (base.coordinate_count(), base.input_count());
    let limits = model.limits();
    let inputs = model.input_names();
    let coordinates = model.coordinate_names();
    let rate = |i: usize, unit: &'static str| Channel {
        name: inputs[i].clone(),
        unit,
        lower: -limits.velocity[i],
        upper: limits.velocity[i],
        source: Source::Command(i),
    };
    let mut figures = Vec::new();
    if nvb > 0 {
        let mut channels: Vec<Channel> = (0..nvb)
            .map(|i| rate(i, base_input_unit(base, i)))
            .collect();
        // What a differential drive's motor controllers take, beside (u, w).
        if let Some(drive) = model.differential_drive() {
            let max = drive.max_speed().unwrap_or(f64::INFINITY);
            for (name, right) in [("wheel.left", false), ("wheel.right", true)] {
                channels.push(Channel {
                    name: name.into(),
                    unit: "rad/s",
                    lower: -max,
                    upper: max,
                    source: Source::Wheel(right),
                });
            }
        }
        figures.push(FigureSpec {
            name: "platform_commands".into(),
            task: None,
            title: "Platform velocity commands".into(),
            panels: vec![Panel::Grid(grid(
                input,
                "Platform velocity commands (base frame) and their limits",
                &channels,
                "command",
            ))],
        });
    }
    let arm = nvb..model.nv();
    let channels: Vec<Channel> = arm
        .map(|i| rate(i, unit(input.arm.kind(i - nvb), Quantity::Rate)))
        .collect();
    figures.push(FigureSpec {
        name: "joint_rates".into(),
        task: None,
        title: "Arm joint rate commands".into(),
        panels: vec![Panel::Grid(grid(
            input,
            "Arm joint rate commands and their limits",
            &channels,
            "rate",
        ))],
    });
    let channels: Vec<Channel> = (nqb..model.nq())
        .map(|i| Channel {
            name: coordinates[i].clone(),
            unit: unit(input.arm.kind(i - nqb), Quantity::Position),
            lower: limits.position_lower[i],
            upper: limits.position_upper[i],
            source: Source::Position(i),
        })
        .collect();
    figures.push(FigureSpec {
        name: "joint_positions".into(),
        task: None,
        title: "Arm joint positions".into(),
        panels: vec![Panel::Grid(grid(
            input,
            "Arm joint positions and their limits",
            &channels,
            "position",
        ))],
    });
    figures
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_follow_the_joint_kind() {
        assert_eq!(unit(JointKind::Revolute, Quantity::Position), "rad");
        assert_eq!(unit(JointKind::Revolute, Quantity::Rate), "rad/s");
        assert_eq!(unit(JointKind::Prismatic, Quantity::Position), "m");
        assert_eq!(unit(JointKind::Prismatic, Quantity::Rate), "m/s");
        assert_eq!(base_input_unit(BaseKind::Unicycle, 0), "m/s");
        assert_eq!(base_input_unit(BaseKind::Unicycle, 1), "rad/s");
        assert_eq!(base_input_unit(BaseKind::Omnidirectional, 1), "m/s");
        assert_eq!(base_input_unit(BaseKind::Omnidirectional, 2), "rad/s");
    }

    #[test]
    fn near_limits_are_drawn_and_far_ones_noted() {
        // Rates of +-0.1 against a +-0.07 limit (violated): both limits in the window.
        let ((lo, hi), shown) = window(-0.1, 0.1, &[-0.07, 0.07]);
        assert_eq!(shown, [true, true]);
        assert!(lo < -0.1 && hi > 0.1 && hi < 0.12);
        // Rates of +-0.05 against +-4.6: off scale, the data keep the axis.
        let ((lo, hi), shown) = window(-0.05, 0.05, &[-4.6, 4.6]);
        assert_eq!(shown, [false, false]);
        assert!(hi < 0.06 && lo > -0.06);
        // A joint near its upper limit, far from its lower one.
        let (_, shown) = window(2.0, 2.7, &[-0.35, 2.8]);
        assert_eq!(shown, [false, true]);
        // No limits, a constant value: a small window about it, no panic.
        let ((lo, hi), shown) = window(0.5, 0.5, &[f64::NEG_INFINITY, f64::INFINITY]);
        assert_eq!(shown, [false, false]);
        assert!(lo < 0.5 && hi > 0.5 && hi - lo < 0.03);
        let ((lo, hi), _) = window(f64::INFINITY, f64::NEG_INFINITY, &[]);
        assert!(lo < -1.0 && hi > 1.0);
    }

    #[test]
    fn limit_values_are_short() {
        assert_eq!(short(2.8973), "2.9");
        assert_eq!(short(-0.07), "-0.07");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(150.0), "150");
        assert_eq!(short(2.176), "2.18");
        assert_eq!(short(1e200), "1e200");
        assert_eq!(short(-2.5e9), "-2500000000");
    }

    #[test]
    fn notes_say_the_limits_and_what_lies_beyond() {
        assert_eq!(limit_note(-2.9, 2.9, [true, true], 0), "limit \u{b1}2.9");
        assert_eq!(
            limit_note(-0.07, 0.07, [true, true], 12),
            "limit \u{b1}0.07, 12 samples beyond"
        );
        assert_eq!(
            limit_note(-4.6, 4.6, [false, false], 0),
            "limit \u{b1}4.6 off scale"
        );
        assert_eq!(
            limit_note(-0.35, 2.8, [false, true], 0),
            "limits -0.35 off scale / 2.8"
        );
        assert_eq!(
            limit_note(f64::NEG_INFINITY, f64::INFINITY, [false, false], 0),
            "no limit"
        );
        assert_eq!(
            limit_note(f64::NEG_INFINITY, 1.0, [false, true], 0),
            "upper limit 1"
        );
        // A placeholder limit (URDF's 1e16) goes unsaid until samples lie beyond it.
        assert_eq!(limit_note(-1e16, 1e16, [false, false], 0), "no limit");
        assert_eq!(
            limit_note(-1e16, 1e16, [false, false], 99),
            "limit \u{b1}1e16 off scale, 99 samples beyond"
        );
    }
}

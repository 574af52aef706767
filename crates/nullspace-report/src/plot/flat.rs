//! Drawing of a [`Plot2d`]: title and note, axes labelled by the shared tick formatter, then
//! obstacles, robots, limits, lines and marked samples, and the legend (inside in a corner, or
//! in a row below).

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::ticks::{Ticks, ticks};
use super::{
    DrawResult, GREY, Legend, OBSTACLE, Plot2d, RED, color, draw_halos, legend, segments, span,
};

/// Sizes of a plot's frame: a figure's panel, or a grid's cell.
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    pub title_size: u32,
    pub margin: u32,
    pub x_label_area: u32,
    pub y_label_area: u32,
}

pub(super) const PANEL: Frame = Frame {
    title_size: 18,
    margin: 10,
    x_label_area: 38,
    y_label_area: 64,
};

const TICK_FONT: u32 = 12;

/// A linear axis whose ticks are ours ([`ticks`]), labelled by the chart's formatter.
struct TickedAxis {
    linear: RangedCoordf64,
    ticks: Vec<f64>,
}

impl TickedAxis {
    fn new(lo: f64, hi: f64, ticks: &Ticks) -> Self {
        TickedAxis {
            linear: (lo..hi).into(),
            ticks: ticks.values.clone(),
        }
    }
}

impl Ranged for TickedAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.linear.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.linear.range()
    }
}

/// Draws `plot` as a figure's panel.
pub(super) fn draw_2d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot2d,
) -> DrawResult<DB::ErrorType> {
    draw_framed(area, plot, PANEL)
}

/// The area left under a title (size `size`) and a grey note line.
pub(super) fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    note: &str,
    size: u32,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut area = area.clone();
    if !title.is_empty() {
        area = area.titled(title, ("sans-serif", size))?;
    }
    if !note.is_empty() {
        let style = ("sans-serif", 12).into_font().color(&GREY.mix(1.0));
        area = area.titled(note, style)?;
    }
    Ok(area)
}

fn text_width(text: &str) -> u32 {
    ("sans-serif", TICK_FONT)
        .into_font()
        .box_size(text)
        .map(|(w, _)| w)
        .unwrap_or(8 * text.chars().count() as u32)
}

/// Ticks for an axis `pixels` long: as many as fit without their labels touching, and at least
/// two where the range allows.
pub(super) fn fit_ticks(lo: f64, hi: f64, pixels: u32, horizontal: bool) -> Ticks {
    let per = if horizontal { 50 } else { 34 };
    let room = |t: &Ticks| {
        let each = if horizontal {
            t.labels.iter().map(|l| text_width(l)).max().unwrap_or(0) + 16
        } else {
            TICK_FONT + 10
        };
        each * t.values.len() as u32 <= pixels
    };
    let mut target = (pixels / per).clamp(2, 12) as usize;
    let mut t = ticks(lo, hi, target);
    while !room(&t) && target > 2 {
        target -= 1;
        t = ticks(lo, hi, target);
    }
    // A short axis whose round step skips the whole range: a finer step, two ticks at least.
    while t.values.len() < 2 && target < 6 {
        target += 1;
        t = ticks(lo, hi, target);
    }
    t
}

/// The x and y ranges of everything drawn in `plot`.
fn data_ranges(plot: &Plot2d) -> ((f64, f64), (f64, f64)) {
    let sketch_points = || {
        plot.sketches.iter().flat_map(|s| {
            s.lines
                .iter()
                .flatten()
                .chain(s.outlines.iter().flatten())
                .chain(&s.joints)
        })
    };
    let circles = || plot.discs.iter().chain(&plot.rings);
    let points = || {
        plot.series
            .iter()
            .flat_map(|s| s.points.iter())
            .chain(sketch_points())
            .chain(plot.areas.iter().flat_map(|a| a.points.iter()))
            .chain(&plot.marks)
    };
    let xs = points()
        .map(|p| p.0)
        .chain(circles().flat_map(|d| [d.0 - d.2, d.0 + d.2]));
    let ys = points()
        .map(|p| p.1)
        .chain(plot.limits.iter().map(|l| l.0))
        .chain(circles().flat_map(|d| [d.1 - d.2, d.1 + d.2]));
    (span(xs), span(ys))
}

/// Draws `plot` in `area` with the frame sizes `frame`.
pub(super) fn draw_framed<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot2d,
    frame: Frame,
) -> DrawResult<DB::ErrorType> {
    let entries = legend::below_2d(plot);
    let (width, height) = area.dim_in_pixel();
    let strip = legend::height(&entries, width).min(height / 3);
    let (area, legend_area) = area.split_vertically(height - strip);
    let area = titled(&area, &plot.title, &plot.note, frame.title_size)?;
    let builder = || {
        let mut builder = ChartBuilder::on(&area);
        builder
            .margin(frame.margin)
            .margin_right(frame.margin + 8)
            .x_label_area_size(frame.x_label_area)
            .y_label_area_size(frame.y_label_area);
        builder
    };
    // The plotting area's size, from a chart that draws nothing.
    let (plot_w, plot_h) = builder()
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)?
        .plotting_area()
        .dim_in_pixel();
    let ((mut x0, mut x1), fitted_y) = data_ranges(plot);
    let (mut y0, mut y1) = plot.y_range.unwrap_or(fitted_y);
    if plot.equal_aspect {
        let (w, h) = (plot_w.max(10) as f64, plot_h.max(10) as f64);
        let scale = ((x1 - x0) / w).max((y1 - y0) / h);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (x0, x1) = (cx - scale * w / 2.0, cx + scale * w / 2.0);
        (y0, y1) = (cy - scale * h / 2.0, cy + scale * h / 2.0);
    }
    let x_ticks = fit_ticks(x0, x1, plot_w, true);
    let y_ticks = fit_ticks(y0, y1, plot_h, false);
    let mut chart = builder().build_cartesian_2d(
        TickedAxis::new(x0, x1, &x_ticks),
        TickedAxis::new(y0, y1, &y_ticks),
    )?;
    let x_label = |v: &f64| x_ticks.label(*v);
    let y_label = |v: &f64| y_ticks.label(*v);
    chart
        .configure_mesh()
        .x_desc(plot.x_label.as_str())
        .y_desc(plot.y_label.as_str())
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .label_style(("sans-serif", TICK_FONT))
        .axis_desc_style(("sans-serif", 13))
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(TRANSPARENT)
        .draw()?;
    let circle = |(x, y, r): (f64, f64, f64)| -> Vec<(f64, f64)> {
        (0..=48)
            .map(|k| {
                let a = k as f64 / 48.0 * std::f64::consts::TAU;
                (x + r * a.cos(), y + r * a.sin())
            })
            .collect()
    };
    for area in &plot.areas {
        chart.draw_series(std::iter::once(Polygon::new(
            area.points.clone(),
            OBSTACLE.mix(0.55).filled(),
        )))?;
        let mut closed = area.points.clone();
        closed.extend(area.points.first().copied());
        chart.draw_series(std::iter::once(PathElement::new(
            closed,
            GREY.stroke_width(1),
        )))?;
    }
    for &disc in &plot.discs {
        chart.draw_series(std::iter::once(Polygon::new(
            circle(disc),
            OBSTACLE.mix(0.55).filled(),
        )))?;
    }
    for &ring in &plot.rings {
        chart.draw_series(std::iter::once(PathElement::new(
            circle(ring),
            GREY.mix(0.45).stroke_width(1),
        )))?;
    }
    for sketch in &plot.sketches {
        let rgb = sketch.color.map(color).unwrap_or(GREY);
        let alpha = sketch.opacity.clamp(0.05, 1.0);
        for outline in &sketch.outlines {
            let mut closed = outline.clone();
            closed.extend(outline.first().copied());
            chart.draw_series(std::iter::once(PathElement::new(
                closed,
                rgb.mix(alpha * 0.45).stroke_width(1),
            )))?;
        }
        for line in &sketch.lines {
            chart.draw_series(
                segments(line)
                    .map(|s| PathElement::new(s.to_vec(), rgb.mix(alpha).stroke_width(3))),
            )?;
        }
        chart.draw_series(
            sketch
                .joints
                .iter()
                .map(|&p| Circle::new(p, 3, rgb.mix(alpha).filled())),
        )?;
    }
    for (y, label) in &plot.limits {
        let style = GREY.stroke_width(1);
        let drawn =
            chart.draw_series(DashedLineSeries::new(vec![(x0, *y), (x1, *y)], 6, 4, style))?;
        if !label.is_empty() {
            drawn
                .label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
        }
    }
    // Marked samples under the lines, so that the lines stay readable through them.
    chart.draw_series(plot.marks.iter().map(|&p| Circle::new(p, 3, RED.filled())))?;
    draw_halos(
        &mut chart,
        plot.halos,
        plot.series.iter().map(|s| (s.points.clone(), s.dashed)),
    )?;
    for series in &plot.series {
        let style = color(series.color).stroke_width(2);
        let points = series.points.clone();
        let drawn = if series.dashed {
            chart.draw_series(DashedLineSeries::new(points, 8, 4, style))?
        } else {
            chart.draw_series(LineSeries::new(points, style))?
        };
        let entry = drawn.label(series.label.as_str());
        if series.dashed && plot.dashed_legend {
            entry.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (6, 0)], style)
                    + PathElement::new(vec![(10, 0), (16, 0)], style)
            });
        } else {
            entry.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
        }
        if plot.markers {
            let fill = color(series.color).filled();
            if series.dashed {
                // Hollow squares for dashed lines: told apart in grey print too.
                chart.draw_series(
                    series
                        .points
                        .iter()
                        .map(|&p| EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], style)),
                )?;
            } else {
                chart.draw_series(series.points.iter().map(|&p| Circle::new(p, 4, fill)))?;
            }
        }
    }
    let corner = match plot.legend {
        Legend::UpperRight => Some(SeriesLabelPosition::UpperRight),
        Legend::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        Legend::LowerRight => Some(SeriesLabelPosition::LowerRight),
        Legend::Below | Legend::Hidden => None,
    };
    if let Some(position) = corner.filter(|_| !plot.series.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 12))
            .position(position)
            .draw()?;
    }
    legend::draw(&legend_area, &entries)
}

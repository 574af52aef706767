//! Legends drawn outside the plotting area: rows of entries (a sample and its text), wrapped
//! to the figure's width, so that they never cover data.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{DrawResult, GREY, Grid, Legend, OBSTACLE, Plot2d, Plot3d, RED, color};

/// What an entry's sample looks like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Glyph {
    /// A line in a palette colour, solid or dashed.
    Line { color: usize, dashed: bool },
    /// A dashed grey limit line.
    Limit,
    /// A red dot (a sample beyond a limit).
    Mark,
    /// A filled grey patch (an obstacle).
    Patch,
    /// A thick line with a joint dot (a robot), in a palette colour or grey.
    Robot(Option<usize>),
}

/// One legend entry.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Entry {
    pub label: String,
    pub glyph: Glyph,
}

const FONT_SIZE: u32 = 13;
const ROW_HEIGHT: u32 = 20;
const SAMPLE: i32 = 26;
const GAP: u32 = 22;

fn push(entries: &mut Vec<Entry>, label: &str, glyph: Glyph) {
    if !label.is_empty() && !entries.iter().any(|e| e.label == label) {
        entries.push(Entry {
            label: label.to_string(),
            glyph,
        });
    }
}

/// The entries of a 2D plot, in drawing order: robots, obstacles, lines, limits, marks.
pub(super) fn entries_2d(plot: &Plot2d, entries: &mut Vec<Entry>) {
    for sketch in &plot.sketches {
        push(entries, &sketch.label, Glyph::Robot(sketch.color));
    }
    for area in &plot.areas {
        push(entries, &area.label, Glyph::Patch);
    }
    for series in &plot.series {
        let glyph = Glyph::Line {
            color: series.color,
            dashed: series.dashed,
        };
        push(entries, &series.label, glyph);
    }
    for (_, label) in &plot.limits {
        push(entries, label, Glyph::Limit);
    }
    if !plot.marks.is_empty() {
        push(entries, &plot.marks_label, Glyph::Mark);
    }
}

/// The entries of a 3D view.
pub(super) fn entries_3d(plot: &Plot3d) -> Vec<Entry> {
    let mut entries = Vec::new();
    for sketch in &plot.sketches {
        push(&mut entries, &sketch.label, Glyph::Robot(sketch.color));
    }
    for solid in &plot.solids {
        push(&mut entries, &solid.label, Glyph::Patch);
    }
    for series in &plot.series {
        let glyph = Glyph::Line {
            color: series.color,
            dashed: series.dashed,
        };
        push(&mut entries, &series.label, glyph);
    }
    entries
}

/// The entries a grid's cells share (each label once).
pub(super) fn entries_grid(grid: &Grid) -> Vec<Entry> {
    let mut entries = Vec::new();
    for cell in &grid.cells {
        entries_2d(cell, &mut entries);
    }
    entries
}

/// The entries of a 2D plot whose legend goes below it (none otherwise).
pub(super) fn below_2d(plot: &Plot2d) -> Vec<Entry> {
    let mut entries = Vec::new();
    if plot.legend == Legend::Below {
        entries_2d(plot, &mut entries);
    }
    entries
}

fn text_width(text: &str) -> u32 {
    ("sans-serif", FONT_SIZE)
        .into_font()
        .box_size(text)
        .map(|(w, _)| w)
        .unwrap_or(8 * text.chars().count() as u32)
}

/// The entries of each row in a strip `width` pixels wide.
fn rows(entries: &[Entry], width: u32) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = u32::MAX;
    for (i, entry) in entries.iter().enumerate() {
        let need = SAMPLE as u32 + 6 + text_width(&entry.label) + GAP;
        if used.saturating_add(need) > width.saturating_sub(20) {
            rows.push(Vec::new());
            used = 0;
        }
        if let Some(row) = rows.last_mut() {
            row.push(i);
        }
        used += need;
    }
    rows
}

/// Height of the strip for `entries` in a figure `width` pixels wide (0 without entries).
pub(super) fn height(entries: &[Entry], width: u32) -> u32 {
    match rows(entries, width).len() {
        0 => 0,
        n => n as u32 * ROW_HEIGHT + 8,
    }
}

/// Draws `entries` in rows centred in `area`.
pub(super) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> DrawResult<DB::ErrorType> {
    let (width, _) = area.dim_in_pixel();
    let font = ("sans-serif", FONT_SIZE)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows(entries, width).iter().enumerate() {
        let widths: Vec<u32> = row
            .iter()
            .map(|&i| SAMPLE as u32 + 6 + text_width(&entries[i].label))
            .collect();
        let total = widths.iter().sum::<u32>() + GAP * (row.len() as u32).saturating_sub(1);
        let mut x = (width.saturating_sub(total) / 2) as i32;
        let y = (4 + r as u32 * ROW_HEIGHT + ROW_HEIGHT / 2) as i32;
        for (&i, w) in row.iter().zip(widths) {
            sample(area, entries[i].glyph, x, y)?;
            area.draw(&Text::new(
                entries[i].label.clone(),
                (x + SAMPLE + 6, y),
                font.clone(),
            ))?;
            x += (w + GAP) as i32;
        }
    }
    Ok(())
}

/// Draws the sample of `glyph` from `(x, y)` to `(x + SAMPLE, y)`.
fn sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    glyph: Glyph,
    x: i32,
    y: i32,
) -> DrawResult<DB::ErrorType> {
    let line = |style: ShapeStyle| PathElement::new(vec![(x, y), (x + SAMPLE, y)], style);
    match glyph {
        Glyph::Line { color: c, dashed } => {
            let style = color(c).stroke_width(2);
            if dashed {
                for k in 0..3 {
                    let from = x + k * 10;
                    area.draw(&PathElement::new(vec![(from, y), (from + 6, y)], style))?;
                }
            } else {
                area.draw(&line(style))?;
            }
        }
        Glyph::Limit => {
            let style = GREY.stroke_width(1);
            for k in 0..3 {
                let from = x + k * 10;
                area.draw(&PathElement::new(vec![(from, y), (from + 6, y)], style))?;
            }
        }
        Glyph::Mark => {
            for k in 0..3 {
                area.draw(&Circle::new((x + 5 + 8 * k, y), 3, RED.filled()))?;
            }
        }
        Glyph::Patch => {
            area.draw(&Rectangle::new(
                [(x + 2, y - 6), (x + SAMPLE - 2, y + 6)],
                OBSTACLE.mix(0.6).filled(),
            ))?;
        }
        Glyph::Robot(c) => {
            let rgb = c.map(color).unwrap_or(GREY);
            area.draw(&line(rgb.mix(0.8).stroke_width(3)))?;
            area.draw(&Circle::new((x + SAMPLE / 2, y), 4, rgb.filled()))?;
        }
    }
    Ok(())
}

//! Drawing of a [`Plot3d`]: an orthographic view from the front right and above, with the same
//! scale on x, y and z (a metre is as long on every axis), a floor grid and back walls at the
//! tick values, tick labels on three edges and the axis titles `x [m]`, `y [m]`, `z [m]`.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::flat::{fit_ticks, titled};
use super::{
    DrawResult, GREY, OBSTACLE, Plot3d, color, convex_hull, draw_halos, legend, segments, span,
};

type P3 = (f64, f64, f64);

/// An orthographic camera: azimuth and elevation of the direction it looks from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View {
    right: P3,
    up: P3,
}

impl View {
    /// The camera of every 3D view: from azimuth -60 degrees (front right: +x, -y) and 25
    /// degrees above the floor, matplotlib's default corner.
    pub(crate) fn standard() -> Self {
        let (azimuth, elevation) = ((-60f64).to_radians(), 25f64.to_radians());
        View {
            right: (-azimuth.sin(), azimuth.cos(), 0.0),
            up: (
                -elevation.sin() * azimuth.cos(),
                -elevation.sin() * azimuth.sin(),
                elevation.cos(),
            ),
        }
    }

    /// The unit vector from the scene towards the camera.
    pub(crate) fn toward_camera() -> P3 {
        let (azimuth, elevation) = ((-60f64).to_radians(), 25f64.to_radians());
        (
            elevation.cos() * azimuth.cos(),
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
        )
    }

    /// Screen coordinates `(u, v)` of world point `p` (u right, v up, metres).
    pub(crate) fn project(&self, p: P3) -> (f64, f64) {
        let dot = |a: P3| a.0 * p.0 + a.1 * p.1 + a.2 * p.2;
        (dot(self.right), dot(self.up))
    }
}

/// A text anchor for a label placed `offset` pixels away from its point.
fn anchor(offset: (i32, i32)) -> Pos {
    let h = match offset.0 {
        d if d < -3 => HPos::Right,
        d if d > 3 => HPos::Left,
        _ => HPos::Center,
    };
    let v = match offset.1 {
        d if d < -3 => VPos::Bottom,
        d if d > 3 => VPos::Top,
        _ => VPos::Center,
    };
    Pos::new(h, v)
}

/// Pixel offset of `length` along the screen image of world direction `d`.
fn screen_offset(view: &View, d: P3, length: f64) -> (i32, i32) {
    let (u, v) = view.project(d);
    let norm = (u * u + v * v).sqrt().max(1e-9);
    ((u / norm * length) as i32, (-v / norm * length) as i32)
}

/// Draws `plot` in `area`.
pub(super) fn draw_3d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot3d,
) -> DrawResult<DB::ErrorType> {
    let entries = legend::entries_3d(plot);
    let (width, height) = area.dim_in_pixel();
    let strip = legend::height(&entries, width).min(height / 3);
    let (area, legend_area) = area.split_vertically(height - strip);
    let area = titled(&area, &plot.title, "", 18)?;
    let view = View::standard();

    let all = || {
        let sketches = plot.sketches.iter().flat_map(|s| {
            s.lines
                .iter()
                .flatten()
                .chain(s.outlines.iter().flatten())
                .chain(&s.joints)
        });
        plot.series
            .iter()
            .flat_map(|s| s.points.iter())
            .chain(sketches)
            .chain(plot.solids.iter().flat_map(|s| s.edges.iter().flatten()))
            .chain(plot.floor.iter().flatten())
            .copied()
    };
    let (x0, x1) = span(all().map(|p| p.0));
    let (y0, y1) = span(all().map(|p| p.1));
    let (z0, z1) = span(all().map(|p| p.2).chain([0.0]));
    let z0 = if z0 < 0.0 && all().all(|p| p.2 >= 0.0) {
        0.0
    } else {
        z0
    };
    let corners: Vec<P3> = [x0, x1]
        .iter()
        .flat_map(|&x| [y0, y1].into_iter().map(move |y| (x, y)))
        .flat_map(|(x, y)| [z0, z1].into_iter().map(move |z| (x, y, z)))
        .collect();
    let screen: Vec<(f64, f64)> = corners.iter().map(|&p| view.project(p)).collect();
    let (mut u0, mut u1) = span(screen.iter().map(|p| p.0));
    let (mut v0, mut v1) = span(screen.iter().map(|p| p.1));
    // Room for tick labels and axis titles around the box, then the same scale on u and v.
    let (left, right, top, bottom) = (96u32, 70u32, 8u32, 44u32);
    let (w, h) = area.dim_in_pixel();
    let (pw, ph) = (
        w.saturating_sub(left + right).max(20) as f64,
        h.saturating_sub(top + bottom).max(20) as f64,
    );
    let scale = ((u1 - u0) / pw).max((v1 - v0) / ph);
    let (cu, cv) = ((u0 + u1) / 2.0, (v0 + v1) / 2.0);
    (u0, u1) = (cu - scale * pw / 2.0, cu + scale * pw / 2.0);
    (v0, v1) = (cv - scale * ph / 2.0, cv + scale * ph / 2.0);
    let mut chart = ChartBuilder::on(&area)
        .margin_left(left)
        .margin_right(right)
        .margin_top(top)
        .margin_bottom(bottom)
        .build_cartesian_2d(u0..u1, v0..v1)?;
    // As many ticks as the axis' image on screen has room for.
    let screen_length = |d: P3| {
        let (u, v) = view.project(d);
        ((u * u + v * v).sqrt() / scale) as u32
    };
    let xt = fit_ticks(x0, x1, screen_length((x1 - x0, 0.0, 0.0)), true);
    // The y edge recedes up and to the right, its labels to its right: they need height.
    let yt = fit_ticks(y0, y1, screen_length((0.0, y1 - y0, 0.0)), false);
    let zt = fit_ticks(z0, z1, screen_length((0.0, 0.0, z1 - z0)), false);

    let line = |points: Vec<P3>| {
        points
            .into_iter()
            .map(|p| view.project(p))
            .collect::<Vec<_>>()
    };
    let grid = BLACK.mix(0.12).stroke_width(1);
    let frame = BLACK.mix(0.45).stroke_width(1);
    // Floor (z0) and back walls (y = y1, x = x0).
    for &x in &xt.values {
        chart.draw_series([
            PathElement::new(line(vec![(x, y0, z0), (x, y1, z0)]), grid),
            PathElement::new(line(vec![(x, y1, z0), (x, y1, z1)]), grid),
        ])?;
    }
    for &y in &yt.values {
        chart.draw_series([
            PathElement::new(line(vec![(x0, y, z0), (x1, y, z0)]), grid),
            PathElement::new(line(vec![(x0, y, z0), (x0, y, z1)]), grid),
        ])?;
    }
    for &z in &zt.values {
        chart.draw_series([PathElement::new(
            line(vec![(x0, y0, z), (x0, y1, z), (x1, y1, z)]),
            grid,
        )])?;
    }
    let edges = [
        vec![(x0, y0, z0), (x1, y0, z0), (x1, y1, z0)],
        vec![(x0, y0, z0), (x0, y1, z0), (x1, y1, z0)],
        vec![
            (x0, y0, z0),
            (x0, y0, z1),
            (x0, y1, z1),
            (x1, y1, z1),
            (x1, y1, z0),
        ],
        vec![(x0, y1, z0), (x0, y1, z1)],
    ];
    chart.draw_series(edges.into_iter().map(|e| PathElement::new(line(e), frame)))?;

    // Tick labels along the front edge (x), the right edge (y) and the left vertical (z), and
    // the axis titles beyond them.
    let font = ("sans-serif", 12).into_font().color(&BLACK);
    let title_font = ("sans-serif", 13).into_font().color(&BLACK);
    for (axis, (ticks, title)) in [(&xt, "x [m]"), (&yt, "y [m]"), (&zt, "z [m]")]
        .into_iter()
        .enumerate()
    {
        let at = |value: f64| match axis {
            0 => (value, y0, z0),
            1 => (x1, value, z0),
            _ => (x0, y0, value),
        };
        // Away from the box: -y for x ticks, +x for y ticks, left for z ticks.
        let offset = |length: f64| match axis {
            0 => screen_offset(&view, (0.0, -1.0, 0.0), length),
            1 => screen_offset(&view, (1.0, 0.0, 0.0), length),
            _ => (-(length as i32), 0),
        };
        let (tick, text) = (offset(6.0), offset(10.0));
        for (&value, label) in ticks.values.iter().zip(&ticks.labels) {
            chart.draw_series(std::iter::once(
                EmptyElement::at(view.project(at(value)))
                    + PathElement::new(vec![(0, 0), tick], frame)
                    + Text::new(label.clone(), text, font.clone().pos(anchor(text))),
            ))?;
        }
        let widest = ticks
            .labels
            .iter()
            .map(|l| 7 * l.chars().count() as i32)
            .max()
            .unwrap_or(0);
        let middle = match (ticks.values.first(), ticks.values.last()) {
            (Some(lo), Some(hi)) => 0.5 * (lo + hi),
            _ => 0.0,
        };
        let title_offset = match axis {
            0 => offset(32.0),
            1 => offset(22.0 + widest as f64),
            _ => (-(widest + 20), 0),
        };
        chart.draw_series(std::iter::once(
            EmptyElement::at(view.project(at(middle)))
                + Text::new(
                    title.to_string(),
                    title_offset,
                    title_font.clone().pos(anchor(title_offset)),
                ),
        ))?;
    }

    // Obstacles: the silhouette filled, then the edges.
    for solid in &plot.solids {
        let hull = convex_hull(&line(solid.hull.clone()));
        chart.draw_series(std::iter::once(Polygon::new(
            hull,
            OBSTACLE.mix(0.3).filled(),
        )))?;
        chart.draw_series(
            solid
                .edges
                .iter()
                .map(|e| PathElement::new(line(e.clone()), GREY.mix(0.8).stroke_width(1))),
        )?;
    }
    for ring in &plot.floor {
        chart.draw_series(std::iter::once(PathElement::new(
            line(ring.clone()),
            GREY.mix(0.5).stroke_width(1),
        )))?;
    }
    for sketch in &plot.sketches {
        let rgb = sketch.color.map(color).unwrap_or(GREY);
        let alpha = sketch.opacity.clamp(0.05, 1.0);
        for solid in &sketch.shaded {
            chart.draw_series(std::iter::once(Polygon::new(
                convex_hull(&line(solid.clone())),
                rgb.mix(alpha * 0.22).filled(),
            )))?;
        }
        for outline in &sketch.outlines {
            chart.draw_series(std::iter::once(PathElement::new(
                line(outline.clone()),
                rgb.mix(alpha * 0.6).stroke_width(1),
            )))?;
        }
        for l in &sketch.lines {
            let flat = line(l.clone());
            chart.draw_series(
                segments(&flat)
                    .map(|s| PathElement::new(s.to_vec(), rgb.mix(alpha).stroke_width(3))),
            )?;
        }
        chart.draw_series(
            sketch
                .joints
                .iter()
                .map(|&p| Circle::new(view.project(p), 3, rgb.mix(alpha).filled())),
        )?;
    }
    draw_halos(
        &mut chart,
        plot.halos,
        plot.series
            .iter()
            .map(|s| (line(s.points.clone()), s.dashed)),
    )?;
    for series in &plot.series {
        let style = color(series.color).stroke_width(2);
        let points = line(series.points.clone());
        if series.dashed {
            chart.draw_series(DashedLineSeries::new(points, 8, 4, style))?;
        } else {
            chart.draw_series(LineSeries::new(points, style))?;
        }
    }
    legend::draw(&legend_area, &entries)
}

#[cfg(test)]
mod tests {
    use super::View;

    #[test]
    fn the_projection_keeps_lengths_along_screen_axes_equal() {
        let view = View::standard();
        // A metre along the vertical is a metre times cos(elevation) on screen.
        let (_, v) = view.project((0.0, 0.0, 1.0));
        assert!((v - 25f64.to_radians().cos()).abs() < 1e-12);
        // A horizontal metre perpendicular to the line of sight is a full metre to the right.
        let (u, v) = view.project((30f64.to_radians().cos(), 30f64.to_radians().sin(), 0.0));
        assert!((u - 1.0).abs() < 1e-12 && v.abs() < 1e-12, "{u} {v}");
        // The camera direction projects to a point.
        let d = View::toward_camera();
        let (u, v) = view.project(d);
        assert!(u.abs() < 1e-12 && v.abs() < 1e-12);
    }
}

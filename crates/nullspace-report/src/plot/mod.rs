//! Plot descriptions and their drawing on any plotters backend (SVG and bitmap alike).
//!
//! A figure is a stack of [`Panel`]s: 2D plots ([`Plot2d`]), 3D views ([`Plot3d`], drawn in an
//! orthographic projection with equal scale on all three axes) and grids of small 2D plots
//! ([`Grid`], one per joint) that share one legend row. Every axis is labelled by
//! [`ticks::ticks`].

mod flat;
mod grid;
mod legend;
mod space;
pub mod ticks;

use plotters::coord::Shift;
use plotters::prelude::*;

pub use grid::grid_shape;
pub(crate) use space::View;

/// One line of a plot.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Colour index into the palette.
    pub color: usize,
    /// Dashed (second and later runs of a comparison).
    pub dashed: bool,
}

/// A robot drawn stroboscopically: a thick polyline through its joints, joint markers, and the
/// outlines of its collision shapes.
#[derive(Debug, Clone, Default)]
pub struct Sketch<P> {
    /// Legend text (the first sketch of a label enters the legend).
    pub label: String,
    /// Polylines (links: base, joint to joint, joint to tool; one per branch of a tree).
    pub lines: Vec<Vec<P>>,
    /// Joint positions, marked by dots.
    pub joints: Vec<P>,
    /// Closed outlines (collision shapes seen from above), drawn thin.
    pub outlines: Vec<Vec<P>>,
    /// Points whose convex hull, as drawn, is a collision shape's silhouette: filled lightly
    /// in the sketch's colour (the robot's solids in a 3D view).
    pub shaded: Vec<Vec<P>>,
    /// Colour index into the palette; `None` for grey.
    pub color: Option<usize>,
    /// Opacity in `0..=1` (earlier samples fainter).
    pub opacity: f64,
}

/// A filled region in data units (an obstacle seen from above), with its legend text.
#[derive(Debug, Clone, Default)]
pub struct Area {
    /// Legend text (the first area of a label enters the legend).
    pub label: String,
    /// Corners of the closed outline.
    pub points: Vec<(f64, f64)>,
}

/// A 2D plot: lines, horizontal limit lines, obstacles, robots, marked samples, in data units.
#[derive(Debug, Clone, Default)]
pub struct Plot2d {
    /// Panel title.
    pub title: String,
    /// A second, smaller title line (grey), e.g. limits that lie off the scale.
    pub note: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// Lines.
    pub series: Vec<Series>,
    /// Horizontal lines `(y, label)`, drawn dashed grey (limits).
    pub limits: Vec<(f64, String)>,
    /// Filled circles `(x, y, radius)` in data units (obstacles).
    pub discs: Vec<(f64, f64, f64)>,
    /// Filled polygons (obstacles in their true shapes).
    pub areas: Vec<Area>,
    /// Outlined circles `(x, y, radius)` in data units (footprints).
    pub rings: Vec<(f64, f64, f64)>,
    /// Robots, stroboscopically.
    pub sketches: Vec<Sketch<(f64, f64)>>,
    /// Samples marked by red dots (values beyond a limit).
    pub marks: Vec<(f64, f64)>,
    /// Legend text of the marks.
    pub marks_label: String,
    /// Same scale on both axes (top views).
    pub equal_aspect: bool,
    /// Lines drawn over a white halo, so that they stand out over robots and obstacles.
    pub halos: bool,
    /// Where the legend goes (place it where the data are not).
    pub legend: Legend,
    /// Mark every point of every line (sparse data such as parameter studies).
    pub markers: bool,
    /// Fixed y range, so that stacked panels share a scale (default: fitted to the data).
    pub y_range: Option<(f64, f64)>,
    /// Draw a dashed line's legend sample dashed too, so that overlaid runs are told apart in
    /// the legend, not by its text alone (default: every sample solid).
    pub dashed_legend: bool,
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Legend {
    /// A box in the upper right corner of the plotting area (the default).
    #[default]
    UpperRight,
    /// A box in the upper left corner.
    UpperLeft,
    /// A box in the lower right corner.
    LowerRight,
    /// A row below the plot, outside the plotting area: it never covers data.
    Below,
    /// No legend (a [`Grid`]'s cells share the grid's row).
    Hidden,
}

/// One line of a 3D view.
#[derive(Debug, Clone, Default)]
pub struct Series3d {
    /// Legend text.
    pub label: String,
    /// Points `(x, y, z)` in world coordinates (z up).
    pub points: Vec<(f64, f64, f64)>,
    /// Colour index into the palette.
    pub color: usize,
    /// Dashed.
    pub dashed: bool,
}

/// A solid drawn in a 3D view: its edges, and points whose projected convex hull is its
/// silhouette (filled light grey).
#[derive(Debug, Clone, Default)]
pub struct Solid3d {
    /// Legend text (the first solid of a label enters the legend).
    pub label: String,
    /// Edges and rings.
    pub edges: Vec<Vec<(f64, f64, f64)>>,
    /// Surface points spanning the silhouette.
    pub hull: Vec<(f64, f64, f64)>,
}

/// A 3D view in world coordinates (z up, metres), drawn with the same scale on every axis.
#[derive(Debug, Clone, Default)]
pub struct Plot3d {
    /// Panel title.
    pub title: String,
    /// Lines; drawn in order, so the last is on top.
    pub series: Vec<Series3d>,
    /// Robots, stroboscopically (their `outlines` are drawn thin).
    pub sketches: Vec<Sketch<(f64, f64, f64)>>,
    /// Obstacles.
    pub solids: Vec<Solid3d>,
    /// Drawn before the sketches: rings and the like without legend (footprints on the floor).
    pub floor: Vec<Vec<(f64, f64, f64)>>,
    /// Lines drawn over a white halo, so that they stand out over robots and obstacles.
    pub halos: bool,
}

/// Small multiples: 2D plots in a grid of [`grid_shape`] (a plot per joint), each with its own
/// y scale, one legend row for all of them under the title.
#[derive(Debug, Clone, Default)]
pub struct Grid {
    /// Title above the grid.
    pub title: String,
    /// The plots, row by row; their own legends are not drawn.
    pub cells: Vec<Plot2d>,
}

/// A figure's part; parts are stacked vertically.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Panel {
    /// A 2D plot.
    Flat(Plot2d),
    /// A 3D view.
    Space(Plot3d),
    /// Small multiples.
    Grid(Grid),
}

/// Height of a [`Panel::Flat`] in pixels.
pub const PANEL_HEIGHT: u32 = 420;
/// Height of a [`Panel::Space`] in pixels.
pub const SPACE_HEIGHT: u32 = 480;

impl Panel {
    /// Its height in pixels in a figure `width` pixels wide: 420 for a plot, 480 for a 3D
    /// view, for a grid its title, its legend rows and its rows of plots.
    pub fn height(&self, width: u32) -> u32 {
        match self {
            Panel::Flat(_) => PANEL_HEIGHT,
            Panel::Space(_) => SPACE_HEIGHT,
            Panel::Grid(grid) => grid::height(grid, width),
        }
    }
}

/// Total height of `panels` stacked in a figure `width` pixels wide (a plot's height for none).
pub fn figure_height(panels: &[Panel], width: u32) -> u32 {
    match panels.iter().map(|p| p.height(width)).sum::<u32>() {
        0 => PANEL_HEIGHT,
        height => height,
    }
}

/// Palette colour `index` (cycled): the first eight of matplotlib's `tab10`.
pub(crate) fn color(index: usize) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(23, 190, 207),
    ];
    PALETTE[index % PALETTE.len()]
}

/// The grey of robots without a colour, limits and obstacle edges.
pub(crate) const GREY: RGBColor = RGBColor(110, 110, 110);
/// The red of samples beyond a limit.
pub(crate) const RED: RGBColor = RGBColor(220, 20, 20);
/// The fill of obstacles.
pub(crate) const OBSTACLE: RGBColor = RGBColor(150, 150, 150);

/// The finite range of `values` padded by 5 % (at least 1e-9 each side); `(-1, 1)` if none.
pub(crate) fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

pub(crate) type DrawResult<E> = Result<(), DrawingAreaErrorKind<E>>;

/// Draws `panels` stacked in `area`, each as high as [`Panel::height`] says.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panels: &[Panel],
) -> DrawResult<DB::ErrorType> {
    area.fill(&WHITE)?;
    let width = area.dim_in_pixel().0;
    let mut rest = area.clone();
    for panel in panels {
        let (part, below) = rest.split_vertically(panel.height(width));
        match panel {
            Panel::Flat(plot) => flat::draw_2d(&part, plot)?,
            Panel::Space(plot) => space::draw_3d(&part, plot)?,
            Panel::Grid(grid) => grid::draw_grid(&part, grid)?,
        }
        rest = below;
    }
    area.present()
}

/// Draws a white band under each of `lines` (points, dashed) when `on`.
pub(crate) fn draw_halos<DB, CT>(
    chart: &mut ChartContext<'_, DB, CT>,
    on: bool,
    lines: impl Iterator<Item = (Vec<(f64, f64)>, bool)>,
) -> DrawResult<DB::ErrorType>
where
    DB: DrawingBackend,
    CT: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    if !on {
        return Ok(());
    }
    let style = WHITE.stroke_width(6);
    for (points, dashed) in lines {
        if dashed {
            chart.draw_series(DashedLineSeries::new(points, 8, 4, style))?;
        } else {
            chart.draw_series(LineSeries::new(points, style))?;
        }
    }
    Ok(())
}

/// The segments of polyline `line`, without the zero-length ones. Thick lines are drawn segment
/// by segment: the bitmap backend joins a polyline's segments with miters, which shoot far out
/// where a robot's links fold back on themselves.
pub(crate) fn segments<P: Copy + PartialEq>(line: &[P]) -> impl Iterator<Item = [P; 2]> + '_ {
    line.windows(2)
        .filter(|pair| pair[0] != pair[1])
        .map(|pair| [pair[0], pair[1]])
}

/// The convex hull of `points`, counter-clockwise, without repeated points (Andrew's monotone
/// chain); fewer than three distinct points come back as they are, deduplicated.
pub(crate) fn convex_hull(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut sorted: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * sorted.len());
    for pass in 0..2 {
        let start = hull.len();
        let ordered: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(sorted.iter())
        } else {
            Box::new(sorted.iter().rev())
        };
        for &p in ordered {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::convex_hull;

    #[test]
    fn hull_of_a_square_with_inner_points() {
        let points = [
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.2, 0.7),
            (1.0, 1.0),
        ];
        let hull = convex_hull(&points);
        assert_eq!(hull, [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        assert_eq!(convex_hull(&[(1.0, 1.0), (1.0, 1.0)]), [(1.0, 1.0)]);
        assert!(convex_hull(&[(f64::NAN, 0.0)]).is_empty());
    }
}

//! Figures and self-contained HTML reports of nullspace runs.
//!
//! Every figure is drawn twice from one description ([`plot::Panel`]): as SVG and as PNG. Text
//! uses the DejaVu Sans font shipped in this crate (`fonts/`, Bitstream Vera licence), registered
//! with plotters' `ab_glyph` renderer, so no system font library is needed. `report.html` inlines
//! every figure (base64 SVG) and an interactive 3D replay of the runs (three.js 0.159, MIT,
//! vendored in `assets/`), and needs no network.

#![warn(missing_docs)]

mod arm;
mod figures;
mod html;
pub mod plot;
mod replay;
mod shapes;
mod tasks;

use std::sync::Once;

use nullspace_kinematics::KinematicModel;
use nullspace_objectives::Obstacle;
use nullspace_sim::SimulationLog;
use plotters::prelude::*;

pub use arm::ArmLayout;
pub use html::html;

/// Pixel width of every figure; a plot or a 3D view is 420 pixels high, a grid of small plots
/// (the joint figures) 230 pixels per row plus its title and legend.
pub const WIDTH: u32 = 960;

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// plotters failed to draw.
    #[error("drawing figure `{figure}`: {message}")]
    Draw {
        /// The figure.
        figure: String,
        /// What plotters said.
        message: String,
    },
    /// The PNG encoder failed.
    #[error("encoding figure `{figure}` as PNG: {message}")]
    Png {
        /// The figure.
        figure: String,
        /// What the encoder said.
        message: String,
    },
    /// Nothing to draw.
    #[error("a report needs at least one run")]
    NoRuns,
}

/// One run to draw: its log and a label (the solver's name in comparisons).
pub struct RunView<'a> {
    /// Legend label.
    pub label: &'a str,
    /// The run's log.
    pub log: &'a SimulationLog,
}

/// Everything a report shows.
pub struct ReportInput<'a> {
    /// Page and figure title.
    pub title: String,
    /// The robot (for the stroboscopic views and the limits).
    pub model: &'a dyn KinematicModel,
    /// Joint kinds (units of the joint figures) and the arm's tree (links of the stroboscopic
    /// views): [`ArmLayout::of`] a [`Robot`](nullspace_kinematics::Robot); the default for
    /// a serial chain of revolute joints.
    pub arm: ArmLayout,
    /// Radius of the platform footprint, drawn in the top view.
    pub footprint_radius: Option<f64>,
    /// Obstacles.
    pub obstacles: &'a [Obstacle],
    /// One or more runs of the same scenario.
    pub runs: Vec<RunView<'a>>,
    /// The summary table: header cells, then rows of cells.
    pub table: (Vec<String>, Vec<Vec<String>>),
    /// The scenario file's text.
    pub scenario: String,
    /// The self-collision damper's safety distance (m), drawn with the self clearance when
    /// the runs have one; `None` draws none.
    pub self_safety_distance: Option<f64>,
    /// The collision damper's safety distance to obstacles (m), drawn with the clearance when
    /// the runs have one; `None` draws none.
    pub safety_distance: Option<f64>,
}

/// A rendered figure.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem.
    pub name: String,
    /// Caption.
    pub title: String,
    /// The stacked task a per-task figure shows (`task_<name>_error`, under "Tasks" in
    /// `report.html`); `None` for the other figures.
    pub task: Option<String>,
    /// SVG document.
    pub svg: String,
    /// PNG file bytes.
    pub png: Vec<u8>,
}

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../fonts/DejaVuSans.ttf");
        // A font bundled at compile time that fails to parse is a build defect, not user input.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// Draws every figure of `input` as SVG and PNG.
pub fn render(input: &ReportInput<'_>) -> Result<Vec<Figure>, ReportError> {
    if input.runs.is_empty() {
        return Err(ReportError::NoRuns);
    }
    register_font();
    figures::specs(input)
        .into_iter()
        .map(|spec| {
            let mut figure = render_panels(spec.name, spec.title, &spec.panels)?;
            figure.task = spec.task;
            Ok(figure)
        })
        .collect()
}

/// Draws one figure of `panels` (stacked, each as high as [`plot::Panel::height`] says) as SVG
/// and PNG, for figures outside a run's report (parameter studies).
pub fn render_panels(
    name: impl Into<String>,
    title: String,
    panels: &[plot::Panel],
) -> Result<Figure, ReportError> {
    let name: String = name.into();
    register_font();
    let height = plot::figure_height(panels, WIDTH);
    let fail = |e: String| ReportError::Draw {
        figure: name.clone(),
        message: e,
    };
    let mut svg = String::new();
    {
        let area = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        plot::draw(&area, panels).map_err(|e| fail(format!("{e:?}")))?;
    }
    let mut rgb = vec![0u8; (WIDTH * height * 3) as usize];
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (WIDTH, height)).into_drawing_area();
        plot::draw(&area, panels).map_err(|e| fail(format!("{e:?}")))?;
    }
    let png = encode_png(&rgb, WIDTH, height).map_err(|message| ReportError::Png {
        figure: name.clone(),
        message,
    })?;
    Ok(Figure {
        name,
        title,
        task: None,
        svg,
        png,
    })
}

fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

//! The stroboscopic views (the paper's Fig. 2, 6 and 7): tool and platform paths, the robot every
//! few steps, obstacles in their true shapes; from above and in 3D, both to scale.

use nalgebra::Vector3;
use nullspace_kinematics::{KinematicModel, ShapeSource};
use nullspace_sim::SimulationLog;

use super::{DESIRED, FigureSpec, run_color};
use crate::ReportInput;
use crate::arm::tip_points;
use crate::plot::{Area, Panel, Plot2d, Plot3d, Series, Series3d, Sketch, Solid3d, View};
use crate::shapes::{Solid, top_outline};

/// About this many robots are drawn per run.
const SAMPLES: usize = 12;

type P3 = (f64, f64, f64);

/// One sample of the robot: links, joints, collision outlines from above, footprint rings.
struct Pose {
    lines: Vec<Vec<P3>>,
    joints: Vec<P3>,
    outlines: Vec<Vec<(f64, f64)>>,
    /// Each collision shape's silhouette points seen along the 3D view.
    silhouettes: Vec<Vec<P3>>,
    footprint: Option<Vec<P3>>,
}

/// The rows drawn: every `stride` rows and the last one.
fn sample_rows(rows: usize) -> Vec<usize> {
    let stride = (rows / SAMPLES).max(1);
    let mut picked: Vec<usize> = (0..rows).step_by(stride).collect();
    if let Some(&last) = picked.last()
        && last + 1 < rows
    {
        picked.push(rows - 1);
    }
    picked
}

/// The robot at rows `rows` of `log`.
fn poses(
    input: &ReportInput<'_>,
    log: &SimulationLog,
    rows: &[usize],
    view: &Vector3<f64>,
) -> Vec<Pose> {
    let model: &dyn KinematicModel = input.model;
    let mut data = model.new_data();
    let shapes = model.collision_shapes();
    rows.iter()
        .filter_map(|&k| {
            let q = log.q_row(k);
            model.compute(q, &mut data).ok()?;
            let b = data.base().translation.vector;
            let joints: Vec<P3> = data
                .joint_frames()
                .iter()
                .map(|f| (f.translation.x, f.translation.y, f.translation.z))
                .collect();
            let tips = tip_points(model, &input.arm, &data, q);
            let lines = input
                .arm
                .polylines((b.x, b.y, 0.0), (b.x, b.y, b.z), &joints, &tips);
            let mut outlines = Vec::new();
            let mut silhouettes = Vec::new();
            let mut footprint = None;
            for shape in shapes {
                let Some(link) = model.link_pose(&data, q, shape.link) else {
                    continue;
                };
                let solid = Solid::collision(shape, &link);
                let outline = top_outline(&solid);
                silhouettes.push(solid.silhouette(view));
                if shape.source == ShapeSource::Footprint {
                    footprint = Some(outline.iter().map(|p| (p.0, p.1, 0.0)).collect());
                }
                outlines.push(outline);
            }
            if footprint.is_none()
                && let Some(r) = input.footprint_radius
            {
                let ring: Vec<(f64, f64)> = (0..36)
                    .map(|i| {
                        let a = i as f64 / 36.0 * std::f64::consts::TAU;
                        (b.x + r * a.cos(), b.y + r * a.sin())
                    })
                    .collect();
                footprint = Some(ring.iter().map(|p| (p.0, p.1, 0.0)).collect());
                outlines.push(ring);
            }
            Some(Pose {
                lines,
                joints,
                outlines,
                silhouettes,
                footprint,
            })
        })
        .collect()
}

/// `name (solver)` in a comparison, `name` alone otherwise.
fn tagged(name: &str, run: &str, runs: usize) -> String {
    if runs > 1 {
        format!("{name} ({run})")
    } else {
        name.to_string()
    }
}

/// `t` rounded to milliseconds, without trailing zeros (`2.5`, `1`).
fn seconds(t: f64) -> String {
    let text = nullspace_fmt::Fixed(t, 3).to_string();
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// `strobe_top` and `strobe_3d`.
pub(super) fn strobe_figures(input: &ReportInput<'_>) -> Vec<FigureSpec> {
    let runs = input.runs.len();
    let first = input.runs[0].log;
    let base = input.model.base_kind();
    let mut top = Plot2d {
        title: "Top view: tool paths, platform path, the robot every few steps".into(),
        x_label: "x [m]".into(),
        y_label: "y [m]".into(),
        equal_aspect: true,
        halos: true,
        legend: crate::plot::Legend::Below,
        ..Default::default()
    };
    let mut space = Plot3d {
        title: "3D view: tool paths, the robot every few steps and its collision shapes at the end (same scale on every axis)"
            .into(),
        halos: true,
        ..Default::default()
    };
    let rows = sample_rows(first.rows());
    let every = rows.get(1).map_or(0.0, |&k| first.time[k] - first.time[0]);
    let view = View::toward_camera();
    let view = Vector3::new(view.0, view.1, view.2);
    for obstacle in input.obstacles {
        let solid = Solid::obstacle(obstacle);
        top.areas.push(Area {
            label: "obstacle".into(),
            points: top_outline(&solid),
        });
        space.solids.push(Solid3d {
            label: "obstacle".into(),
            edges: solid.edges(&view),
            hull: solid.silhouette(&view),
        });
    }
    // A comparison draws one 3D panel per run: overlaid, two robots of many bodies hide each
    // other. The top view keeps them together.
    let template = space.clone();
    let mut spaces: Vec<Plot3d> = Vec::new();
    for (r, run) in input.runs.iter().enumerate() {
        if runs > 1 {
            spaces.push(std::mem::replace(&mut space, template.clone()));
            space.title = format!("3D view: {}", run.label);
        }
        let color = run_color(r);
        let log = run.log;
        let rows = sample_rows(log.rows());
        let poses = poses(input, log, &rows, &view);
        let n = poses.len().max(2) as f64 - 1.0;
        let robot = tagged(
            &format!("robot every {} s", seconds(every)),
            run.label,
            runs,
        );
        for (i, pose) in poses.iter().enumerate() {
            // Earlier samples fainter: the robot's motion reads in time order.
            let opacity = 0.3 + 0.6 * i as f64 / n;
            let flat = |line: &Vec<P3>| line.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>();
            top.sketches.push(Sketch {
                label: robot.clone(),
                lines: pose.lines.iter().map(flat).collect(),
                joints: pose.joints.iter().map(|p| (p.0, p.1)).collect(),
                outlines: pose.outlines.clone(),
                shaded: Vec::new(),
                color: Some(color),
                opacity,
            });
            space.sketches.push(Sketch {
                label: robot.clone(),
                lines: pose.lines.clone(),
                joints: pose.joints.clone(),
                outlines: pose.footprint.iter().cloned().collect(),
                // The last pose's solids only: shaded at every sample, a still base piles
                // them into one blot.
                shaded: if i + 1 == poses.len() {
                    pose.silhouettes.clone()
                } else {
                    Vec::new()
                },
                color: Some(color),
                opacity,
            });
        }
        if base.coordinate_count() == 3 {
            top.series.push(Series {
                label: tagged("platform path", run.label, runs),
                points: (0..log.rows())
                    .map(|k| (log.q_row(k)[0], log.q_row(k)[1]))
                    .collect(),
                color,
                dashed: true,
            });
        }
        top.series.push(Series {
            label: tagged("tool path", run.label, runs),
            points: log.h.iter().map(|p| (p[0], p[1])).collect(),
            color,
            dashed: false,
        });
        space.series.push(Series3d {
            label: tagged("tool path", run.label, runs),
            points: log.h.iter().map(|p| (p[0], p[1], p[2])).collect(),
            color,
            dashed: false,
        });
    }
    spaces.push(space);
    if runs > 1 {
        // The first entry is the empty template the first run replaced.
        spaces.remove(0);
    }
    // The desired path last, on top of the actual ones.
    top.series.push(Series {
        label: "desired tool path".into(),
        points: first.hd.iter().map(|p| (p[0], p[1])).collect(),
        color: DESIRED,
        dashed: true,
    });
    for space in &mut spaces {
        space.series.push(Series3d {
            label: "desired tool path".into(),
            points: first.hd.iter().map(|p| (p[0], p[1], p[2])).collect(),
            color: DESIRED,
            dashed: true,
        });
    }
    vec![
        FigureSpec {
            name: "strobe_top".into(),
            task: None,
            title: "Stroboscopic view from above".into(),
            panels: vec![Panel::Flat(top)],
        },
        FigureSpec {
            name: "strobe_3d".into(),
            task: None,
            title: "Stroboscopic view in 3D".into(),
            panels: spaces.into_iter().map(Panel::Space).collect(),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::sample_rows;

    #[test]
    fn samples_include_the_first_and_last_rows() {
        assert_eq!(sample_rows(0), Vec::<usize>::new());
        assert_eq!(sample_rows(1), [0]);
        assert_eq!(sample_rows(5), [0, 1, 2, 3, 4]);
        let rows = sample_rows(301);
        assert_eq!((rows[0], rows[rows.len() - 1]), (0, 300));
        assert!(rows.len() <= 14, "{rows:?}");
    }
}

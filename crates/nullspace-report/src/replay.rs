//! The interactive 3D replay of `report.html`: the robot of every run (links through its
//! joints, collision shapes, footprint), the obstacles in their true shapes, the desired and
//! actual tool paths, drawn with three.js (vendored in `assets/`, MIT) under a time slider.
//!
//! The poses come from the same forward kinematics as the stroboscopic figures
//! ([`KinematicModel::compute`], [`ArmLayout::polylines`](crate::ArmLayout) and
//! [`KinematicModel::link_pose`]), sampled at no more than [`MAX_FRAMES`] rows per run, and are
//! embedded as one JSON document with lengths rounded to 0.1 mm.

use nalgebra::Isometry3;
use nullspace_kinematics::{KinematicModel, MeshPoints, Primitive, ShapeSource};
use nullspace_objectives::{Obstacle, ObstacleShape};
use serde_json::{Value, json};

use crate::arm::tip_points;
use crate::figures::{DESIRED, run_color};
use crate::{ReportInput, RunView};

/// At most this many frames per run (the last row always among them).
pub const MAX_FRAMES: usize = 2000;

/// three.js 0.159.0, the UMD build (`assets/README.md` says where it comes from).
const THREE: &str = include_str!("../assets/three.min.js");
/// three.js's `ConvexHull` and `ConvexGeometry` (examples, MIT) for a classic script: the hulls
/// of mesh collision shapes.
const HULL: &str = include_str!("../assets/convex-hull.js");
/// The page script of the replay.
const SCRIPT: &str = include_str!("../assets/replay.js");

/// The rows shown: every `stride` rows, so that at most [`MAX_FRAMES`] are taken, and the last.
pub(crate) fn frame_rows(rows: usize) -> Vec<usize> {
    if rows <= MAX_FRAMES {
        return (0..rows).collect();
    }
    // At most MAX_FRAMES - 1 rows from the stride, and the last.
    let stride = (rows - 1).div_ceil(MAX_FRAMES - 2);
    let mut picked: Vec<usize> = (0..rows).step_by(stride).collect();
    if let Some(&last) = picked.last()
        && last + 1 < rows
    {
        picked.push(rows - 1);
    }
    picked
}

/// `v` rounded to 1e-4 (0.1 mm for lengths); `null` when not finite.
fn round(v: f64) -> Value {
    if v.is_finite() {
        json!((v * 1e4).round() / 1e4 + 0.0)
    } else {
        Value::Null
    }
}

/// Points as one flat array `[x0, y0, z0, x1, ...]`.
fn flat(points: impl IntoIterator<Item = (f64, f64, f64)>) -> Value {
    Value::Array(
        points
            .into_iter()
            .flat_map(|p| [round(p.0), round(p.1), round(p.2)])
            .collect(),
    )
}

/// A pose as `[x, y, z, qx, qy, qz, qw]` (three.js's quaternion order).
fn pose(iso: &Isometry3<f64>) -> [Value; 7] {
    let t = iso.translation.vector;
    let q = iso.rotation.coords;
    [t.x, t.y, t.z, q.x, q.y, q.z, q.w].map(round)
}

/// At most this many vertices of a collision mesh are drawn (evenly strided).
const MESH_POINTS: usize = 600;

/// A robot primitive; cylinders and capsules lie along their local z; a mesh as (some of) its
/// vertices, in the shape's frame, of which the page draws the convex hull.
fn primitive(primitive: &Primitive) -> Value {
    match *primitive {
        Primitive::Box { size } => json!({"kind": "box", "size": [size.x, size.y, size.z]}),
        Primitive::Mesh(ref mesh) => hull(mesh),
        Primitive::Cylinder { radius, length } => {
            json!({"kind": "cylinder", "radius": radius, "length": length})
        }
        Primitive::Sphere { radius } => json!({"kind": "sphere", "radius": radius}),
        Primitive::Capsule { radius, length } => {
            json!({"kind": "capsule", "radius": radius, "length": length})
        }
    }
}

/// A mesh as (some of) its vertices, of which the page draws the convex hull.
fn hull(mesh: &MeshPoints) -> Value {
    let points = mesh.points();
    let stride = points.len().div_ceil(MESH_POINTS).max(1);
    let kept = points.iter().step_by(stride).map(|p| (p.x, p.y, p.z));
    json!({"kind": "hull", "points": flat(kept)})
}

/// An obstacle; a mesh as its hull's points in the obstacle's frame (drawn grey like the rest).
fn obstacle(obstacle: &Obstacle) -> Value {
    let mut shape = match obstacle.shape {
        ObstacleShape::Mesh(ref mesh) => hull(mesh),
        ObstacleShape::Sphere { radius } => json!({"kind": "sphere", "radius": radius}),
        ObstacleShape::Box { size } => json!({"kind": "box", "size": [size.x, size.y, size.z]}),
        ObstacleShape::Cylinder { radius, height } => {
            json!({"kind": "cylinder", "radius": radius, "length": height})
        }
    };
    shape["name"] = json!(obstacle.name);
    shape["pose"] = json!(pose(&obstacle.pose));
    shape
}

/// `#rrggbb` of palette colour `index`.
fn hex(index: usize) -> String {
    let c = crate::plot::color(index);
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// One run: its frames' times, the robot's link polylines, joints, shape poses, tool and base.
fn run(input: &ReportInput<'_>, index: usize, view: &RunView<'_>) -> Value {
    let model: &dyn KinematicModel = input.model;
    let log = view.log;
    let shapes = model.collision_shapes();
    let has_footprint = shapes.iter().any(|s| s.source == ShapeSource::Footprint);
    // A footprint given only as a radius: a thin disc on the floor under the base.
    let disc = input.footprint_radius.filter(|_| !has_footprint);
    let mut kinds: Vec<Value> = shapes
        .iter()
        .map(|s| {
            let mut kind = primitive(&s.primitive);
            kind["footprint"] = json!(s.source == ShapeSource::Footprint);
            kind
        })
        .collect();
    if let Some(radius) = disc {
        kinds
            .push(json!({"kind": "cylinder", "radius": radius, "length": 0.02, "footprint": true}));
    }
    let mobile = model.base_kind().coordinate_count() == 3;
    let mut data = model.new_data();
    let (mut time, mut lines, mut joints, mut poses) = (vec![], vec![], vec![], vec![]);
    let (mut tool, mut base) = (vec![], vec![]);
    for k in frame_rows(log.rows()) {
        let (Some(&t), Some(h)) = (log.time.get(k), log.h.get(k)) else {
            continue;
        };
        let q = log.q_row(k);
        if model.compute(q, &mut data).is_err() {
            continue;
        }
        let b = data.base();
        let at = b.translation.vector;
        let frames: Vec<(f64, f64, f64)> = data
            .joint_frames()
            .iter()
            .map(|f| (f.translation.x, f.translation.y, f.translation.z))
            .collect();
        let tips = tip_points(model, &input.arm, &data, q);
        let polylines = input
            .arm
            .polylines((at.x, at.y, 0.0), (at.x, at.y, at.z), &frames, &tips);
        let mut placed: Vec<Value> = Vec::with_capacity(7 * kinds.len());
        for shape in shapes {
            // A shape on a link the model cannot place is drawn at the origin.
            let link = model.link_pose(&data, q, shape.link);
            let at = link.map_or(Isometry3::identity(), |link| link * shape.origin);
            placed.extend(pose(&at));
        }
        if disc.is_some() {
            let mut floor = *b;
            floor.translation.vector.z = 0.01;
            placed.extend(pose(&floor));
        }
        time.push(round(t));
        lines.push(Value::Array(polylines.into_iter().map(flat).collect()));
        joints.push(flat(frames));
        poses.push(Value::Array(placed));
        tool.push((h[0], h[1], h[2]));
        base.push((at.x, at.y, 0.0));
    }
    json!({
        "label": view.label,
        "color": hex(run_color(index)),
        "t": time,
        "shapes": kinds,
        "lines": lines,
        "joints": joints,
        "poses": poses,
        "tool": flat(tool),
        "base": if mobile { flat(base) } else { Value::Null },
    })
}

/// The replay's data as JSON, safe inside a `<script>` element (every `<` escaped).
pub(crate) fn data(input: &ReportInput<'_>) -> String {
    let first = input.runs.first().map(|r| r.log);
    let desired = first.map_or(Value::Array(vec![]), |log| {
        flat(
            frame_rows(log.rows())
                .into_iter()
                .filter_map(|k| log.hd.get(k).map(|p| (p[0], p[1], p[2]))),
        )
    });
    let value = json!({
        "runs": input.runs.iter().enumerate().map(|(i, r)| run(input, i, r)).collect::<Vec<_>>(),
        "desired": desired,
        "desiredColor": hex(DESIRED),
        "obstacles": input.obstacles.iter().map(obstacle).collect::<Vec<_>>(),
    });
    value.to_string().replace('<', "\\u003c")
}

/// The replay section of the page: the view, its controls, the data and the scripts.
pub(crate) fn section(input: &ReportInput<'_>) -> String {
    let mut html = String::from(
        "<h2>3D replay</h2>\n<div id=\"replay\" data-replay=\"loading\">\n<div id=\"replay-view\"></div>\n<div class=\"replay-bar\"><button id=\"replay-play\" type=\"button\">Play</button> <input id=\"replay-slider\" type=\"range\" min=\"0\" max=\"0\" step=\"any\" value=\"0\" aria-label=\"time\"> <output id=\"replay-time\">t = 0 s</output> <select id=\"replay-speed\" aria-label=\"speed\"><option value=\"0.25\">0.25×</option><option value=\"0.5\">0.5×</option><option value=\"1\" selected>1×</option><option value=\"2\">2×</option><option value=\"4\">4×</option></select> <label><input id=\"replay-follow\" type=\"checkbox\"> follow the robot</label> <button id=\"replay-reset\" type=\"button\">Reset view</button> <span id=\"replay-runs\"></span></div>\n<p id=\"replay-status\" class=\"replay-note\">The replay needs JavaScript and WebGL.</p>\n</div>\n",
    );
    html.push_str("<script type=\"application/json\" id=\"replay-data\">");
    html.push_str(&data(input));
    html.push_str("</script>\n<script>\n");
    html.push_str(THREE);
    html.push_str("\n</script>\n<script>\n");
    html.push_str(HULL);
    html.push_str("\n</script>\n<script>\n");
    html.push_str(SCRIPT);
    html.push_str("\n</script>\n");
    html
}

/// The CSS of the replay section; `body.replay-full` shows it alone, filling the window.
pub(crate) const STYLE: &str = "#replay-view{position:relative;height:560px;border:1px solid #ddd;background:#fbfbfb}#replay-view canvas{display:block;cursor:grab}.replay-bar{display:flex;flex-wrap:wrap;align-items:center;gap:6px;padding:6px 0}.replay-bar input[type=range]{flex:1;min-width:200px}#replay-time{font-variant-numeric:tabular-nums;min-width:11em}.replay-run{margin-left:8px;white-space:nowrap}.replay-swatch{display:inline-block;width:12px;height:12px;margin-right:3px;vertical-align:-1px}.replay-note{color:#555;font-size:90%;margin:0}body.replay-full{margin:0;max-width:none;overflow:hidden}body.replay-full #replay{position:fixed;inset:0;background:#fff;z-index:10;padding:0 8px}body.replay-full #replay-view{height:calc(100vh - 84px);border:0}body.replay-full .replay-bar{height:40px;padding:0}";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_capped_and_keep_the_last_row() {
        assert_eq!(frame_rows(0), Vec::<usize>::new());
        assert_eq!(frame_rows(3), [0, 1, 2]);
        assert_eq!(frame_rows(MAX_FRAMES), (0..MAX_FRAMES).collect::<Vec<_>>());
        let rows = frame_rows(100_001);
        assert!(rows.len() <= MAX_FRAMES, "{}", rows.len());
        assert_eq!((rows[0], rows[rows.len() - 1]), (0, 100_000));
    }

    #[test]
    fn a_mesh_sends_at_most_its_cap_of_vertices() {
        let points: Vec<nalgebra::Point3<f64>> = (0..1500)
            .map(|i| nalgebra::Point3::new(i as f64 * 1e-3, 0.0, 0.5))
            .collect();
        let mesh = Primitive::Mesh(nullspace_kinematics::MeshPoints::new(points, "arm.stl"));
        let shape = primitive(&mesh);
        assert_eq!(shape["kind"], "hull");
        let sent = shape["points"].as_array().unwrap();
        assert_eq!(sent.len(), 3 * 500);
        assert_eq!(sent[3], json!(0.003));
    }

    #[test]
    fn a_mesh_obstacle_is_sent_as_hull_points_with_its_pose() {
        let points = vec![
            nalgebra::Point3::new(0.0, 0.0, 0.0),
            nalgebra::Point3::new(0.25, 0.0, 0.0),
            nalgebra::Point3::new(0.0, 0.5, 0.0),
            nalgebra::Point3::new(0.0, 0.0, 0.125),
        ];
        let crate_ = Obstacle {
            name: "crate".into(),
            shape: ObstacleShape::Mesh(nullspace_kinematics::MeshPoints::new(points, "c.stl")),
            pose: Isometry3::translation(1.0, 2.0, 0.5),
        };
        let shape = obstacle(&crate_);
        assert_eq!(shape["kind"], "hull");
        assert_eq!(shape["name"], "crate");
        assert_eq!(
            shape["points"],
            json!([
                0.0, 0.0, 0.0, 0.25, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.125
            ])
        );
        assert_eq!(shape["pose"], json!([1.0, 2.0, 0.5, 0.0, 0.0, 0.0, 1.0]));
    }

    #[test]
    fn numbers_are_rounded_and_json_stays_inside_its_script() {
        assert_eq!(round(0.123_456_7).to_string(), "0.1235");
        assert_eq!(round(-0.000_01).to_string(), "0.0");
        assert_eq!(round(f64::NAN), Value::Null);
        let box_ = Obstacle {
            name: "</script><b>".into(),
            shape: ObstacleShape::Box {
                size: nalgebra::Vector3::new(0.2, 0.3, 0.4),
            },
            pose: Isometry3::translation(1.0, 2.0, 0.5),
        };
        let text = obstacle(&box_).to_string().replace('<', "\\u003c");
        assert!(!text.contains('<'));
        let back: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["name"], "</script><b>");
        assert_eq!(back["pose"], json!([1.0, 2.0, 0.5, 0.0, 0.0, 0.0, 1.0]));
    }
}

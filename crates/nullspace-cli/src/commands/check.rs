//! `nullspace check`: what a robot is: its chain, coordinates, inputs, limits and the collision
//! bodies that obstacle avoidance sees, and the self-collision pairs kept.

use nullspace_fmt::Fixed;
use std::fmt::Write as _;

use nullspace_kinematics::{
    JointKind, KinematicModel, PairExclusion, Primitive, Robot, ShapeSource,
};
use nullspace_objectives::CollisionModel;

use crate::CliError;

/// `nullspace check`: the chain, coordinates, inputs, limits and collision bodies.
pub fn check_text(robot: &Robot) -> Result<String, CliError> {
    let mut out = String::new();
    let chain = robot.chain();
    let _ = writeln!(out, "robot {}: OK", robot.name());
    let _ = writeln!(
        out,
        "base   {} on link `{}`",
        robot.base_kind(),
        chain.base_link
    );
    if let Some(drive) = robot.differential_drive() {
        let limit = drive.max_speed().map_or("no speed limit".to_string(), |m| {
            format!("at most {m} rad/s")
        });
        let _ = writeln!(
            out,
            "wheels radius {} m, track width {} m, {limit}",
            nullspace_fmt::Number(drive.radius()),
            nullspace_fmt::Number(drive.track_width())
        );
    }
    let _ = writeln!(out, "tip    link `{}`", chain.tip_link);
    if robot.tip_links().len() > 1 {
        let tips: Vec<String> = robot.tip_links().iter().map(|t| format!("`{t}`")).collect();
        let _ = writeln!(out, "tips   {} (one tree)", tips.join(", "));
    }
    let what = if chain.is_serial() { "chain" } else { "tree " };
    let _ = writeln!(out, "{what}  {} moving joints", chain.joints.len());
    let _ = writeln!(
        out,
        "links  {} (frames for [[tasks]]): {}",
        robot.link_names().len(),
        robot.link_names().join(", ")
    );
    let width = robot
        .coordinate_names()
        .iter()
        .chain(robot.input_names())
        .map(|n| n.len())
        .max()
        .unwrap_or(0)
        .max(8);
    for joint in &chain.joints {
        let kind = match joint.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        let t = joint.origin.translation.vector;
        let (roll, pitch, yaw) = joint.origin.rotation.euler_angles();
        let a = joint.axis;
        let _ = writeln!(
            out,
            "  {:<width$} {:<9} origin xyz [{}, {}, {}] rpy [{}, {}, {}] axis [{:.3}, {:.3}, {:.3}]",
            joint.name,
            kind,
            Fixed(t.x, 4),
            Fixed(t.y, 4),
            Fixed(t.z, 4),
            // + 0.0 prints -0 as 0.
            Fixed(roll + 0.0, 4),
            Fixed(pitch + 0.0, 4),
            Fixed(yaw + 0.0, 4),
            a.x,
            a.y,
            a.z
        );
    }
    let limits = robot.limits();
    let _ = writeln!(out, "coordinates ({}):", robot.nq());
    for (i, name) in robot.coordinate_names().iter().enumerate() {
        let _ = writeln!(
            out,
            "  {:<width$} [{}, {}]",
            name,
            fmt_limit(limits.position_lower[i]),
            fmt_limit(limits.position_upper[i])
        );
    }
    let _ = writeln!(out, "inputs ({}):", robot.nv());
    for (i, name) in robot.input_names().iter().enumerate() {
        let _ = writeln!(
            out,
            "  {:<width$} |v| <= {}",
            name,
            fmt_limit(limits.velocity[i])
        );
    }
    bodies(&mut out, robot)?;
    Ok(out)
}

fn fmt_limit(x: f64) -> String {
    if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        Fixed(x, 4).to_string()
    }
}

/// One line per collision body: link, shape, size and where it comes from, as the collision
/// layer builds it (meshes as convex hulls).
fn bodies(out: &mut String, robot: &Robot) -> Result<(), CliError> {
    let model = CollisionModel::new(robot, Vec::new())?;
    let shapes = robot.collision_shapes();
    let skipped = robot.warnings().len();
    let _ = write!(out, "collision bodies ({})", shapes.len());
    if skipped > 0 {
        let _ = write!(out, "; {skipped} skipped (see the warnings)");
    }
    let _ = writeln!(out, ":");
    if shapes.is_empty() {
        let _ = writeln!(out, "  none: obstacle avoidance sees nothing of this robot");
        return Ok(());
    }
    let rows: Vec<[String; 4]> = shapes
        .iter()
        .zip(model.bodies())
        .map(|(shape, body)| {
            let link = robot
                .link_names()
                .get(shape.link)
                .cloned()
                .unwrap_or_default();
            let (kind, size) = match &shape.primitive {
                Primitive::Box { size } => (
                    "box",
                    format!(
                        "{} x {} x {} m",
                        Fixed(size.x, 4),
                        Fixed(size.y, 4),
                        Fixed(size.z, 4)
                    ),
                ),
                Primitive::Cylinder { radius, length } => (
                    "cylinder",
                    format!(
                        "radius {} m, length {} m",
                        Fixed(*radius, 4),
                        Fixed(*length, 4)
                    ),
                ),
                Primitive::Sphere { radius } => {
                    ("sphere", format!("radius {} m", Fixed(*radius, 4)))
                }
                Primitive::Capsule { radius, length } => (
                    "capsule",
                    format!(
                        "radius {} m, length {} m",
                        Fixed(*radius, 4),
                        Fixed(*length, 4)
                    ),
                ),
                Primitive::Mesh(_) => ("mesh hull", hull_size(body)),
            };
            let source = match (&shape.primitive, shape.source) {
                (Primitive::Mesh(mesh), _) => format!("mesh {}", mesh.path().display()),
                (_, ShapeSource::Urdf) => "URDF collision".into(),
                (_, ShapeSource::Footprint) => "manifest footprint".into(),
                (_, ShapeSource::ManifestCapsule) => "manifest capsule".into(),
            };
            [link, kind.to_string(), size, source]
        })
        .collect();
    let width = |i: usize| rows.iter().map(|r| r[i].len()).max().unwrap_or(0);
    let (w0, w1, w2) = (width(0).max(4), width(1).max(5), width(2).max(4));
    let _ = writeln!(
        out,
        "  {:<w0$} {:<w1$} {:<w2$} source",
        "link", "shape", "size"
    );
    for [link, kind, size, source] in &rows {
        let _ = writeln!(out, "  {link:<w0$} {kind:<w1$} {size:<w2$} {source}");
    }
    unused(out, robot);
    self_pairs(out, robot, &model);
    Ok(())
}

/// The URDF collision shapes the robot does not use, each with why.
fn unused(out: &mut String, robot: &Robot) {
    let unused = robot.unused_collisions();
    if unused.is_empty() {
        return;
    }
    let shapes: usize = unused.iter().map(|u| u.shapes).sum();
    let _ = writeln!(
        out,
        "collision shapes not used ({shapes} on {} links):",
        unused.len()
    );
    let width = unused.iter().map(|u| u.link.len()).max().unwrap_or(0);
    for u in unused {
        let _ = writeln!(out, "  {:<width$} {} x, {}", u.link, u.shapes, u.reason);
    }
}

/// The self-collision pairs kept, and how many each rule excluded.
fn self_pairs(out: &mut String, robot: &Robot, model: &CollisionModel) {
    if robot.self_collision().is_none() {
        let _ = writeln!(
            out,
            "self-collision: off ([collision] srdf, self_exclude or self_collision = true in the manifest)"
        );
        return;
    }
    let pairs = model.self_pairs();
    let excluded = [
        (PairExclusion::SameGroup, "on one rigid group"),
        (PairExclusion::Adjacent, "adjacent"),
        (PairExclusion::Srdf, "SRDF"),
        (PairExclusion::Manifest, "manifest"),
    ]
    .map(|(reason, label)| format!("{} {label}", pairs.excluded(reason)))
    .join(", ");
    let _ = writeln!(
        out,
        "self-collision pairs ({} kept; excluded: {excluded}):",
        pairs.pairs().len()
    );
    let link = |body: usize| {
        let index = model.bodies()[body].link;
        robot.link_names().get(index).cloned().unwrap_or_default()
    };
    // One line per link pair, with how many body pairs it holds when more than one.
    let mut names: Vec<(String, String, usize)> = Vec::new();
    for p in pairs.pairs() {
        let (a, b) = (link(p.a), link(p.b));
        match names.iter_mut().find(|(x, y, _)| *x == a && *y == b) {
            Some((_, _, count)) => *count += 1,
            None => names.push((a, b, 1)),
        }
    }
    let width = names.iter().map(|(a, _, _)| a.len()).max().unwrap_or(0);
    for (a, b, count) in &names {
        if *count > 1 {
            let _ = writeln!(out, "  {a:<width$} - {b} ({count} body pairs)");
        } else {
            let _ = writeln!(out, "  {a:<width$} - {b}");
        }
    }
}

/// A hull's vertex count (and what simplification did) and the sides of its bounding box.
fn hull_size(body: &nullspace_objectives::Body) -> String {
    let e = body.extents();
    let box_sides = format!(
        "box {} x {} x {} m",
        Fixed(e.x, 4),
        Fixed(e.y, 4),
        Fixed(e.z, 4)
    );
    let Some(hull) = body.hull() else {
        return box_sides;
    };
    let mut vertices = if hull.vertices < hull.exact_vertices {
        format!(
            "{} vertices (of {}, dilated {} m)",
            hull.vertices,
            hull.exact_vertices,
            Fixed(hull.border, 4)
        )
    } else {
        format!("{} vertices", hull.vertices)
    };
    if hull.thickening > 0.0 {
        let _ = write!(
            vertices,
            " (flat mesh, thickened {} m)",
            Fixed(hull.thickening, 4)
        );
    }
    format!("{vertices}, {box_sides}")
}

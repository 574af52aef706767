//! Convex hulls of mesh collision shapes, optionally simplified so that they still contain the
//! mesh.
//!
//! The exact hull is parry's quickhull of the mesh's vertices. A cap on its vertices
//! ([`MeshPoints::max_hull_vertices`]) keeps that many of them, chosen greedily (start with a
//! large tetrahedron, then add the vertex farthest outside the current hull), and dilates their
//! hull by the largest distance of a dropped vertex: the simplified body contains the exact
//! hull and is at most that distance larger. A flat or one-dimensional mesh (a plate, a single
//! point) has no volume to hull: it is thickened first, along each axis, by [`THICKENING`] or
//! 0.2 % of its size, whichever is larger (quickhull needs that much to see a volume).

use nullspace_kinematics::MeshPoints;
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{ConvexPolyhedron, SharedShape};
use parry3d_f64::transformation::try_convex_hull;

/// How far (m), at least, a mesh without volume is thickened on each side, along each axis.
pub const THICKENING: f64 = 5e-4;

/// The thickening relative to the diagonal of the mesh's bounding box, when that is larger.
const RELATIVE_THICKENING: f64 = 2e-3;

/// A mesh's collision hull and what it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullInfo {
    /// Distinct vertices of the mesh.
    pub mesh_vertices: usize,
    /// Vertices of the exact convex hull.
    pub exact_vertices: usize,
    /// Vertices of the hull used (the exact one's, or fewer when simplified).
    pub vertices: usize,
    /// How far (m) the simplified hull is dilated to contain the exact one (0 when exact).
    pub border: f64,
    /// How far (m) a mesh without volume was thickened on each side (0 for a mesh with
    /// volume): [`THICKENING`] or 0.2 % of its bounding box's diagonal, whichever is larger.
    pub thickening: f64,
}

/// The collision shape of `mesh`; `None` for a mesh without points.
pub(super) fn mesh_hull(mesh: &MeshPoints) -> Option<(SharedShape, HullInfo)> {
    let points: Vec<Vector> = mesh
        .points()
        .iter()
        .map(|p| Vector::new(p.x, p.y, p.z))
        .collect();
    if points.is_empty() {
        return None;
    }
    let (hull, thickening) = match exact_hull(&points) {
        Some(hull) => (hull, 0.0),
        None => {
            let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
            let by = THICKENING.max(RELATIVE_THICKENING * lo.distance(hi));
            (exact_hull(&thicken(&points, by))?, by)
        }
    };
    let mut info = HullInfo {
        mesh_vertices: points.len(),
        exact_vertices: hull.len(),
        vertices: hull.len(),
        border: 0.0,
        thickening,
    };
    match mesh.max_hull_vertices() {
        Some(max) if max >= 4 && hull.len() > max => {
            let simplified = simplify(&hull, max).and_then(|(kept, border)| {
                let shape = if border > 0.0 {
                    SharedShape::round_convex_hull(&kept, border)?
                } else {
                    SharedShape::convex_hull(&kept)?
                };
                Some((shape, kept.len(), border))
            });
            // A simplified hull too thin for quickhull (a sliver of a flat mesh): keep the exact
            // one, which always contains the mesh.
            let Some((shape, vertices, border)) = simplified else {
                return Some((SharedShape::convex_hull(&hull)?, info));
            };
            info.vertices = vertices;
            info.border = border;
            Some((shape, info))
        }
        _ => Some((SharedShape::convex_hull(&hull)?, info)),
    }
}

/// The vertices of the convex hull of `points`, if it has volume.
fn exact_hull(points: &[Vector]) -> Option<Vec<Vector>> {
    let (vertices, indices) = try_convex_hull(points).ok()?;
    let polyhedron = ConvexPolyhedron::from_convex_mesh(vertices, &indices)?;
    let vertices = polyhedron.points().to_vec();
    let volume = polyhedron_volume(&polyhedron);
    (vertices.len() >= 4 && volume > 0.0).then_some(vertices)
}

fn polyhedron_volume(polyhedron: &ConvexPolyhedron) -> f64 {
    let aabb = polyhedron.local_aabb();
    let extents = aabb.maxs - aabb.mins;
    // A hull whose box is thinner than a nanometre in some direction is flat for our purposes.
    if extents.min_element() < 1e-9 {
        0.0
    } else {
        extents.x * extents.y * extents.z
    }
}

/// Each point moved by +-`by` along each axis: the Minkowski sum with a small octahedron.
fn thicken(points: &[Vector], by: f64) -> Vec<Vector> {
    let mut out = Vec::with_capacity(points.len() * 6);
    for p in points {
        for axis in [Vector::X, Vector::Y, Vector::Z] {
            out.push(*p + axis * by);
            out.push(*p - axis * by);
        }
    }
    out
}

/// At most `max` of the hull vertices `hull`, and the largest distance of any of `hull` to
/// their hull.
fn simplify(hull: &[Vector], max: usize) -> Option<(Vec<Vector>, f64)> {
    let mut kept = initial_tetrahedron(hull)?;
    while kept.len() < max {
        let Ok((vertices, triangles)) = try_convex_hull(&kept) else {
            break;
        };
        let centre = vertices.iter().copied().sum::<Vector>() / vertices.len() as f64;
        let planes: Vec<(Vector, f64)> = triangles
            .iter()
            .filter_map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                let mut normal = (b - a).cross(c - a).try_normalize()?;
                if normal.dot(centre - a) > 0.0 {
                    normal = -normal;
                }
                Some((normal, normal.dot(a)))
            })
            .collect();
        let outside = |p: &Vector| {
            planes
                .iter()
                .map(|(n, d)| n.dot(*p) - d)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let Some((farthest, distance)) = hull
            .iter()
            .map(|p| (*p, outside(p)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
        else {
            break;
        };
        if distance <= 1e-12 {
            break;
        }
        kept.push(farthest);
    }
    let polyhedron = ConvexPolyhedron::from_convex_hull(&kept)?;
    let border = hull
        .iter()
        .map(|p| polyhedron.distance_to_local_point(*p, true))
        .fold(0.0, f64::max);
    Some((polyhedron.points().to_vec(), border))
}

/// Four vertices spanning a large tetrahedron: an extreme vertex, the one farthest from it,
/// the one farthest from their line, the one farthest from their plane.
fn initial_tetrahedron(hull: &[Vector]) -> Option<Vec<Vector>> {
    let farthest = |score: &dyn Fn(&Vector) -> f64| {
        hull.iter()
            .copied()
            .max_by(|a, b| score(a).total_cmp(&score(b)))
    };
    let a = farthest(&|p| -p.x)?;
    let b = farthest(&|p| p.distance_squared(a))?;
    let axis = (b - a).try_normalize()?;
    let c = farthest(&|p| (*p - a).reject_from_normalized(axis).length_squared())?;
    let normal = (b - a).cross(c - a).try_normalize()?;
    let d = farthest(&|p| (*p - a).dot(normal).abs())?;
    ((d - a).dot(normal).abs() > 1e-12).then(|| vec![a, b, c, d])
}

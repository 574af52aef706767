//! Obstacles and robot collision shapes as drawable geometry: silhouettes (points whose
//! projected convex hull is the shape's outline seen along a direction) and wireframe edges.

use nalgebra::{Isometry3, Point3, Unit, Vector3};
use nullspace_kinematics::{CollisionShape, Primitive};
use nullspace_objectives::{Obstacle, ObstacleShape};

type P3 = (f64, f64, f64);

/// A convex solid in its local frame (cylinders and capsules along local z, centred; a mesh
/// as the convex hull of its vertices).
#[derive(Debug, Clone, PartialEq)]
enum Form {
    Cuboid { half: Vector3<f64> },
    Cylinder { radius: f64, half: f64 },
    Ball { radius: f64 },
    Capsule { radius: f64, half: f64 },
    Hull { points: Vec<Point3<f64>> },
}

/// A solid at a world pose.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Solid {
    form: Form,
    pose: Isometry3<f64>,
}

/// Samples on a full circle.
const CIRCLE: usize = 36;

impl Solid {
    /// An obstacle in its true shape.
    pub(crate) fn obstacle(obstacle: &Obstacle) -> Self {
        let form = match obstacle.shape {
            ObstacleShape::Mesh(ref mesh) => Form::Hull {
                points: mesh.points().to_vec(),
            },
            ObstacleShape::Sphere { radius } => Form::Ball { radius },
            ObstacleShape::Box { size } => Form::Cuboid { half: size / 2.0 },
            ObstacleShape::Cylinder { radius, height } => Form::Cylinder {
                radius,
                half: height / 2.0,
            },
        };
        Solid {
            form,
            pose: obstacle.pose,
        }
    }

    /// A robot's collision shape on a link at world pose `link`.
    pub(crate) fn collision(shape: &CollisionShape, link: &Isometry3<f64>) -> Self {
        let form = match &shape.primitive {
            Primitive::Box { size } => Form::Cuboid { half: size / 2.0 },
            Primitive::Cylinder { radius, length } => Form::Cylinder {
                radius: *radius,
                half: length / 2.0,
            },
            Primitive::Sphere { radius } => Form::Ball { radius: *radius },
            Primitive::Capsule { radius, length } => Form::Capsule {
                radius: *radius,
                half: length / 2.0,
            },
            Primitive::Mesh(mesh) => Form::Hull {
                points: mesh.points().to_vec(),
            },
        };
        Solid {
            form,
            pose: link * shape.origin,
        }
    }

    fn world(&self, local: Point3<f64>) -> P3 {
        let p = self.pose * local;
        (p.x, p.y, p.z)
    }

    fn axis(&self) -> Vector3<f64> {
        self.pose * Vector3::z()
    }

    /// Points whose convex hull, projected along `view` (towards the viewer), is the solid's
    /// outline: a box's corners, a cylinder's end circles, circles facing the viewer for balls
    /// and capsule ends.
    pub(crate) fn silhouette(&self, view: &Vector3<f64>) -> Vec<P3> {
        let centre = self.pose.translation.vector;
        match &self.form {
            Form::Cuboid { half } => corners(*half).map(|c| self.world(c)).to_vec(),
            Form::Cylinder { radius, half } => [-*half, *half]
                .iter()
                .flat_map(|&z| circle(centre + self.axis() * z, &self.axis(), *radius))
                .collect(),
            Form::Ball { radius } => circle(centre, view, *radius),
            Form::Capsule { radius, half } => [-*half, *half]
                .iter()
                .flat_map(|&z| circle(centre + self.axis() * z, view, *radius))
                .collect(),
            Form::Hull { points } => points.iter().map(|p| self.world(*p)).collect(),
        }
    }

    /// Edges of a wireframe seen along `view`: a box's twelve edges; a cylinder's or capsule's
    /// end circles and the two side lines of its outline; a ball's outline and equator.
    pub(crate) fn edges(&self, view: &Vector3<f64>) -> Vec<Vec<P3>> {
        let centre = self.pose.translation.vector;
        let axis = self.axis();
        let sides = |radius: f64, half: f64| -> Vec<Vec<P3>> {
            let across = axis.cross(view);
            if across.norm() < 1e-9 {
                return Vec::new();
            }
            let across = across.normalize() * radius;
            [1.0, -1.0]
                .iter()
                .map(|s| {
                    let a = centre + across * *s - axis * half;
                    let b = centre + across * *s + axis * half;
                    vec![(a.x, a.y, a.z), (b.x, b.y, b.z)]
                })
                .collect()
        };
        let closed = |mut ring: Vec<P3>| {
            ring.extend(ring.first().copied());
            ring
        };
        match &self.form {
            Form::Cuboid { half } => {
                let c = corners(*half).map(|c| self.world(c));
                // Corner k has bit 0 for x, bit 1 for y, bit 2 for z: edges join corners one bit apart.
                (0..8)
                    .flat_map(|a: usize| [1, 2, 4].map(move |bit| (a, a ^ bit)))
                    .filter(|(a, b)| a < b)
                    .map(|(a, b)| vec![c[a], c[b]])
                    .collect()
            }
            Form::Cylinder { radius, half } => {
                let mut edges: Vec<Vec<P3>> = [-*half, *half]
                    .iter()
                    .map(|&z| closed(circle(centre + axis * z, &axis, *radius)))
                    .collect();
                edges.extend(sides(*radius, *half));
                edges
            }
            Form::Ball { radius } => vec![
                closed(circle(centre, view, *radius)),
                closed(circle(centre, &axis, *radius)),
            ],
            Form::Capsule { radius, half } => {
                let mut edges: Vec<Vec<P3>> = [-*half, *half]
                    .iter()
                    .map(|&z| closed(circle(centre + axis * z, view, *radius)))
                    .collect();
                edges.extend(sides(*radius, *half));
                edges
            }
            // A hull's wireframe would be its every face; its outline seen along `view` says
            // as much at figure size.
            Form::Hull { .. } => vec![closed(outline_along(&self.silhouette(view), view))],
        }
    }
}

/// The eight corners of a box of half sizes `half`; corner `k` takes `+half` where bit 0 (x),
/// 1 (y), 2 (z) of `k` is set.
fn corners(half: Vector3<f64>) -> [Point3<f64>; 8] {
    std::array::from_fn(|k| {
        let sign = |bit: usize| if k & (1 << bit) != 0 { 1.0 } else { -1.0 };
        Point3::new(sign(0) * half.x, sign(1) * half.y, sign(2) * half.z)
    })
}

/// `CIRCLE` points on the circle of `radius` about `centre` in the plane normal to `normal`.
fn circle(centre: Vector3<f64>, normal: &Vector3<f64>, radius: f64) -> Vec<P3> {
    let n = Unit::try_new(*normal, 1e-12).unwrap_or(Vector3::z_axis());
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let a = n.cross(&helper).normalize();
    let b = n.cross(&a);
    (0..CIRCLE)
        .map(|k| {
            let t = k as f64 / CIRCLE as f64 * std::f64::consts::TAU;
            let p = centre + (a * t.cos() + b * t.sin()) * radius;
            (p.x, p.y, p.z)
        })
        .collect()
}

/// The points of `points` on the outline of their projection along `view`, in order.
fn outline_along(points: &[P3], view: &Vector3<f64>) -> Vec<P3> {
    let n = Unit::try_new(*view, 1e-12).unwrap_or(Vector3::z_axis());
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let a = n.cross(&helper).normalize();
    let b = n.cross(&a);
    let flat = |p: &P3| {
        let v = Vector3::new(p.0, p.1, p.2);
        (v.dot(&a), v.dot(&b))
    };
    let projected: Vec<(f64, f64)> = points.iter().map(flat).collect();
    crate::plot::convex_hull(&projected)
        .iter()
        .filter_map(|q| points.iter().find(|p| flat(p) == *q).copied())
        .collect()
}

/// The outline of `solid` seen from above, as corners of a convex polygon in `(x, y)`.
pub(crate) fn top_outline(solid: &Solid) -> Vec<(f64, f64)> {
    let points: Vec<(f64, f64)> = solid
        .silhouette(&Vector3::z())
        .iter()
        .map(|p| (p.0, p.1))
        .collect();
    crate::plot::convex_hull(&points)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn area(polygon: &[(f64, f64)]) -> f64 {
        let n = polygon.len();
        (0..n)
            .map(|i| {
                let (a, b) = (polygon[i], polygon[(i + 1) % n]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum::<f64>()
            / 2.0
    }

    #[test]
    fn a_rotated_box_is_a_rotated_rectangle_from_above() {
        let obstacle = Obstacle {
            name: "shelf".into(),
            shape: ObstacleShape::Box {
                size: Vector3::new(0.6, 0.2, 0.05),
            },
            pose: Isometry3::from_parts(
                Translation3::new(1.8, 0.35, 1.25),
                UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5),
            ),
        };
        let outline = top_outline(&Solid::obstacle(&obstacle));
        assert_eq!(outline.len(), 4);
        assert!((area(&outline) - 0.6 * 0.2).abs() < 1e-12);
        let (c, s) = (0.5f64.cos(), 0.5f64.sin());
        let corner = (1.8 + 0.3 * c - 0.1 * s, 0.35 + 0.3 * s + 0.1 * c);
        assert!(
            outline
                .iter()
                .any(|p| (p.0 - corner.0).abs() < 1e-12 && (p.1 - corner.1).abs() < 1e-12)
        );
        assert_eq!(Solid::obstacle(&obstacle).edges(&Vector3::z()).len(), 12);
    }

    #[test]
    fn cylinders_and_spheres_are_discs_from_above() {
        let post = Obstacle::vertical_cylinder("post", 1.2, 0.3, 0.1, 2.0);
        let disc = std::f64::consts::PI * 0.01;
        let outline = top_outline(&Solid::obstacle(&post));
        assert!((area(&outline) - disc).abs() < 0.01 * disc);
        assert!(
            outline
                .iter()
                .all(|p| ((p.0 - 1.2).hypot(p.1 - 0.3) - 0.1).abs() < 1e-12)
        );
        let lamp = Obstacle {
            name: "lamp".into(),
            shape: ObstacleShape::Sphere { radius: 0.1 },
            pose: Isometry3::translation(2.0, 0.35, 1.05),
        };
        assert!((area(&top_outline(&Solid::obstacle(&lamp))) - disc).abs() < 0.01 * disc);
    }

    #[test]
    fn a_mesh_obstacle_is_its_hull_at_its_pose() {
        // A unit square's corners at two heights, and a point inside; turned a quarter about z.
        let mut points: Vec<Point3<f64>> = corners(Vector3::repeat(0.5)).to_vec();
        points.push(Point3::new(0.1, 0.1, 0.0));
        let crate_ = Obstacle {
            name: "crate".into(),
            shape: ObstacleShape::Mesh(nullspace_kinematics::MeshPoints::new(points, "c.stl")),
            pose: Isometry3::from_parts(
                Translation3::new(2.0, 1.0, 0.5),
                UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_4),
            ),
        };
        let outline = top_outline(&Solid::obstacle(&crate_));
        assert_eq!(outline.len(), 4, "{outline:?}");
        assert!((area(&outline) - 1.0).abs() < 1e-12);
        let half_diagonal = 0.5 * 2f64.sqrt();
        assert!(
            outline
                .iter()
                .any(|p| (p.0 - (2.0 + half_diagonal)).abs() < 1e-12 && (p.1 - 1.0).abs() < 1e-12),
            "{outline:?}"
        );
    }

    #[test]
    fn a_lying_capsule_is_a_stadium_from_above() {
        let shape =
            CollisionShape::capsule_between(0, Vector3::zeros(), Vector3::new(0.4, 0.0, 0.0), 0.05);
        let outline = top_outline(&Solid::collision(&shape, &Isometry3::identity()));
        let stadium = 0.4 * 0.1 + std::f64::consts::PI * 0.05 * 0.05;
        assert!((area(&outline) - stadium).abs() < 0.01 * stadium);
    }

    #[test]
    fn a_mesh_is_its_hull_from_above_and_in_3d() {
        // A unit cube's corners and its face centres (inside the hull), turned a quarter about z.
        let mut points: Vec<Point3<f64>> = corners(Vector3::repeat(0.5)).to_vec();
        points.extend([Point3::new(0.5, 0.0, 0.0), Point3::new(0.0, 0.0, 0.5)]);
        let shape = CollisionShape {
            link: 0,
            origin: Isometry3::rotation(Vector3::z() * std::f64::consts::FRAC_PI_4),
            primitive: Primitive::Mesh(nullspace_kinematics::MeshPoints::new(points, "cube.stl")),
            source: nullspace_kinematics::ShapeSource::Urdf,
        };
        let solid = Solid::collision(&shape, &Isometry3::translation(1.0, 0.0, 0.0));
        let outline = top_outline(&solid);
        assert_eq!(outline.len(), 4, "{outline:?}");
        assert!((area(&outline) - 1.0).abs() < 1e-12);
        let half_diagonal = 0.5 * 2f64.sqrt();
        assert!(
            outline
                .iter()
                .any(|p| (p.0 - (1.0 + half_diagonal)).abs() < 1e-12)
        );
        // Its 3D outline seen from the side is one closed ring of the hull's corners.
        let edges = solid.edges(&Vector3::y());
        assert_eq!(edges.len(), 1);
        assert_eq!(edges[0].first(), edges[0].last());
    }
}

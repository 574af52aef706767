//! Mesh obstacles: the same convex hulls as robot meshes, on the obstacle side of the query.
//! A probe sphere on the robot's link is tested against a mesh obstacle at a world pose, and
//! compared with parry's exact distance to the obstacle's triangle mesh.

use nalgebra::{Isometry3, Point3, Vector3};
use nullspace_kinematics::{Configuration, KinematicModel, MeshPoints, Primitive};
use nullspace_objectives::{
    CollisionData, CollisionModel, ObjectiveError, Obstacle, ObstacleShape,
};
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;
use proptest::prelude::*;

use super::shapes::{U_BOXES, octagonal_prism, u_shape};
use super::{origin, points, robot_with_shape, trimesh};

const R: f64 = 1e-3;

/// Distance from a tiny sphere at world `point` (plus its radius back) to the mesh obstacle
/// `mesh` at `pose`, and parry's exact distance from `point` to `exact`, the same mesh as a
/// `TriMesh` placed at `pose`.
fn obstacle_distances(
    mesh: MeshPoints,
    pose: Isometry3<f64>,
    exact: &TriMesh,
    point: Vector3<f64>,
) -> (f64, f64) {
    let robot = robot_with_shape(
        Primitive::Sphere { radius: R },
        Isometry3::translation(point.x, point.y, point.z),
    );
    let obstacle = Obstacle {
        name: "crate".into(),
        shape: ObstacleShape::Mesh(mesh),
        pose,
    };
    let model = CollisionModel::new(&robot, vec![obstacle]).unwrap();
    let mut data = robot.new_data();
    let config = Configuration::compute(&robot, &[0.0], &mut data).unwrap();
    let mut proximities = CollisionData::new(&model, 100.0);
    proximities.update(&model, &config);
    let hull = proximities.proximities()[0].distance + R;
    let exact = exact.distance_to_local_point(Vector::new(point.x, point.y, point.z), false);
    (hull, exact)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_convex_mesh_obstacle_is_as_far_as_its_mesh(
        direction in prop::array::uniform3(-1.0..1.0f64),
        distance in 0.01..0.5f64,
    ) {
        let direction = Vector3::from(direction);
        prop_assume!(direction.norm() > 0.1);
        let (vertices, triangles) = octagonal_prism();
        let mesh = MeshPoints::new(points(&vertices), "prism.stl");
        let exact = trimesh(&vertices, &triangles, &origin());
        let centre = origin() * Point3::new(0.0, 0.0, 0.15);
        let point = centre.coords + direction.normalize() * (0.2 + distance);
        let (hull, exact) = obstacle_distances(mesh, origin(), &exact, point);
        prop_assert!((hull - exact).abs() < 1e-7, "hull {hull}, mesh {exact}");
    }

    #[test]
    fn a_non_convex_mesh_obstacle_is_never_farther_than_its_mesh(
        direction in prop::array::uniform3(-1.0..1.0f64),
        distance in 0.0..0.3f64,
    ) {
        let direction = Vector3::from(direction);
        prop_assume!(direction.norm() > 0.1);
        let (vertices, triangles) = u_shape();
        let mesh = MeshPoints::new(points(&vertices), "u.stl");
        let exact = trimesh(&vertices, &triangles, &origin());
        let centre = origin() * Point3::new(0.0, 0.0, 0.07);
        let point = centre.coords + direction.normalize() * (0.02 + distance);
        let local = origin().inverse() * Point3::from(point);
        let inside_mesh = U_BOXES
            .iter()
            .any(|(lo, hi)| (0..3).all(|i| lo[i] <= local[i] && local[i] <= hi[i]));
        prop_assume!(!inside_mesh);
        let (hull, exact) = obstacle_distances(mesh, origin(), &exact, point);
        prop_assert!(hull <= exact + 1e-7, "hull {hull}, mesh {exact}");
        prop_assert!(hull >= exact - 0.09, "hull {hull}, mesh {exact}");
    }

    #[test]
    fn a_simplified_mesh_obstacle_contains_its_mesh_within_its_border(
        direction in prop::array::uniform3(-1.0..1.0f64),
        distance in 0.01..0.5f64,
    ) {
        let direction = Vector3::from(direction);
        prop_assume!(direction.norm() > 0.1);
        let (vertices, triangles) = octagonal_prism();
        let mesh = MeshPoints::new(points(&vertices), "prism.stl").with_max_hull_vertices(Some(6));
        let exact = trimesh(&vertices, &triangles, &origin());
        let centre = origin() * Point3::new(0.0, 0.0, 0.15);
        let point = centre.coords + direction.normalize() * (0.2 + distance);
        let border = Obstacle { name: "o".into(), shape: ObstacleShape::Mesh(mesh.clone()), pose: origin() }
            .check()
            .unwrap()
            .unwrap()
            .border;
        prop_assert!(border > 0.0);
        let (hull, exact) = obstacle_distances(mesh, origin(), &exact, point);
        prop_assert!(hull <= exact + 1e-7, "hull {hull}, mesh {exact}");
        // Distances are certified lower bounds: a rounded hull's may sit a few micrometres
        // below its true distance (docs/objectives.md).
        prop_assert!(hull >= exact - border - 1e-5, "hull {hull}, mesh {exact}, border {border}");
    }
}

#[test]
fn the_model_reports_a_mesh_obstacles_hull_and_refuses_an_empty_one() {
    let robot = robot_with_shape(Primitive::Sphere { radius: R }, Isometry3::identity());
    let (vertices, _) = octagonal_prism();
    let prism = Obstacle {
        name: "prism".into(),
        shape: ObstacleShape::Mesh(MeshPoints::new(points(&vertices), "prism.stl")),
        pose: origin(),
    };
    let ball = Obstacle {
        name: "ball".into(),
        shape: ObstacleShape::Sphere { radius: 0.1 },
        pose: Isometry3::identity(),
    };
    let model = CollisionModel::new(&robot, vec![ball.clone(), prism]).unwrap();
    assert!(model.obstacle_hull(0).is_none());
    let info = model.obstacle_hull(1).unwrap();
    assert_eq!(info.exact_vertices, 16);
    assert_eq!(info.border, 0.0);
    let empty = Obstacle {
        name: "nothing".into(),
        shape: ObstacleShape::Mesh(MeshPoints::new(Vec::new(), "empty.stl")),
        pose: Isometry3::identity(),
    };
    let err = CollisionModel::new(&robot, vec![ball, empty])
        .err()
        .unwrap();
    assert!(
        matches!(&err, ObjectiveError::InvalidObstacleMesh { obstacle, path } if obstacle == "nothing" && path.ends_with("empty.stl")),
        "{err}"
    );
    let message = err.to_string();
    assert!(
        message.contains("`nothing`") && message.contains("empty.stl"),
        "{message}"
    );
}

//! Mesh collision bodies are convex hulls: against parry's exact distance to the triangle mesh
//! (`TriMesh`), equal for a convex mesh and never farther for a non-convex one; a simplified
//! hull still contains the mesh, within the dilation it reports; flat and degenerate point
//! clouds still give a body; and the broad phase changes no proximity. Mesh obstacles
//! (`obstacles.rs`) are the same hulls, checked the same way.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use nullspace_kinematics::{
    BaseKind, Chain, ChainLink, CollisionShape, Configuration, Joint, JointKind, KinematicModel,
    MeshPoints, Primitive, Robot, ShapeSource,
};
use nullspace_objectives::{CollisionData, CollisionModel, Obstacle, ObstacleShape, THICKENING};
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;
use proptest::prelude::*;

mod obstacles;
mod shapes;

use shapes::{U_BOXES, octagonal_prism, u_shape};

/// A fixed robot whose one link carries `mesh` at `origin`.
fn robot_with(mesh: MeshPoints, origin: Isometry3<f64>) -> Robot {
    robot_with_shape(Primitive::Mesh(mesh), origin)
}

/// A fixed robot whose one link (turning about z at the origin) carries `primitive` at `origin`.
fn robot_with_shape(primitive: Primitive, origin: Isometry3<f64>) -> Robot {
    let chain = Chain {
        joints: vec![Joint {
            name: "j".into(),
            kind: JointKind::Revolute,
            origin: Isometry3::identity(),
            axis: Vector3::z_axis(),
            lower: -1.0,
            upper: 1.0,
            max_velocity: 1.0,
        }],
        links: vec![
            ChainLink {
                name: "base".into(),
                joint: None,
                offset: Isometry3::identity(),
            },
            ChainLink {
                name: "hand".into(),
                joint: Some(0),
                offset: Isometry3::identity(),
            },
        ],
        tip: Isometry3::identity(),
        base_link: "base".into(),
        tip_link: "hand".into(),
        parents: Vec::new(),
    };
    let mut robot = Robot::new("meshy", BaseKind::Fixed, chain);
    robot.set_collision_shapes(vec![CollisionShape {
        link: 1,
        origin,
        primitive,
        source: ShapeSource::Urdf,
    }]);
    robot
}

fn points(vertices: &[[f64; 3]]) -> Vec<Point3<f64>> {
    vertices.iter().map(|v| Point3::from(*v)).collect()
}

fn trimesh(vertices: &[[f64; 3]], triangles: &[[u32; 3]], origin: &Isometry3<f64>) -> TriMesh {
    let vertices = vertices
        .iter()
        .map(|v| {
            let p = origin * Point3::from(*v);
            Vector::new(p.x, p.y, p.z)
        })
        .collect();
    TriMesh::new(vertices, triangles.to_vec()).unwrap()
}

/// Distance from the robot's one body to a tiny sphere at `point` (plus its radius back),
/// and parry's exact distance from `point` to the triangle mesh's surface.
fn distances(robot: &Robot, mesh: &TriMesh, point: Vector3<f64>, q: f64) -> (f64, f64) {
    const R: f64 = 1e-3;
    let sphere = Obstacle {
        name: "probe".into(),
        shape: ObstacleShape::Sphere { radius: R },
        pose: Isometry3::translation(point.x, point.y, point.z),
    };
    let model = CollisionModel::new(robot, vec![sphere]).unwrap();
    let mut data = robot.new_data();
    let qs = [q];
    let config = Configuration::compute(robot, &qs, &mut data).unwrap();
    let mut proximities = CollisionData::new(&model, 100.0);
    proximities.update(&model, &config);
    let body = proximities.proximities()[0].distance + R;
    // The mesh was placed for q = 0; rotating the link by q about z is rotating the point back.
    let p = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -q) * point;
    let exact = mesh.distance_to_local_point(Vector::new(p.x, p.y, p.z), false);
    (body, exact)
}

fn origin() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.1, -0.05, 0.2),
        UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_convex_mesh_hull_is_as_far_as_the_mesh(
        direction in prop::array::uniform3(-1.0..1.0f64),
        distance in 0.01..0.5f64,
        q in -1.0..1.0f64,
    ) {
        let direction = Vector3::from(direction);
        prop_assume!(direction.norm() > 0.1);
        let (vertices, triangles) = octagonal_prism();
        let robot = robot_with(MeshPoints::new(points(&vertices), "prism.stl"), origin());
        let mesh = trimesh(&vertices, &triangles, &origin());
        // A point outside: from the prism's centre, out past its surface.
        let centre = origin() * Point3::new(0.0, 0.0, 0.15);
        let point = centre.coords + direction.normalize() * (0.2 + distance);
        let p = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q) * point;
        let (hull, exact) = distances(&robot, &mesh, p, q);
        prop_assert!((hull - exact).abs() < 1e-7, "hull {hull}, mesh {exact}");
    }

    #[test]
    fn a_non_convex_mesh_hull_is_never_farther_than_the_mesh(
        direction in prop::array::uniform3(-1.0..1.0f64),
        distance in 0.0..0.3f64,
    ) {
        let direction = Vector3::from(direction);
        prop_assume!(direction.norm() > 0.1);
        let (vertices, triangles) = u_shape();
        let robot = robot_with(MeshPoints::new(points(&vertices), "u.stl"), origin());
        let mesh = trimesh(&vertices, &triangles, &origin());
        let centre = origin() * Point3::new(0.0, 0.0, 0.07);
        let point = centre.coords + direction.normalize() * (0.02 + distance);
        let local = origin().inverse() * Point3::from(point);
        let inside_mesh = U_BOXES
            .iter()
            .any(|(lo, hi)| (0..3).all(|i| lo[i] <= local[i] && local[i] <= hi[i]));
        prop_assume!(!inside_mesh);
        let (hull, exact) = distances(&robot, &mesh, point, 0.0);
        prop_assert!(hull <= exact + 1e-7, "hull {hull}, mesh {exact}");
        // ... and no nearer than the hull's largest gap to the mesh (the notch between the fingers).
        prop_assert!(hull >= exact - 0.09, "hull {hull}, mesh {exact}");
    }
}

#[test]
fn between_the_fingers_the_hull_is_nearer_than_the_mesh() {
    let (vertices, triangles) = u_shape();
    let robot = robot_with(
        MeshPoints::new(points(&vertices), "u.stl"),
        Isometry3::identity(),
    );
    let mesh = trimesh(&vertices, &triangles, &Isometry3::identity());
    let (hull, exact) = distances(&robot, &mesh, Vector3::new(0.0, 0.0, 0.12), 0.0);
    assert!(hull < 0.0, "inside the hull: {hull}");
    assert!((exact - 0.03).abs() < 1e-6, "to a finger: {exact}");
}

#[test]
fn a_simplified_hull_contains_the_mesh_within_its_dilation() {
    // A fine sphere-like cloud: 400 points on a sphere of radius 0.1.
    let cloud: Vec<Point3<f64>> = (0..400)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / 400.0;
            let a = i as f64 * 2.399_963;
            let r = (1.0 - z * z).sqrt();
            Point3::new(0.1 * r * a.cos(), 0.1 * r * a.sin(), 0.1 * z)
        })
        .collect();
    let exact_robot = robot_with(
        MeshPoints::new(cloud.clone(), "s.obj"),
        Isometry3::identity(),
    );
    let exact = CollisionModel::new(&exact_robot, Vec::new()).unwrap();
    let exact_info = *exact.bodies()[0].hull().unwrap();
    assert_eq!(exact_info.vertices, 400);
    assert_eq!(exact_info.border, 0.0);
    for cap in [8, 24, 64] {
        let robot = robot_with(
            MeshPoints::new(cloud.clone(), "s.obj").with_max_hull_vertices(Some(cap)),
            Isometry3::identity(),
        );
        let model = CollisionModel::new(&robot, Vec::new()).unwrap();
        let info = *model.bodies()[0].hull().unwrap();
        assert!(info.vertices <= cap, "{cap}: {info:?}");
        assert_eq!(info.exact_vertices, 400);
        assert!(info.border > 0.0 && info.border < 0.1, "{cap}: {info:?}");
        // From every direction: never farther than the exact hull, and nearer by at most the
        // dilation.
        for i in 0..50 {
            let a = i as f64 * 0.77;
            let b = i as f64 * 1.31;
            let d = Vector3::new(a.cos() * b.sin(), a.sin() * b.sin(), b.cos());
            let point = d * 0.3;
            let simplified = probe(&robot, point);
            let reference = probe(&exact_robot, point);
            assert!(
                simplified <= reference + 1e-9,
                "{cap}: {simplified} > {reference}"
            );
            assert!(
                simplified >= reference - info.border - 1e-9,
                "{cap}: {simplified} vs {reference}, border {}",
                info.border
            );
        }
    }
}

/// Distance from the body of `robot` at q = 0 to a 1 mm sphere at `point`.
fn probe(robot: &Robot, point: Vector3<f64>) -> f64 {
    let model = CollisionModel::new(
        robot,
        vec![Obstacle {
            name: "p".into(),
            shape: ObstacleShape::Sphere { radius: 1e-3 },
            pose: Isometry3::translation(point.x, point.y, point.z),
        }],
    )
    .unwrap();
    let mut data = robot.new_data();
    let config = Configuration::compute(robot, &[0.0], &mut data).unwrap();
    let mut proximities = CollisionData::new(&model, 100.0);
    proximities.update(&model, &config);
    proximities.proximities()[0].distance + 1e-3
}

#[test]
fn flat_and_degenerate_clouds_still_give_a_body() {
    let plate = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(0.2, 0.0, 0.0),
        Point3::new(0.2, 0.1, 0.0),
        Point3::new(0.0, 0.1, 0.0),
    ];
    let line = vec![Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, 0.3)];
    let point = vec![Point3::new(0.0, 0.0, 0.1); 3];
    for (cloud, above) in [(plate, 0.1), (line, 0.4), (point, 0.2)] {
        let robot = robot_with(MeshPoints::new(cloud, "flat.stl"), Isometry3::identity());
        let model = CollisionModel::new(&robot, Vec::new()).unwrap();
        let thickening = model.bodies()[0].hull().unwrap().thickening;
        assert!((THICKENING..1e-3).contains(&thickening), "{thickening}");
        let d = probe(&robot, Vector3::new(0.0, 0.0, above));
        assert!((d - 0.1).abs() <= thickening + 1e-9, "{d}");
    }
    let empty = robot_with(
        MeshPoints::new(Vec::new(), "none.stl"),
        Isometry3::identity(),
    );
    let err = CollisionModel::new(&empty, Vec::new()).err().unwrap();
    assert!(err.to_string().contains("link `hand`"), "{err}");
    assert!(err.to_string().contains("none.stl"), "{err}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Random clouds, with duplicates and on planes and lines, never make hull building panic.
    #[test]
    fn any_cloud_gives_a_body(
        raw in prop::collection::vec(prop::array::uniform3(-1i32..2), 1..20),
        scale in 1e-4..10.0f64,
        cap in prop::option::of(4usize..12),
    ) {
        let cloud = raw
            .iter()
            .map(|p| Point3::new(p[0] as f64, p[1] as f64, p[2] as f64) * scale)
            .collect();
        let robot = robot_with(
            MeshPoints::new(cloud, "r.stl").with_max_hull_vertices(cap),
            Isometry3::identity(),
        );
        let model = CollisionModel::new(&robot, Vec::new()).unwrap();
        let info = model.bodies()[0].hull().unwrap();
        prop_assert!(info.vertices >= 4);
        if let Some(cap) = cap {
            prop_assert!(info.vertices <= cap || info.vertices == info.exact_vertices);
        }
    }

    /// Nearly flat clouds (a plate with noise far below quickhull's tolerance, or just above).
    #[test]
    fn nearly_flat_clouds_give_a_body(
        raw in prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 4..40),
        noise in -12i32..-2,
        cap in prop::option::of(4usize..12),
    ) {
        let rotation = UnitQuaternion::from_euler_angles(0.4, 1.1, -0.3);
        let cloud = raw
            .iter()
            .map(|p| rotation * Point3::new(p[0], p[1], p[2] * 10f64.powi(noise)))
            .collect();
        let robot = robot_with(
            MeshPoints::new(cloud, "n.stl").with_max_hull_vertices(cap),
            Isometry3::identity(),
        );
        let model = CollisionModel::new(&robot, Vec::new()).unwrap();
        let info = model.bodies()[0].hull().unwrap();
        prop_assert!(info.vertices >= 4);
        prop_assert!(info.vertices <= info.exact_vertices);
    }
}

#[test]
fn the_broad_phase_changes_no_proximity() {
    let (vertices, _) = u_shape();
    let robot = robot_with(MeshPoints::new(points(&vertices), "u.stl"), origin());
    let obstacles: Vec<Obstacle> = (0..30)
        .map(|i| {
            let a = i as f64 * 0.9;
            let r = 0.1 + 0.05 * i as f64;
            Obstacle {
                name: format!("o{i}"),
                shape: match i % 3 {
                    0 => ObstacleShape::Sphere { radius: 0.05 },
                    1 => ObstacleShape::Box {
                        size: Vector3::new(0.1, 0.2, 0.05),
                    },
                    // A mesh obstacle: its bounding sphere is the hull's.
                    _ => ObstacleShape::Mesh(MeshPoints::new(
                        points(&octagonal_prism().0),
                        "prism.stl",
                    )),
                },
                pose: Isometry3::translation(r * a.cos(), r * a.sin(), 0.1),
            }
        })
        .collect();
    let mut broad = CollisionModel::new(&robot, obstacles).unwrap();
    let mut data = robot.new_data();
    for q in [-0.8, 0.0, 0.4] {
        let qs = [q];
        let config = Configuration::compute(&robot, &qs, &mut data).unwrap();
        for reach in [0.05, 0.3, 1.0] {
            broad.set_broad_phase(true);
            let mut with = CollisionData::new(&broad, reach);
            with.update(&broad, &config);
            broad.set_broad_phase(false);
            let mut without = CollisionData::new(&broad, reach);
            without.update(&broad, &config);
            assert_eq!(
                with.proximities(),
                without.proximities(),
                "q {q}, reach {reach}"
            );
        }
    }
}

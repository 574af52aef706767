//! One collision update (every body-obstacle pair within the reach, from parry) of a 20-link
//! robot among 20 obstacles, with and without the bounding-sphere broad phase.
//!
//! `room`: the obstacles spread over a 6 m x 6 m room around the robot (most far from it, as in
//! the shipped scenarios); `clutter`: all of them within 0.6 m of the arm, so the broad phase
//! skips almost nothing and only its own cost shows. Bodies: capsules, boxes, cylinders, spheres
//! and 40-vertex mesh hulls in turn.
//!
//! ```sh
//! CARGO_BUILD_JOBS=1 cargo bench -p nullspace-objectives --bench collision
//! ```

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use nullspace_kinematics::{
    BaseKind, Chain, ChainLink, CollisionShape, Configuration, Joint, JointKind, KinematicModel,
    MeshPoints, Primitive, Robot, ShapeSource,
};
use nullspace_objectives::{CollisionData, CollisionModel, Obstacle, ObstacleShape};

const LINKS: usize = 20;

/// A unicycle carrying a 20-joint arm (yaw and pitch joints in turn, 0.12 m apart), one body
/// per link.
fn robot() -> Robot {
    let joints = (0..LINKS)
        .map(|i| Joint {
            name: format!("j{i}"),
            kind: JointKind::Revolute,
            origin: Isometry3::translation(0.0, 0.0, if i == 0 { 0.4 } else { 0.12 }),
            axis: if i % 2 == 0 {
                Vector3::z_axis()
            } else {
                Vector3::y_axis()
            },
            lower: -3.0,
            upper: 3.0,
            max_velocity: 1.0,
        })
        .collect();
    let links = std::iter::once(ChainLink {
        name: "base".into(),
        joint: None,
        offset: Isometry3::identity(),
    })
    .chain((0..LINKS).map(|i| ChainLink {
        name: format!("l{i}"),
        joint: Some(i),
        offset: Isometry3::identity(),
    }))
    .collect();
    let chain = Chain {
        joints,
        links,
        tip: Isometry3::translation(0.0, 0.0, 0.1),
        base_link: "base".into(),
        tip_link: format!("l{}", LINKS - 1),
        parents: Vec::new(),
    };
    let mut robot = Robot::new("twenty", BaseKind::Unicycle, chain);
    let sphere_cloud: Vec<Point3<f64>> = (0..40)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / 40.0;
            let a = k as f64 * 2.399_963;
            let r = (1.0 - z * z).sqrt();
            Point3::new(0.04 * r * a.cos(), 0.04 * r * a.sin(), 0.06 * (1.0 + z))
        })
        .collect();
    let shapes = (0..LINKS)
        .map(|i| {
            let primitive = match i % 5 {
                0 => Primitive::Capsule {
                    radius: 0.04,
                    length: 0.08,
                },
                1 => Primitive::Box {
                    size: Vector3::new(0.08, 0.08, 0.12),
                },
                2 => Primitive::Cylinder {
                    radius: 0.04,
                    length: 0.12,
                },
                3 => Primitive::Sphere { radius: 0.05 },
                _ => Primitive::Mesh(MeshPoints::new(sphere_cloud.clone(), "bench.stl")),
            };
            CollisionShape {
                link: i + 1,
                origin: Isometry3::translation(0.0, 0.0, 0.06),
                primitive,
                source: ShapeSource::Urdf,
            }
        })
        .collect();
    robot.set_collision_shapes(shapes);
    robot
}

/// 20 obstacles (spheres, boxes, cylinders in turn) at distance `near..far` from the arm's
/// axis, around it.
fn obstacles(near: f64, far: f64) -> Vec<Obstacle> {
    (0..20)
        .map(|i| {
            let a = i as f64 * 2.1;
            let r = near + (far - near) * (i as f64 / 19.0);
            let (x, y, z) = (r * a.cos(), r * a.sin(), 0.3 + 0.1 * (i % 8) as f64);
            let shape = match i % 3 {
                0 => ObstacleShape::Sphere { radius: 0.1 },
                1 => ObstacleShape::Box {
                    size: Vector3::new(0.2, 0.3, 0.1),
                },
                _ => ObstacleShape::Cylinder {
                    radius: 0.08,
                    height: 0.5,
                },
            };
            Obstacle {
                name: format!("o{i}"),
                shape,
                pose: Isometry3::from_parts(
                    Translation3::new(x, y, z),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, a),
                ),
            }
        })
        .collect()
}

fn bench_collision(c: &mut Criterion) {
    let robot = robot();
    // A bent arm: every other pitch joint at 0.25 rad, yaws spread.
    let q: Vec<f64> = (0..robot.nq())
        .map(|i| match i {
            0..3 => 0.0,
            i if (i - 3) % 2 == 0 => 0.3,
            _ => 0.25,
        })
        .collect();
    let mut data = robot.new_data();
    let config = Configuration::compute(&robot, &q, &mut data).unwrap();
    for (scene, near, far) in [("room", 0.8, 4.0), ("clutter", 0.15, 0.6)] {
        let mut model = CollisionModel::new(&robot, obstacles(near, far)).unwrap();
        for reach in [0.3, 1.0] {
            for broad in [true, false] {
                model.set_broad_phase(broad);
                let mut proximities = CollisionData::new(&model, reach);
                let name = format!(
                    "collision update/{scene}/reach {reach}/{}",
                    if broad { "broad phase" } else { "every pair" }
                );
                c.bench_function(&name, |b| {
                    b.iter(|| {
                        proximities.update(&model, &config);
                        std::hint::black_box(proximities.proximities().len())
                    })
                });
            }
        }
    }
}

criterion_group!(benches, bench_collision);
criterion_main!(benches);

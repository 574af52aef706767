//! The control step allocates nothing after construction (docs/design.md section 7).
//!
//! `allocation-counter` (a dev-dependency) brings a counting global allocator into every binary
//! that uses it: only this test file, its own test binary, so no other test shares it. It counts
//! the allocations (a reallocation counts as one) of the calling thread only, so tests running
//! in parallel on other threads do not disturb a count. No `unsafe` here: the workspace forbids it.

mod support;

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{AkashaModel, BaseKind, KinematicModel, Robot, UrdfDocument};
use nullspace_objectives::Posture;
use nullspace_sim::{ExpressionTrajectory, Trajectory};
use nullspace_solvers::PseudoInverse;
use support::{EXPERIMENT1_PATH, EXPERIMENT1_Q0};

fn allocations_during(f: impl FnOnce()) -> u64 {
    allocation_counter::measure(f).count_total
}

fn controller(model: Arc<dyn KinematicModel>, kind: TaskKind) -> TrackingController {
    let task = Task::new(kind, &[0.9]).unwrap();
    let mut controller =
        TrackingController::new(model.clone(), task, 0.1, Box::new(PseudoInverse::default()))
            .unwrap();
    let names: Vec<String> = model.coordinate_names().iter().skip(3).cloned().collect();
    let targets: Vec<(&str, f64, f64)> = names.iter().map(|n| (n.as_str(), 0.3, 1.0)).collect();
    controller
        .add_objective(
            1.0,
            Box::new(Posture::new(model.as_ref(), &targets).unwrap()),
        )
        .unwrap();
    controller
}

#[test]
fn akasha_step_allocates_nothing() {
    let akasha_urdf = Robot::from_manifest(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/akasha/robot.toml"
    ))
    .unwrap();
    for model in [
        Arc::new(AkashaModel::default()) as Arc<dyn KinematicModel>,
        Arc::new(akasha_urdf),
    ] {
        let mut controller = controller(model, TaskKind::Position);
        let trajectory = ExpressionTrajectory::position(EXPERIMENT1_PATH).unwrap();
        let q = EXPERIMENT1_Q0;
        // The first step may size solver buffers; every later one must not allocate.
        let target = trajectory.sample(0.0).unwrap();
        controller.step(&q, None, &target, &target).unwrap();
        let count = allocations_during(|| {
            for k in 0..100 {
                let now = trajectory.sample(k as f64 * 0.1).unwrap();
                let next = trajectory.sample((k + 1) as f64 * 0.1).unwrap();
                controller.step(&q, None, &now, &next).unwrap();
            }
        });
        assert_eq!(count, 0, "{} allocations in 100 control steps", count);
    }
}

#[test]
fn pose_task_step_with_singular_damping_allocates_nothing() {
    // AKASHA's arm on an omnidirectional base has 6 inputs for 6 pose rows, but its two pitch
    // joints turn about one axis: the Gram matrix is singular everywhere, so this exercises
    // the damped path (Jacobi eigenvalues, refactorisation) as well.
    let urdf = UrdfDocument::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/akasha/akasha.urdf"
    ))
    .unwrap();
    let robot = Robot::from_urdf(&urdf, "base_link", "tool", BaseKind::Omnidirectional).unwrap();
    let mut controller = controller(Arc::new(robot), TaskKind::Pose);
    let target = Isometry3::from_parts(
        Translation3::new(0.7, 0.1, 0.4),
        UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
    );
    let q = [0.0, 0.0, 0.0, 0.2, 0.8, -0.9];
    let first = controller.step(&q, None, &target, &target).unwrap();
    assert!(first.report.damping > 0.0);
    let count = allocations_during(|| {
        for _ in 0..100 {
            controller.step(&q, None, &target, &target).unwrap();
        }
    });
    assert_eq!(count, 0);
}

#[test]
fn counter_sees_allocations() {
    let count = allocations_during(|| {
        let v: Vec<u64> = std::hint::black_box((0..10).collect());
        drop(v);
    });
    assert!(count >= 1);
}

#[test]
fn qp_step_on_its_fast_path_allocates_nothing() {
    let model: Arc<dyn KinematicModel> = Arc::new(AkashaModel::default());
    let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
    let qp = nullspace_solvers::ClarabelQp::default();
    let mut controller = TrackingController::new(model, task, 0.1, Box::new(qp)).unwrap();
    // Far from every limit, with a nearby target: the closed form keeps every bound.
    let q = [0.0, 0.0, 0.0, 0.0, 1.2, -1.0];
    let target = Isometry3::from_parts(
        Translation3::new(0.55, 0.0, 0.55),
        UnitQuaternion::identity(),
    );
    let first = controller.step(&q, None, &target, &target).unwrap();
    assert!(first.report.closed_form);
    let count = allocations_during(|| {
        for _ in 0..100 {
            assert!(
                controller
                    .step(&q, None, &target, &target)
                    .unwrap()
                    .report
                    .closed_form
            );
        }
    });
    assert_eq!(count, 0);
}

#[test]
fn faults_add_no_allocation_per_step() {
    use nullspace_sim::{Faults, PlantKind};
    let faults = Faults {
        seed: 1,
        q_noise: vec![0.001; 6],
        h_noise: [0.002; 3],
        delay: 2,
        drop_rate: 0.2,
        drop_pattern: None,
        period_jitter: 0.01,
        slip: Some([0.1, 0.1]),
    };
    let extra = |duration: f64| {
        let solver = || Box::new(PseudoInverse::default());
        let clean = support::experiment1(solver(), PlantKind::Exact, duration);
        let mut faulty = support::experiment1(solver(), PlantKind::Exact, duration);
        faulty.inject_faults(faults.clone()).unwrap();
        let clean = allocations_during(|| {
            clean.run(|_, _| {}).unwrap();
        });
        let faulty = allocations_during(|| {
            faulty.run(|_, _| {}).unwrap();
        });
        faulty as i64 - clean as i64
    };
    // Constant set-up (the log's extra columns, the settings it keeps), nothing per step.
    assert_eq!(extra(1.0), extra(5.0));
}

#[test]
fn collision_objectives_and_dampers_allocate_nothing_per_step() {
    use nullspace_objectives::{
        BodyRepulsion, CollisionDamper, CollisionModel, Distances, Obstacle, PlatformAvoidance,
    };
    // Experiment 2's set-up: the proximities are queried once per step into the controller's
    // collision data, then read by two objectives and the damper rows.
    let robot = Arc::new(
        Robot::from_manifest(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../robots/akasha/robot.toml"
        ))
        .unwrap(),
    );
    let obstacles = vec![
        Obstacle::vertical_cylinder("first", 0.6, -0.9, 0.1, 0.15),
        Obstacle::vertical_cylinder("second", 1.2, -1.1, 0.1, 0.15),
    ];
    let collision = Arc::new(CollisionModel::new(robot.as_ref(), obstacles).unwrap());
    let model: Arc<dyn KinematicModel> = robot.clone();
    let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
    let mut controller =
        TrackingController::new(model, task, 0.1, Box::new(PseudoInverse::default())).unwrap();
    controller.set_collision_model(collision.clone()).unwrap();
    let distances = Distances {
        influence: 1.5,
        safety: 0.05,
    };
    let platform = PlatformAvoidance::new(robot.as_ref(), &collision, distances, 0.2, 8.0);
    controller
        .add_objective(1.0, Box::new(platform.unwrap()))
        .unwrap();
    let repulsion = BodyRepulsion::new(&collision, distances, 1.0).unwrap();
    controller.add_objective(1.0, Box::new(repulsion)).unwrap();
    let damper = CollisionDamper::new(&collision, distances, 0.5).unwrap();
    controller.add_limit(Box::new(damper)).unwrap();
    let q = [0.0, -1.0, 0.0, 0.0, 0.8, -0.9];
    let target = Isometry3::translation(0.6, -1.0, 0.45);
    controller.step(&q, None, &target, &target).unwrap();
    assert!(
        !controller
            .collision_data()
            .unwrap()
            .proximities()
            .is_empty()
    );
    let count = allocations_during(|| {
        for _ in 0..100 {
            controller.step(&q, None, &target, &target).unwrap();
        }
    });
    assert_eq!(count, 0, "{count} allocations in 100 steps with collisions");
}

#[test]
fn self_collision_objective_and_damper_allocate_nothing_per_step() {
    use nullspace_objectives::{
        CollisionModel, Distances, Obstacle, ObstacleShape, SelfCollisionDamper, SelfRepulsion,
    };
    // The tiago-like robot (mesh hulls, self-collision pairs from its SRDF) over a table: the
    // self pairs are queried into the same collision data as the obstacle.
    let robot = Arc::new(
        Robot::from_manifest(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../robots/tiago-like/robot.toml"
        ))
        .unwrap(),
    );
    let table = Obstacle {
        name: "table".into(),
        shape: ObstacleShape::Box {
            size: nalgebra::Vector3::new(0.5, 0.8, 0.04),
        },
        pose: Isometry3::translation(0.5, 0.0, 0.9),
    };
    let collision = Arc::new(CollisionModel::new(robot.as_ref(), vec![table]).unwrap());
    let model: Arc<dyn KinematicModel> = robot.clone();
    let task = Task::new(TaskKind::Position, &[0.85]).unwrap();
    let mut controller =
        TrackingController::new(model, task, 0.05, Box::new(PseudoInverse::default())).unwrap();
    controller.set_collision_model(collision.clone()).unwrap();
    let distances = Distances {
        influence: 0.12,
        safety: 0.02,
    };
    let repulsion = SelfRepulsion::new(&collision, distances, 0.3).unwrap();
    controller.add_objective(1.0, Box::new(repulsion)).unwrap();
    let damper = SelfCollisionDamper::new(&collision, distances, 0.3).unwrap();
    controller.add_limit(Box::new(damper)).unwrap();
    // The elbow folded so far that the forearm is near the upper arm.
    let q = [0.0, 0.0, 0.0, 0.15, 0.0, 0.6, 0.0, 1.6, 0.0, 0.9, 0.0];
    let target = Isometry3::translation(0.6, 0.0, 1.2);
    controller.step(&q, None, &target, &target).unwrap();
    let data = controller.collision_data().unwrap();
    assert!(!data.self_proximities().is_empty());
    let count = allocations_during(|| {
        for _ in 0..100 {
            controller.step(&q, None, &target, &target).unwrap();
        }
    });
    assert_eq!(
        count, 0,
        "{count} allocations in 100 steps with self-collision"
    );
}

#[test]
fn requested_frames_of_a_two_arm_tree_allocate_nothing_per_compute() {
    // PR2: both arms on the torso lift, on an omnidirectional base; every link a frame.
    let doc = UrdfDocument::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/urdf/pr2.urdf"
    ))
    .unwrap();
    let tips = ["r_gripper_tool_frame", "l_gripper_tool_frame"];
    let robot =
        Robot::from_urdf_tips(&doc, "base_footprint", &tips, BaseKind::Omnidirectional).unwrap();
    let links: Vec<usize> = (0..robot.link_names().len()).collect();
    let mut data = robot.new_data_with_frames(&links).unwrap();
    let mut q = vec![0.1; robot.nq()];
    nullspace_kinematics::Configuration::compute(&robot, &q, &mut data).unwrap();
    let count = allocations_during(|| {
        for k in 0..100 {
            q[3 + k % 15] += 0.01;
            let config = nullspace_kinematics::Configuration::compute(&robot, &q, &mut data);
            assert!(config.is_ok());
        }
    });
    assert_eq!(
        count, 0,
        "{count} allocations in 100 computations with frames"
    );
    assert_eq!(data.frame_count(), links.len());
}

//! One full control step (FK, Jacobian, law, posture objective, closed form, bounds):
//! AKASHA closed form and from URDF (position task), and a 7-joint URDF arm (pose task).

use std::f64::consts::PI;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{AkashaModel, BaseKind, KinematicModel, Robot, UrdfDocument};
use nullspace_objectives::Posture;
use nullspace_solvers::PseudoInverse;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn bench_step(
    c: &mut Criterion,
    name: &str,
    model: Arc<dyn KinematicModel>,
    kind: TaskKind,
    q: &[f64],
    target: Isometry3<f64>,
) {
    let task = Task::new(kind, &[0.9]).unwrap();
    let mut controller =
        TrackingController::new(model.clone(), task, 0.1, Box::new(PseudoInverse::default()))
            .unwrap();
    let skip = model.base_kind().coordinate_count();
    let names: Vec<String> = model.coordinate_names()[skip..].to_vec();
    let targets: Vec<(&str, f64, f64)> = names.iter().map(|n| (n.as_str(), 0.2, 1.0)).collect();
    controller
        .add_objective(
            1.0,
            Box::new(Posture::new(model.as_ref(), &targets).unwrap()),
        )
        .unwrap();
    let next = Isometry3::from_parts(
        Translation3::new(0.02, 0.0, 0.0),
        UnitQuaternion::identity(),
    ) * target;
    controller.step(q, None, &target, &next).unwrap();
    c.bench_function(name, |b| {
        b.iter(|| {
            controller
                .step(std::hint::black_box(q), None, &target, &next)
                .unwrap()
        })
    });
}

fn bench(c: &mut Criterion) {
    let q = [
        0.0,
        0.0,
        0.0,
        -29.0 * PI / 36.0,
        2.0 * PI / 3.0,
        4.0 * PI / 9.0,
    ];
    let target =
        Isometry3::from_parts(Translation3::new(0.5, 0.0, 0.5), UnitQuaternion::identity());
    bench_step(
        c,
        "control_step/akasha_analytic",
        Arc::new(AkashaModel::default()),
        TaskKind::Position,
        &q,
        target,
    );
    let akasha = Robot::from_manifest(format!("{ROOT}/robots/akasha/robot.toml")).unwrap();
    bench_step(
        c,
        "control_step/akasha_urdf",
        Arc::new(akasha),
        TaskKind::Position,
        &q,
        target,
    );

    let doc = UrdfDocument::read(format!("{ROOT}/tests/data/urdf/kuka_iiwa.urdf")).unwrap();
    let iiwa =
        Robot::from_urdf(&doc, "lbr_iiwa_link_0", "lbr_iiwa_link_7", BaseKind::Fixed).unwrap();
    let q7 = [0.3, 0.5, -0.2, -1.2, 0.4, 0.8, 0.1];
    let pose = Isometry3::from_parts(
        Translation3::new(0.4, 0.1, 0.6),
        UnitQuaternion::from_euler_angles(3.0, 0.1, 0.2),
    );
    bench_step(
        c,
        "control_step/iiwa7_urdf_pose",
        Arc::new(iiwa),
        TaskKind::Pose,
        &q7,
        pose,
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);

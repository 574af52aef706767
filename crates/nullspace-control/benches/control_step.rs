//! One full control step (FK, Jacobian, law, posture objective, bounds, solver):
//! AKASHA closed form and from URDF (position task), a 7-joint URDF arm (pose task), and the
//! QP step on both with its fast path and with Clarabel forced.

use std::f64::consts::PI;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{AkashaModel, BaseKind, KinematicModel, Robot, UrdfDocument};
use nullspace_objectives::Posture;
use nullspace_solvers::{ClarabelQp, PseudoInverse, QpSettings, RedundancySolver};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

struct Case<'a> {
    name: &'a str,
    model: Arc<dyn KinematicModel>,
    kind: TaskKind,
    q: &'a [f64],
    target: Isometry3<f64>,
}

fn bench_step(c: &mut Criterion, case: Case<'_>, solver: Box<dyn RedundancySolver>) {
    let task = Task::new(case.kind, &[0.9]).unwrap();
    let model = case.model;
    let mut controller = TrackingController::new(model.clone(), task, 0.1, solver).unwrap();
    let skip = model.base_kind().coordinate_count();
    let names: Vec<String> = model.coordinate_names()[skip..].to_vec();
    let targets: Vec<(&str, f64, f64)> = names.iter().map(|n| (n.as_str(), 0.2, 1.0)).collect();
    controller
        .add_objective(
            1.0,
            Box::new(Posture::new(model.as_ref(), &targets).unwrap()),
        )
        .unwrap();
    let target = case.target;
    let next = Isometry3::from_parts(
        Translation3::new(0.02, 0.0, 0.0),
        UnitQuaternion::identity(),
    ) * target;
    let q = case.q;
    controller.step(q, None, &target, &next).unwrap();
    c.bench_function(case.name, |b| {
        b.iter(|| {
            controller
                .step(std::hint::black_box(q), None, &target, &next)
                .unwrap()
                .report
                .status
        })
    });
}

fn closed_form() -> Box<dyn RedundancySolver> {
    Box::new(PseudoInverse::default())
}

fn qp(fast_path: bool) -> Box<dyn RedundancySolver> {
    Box::new(ClarabelQp::new(
        QpSettings::default().with_fast_path(fast_path),
    ))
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
    let akasha: Arc<dyn KinematicModel> = Arc::new(AkashaModel::default());
    let akasha_urdf: Arc<dyn KinematicModel> =
        Arc::new(Robot::from_manifest(format!("{ROOT}/robots/akasha/robot.toml")).unwrap());
    let doc = UrdfDocument::read(format!("{ROOT}/tests/data/urdf/kuka_iiwa.urdf")).unwrap();
    let iiwa: Arc<dyn KinematicModel> = Arc::new(
        Robot::from_urdf(&doc, "lbr_iiwa_link_0", "lbr_iiwa_link_7", BaseKind::Fixed).unwrap(),
    );
    let q7 = [0.3, 0.5, -0.2, -1.2, 0.4, 0.8, 0.1];
    let pose = Isometry3::from_parts(
        Translation3::new(0.4, 0.1, 0.6),
        UnitQuaternion::from_euler_angles(3.0, 0.1, 0.2),
    );
    // An AKASHA state far from every limit, with a nearby target: no bound is active.
    let relaxed = [0.0, 0.0, 0.0, 0.0, 1.2, -1.0];
    let near = Isometry3::from_parts(
        Translation3::new(0.55, 0.0, 0.55),
        UnitQuaternion::identity(),
    );

    let case = |name, model: &Arc<dyn KinematicModel>, kind, q, target| Case {
        name,
        model: model.clone(),
        kind,
        q,
        target,
    };
    bench_step(
        c,
        case(
            "control_step/akasha_analytic",
            &akasha,
            TaskKind::Position,
            &q,
            target,
        ),
        closed_form(),
    );
    bench_step(
        c,
        case(
            "control_step/akasha_urdf",
            &akasha_urdf,
            TaskKind::Position,
            &q,
            target,
        ),
        closed_form(),
    );
    bench_step(
        c,
        case(
            "control_step/iiwa7_urdf_pose",
            &iiwa,
            TaskKind::Pose,
            &q7,
            pose,
        ),
        closed_form(),
    );
    bench_step(
        c,
        case(
            "qp_step/akasha_fast_path",
            &akasha,
            TaskKind::Position,
            &relaxed,
            near,
        ),
        qp(true),
    );
    bench_step(
        c,
        case(
            "qp_step/akasha_clarabel",
            &akasha,
            TaskKind::Position,
            &relaxed,
            near,
        ),
        qp(false),
    );
    bench_step(
        c,
        case(
            "qp_step/iiwa7_pose_fast_path",
            &iiwa,
            TaskKind::Pose,
            &q7,
            pose,
        ),
        qp(true),
    );
    bench_step(
        c,
        case(
            "qp_step/iiwa7_pose_clarabel",
            &iiwa,
            TaskKind::Pose,
            &q7,
            pose,
        ),
        qp(false),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);

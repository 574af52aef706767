//! One control step of a stack of tasks with strict priorities, for 1, 2 and 3 levels: AKASHA
//! from its URDF (tool position; + base heading toward the tool; + posture of `q2`) and the
//! dual-arm Panda (relative pose of the hands; + position of the left hand; + posture of four
//! joints), with the closed form, the QP on its fast path, and the QP with a position limit
//! active (Clarabel's hierarchy, and the active set's). Each case checks in its setup which
//! path the solver took.

use std::collections::BTreeMap;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Translation3, Vector3};
use nullspace_control::{StackEntry, TrackingController};
use nullspace_kinematics::{BaseKind, Configuration, KinematicModel, Robot, UrdfDocument};
use nullspace_objectives::tasks::{
    BaseHeadingConfig, Frame, FrameTask, PostureTaskConfig, RelativePoseTask, TaskConfig,
    TaskTarget,
};
use nullspace_objectives::{BuildContext, Scalar};
use nullspace_solvers::{ActiveSetQp, ClarabelQp, PseudoInverse, RedundancySolver};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const PERIOD: f64 = 0.1;
const GAIN: [f64; 1] = [0.9];

/// Which solver a case runs, and the path it must take.
#[derive(Clone, Copy)]
enum Solver {
    /// `PseudoInverse::default()`.
    ClosedForm,
    /// `ClarabelQp::default()` where no bound is active: its fast path answers.
    QpFastPath,
    /// `ClarabelQp::default()` with a position limit active: Clarabel answers.
    QpActive,
    /// `ActiveSetQp::default()` with the same limit active: the dense active set answers.
    ActiveSet,
}

impl Solver {
    fn name(self) -> &'static str {
        match self {
            Solver::ClosedForm => "pinv",
            Solver::QpFastPath => "qp_fast_path",
            Solver::QpActive => "qp_clarabel",
            Solver::ActiveSet => "qp_active_set",
        }
    }

    fn build(self) -> Box<dyn RedundancySolver> {
        match self {
            Solver::ClosedForm => Box::new(PseudoInverse::default()),
            Solver::QpFastPath | Solver::QpActive => Box::new(ClarabelQp::default()),
            Solver::ActiveSet => Box::new(ActiveSetQp::default()),
        }
    }
}

/// The world pose of `link` (the tool for `None`) at `q`.
fn pose(model: &dyn KinematicModel, q: &[f64], link: Option<usize>) -> Isometry3<f64> {
    let mut data = model.new_data();
    let config = Configuration::compute(model, q, &mut data).unwrap();
    match link {
        None => *config.data().tool(),
        Some(link) => model.link_pose(config.data(), q, link).unwrap(),
    }
}

/// A target `offset` away from `pose` (world axes, or the axes `pose` is written in), moving a
/// further tenth of `offset` over the step.
fn moving_target(pose: Isometry3<f64>, offset: Vector3<f64>) -> TaskTarget {
    let shift = |v: Vector3<f64>| Translation3::from(v) * pose;
    TaskTarget {
        now: shift(offset),
        next: shift(offset * 1.1),
    }
}

/// A posture task holding each named coordinate at its value in `q` plus `delta`.
fn posture(
    model: &dyn KinematicModel,
    build: &BuildContext<'_>,
    q: &[f64],
    coordinates: &[&str],
    delta: f64,
) -> Box<dyn nullspace_objectives::tasks::Task> {
    let names = model.coordinate_names();
    let targets: BTreeMap<String, Scalar> = coordinates
        .iter()
        .map(|&c| {
            let i = names.iter().position(|n| n == c).unwrap();
            (c.to_string(), Scalar::Number(q[i] + delta))
        })
        .collect();
    PostureTaskConfig {
        targets,
        gains: GAIN.to_vec(),
    }
    .build("posture", build)
    .unwrap()
}

fn no_constants(text: &str) -> Result<f64, String> {
    Err(format!("`{text}`: no expressions in benchmarks"))
}

fn build_context(model: &dyn KinematicModel) -> BuildContext<'_> {
    BuildContext {
        robot: model,
        #[cfg(feature = "collision")]
        collision: None,
        constant: &no_constants,
    }
}

/// AKASHA's first `levels` levels at `q`, with one target per task.
fn akasha_stack(
    model: &dyn KinematicModel,
    q: &[f64],
    levels: usize,
) -> (Vec<StackEntry>, Vec<TaskTarget>) {
    let build = build_context(model);
    let nv = model.nv();
    let tool = FrameTask::new("tool", "position", Frame::Tool, &[0, 1, 2], &GAIN, nv);
    let mut entries = vec![StackEntry::new(Box::new(tool), 1)];
    let mut targets = vec![moving_target(
        pose(model, q, None),
        Vector3::new(0.03, 0.02, -0.02),
    )];
    if levels >= 2 {
        let heading = BaseHeadingConfig {
            gains: GAIN.to_vec(),
            toward: Some("tool".into()),
        }
        .build("heading", &build)
        .unwrap();
        entries.push(StackEntry::new(heading, 2));
        targets.push(TaskTarget::fixed(Isometry3::identity()));
    }
    if levels >= 3 {
        entries.push(StackEntry::new(posture(model, &build, q, &["q2"], 0.05), 3));
        targets.push(TaskTarget::fixed(Isometry3::identity()));
    }
    (entries, targets)
}

/// The dual-arm Panda's first `levels` levels at `q`, with one target per task.
fn dual_stack(
    model: &dyn KinematicModel,
    q: &[f64],
    levels: usize,
) -> (Vec<StackEntry>, Vec<TaskTarget>) {
    let build = build_context(model);
    let nv = model.nv();
    let left = model.link_index("left_tcp").unwrap();
    let right = model.link_index("right_tcp").unwrap();
    let (a, b) = (Frame::Link(left), Frame::Link(right));
    let grasp = RelativePoseTask::new("grasp", a, b, &[0, 1, 2, 3, 4, 5], &GAIN, nv);
    let relative = pose(model, q, Some(right)).inverse() * pose(model, q, Some(left));
    // Squeeze the box: the left hand 2 cm closer to the right along the right hand's z axis.
    let mut entries = vec![StackEntry::new(Box::new(grasp), 1)];
    let mut targets = vec![moving_target(relative, Vector3::new(0.0, 0.0, -0.02))];
    if levels >= 2 {
        let hand = FrameTask::new("left", "position", a, &[0, 1, 2], &GAIN, nv);
        entries.push(StackEntry::new(Box::new(hand), 2));
        // Lift the box 3 cm and bring it 2 cm closer.
        let pose = pose(model, q, Some(left));
        targets.push(moving_target(pose, Vector3::new(-0.02, 0.0, 0.03)));
    }
    if levels >= 3 {
        let joints = ["left_joint3", "left_joint7", "right_joint3", "right_joint7"];
        entries.push(StackEntry::new(posture(model, &build, q, &joints, 0.05), 3));
        targets.push(TaskTarget::fixed(Isometry3::identity()));
    }
    (entries, targets)
}

type StackBuilder = fn(&dyn KinematicModel, &[f64], usize) -> (Vec<StackEntry>, Vec<TaskTarget>);

struct Case<'a> {
    robot: &'a str,
    model: &'a Arc<dyn KinematicModel>,
    stack: StackBuilder,
    /// A state far from every limit.
    relaxed: &'a [f64],
    /// A state with a joint at its limit, where the task drives it further.
    at_limit: &'a [f64],
}

fn bench_case(c: &mut Criterion, case: &Case<'_>, levels: usize, solver: Solver) {
    let q = match solver {
        Solver::QpActive | Solver::ActiveSet => case.at_limit,
        Solver::ClosedForm | Solver::QpFastPath => case.relaxed,
    };
    let (entries, targets) = (case.stack)(case.model.as_ref(), q, levels);
    let mut controller =
        TrackingController::with_tasks(case.model.clone(), entries, PERIOD, solver.build())
            .unwrap();
    let output = controller.step_tasks(q, None, &targets).unwrap();
    let name = format!(
        "task_stack/{}/{levels}_levels/{}",
        case.robot,
        solver.name()
    );
    assert!(output.fallback.is_none(), "{name}: {:?}", output.fallback);
    assert_eq!(output.report.levels.len(), levels, "{name}");
    // The closed form reports bounds it breaks: none away from the limits.
    assert_eq!(output.report.bound_violations, 0, "{name}");
    assert_eq!(
        output.report.closed_form,
        !matches!(solver, Solver::QpActive | Solver::ActiveSet),
        "{name}: which path answered"
    );
    c.bench_function(&name, |b| {
        b.iter(|| {
            controller
                .step_tasks(std::hint::black_box(q), None, &targets)
                .unwrap()
                .report
                .status
        })
    });
}

fn bench(c: &mut Criterion) {
    let akasha: Arc<dyn KinematicModel> =
        Arc::new(Robot::from_manifest(format!("{ROOT}/robots/akasha/robot.toml")).unwrap());
    let doc = UrdfDocument::read(format!("{ROOT}/robots/dual-panda/dual_panda.urdf")).unwrap();
    let dual: Arc<dyn KinematicModel> = Arc::new(
        Robot::from_urdf_tips(
            &doc,
            "base_link",
            &["left_tcp", "right_tcp"],
            BaseKind::Omnidirectional,
        )
        .unwrap(),
    );

    // AKASHA: x, y, psi, q1, q2, q3; arm turned a little so the heading task has work to do.
    let akasha_relaxed = [0.0, 0.0, 0.0, 0.2, 1.2, -1.0];
    // q3 a hair inside its lower limit (-2.6), the target pulling it further.
    let akasha_at_limit = [0.0, 0.0, 0.0, 0.2, 2.0, -2.5995];

    // The dual-arm box grasp of robots/dual-panda/README.md, the right arm mirrored.
    let left = [0.282, 0.838, -0.319, -1.973, -0.993, 2.469, 0.165];
    let mirror = [-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
    let mut dual_relaxed = vec![0.0; 3];
    dual_relaxed.extend(left);
    dual_relaxed.extend(left.iter().zip(mirror).map(|(q, s)| q * s));
    // The left wrist (joint 6) a hair inside its upper limit (3.7525), the task pulling it
    // further.
    let mut dual_at_limit = dual_relaxed.clone();
    dual_at_limit[3 + 5] = 3.752;

    let cases = [
        Case {
            robot: "akasha_urdf",
            model: &akasha,
            stack: akasha_stack,
            relaxed: &akasha_relaxed,
            at_limit: &akasha_at_limit,
        },
        Case {
            robot: "dual_panda",
            model: &dual,
            stack: dual_stack,
            relaxed: &dual_relaxed,
            at_limit: &dual_at_limit,
        },
    ];
    for case in &cases {
        for solver in [
            Solver::ClosedForm,
            Solver::QpFastPath,
            Solver::QpActive,
            Solver::ActiveSet,
        ] {
            for levels in 1..=3 {
                bench_case(c, case, levels, solver);
            }
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Scaling with joint count: seeded synthetic serial chains of 7, 14, 28 and 56 revolute joints
//! on a unicycle base (`nullspace_peers::synthetic`), each at a seeded configuration:
//!
//! - `scaling_fk/<n>`: forward kinematics (`Chain::forward`, every joint frame and the tool);
//! - `scaling_jacobian/<n>`: the n joint columns of the tool Jacobian from those frames
//!   (`Chain::jacobian_columns`);
//! - `scaling_fk_jacobian/<n>`: both plus the base columns (`KinematicModel::compute`);
//! - `scaling_step_pinv/<n>`: one control step (pose task, posture objective on every joint,
//!   velocity and position limits) with `PseudoInverse`;
//! - `scaling_step_qp_fast_path/<n>`: the same step with `ClarabelQp::default()`, no bound
//!   active, so that its fast path answers;
//! - `scaling_step_qp_active/<n>`: the same with the joint the closed form moves fastest held
//!   5e-4 rad inside a position limit it moves toward, so that Clarabel runs.
//!
//! Each step case checks in its setup which path answered and that no fallback was used.

use std::sync::Arc;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Translation3};
use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{Configuration, KinematicModel, Robot};
use nullspace_objectives::Posture;
use nullspace_peers::synthetic::{JOINT_COUNTS, SEED, chain_robot, configuration};
use nullspace_solvers::{ClarabelQp, PseudoInverse, RedundancySolver};
use std::hint::black_box;

const PERIOD: f64 = 0.1;

/// The controller of one step case: pose task (gain 0.9), posture objective toward 0.2 rad on
/// every arm joint.
fn controller(model: Arc<Robot>, solver: Box<dyn RedundancySolver>) -> TrackingController {
    let task = Task::new(TaskKind::Pose, &[0.9]).unwrap();
    let mut controller = TrackingController::new(model.clone(), task, PERIOD, solver).unwrap();
    let skip = model.base_kind().coordinate_count();
    let names: Vec<String> = model.coordinate_names()[skip..].to_vec();
    let targets: Vec<(&str, f64, f64)> = names.iter().map(|n| (n.as_str(), 0.2, 1.0)).collect();
    controller
        .add_objective(
            1.0,
            Box::new(Posture::new(model.as_ref(), &targets).unwrap()),
        )
        .unwrap();
    controller
}

/// The tool target: 2 cm from the tool along x now, 2.2 cm at the next step.
fn targets(model: &Robot, q: &[f64]) -> (Isometry3<f64>, Isometry3<f64>) {
    let mut data = model.new_data();
    let tool = *Configuration::compute(model, q, &mut data)
        .unwrap()
        .data()
        .tool();
    (
        Translation3::new(0.02, 0.0, 0.0) * tool,
        Translation3::new(0.022, 0.0, 0.0) * tool,
    )
}

/// The robot with the arm joint the closed form moves fastest at `q` given a position limit
/// 5e-4 rad ahead of it in the direction it moves.
fn with_active_limit(robot: &Robot, q: &[f64]) -> Robot {
    let model = Arc::new(robot.clone());
    let (now, next) = targets(robot, q);
    let mut closed = controller(model.clone(), Box::new(PseudoInverse::default()));
    let command = closed.step(q, None, &now, &next).unwrap().command.clone();
    let (nqb, nvb) = (
        robot.base_kind().coordinate_count(),
        robot.base_kind().input_count(),
    );
    let joint = (0..robot.chain().joints.len())
        .max_by(|&a, &b| command[nvb + a].abs().total_cmp(&command[nvb + b].abs()))
        .unwrap();
    let (qj, vj) = (q[nqb + joint], command[nvb + joint]);
    let name = robot.chain().joints[joint].name.clone();
    let mut limited = robot.clone();
    let (lower, upper) = if vj > 0.0 {
        (None, Some(qj + 5e-4))
    } else {
        (Some(qj - 5e-4), None)
    };
    limited
        .override_joint_limits(
            "bench",
            &name,
            &nullspace_kinematics::JointLimitUpdate {
                lower,
                upper,
                ..Default::default()
            },
        )
        .unwrap();
    limited
}

#[derive(Clone, Copy)]
enum Solver {
    ClosedForm,
    QpFastPath,
    QpActive,
}

impl Solver {
    fn group(self) -> &'static str {
        match self {
            Solver::ClosedForm => "scaling_step_pinv",
            Solver::QpFastPath => "scaling_step_qp_fast_path",
            Solver::QpActive => "scaling_step_qp_active",
        }
    }
}

fn bench_steps(c: &mut Criterion, solver: Solver) {
    let mut group = c.benchmark_group(solver.group());
    for n in JOINT_COUNTS {
        let robot = chain_robot(n, SEED);
        let q = configuration(n, SEED);
        let (model, boxed): (Robot, Box<dyn RedundancySolver>) = match solver {
            Solver::ClosedForm => (robot, Box::new(PseudoInverse::default())),
            Solver::QpFastPath => (robot, Box::new(ClarabelQp::default())),
            Solver::QpActive => (
                with_active_limit(&robot, &q),
                Box::new(ClarabelQp::default()),
            ),
        };
        let (now, next) = targets(&model, &q);
        let mut controller = controller(Arc::new(model), boxed);
        let output = controller.step(&q, None, &now, &next).unwrap();
        let name = format!("{}/{n}", solver.group());
        assert!(output.fallback.is_none(), "{name}: {:?}", output.fallback);
        assert_eq!(output.report.damping, 0.0, "{name}: damped");
        match solver {
            Solver::ClosedForm | Solver::QpFastPath => {
                assert!(output.report.closed_form, "{name}: {:?}", output.report);
                assert_eq!(output.report.bound_violations, 0, "{name}");
            }
            Solver::QpActive => assert!(
                !output.report.closed_form && output.report.iterations > 0,
                "{name}: {:?}",
                output.report
            ),
        }
        group.bench_with_input(BenchmarkId::from_parameter(n), &q, |b, q| {
            b.iter(|| {
                controller
                    .step(black_box(q), None, &now, &next)
                    .unwrap()
                    .report
                    .status
            })
        });
    }
    group.finish();
}

fn bench_kinematics(c: &mut Criterion) {
    let mut fk = c.benchmark_group("scaling_fk");
    for n in JOINT_COUNTS {
        let robot = chain_robot(n, SEED);
        let q = configuration(n, SEED);
        let root = robot.base_kind().placement(&q[..3]);
        let mut frames = vec![Isometry3::identity(); n];
        fk.bench_with_input(BenchmarkId::from_parameter(n), &q[3..], |b, joints| {
            b.iter(|| robot.chain().forward(&root, black_box(joints), &mut frames))
        });
    }
    fk.finish();

    let mut jacobian = c.benchmark_group("scaling_jacobian");
    for n in JOINT_COUNTS {
        let robot = chain_robot(n, SEED);
        let q = configuration(n, SEED);
        let mut data = robot.new_data();
        robot.compute(&q, &mut data).unwrap();
        let frames = data.joint_frames().to_vec();
        let tool = data.tool().translation.vector;
        let mut out = data.jacobian().clone();
        jacobian.bench_with_input(BenchmarkId::from_parameter(n), &frames, |b, frames| {
            b.iter(|| {
                robot
                    .chain()
                    .jacobian_columns(black_box(frames), &tool, &mut out, 2);
                out[(0, 2)]
            })
        });
    }
    jacobian.finish();

    let mut both = c.benchmark_group("scaling_fk_jacobian");
    for n in JOINT_COUNTS {
        let robot = chain_robot(n, SEED);
        let q = configuration(n, SEED);
        let mut data = robot.new_data();
        both.bench_with_input(BenchmarkId::from_parameter(n), &q, |b, q| {
            b.iter(|| robot.compute(black_box(q), &mut data).unwrap())
        });
    }
    both.finish();
}

fn bench(c: &mut Criterion) {
    bench_kinematics(c);
    bench_steps(c, Solver::ClosedForm);
    bench_steps(c, Solver::QpFastPath);
    bench_steps(c, Solver::QpActive);
}

criterion_group!(benches, bench);
criterion_main!(benches);

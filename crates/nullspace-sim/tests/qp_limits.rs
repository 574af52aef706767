//! The QP keeps every limit over whole runs (exact plant), drives a joint back inside its range,
//! relaxes impossible tasks through the slack, and falls back safely when Clarabel fails.

mod support;

use std::sync::Arc;
use support::{EXPERIMENT1_PATH, EXPERIMENT1_Q0, experiment1_posture};

use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{AkashaModel, KinematicModel, Limits};
use nullspace_sim::{
    Actuator, ExpressionTrajectory, LIMIT_TOLERANCE, Metrics, PlantKind, Simulation, SimulationLog,
};
use nullspace_solvers::{ClarabelQp, QpFormulation, QpSettings, RedundancySolver};
use proptest::prelude::*;

/// Clarabel's feasibility tolerance, scaled by a period: the most a solved bound can be missed by.
const SOLVER_TOLERANCE: f64 = 1e-7;

fn run(
    solver: Box<dyn RedundancySolver>,
    axes: [&str; 3],
    q0: &[f64],
    duration: f64,
    accel: Option<f64>,
) -> SimulationLog {
    let model: Arc<dyn KinematicModel> = Arc::new(AkashaModel::default());
    let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
    let mut controller = TrackingController::new(model.clone(), task, 0.1, solver).unwrap();
    let posture = experiment1_posture(model.as_ref());
    controller.add_objective(1.0, Box::new(posture)).unwrap();
    if let Some(a) = accel {
        controller.set_acceleration_limits(&[a; 5]).unwrap();
    }
    let trajectory = ExpressionTrajectory::position(axes).unwrap();
    Simulation::new(
        controller,
        Box::new(trajectory),
        PlantKind::Exact,
        Actuator::default(),
        q0,
        duration,
    )
    .unwrap()
    .run(|_, _| {})
    .unwrap()
}

fn assert_within_limits(log: &SimulationLog, limits: &Limits, from_row: usize) {
    for k in from_row..log.rows() {
        for (i, &q) in log.q_row(k).iter().enumerate() {
            let excess = (limits.position_lower[i] - q).max(q - limits.position_upper[i]);
            assert!(
                excess <= LIMIT_TOLERANCE + SOLVER_TOLERANCE,
                "row {k}: {} = {q} leaves its limits by {excess:e}",
                log.coordinate_names[i]
            );
        }
        for (i, &v) in log.v_row(k).iter().enumerate() {
            let excess = v.abs() - limits.velocity[i];
            assert!(
                excess <= LIMIT_TOLERANCE + SOLVER_TOLERANCE,
                "row {k}: {} = {v} exceeds its limit by {excess:e}",
                log.input_names[i]
            );
        }
        assert!(log.v_row(k).iter().all(|v| v.is_finite()));
    }
}

#[test]
fn experiment1_keeps_every_limit_and_still_tracks() {
    let limits = AkashaModel::default().limits().clone();
    let closed = run(
        Box::new(nullspace_solvers::PseudoInverse::default()),
        EXPERIMENT1_PATH,
        &EXPERIMENT1_Q0,
        30.0,
        None,
    );
    let qp = run(
        Box::new(ClarabelQp::default()),
        EXPERIMENT1_PATH,
        &EXPERIMENT1_Q0,
        30.0,
        None,
    );
    let closed_metrics = Metrics::from_log(&closed, &limits, 0.9);
    let qp_metrics = Metrics::from_log(&qp, &limits, 0.9);
    // docs/design.md section 5: the closed form breaks q2's upper limit and start-up velocity limits.
    assert!(
        closed_metrics
            .limits
            .position_violations_by_coordinate
            .get("q2")
            .copied()
            .unwrap_or(0)
            > 0
    );
    assert!(closed_metrics.limits.velocity_violations > 0);
    assert_within_limits(&qp, &limits, 0);
    assert!(qp_metrics.tracking_error.max_after_settling.unwrap() < 0.01);
    assert!(qp_metrics.closed_form_share > 0.0 && qp_metrics.closed_form_share < 1.0);
    assert_eq!(qp_metrics.fallback_steps, 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn random_starts_and_paths_never_leave_the_limits(
        arm in prop::array::uniform3(-1.0..1.0f64),
        speed in 0.05..0.4f64,
        height in 0.3..0.6f64,
    ) {
        let limits = AkashaModel::default().limits().clone();
        // Random arm configuration strictly inside the limits.
        let q0 = [0.0, 0.0, 0.0, arm[0] * 3.0, 1.2 + arm[1] * 1.4, arm[2] * 2.5];
        let x = format!("0.6 + {speed}*t");
        let z = format!("{height} + 0.1*sin(t)");
        let log = run(Box::new(ClarabelQp::default()), [&x, "0.2*sin(0.5*t)", &z], &q0, 8.0, None);
        assert_within_limits(&log, &limits, 0);
    }
}

#[test]
fn a_joint_started_outside_its_range_is_driven_back_inside() {
    let limits = AkashaModel::default().limits().clone();
    let mut q0 = EXPERIMENT1_Q0;
    q0[4] = limits.position_upper[4] + 0.1; // q2 0.1 rad above its upper limit
    let log = run(
        Box::new(ClarabelQp::default()),
        EXPERIMENT1_PATH,
        &q0,
        10.0,
        None,
    );
    let inside = (0..log.rows())
        .find(|&k| log.q_row(k)[4] <= limits.position_upper[4] + 1e-9)
        .expect("q2 never came back");
    assert!(
        log.time[inside] <= 1.0,
        "q2 took {} s to come back",
        log.time[inside]
    );
    assert_within_limits(&log, &limits, inside);
}

#[test]
fn impossible_tasks_relax_through_the_slack_and_say_so() {
    let limits = AkashaModel::default().limits().clone();
    // 1.5 m/s along x: far beyond |u| <= 0.6 m/s plus what the arm can add.
    let log = run(
        Box::new(ClarabelQp::default()),
        ["0.5 + 1.5*t", "0", "0.5"],
        &EXPERIMENT1_Q0,
        6.0,
        None,
    );
    let metrics = Metrics::from_log(&log, &limits, 0.9);
    assert_eq!(log.rows(), 61, "the run continues to the end");
    assert!(
        metrics.task_relaxation.steps > 10 && metrics.task_relaxation.max_slack > 0.1,
        "{:?}",
        metrics.task_relaxation
    );
    let last = log.rows() - 1;
    assert!(
        log.position_error(last) > log.position_error(20),
        "the error grows"
    );
    assert_within_limits(&log, &limits, 0);
}

#[test]
fn clarabel_failures_reach_the_fallback_never_a_nan() {
    let limits = AkashaModel::default().limits().clone();
    // The penalised form's iteration limit is a failure (the exact form's stages hand over to
    // the active set's instead).
    let settings = QpSettings::default()
        .with_formulation(QpFormulation::Penalised)
        .with_max_iter(1)
        .with_fast_path(false);
    let failing = ClarabelQp::new(settings);
    let log = run(
        Box::new(failing),
        EXPERIMENT1_PATH,
        &EXPERIMENT1_Q0,
        5.0,
        None,
    );
    let metrics = Metrics::from_log(&log, &limits, 0.9);
    assert_eq!(metrics.fallback_steps, log.rows(), "every step fell back");
    assert!(log.q.iter().chain(&log.v).all(|x| x.is_finite()));
    assert_within_limits(&log, &limits, 0);
}

#[test]
fn acceleration_limits_bound_the_change_of_command() {
    let limits = AkashaModel::default().limits().clone();
    let accel = 2.0;
    let log = run(
        Box::new(ClarabelQp::default()),
        EXPERIMENT1_PATH,
        &EXPERIMENT1_Q0,
        10.0,
        Some(accel),
    );
    let mut previous = vec![0.0; 5];
    for k in 0..log.rows() {
        for (i, (&v, p)) in log.v_row(k).iter().zip(&mut previous).enumerate() {
            assert!(
                (v - *p).abs() <= accel * 0.1 + 1e-6,
                "row {k} input {i}: jump {}",
                v - *p
            );
            *p = v;
        }
    }
    assert_within_limits(&log, &limits, 0);
}

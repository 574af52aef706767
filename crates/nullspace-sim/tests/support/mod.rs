//! The paper's experiment 1, shared by the integration tests of this crate.

#![allow(dead_code)] // each test binary uses part of it

use std::f64::consts::PI;

use nullspace_kinematics::KinematicModel;
use nullspace_objectives::Posture;

/// Start: platform at the origin, arm at (-29 pi/36, 2 pi/3, 4 pi/9).
pub const EXPERIMENT1_Q0: [f64; 6] = [
    0.0,
    0.0,
    0.0,
    -29.0 * PI / 36.0,
    2.0 * PI / 3.0,
    4.0 * PI / 9.0,
];

/// h_d(t) = [0.5 + 0.2 t, 0.3 sin(0.4 t), 0.5 + 0.1 sin(0.4 t)].
pub const EXPERIMENT1_PATH: [&str; 3] = ["0.5 + 0.2*t", "0.3*sin(0.4*t)", "0.5 + 0.1*sin(0.4*t)"];

/// v0 = H [0, 0, 0 - q1, 1.22 - q2, -1.05 - q3], H = I.
pub fn experiment1_posture(model: &dyn KinematicModel) -> Posture {
    Posture::new(
        model,
        &[("q1", 0.0, 1.0), ("q2", 1.22, 1.0), ("q3", -1.05, 1.0)],
    )
    .unwrap()
}

/// Experiment 1 on AKASHA with `solver`: position task, `W = 0.9 I`, `T0 = 0.1 s`, the
/// posture objective, plant `plant`, `duration` seconds.
pub fn experiment1(
    solver: Box<dyn nullspace_solvers::RedundancySolver>,
    plant: nullspace_sim::PlantKind,
    duration: f64,
) -> nullspace_sim::Simulation {
    let model = std::sync::Arc::new(nullspace_kinematics::AkashaModel::default());
    experiment1_on(model, solver, plant, 0.1, 0.9, duration)
}

/// Experiment 1 on any model of AKASHA, with period `period` and gains `W = gain I`.
pub fn experiment1_on(
    model: std::sync::Arc<dyn KinematicModel>,
    solver: Box<dyn nullspace_solvers::RedundancySolver>,
    plant: nullspace_sim::PlantKind,
    period: f64,
    gain: f64,
    duration: f64,
) -> nullspace_sim::Simulation {
    use nullspace_control::{Task, TaskKind, TrackingController};
    use nullspace_sim::{Actuator, ExpressionTrajectory, Simulation};
    let task = Task::new(TaskKind::Position, &[gain]).unwrap();
    let mut controller = TrackingController::new(model.clone(), task, period, solver).unwrap();
    let posture = experiment1_posture(model.as_ref());
    controller.add_objective(1.0, Box::new(posture)).unwrap();
    let trajectory = ExpressionTrajectory::position(EXPERIMENT1_PATH).unwrap();
    Simulation::new(
        controller,
        Box::new(trajectory),
        plant,
        Actuator::default(),
        &EXPERIMENT1_Q0,
        duration,
    )
    .unwrap()
}

//! Every secondary objective acts in the null space of the task only: with the design plant the
//! task error sequence is the same with and without it, e(k+1) = W e(k).

use std::sync::Arc;

use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{KinematicModel, Robot};
use nullspace_objectives::{
    BodyRepulsion, CollisionModel, Distances, JointLimitAvoidance, ManipulabilityGradient,
    Objective, Obstacle, PlatformAvoidance, Posture,
};
use nullspace_sim::{Actuator, ExpressionTrajectory, PlantKind, Simulation, SimulationLog};
use nullspace_solvers::PseudoInverse;

const AKASHA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../robots/akasha/robot.toml"
);

fn run(
    robot: &Arc<Robot>,
    collision: &Arc<CollisionModel>,
    objective: Option<Box<dyn Objective>>,
) -> SimulationLog {
    let model: Arc<dyn KinematicModel> = robot.clone();
    let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
    let mut controller =
        TrackingController::new(model, task, 0.1, Box::new(PseudoInverse::default())).unwrap();
    controller.set_collision_model(collision.clone()).unwrap();
    if let Some(objective) = objective {
        controller.add_objective(1.0, objective).unwrap();
    }
    let line = ExpressionTrajectory::position(["0.6 + 0.15*t", "-1.0", "0.45"]).unwrap();
    Simulation::new(
        controller,
        Box::new(line),
        PlantKind::Design,
        Actuator::default(),
        &[0.0, -1.0, 0.0, 0.3, 0.8, -0.9],
        12.0,
    )
    .unwrap()
    .run(|_, _| {})
    .unwrap()
}

#[test]
fn objectives_leave_the_task_error_unchanged() {
    let robot = Arc::new(Robot::from_manifest(AKASHA).unwrap());
    let obstacles = vec![
        Obstacle::vertical_cylinder("first", 1.5, -0.9, 0.1, 0.15),
        Obstacle::vertical_cylinder("second", 3.0, -1.1, 0.1, 0.15),
    ];
    let scene = Arc::new(CollisionModel::new(robot.as_ref(), obstacles).unwrap());
    let distances = Distances {
        influence: 2.5,
        safety: 0.05,
    };
    let reference = run(&robot, &scene, None);
    let objectives: Vec<(&str, Box<dyn Objective>)> = vec![
        (
            "posture",
            Box::new(
                Posture::new(
                    robot.as_ref(),
                    &[("q1", -0.698, 1.0), ("q2", 2.27, 1.0), ("q3", -2.27, 1.0)],
                )
                .unwrap(),
            ),
        ),
        (
            "manipulability",
            Box::new(ManipulabilityGradient::new(2.0).unwrap()),
        ),
        (
            "joint-limits",
            Box::new(JointLimitAvoidance::new(1.0, 0.3).unwrap()),
        ),
        (
            "platform-avoidance",
            Box::new(PlatformAvoidance::new(robot.as_ref(), &scene, distances, 0.2, 8.0).unwrap()),
        ),
        (
            "body-repulsion",
            Box::new(BodyRepulsion::new(&scene, distances, 1.0).unwrap()),
        ),
    ];
    for (name, objective) in objectives {
        let log = run(&robot, &scene, Some(objective));
        let moved = (0..log.rows())
            .map(|k| {
                (0..6)
                    .map(|i| (log.q_row(k)[i] - reference.q_row(k)[i]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        assert!(
            moved > 1e-3,
            "{name}: the objective had no effect on the motion"
        );
        for k in 0..log.rows() {
            for axis in 0..3 {
                let gap = (log.error[k][axis] - reference.error[k][axis]).abs();
                assert!(
                    gap < 1e-9,
                    "{name}: step {k} axis {axis}: task error changed by {gap:e}"
                );
            }
        }
    }
}

/// Writes one non-finite entry into v0, as a buggy or overflowing objective might.
struct Broken(f64);

impl Objective for Broken {
    fn name(&self) -> &str {
        "broken-gradient"
    }

    fn preferred_velocity(
        &mut self,
        _ctx: &nullspace_objectives::StepContext<'_>,
        out: &mut nalgebra::DVector<f64>,
    ) -> Result<(), nullspace_objectives::ObjectiveError> {
        out[3] = self.0;
        Ok(())
    }
}

#[test]
fn a_non_finite_preferred_velocity_is_an_error_naming_the_objective() {
    let robot = Arc::new(Robot::from_manifest(AKASHA).unwrap());
    let q = [0.0, -1.0, 0.0, 0.3, 0.8, -0.9];
    let pose = nalgebra::Isometry3::translation(0.6, -1.0, 0.45);
    // NaN and infinity from the objective itself, and a finite value its weight overflows.
    for (value, weight) in [(f64::NAN, 1.0), (f64::NEG_INFINITY, 1.0), (1e300, 1e10)] {
        let model: Arc<dyn KinematicModel> = robot.clone();
        let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
        let mut controller =
            TrackingController::new(model, task, 0.1, Box::new(PseudoInverse::default())).unwrap();
        controller
            .add_objective(weight, Box::new(Broken(value)))
            .unwrap();
        let err = controller.step(&q, None, &pose, &pose).unwrap_err();
        let message = err.to_string();
        assert!(
            message.contains("broken-gradient")
                && message.contains("v0")
                && message.contains("`q2`"),
            "{value} x {weight}: {message}"
        );
    }
}

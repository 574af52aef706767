//! # nullspace
//!
//! Redundancy resolution for mobile manipulators: a robot arm on a wheeled platform, with more
//! velocity inputs than task coordinates. Robots come from URDF plus a small manifest; the
//! controller is the discrete tracking law of "Linear Algebra Applied to Kinematic Control of
//! Mobile Manipulators" with secondary objectives in the null space of the task.
//!
//! This facade re-exports the workspace crates:
//!
//! * [`kinematics`] — robot models, mobile bases, forward kinematics and Jacobians;
//! * [`solvers`] — the velocity problem and the redundancy solvers;
//! * [`objectives`] — secondary objectives;
//! * [`control`] — the real-time tracking controller (law, objectives, limits, solver);
//! * [`sim`] — the offline harness: trajectories, plants, faults, simulation, logs and metrics.
//!
//! ```
//! use std::sync::Arc;
//! use nullspace::prelude::*;
//!
//! let robot = Arc::new(AkashaModel::default());
//! let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
//! let mut controller =
//!     TrackingController::new(robot.clone(), task, 0.1, Box::new(PseudoInverse::default())).unwrap();
//! let posture = Posture::new(robot.as_ref(), &[("q2", 1.22, 1.0), ("q3", -1.05, 1.0)]).unwrap();
//! controller.add_objective(1.0, Box::new(posture)).unwrap();
//!
//! let path = ExpressionTrajectory::position(["0.5 + 0.2*t", "0.3*sin(0.4*t)", "0.5"]).unwrap();
//! let log = Simulation::new(controller, Box::new(path), PlantKind::Exact, Actuator::default(),
//!                           &[0.0, 0.0, 0.0, 0.0, 1.0, -1.0], 5.0)
//!     .unwrap()
//!     .run(|_, _| {})
//!     .unwrap();
//! assert!(log.position_error(log.rows() - 1) < 0.01);
//! ```

#![warn(missing_docs)]

pub use nalgebra;
pub use nullspace_control as control;
pub use nullspace_kinematics as kinematics;
pub use nullspace_objectives as objectives;
pub use nullspace_scenario as scenario;
pub use nullspace_sim as sim;
pub use nullspace_solvers as solvers;

/// The types most programs need.
pub mod prelude {
    pub use nullspace_control::{Task, TaskKind, TrackingController};
    pub use nullspace_kinematics::{
        AkashaModel, BaseKind, KinematicModel, KinematicsData, Robot, load_robot,
    };
    pub use nullspace_objectives::{Limit, Objective, Posture, StepContext};
    pub use nullspace_sim::{
        Actuator, ExpressionTrajectory, Metrics, PlantKind, Simulation, SimulationLog, Trajectory,
        WaypointTrajectory,
    };
    pub use nullspace_solvers::{
        ClarabelQp, PseudoInverse, QpSettings, RedundancySolver, SolveReport, VelocityProblem,
    };
}

/// The README's library snippet, compiled and run as a doctest (`cargo test --doc -p nullspace`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

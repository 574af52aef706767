//! Tracking control for nullspace: the paper's discrete law (eq. 4-7), trajectories, plants,
//! closed-loop simulation, logs and metrics.
//!
//! * [`Task`] — position or pose task with diagonal gains `W`; computes `b` of eq. 5.
//! * [`TrackingController`] — one control step: kinematics, law, objectives, bounds, solver.
//! * [`Trajectory`] — [`ExpressionTrajectory`] (per-axis expressions of `t`) and
//!   [`WaypointTrajectory`].
//! * [`Plant`] — `design` (the paper's model, eq. 3), `euler`, `exact` (zero-order hold).
//! * [`Simulation`] — runs them together into a [`SimulationLog`]; [`Metrics`] summarise it.
//! * [`Faults`] — noise, delay, dropped cycles, period jitter and wheel slip the simulation
//!   can inject between plant and controller ([`FaultInjector`]).

#![warn(missing_docs)]

mod controller;
mod error;
mod expression;
mod fallback;
mod faults;
mod log;
mod metrics;
mod plant;
mod simulation;
mod step;
mod task;
mod trajectory;

pub use controller::TrackingController;
pub use error::ControlError;
pub use expression::{TimeExpression, evaluate_constant};
pub use fallback::{Fallback, scale_into_bounds};
pub use faults::{FaultInjector, Faults};
pub use log::{ExtraColumns, SimulationLog, StepRecord};
pub use metrics::{
    Clearance, ErrorStats, FaultStats, LIMIT_TOLERANCE, LimitStats, Metrics, MinMean, Relaxation,
    Timing,
};
pub use plant::{Actuator, Plant, PlantKind};
pub use simulation::{CLEARANCE_HORIZON, DEFAULT_MAX_STEPS, Simulation, step_count};
pub use step::StepOutput;
pub use task::{Task, TaskKind};
pub use trajectory::{ExpressionTrajectory, Trajectory, Waypoint, WaypointTrajectory};

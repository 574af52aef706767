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
#[cfg(feature = "sim")]
mod expression;
mod fallback;
#[cfg(feature = "sim")]
mod faults;
#[cfg(feature = "sim")]
mod log;
#[cfg(feature = "sim")]
mod metrics;
#[cfg(feature = "sim")]
mod plant;
#[cfg(feature = "sim")]
mod simulation;
mod step;
mod task;
#[cfg(feature = "sim")]
mod trajectory;

pub use controller::TrackingController;
pub use error::ControlError;
#[cfg(feature = "sim")]
pub use expression::{TimeExpression, evaluate_constant};
pub use fallback::{Fallback, scale_into_bounds};
#[cfg(feature = "sim")]
pub use faults::{FaultInjector, Faults};
#[cfg(feature = "sim")]
pub use log::{ExtraColumns, SimulationLog, StepRecord};
#[cfg(feature = "sim")]
pub use metrics::{
    Clearance, ErrorStats, FaultStats, LIMIT_TOLERANCE, LimitStats, Metrics, MinMean, Relaxation,
    Timing,
};
#[cfg(feature = "sim")]
pub use plant::{Actuator, Plant, PlantKind};
#[cfg(feature = "sim")]
pub use simulation::{CLEARANCE_HORIZON, DEFAULT_MAX_STEPS, Simulation, step_count};
pub use step::StepOutput;
pub use task::{Task, TaskKind};
#[cfg(feature = "sim")]
pub use trajectory::{ExpressionTrajectory, Trajectory, Waypoint, WaypointTrajectory};

//! The offline harness of nullspace: how a simulated robot answers the controller's commands.
//!
//! * [`Trajectory`] — [`ExpressionTrajectory`] (per-axis expressions of `t`) and
//!   [`WaypointTrajectory`].
//! * [`Plant`] — `design` (the paper's model, eq. 3), `euler`, `exact` (zero-order hold).
//! * [`Simulation`] — runs a [`TrackingController`](nullspace_control::TrackingController), a
//!   trajectory and a plant together into a [`SimulationLog`]; [`Metrics`] summarise it.
//! * [`Faults`] — noise, delay, dropped cycles, period jitter and wheel slip the simulation
//!   can inject between plant and controller ([`FaultInjector`]).

#![warn(missing_docs)]

mod acceleration;
mod error;
mod expression;
mod faults;
mod log;
mod metrics;
mod norm;
mod plant;
mod simulation;
mod smoothness;
mod target_frame;
mod trajectory;
mod units;

pub use error::SimError;
pub use expression::{MAX_EXPRESSION_LEN, TimeExpression, evaluate_constant};
pub use faults::{FaultInjector, Faults};
pub use log::{ExtraColumns, SimulationLog, StepRecord, TaskColumns};
pub use metrics::{
    AccelerationStats, Clearance, ErrorStats, FaultStats, LIMIT_TOLERANCE, LimitStats, Metrics,
    MinMean, Relaxation, SelfClearanceStats, TaskMetrics, Timing, real, real_or_null,
};
pub use norm::{euclidean_norm, root_mean_square};
pub use plant::{Actuator, Plant, PlantKind};
pub use simulation::{CLEARANCE_HORIZON, DEFAULT_MAX_STEPS, MAX_LOG_BYTES, Simulation, step_count};
pub use smoothness::{
    InputSmoothness, OSCILLATION_SHARE, REVERSAL_SHARE, RunSmoothness, Smoothness, Worst,
    command_scale, reversal_steps,
};
pub use target_frame::TargetFrame;
pub use trajectory::{ExpressionTrajectory, Trajectory, Waypoint, WaypointTrajectory};
pub use units::{task_axis_unit, task_error_unit};

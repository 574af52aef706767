//! The real-time tracking controller of nullspace: the paper's discrete law (eq. 4-7) with
//! objectives, limits and a pluggable solver. Nothing here simulates, logs or reads files:
//! plants, simulations, logs and metrics are the offline harness, `nullspace-sim`.
//!
//! * [`Task`] — the paper's one tool task (position or pose, diagonal gains `W`).
//! * [`StackEntry`] — any task of `nullspace_objectives::tasks` with its priority level, for
//!   a stack of tasks with strict priorities ([`TrackingController::with_tasks`]).
//! * [`TrackingController`] — one control step ([`TrackingController::step`] returns a
//!   [`StepOutput`]): kinematics, law, objectives, limits, solver, and the [`Fallback`] when
//!   the solver fails.

#![warn(missing_docs)]

mod controller;
mod error;
mod fallback;
mod stack;
mod step;
mod task;

pub use controller::TrackingController;
pub use error::ControlError;

/// The shortest control period accepted (s): 1 MHz.
pub const MIN_PERIOD: f64 = 1e-6;
/// The longest control period accepted (s): one step an hour. Beyond either, the law's
/// `1 / T0` and the metrics' times leave the range where they mean anything (and overflow).
pub const MAX_PERIOD: f64 = 3600.0;

/// Whether `period` is a control period the controller accepts: `MIN_PERIOD..=MAX_PERIOD`.
pub fn valid_period(period: f64) -> bool {
    (MIN_PERIOD..=MAX_PERIOD).contains(&period)
}
pub use fallback::{Fallback, scale_into_bounds};
pub use stack::{MAX_TASK_NAME, MAX_TASKS, StackEntry, TaskStatus, check_task_name};
pub use step::StepOutput;
pub use task::{Task, TaskKind};

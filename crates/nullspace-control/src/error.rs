//! Typed errors of control and simulation.

use nullspace_kinematics::KinematicsError;
use nullspace_objectives::ObjectiveError;
use nullspace_solvers::SolverError;

/// Why a controller, trajectory or simulation could not be built or stepped.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// Kinematics rejected a state (wrong size, NaN).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The solver rejected the problem.
    #[error("solver: {0}")]
    Solver(#[from] SolverError),
    /// An objective failed.
    #[error(transparent)]
    Objective(#[from] ObjectiveError),
    /// The control period is not a positive finite number.
    #[error("period T0 is {0}; it must be a positive, finite number of seconds")]
    InvalidPeriod(f64),
    /// A duration is negative, NaN or infinite.
    #[error("duration is {0}; it must be a finite, non-negative number of seconds")]
    InvalidDuration(f64),
    /// A run would take more control steps than allowed (each is logged in memory).
    #[error(
        "duration {} s at period T0 = {} s is {} control steps, more than the maximum of {max_steps}; shorten the run, lengthen the period, or raise `max_steps`",
        Readable(*.duration), Readable(*.period), Readable(*.steps)
    )]
    TooManySteps {
        /// Duration asked for (s).
        duration: f64,
        /// Control period (s).
        period: f64,
        /// `duration / period`, rounded.
        steps: f64,
        /// The maximum in force.
        max_steps: usize,
    },
    /// A tracking gain is outside (0, 1).
    #[error("task gain {index} is {value}; every gain w_i must satisfy 0 < w_i < 1")]
    InvalidGain {
        /// Which gain.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The number of gains matches neither 1 nor the task rows.
    #[error("the {kind} task has {rows} rows but {found} gains were given (give 1 or {rows})")]
    GainCount {
        /// Task kind.
        kind: &'static str,
        /// Task rows.
        rows: usize,
        /// Gains given.
        found: usize,
    },
    /// An expression (a trajectory axis, a constant) could not be parsed or evaluated.
    #[error("{field}: {message}")]
    Expression {
        /// What the expression is for (`trajectory x`, `initial.q (q2)`).
        field: String,
        /// What went wrong.
        message: String,
    },
    /// A trajectory produced NaN or infinity.
    #[error("trajectory {axis} is {value} at t = {t} s; trajectories must stay finite")]
    NonFiniteTarget {
        /// The axis.
        axis: &'static str,
        /// Time of evaluation.
        t: f64,
        /// The value.
        value: f64,
    },
    /// Waypoints are empty, unsorted or not finite.
    #[error("waypoints: {0}")]
    Waypoints(String),
    /// A plant or a parameter was asked for by an unknown name.
    #[error("unknown {what} `{name}` (known: {known})")]
    UnknownName {
        /// What kind of thing.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names that exist.
        known: &'static str,
    },
    /// A numeric parameter is outside its range.
    #[error("{field} is {value}; {expected}")]
    InvalidParameter {
        /// Field.
        field: &'static str,
        /// Value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
    /// An objective or limit reads collision proximities, and the controller has no collision
    /// model.
    #[error(
        "`{who}` reads collision proximities: give the controller a collision model first (set_collision_model; in a scenario, [[obstacles]])"
    )]
    MissingCollisionModel {
        /// The objective or limit.
        who: String,
    },
    /// A pose task was given a trajectory without orientation.
    #[error("a pose task needs a trajectory with orientation (roll, pitch, yaw)")]
    MissingOrientation,
    /// A vector handed to the plant or the fault injector has the wrong length.
    #[error(
        "{what} has {found} entries; expected {expected} (one per input or coordinate of the robot)"
    )]
    WrongLength {
        /// Which vector.
        what: &'static str,
        /// The length the robot needs.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A `[faults]` setting is out of range or does not fit the robot.
    #[error("faults.{field} {message}")]
    InvalidFault {
        /// The field as a scenario writes it under `[faults]` (`drop_rate`, `q_noise.psi`).
        field: String,
        /// What is wrong, starting with the value (`is 1.5; it must lie in [0, 1)`).
        message: String,
    },
}

/// A number as a person reads it: plain in the usual range, with an exponent outside it
/// (`1e-300`, not three hundred zeros).
pub(crate) struct Readable(pub(crate) f64);

impl std::fmt::Display for Readable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

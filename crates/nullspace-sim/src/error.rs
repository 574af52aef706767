//! Typed errors of simulations: trajectories, plants, faults and run lengths.

use nullspace_control::ControlError;
use nullspace_kinematics::KinematicsError;

/// Why a trajectory, plant or simulation could not be built or run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The controller failed (boxed: it is the largest of these errors).
    #[error(transparent)]
    Control(Box<ControlError>),
    /// Kinematics rejected a state (wrong size, NaN).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A duration is negative, NaN or infinite.
    #[error("duration is {}; it must be a finite, non-negative number of seconds", nullspace_fmt::Number(*.0))]
    InvalidDuration(f64),
    /// A run would take more control steps than allowed (each is logged in memory).
    #[error(
        "duration {} s at period T0 = {} s is {} control steps, more than the maximum of {max_steps}; shorten the run, lengthen the period, or raise `max_steps`",
        nullspace_fmt::Number(*.duration), nullspace_fmt::Number(*.period), nullspace_fmt::Number(*.steps)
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
    /// A run's log would take more memory than a run may use.
    #[error(
        "{steps} control steps would log about {} in memory (with trajectory.csv), more than the \
         {} a run may use (MAX_LOG_BYTES); shorten the run or lengthen the period",
        gibibytes(*.bytes), gibibytes(*.max)
    )]
    LogTooLarge {
        /// The run's steps.
        steps: usize,
        /// The estimate, in bytes.
        bytes: u64,
        /// The cap, in bytes.
        max: u64,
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
    #[error("trajectory {axis} is {} at t = {} s; trajectories must stay finite", nullspace_fmt::Number(*.value), nullspace_fmt::Number(*.t))]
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
    /// A pose task was given a trajectory without orientation.
    #[error("a pose task needs a trajectory with orientation (roll, pitch, yaw)")]
    MissingOrientation,
    /// Something the simulation does not do (yet), said in words.
    #[error("{0}")]
    Unsupported(&'static str),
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
    /// A numeric parameter of the harness is outside its range.
    #[error("{field} is {}; {expected}", nullspace_fmt::Number(*.value))]
    InvalidParameter {
        /// Field.
        field: &'static str,
        /// Value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
}

impl From<ControlError> for SimError {
    fn from(error: ControlError) -> Self {
        SimError::Control(Box::new(error))
    }
}

fn gibibytes(bytes: u64) -> String {
    format!(
        "{} GiB",
        nullspace_fmt::Significant(bytes as f64 / f64::from(1u32 << 30), 3)
    )
}

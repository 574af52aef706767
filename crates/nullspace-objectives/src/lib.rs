//! Secondary objectives for nullspace: preferred input velocities `v0` that the controller
//! serves in the null space of the task (the paper's homogeneous solution).
//!
//! Each objective is one small type implementing [`Objective`]; the controller sums their
//! outputs with scalar weights, `v0 = sum_i H_i objective_i(q)`.

#![warn(missing_docs)]

mod collision;
mod constraint;
mod joint_limits;
mod manipulability;
mod platform;
mod posture;
mod repulsion;

pub use collision::{Body, CollisionScene, Obstacle, ObstacleShape, Proximity};
pub use constraint::{CollisionDamper, Constraint};
pub use joint_limits::JointLimitAvoidance;
pub use manipulability::ManipulabilityGradient;
pub use platform::PlatformAvoidance;
pub use posture::{Posture, PostureTarget};
pub use repulsion::{BodyRepulsion, Distances};

use nalgebra::DVector;
use nullspace_kinematics::{KinematicModel, KinematicsData, KinematicsError};

/// What an objective may read: the model, the configuration and this step's kinematics.
#[derive(Clone, Copy)]
pub struct ObjectiveContext<'a> {
    /// The robot model.
    pub model: &'a dyn KinematicModel,
    /// Coordinates `q` at this step.
    pub q: &'a [f64],
    /// Forward kinematics and Jacobian at `q`, already computed.
    pub kinematics: &'a KinematicsData,
    /// Control period `T0` in seconds.
    pub period: f64,
    /// Rows of the task (3: position, 6: pose); the Jacobian's first `task_rows` rows.
    pub task_rows: usize,
}

/// Why an objective could not be built or evaluated.
#[derive(Debug, thiserror::Error)]
pub enum ObjectiveError {
    /// A coordinate named in the objective does not exist on the robot.
    #[error(
        "objective `{objective}`: robot `{robot}` has no coordinate `{coordinate}` (coordinates: {known})"
    )]
    UnknownCoordinate {
        /// The objective.
        objective: String,
        /// The robot.
        robot: String,
        /// The unknown name.
        coordinate: String,
        /// The names that exist.
        known: String,
    },
    /// A gain or target is NaN or infinite.
    #[error("objective `{objective}`: {field} is {value}; it must be finite")]
    NonFinite {
        /// The objective.
        objective: String,
        /// The field at fault.
        field: String,
        /// The value.
        value: f64,
    },
    /// An obstacle has a non-finite pose or a size that is not positive.
    #[error("obstacle `{obstacle}`: {field} is {value}; sizes must be positive and poses finite")]
    InvalidObstacle {
        /// The obstacle.
        obstacle: String,
        /// The field at fault.
        field: String,
        /// The value.
        value: f64,
    },
    /// An objective needs something the robot does not have (a mobile base, a footprint).
    #[error("objective `{objective}`: {message}")]
    Unsupported {
        /// The objective.
        objective: String,
        /// What is missing.
        message: String,
    },
    /// A parameter is outside its range.
    #[error("objective `{objective}`: {field} is {value}; {expected}")]
    InvalidParameter {
        /// The objective.
        objective: String,
        /// The parameter.
        field: String,
        /// Its value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
    /// Kinematics failed (wrong sizes).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// A secondary objective: writes its preferred input velocity (length nv) into `out`.
///
/// `out` arrives zeroed. Implementations keep any scratch space they need, so that evaluating
/// them allocates nothing after construction.
pub trait Objective: Send {
    /// A short name for logs.
    fn name(&self) -> &str;

    /// Writes the preferred velocity of this objective at the state in `ctx`.
    fn preferred_velocity(
        &mut self,
        ctx: &ObjectiveContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError>;
}

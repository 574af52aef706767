//! Tasks, secondary objectives and limits for nullspace: the three extension points.
//!
//! * Objectives (`objectives/`, one file each) write preferred input velocities `v0` that the
//!   controller serves in the null space of the task (the paper's homogeneous solution); it
//!   sums them with scalar weights, `v0 = sum_i H_i objective_i(q)`. Trait [`Objective`].
//! * Limits (`limits/`, one file each) are everything the QP enforces: a box `lo <= v <= hi`
//!   and/or rows `G v <= h`. Trait [`Limit`].
//! * Tasks (`tasks/`, one file each) are what the robot must do: rows of `J v = b` with the
//!   paper's law, stacked by priority. Trait [`tasks::Task`].
//! * All three read one [`StepContext`]; collision geometry is a shared `CollisionModel` with
//!   per-controller `CollisionData` (`collision/`, feature `collision`).
//!
//! # Features
//!
//! * `collision` (default): parry3d-f64 and glamx; the collision model and data, obstacles,
//!   [`StepContext`]'s proximities, and the objectives and limits that read them
//!   (`PlatformAvoidance`, `BodyRepulsion`, `CollisionDamper`, and between the robot's own
//!   bodies `SelfRepulsion`, `SelfCollisionDamper`). Without it: posture,
//!   manipulability gradient, joint-limit avoidance and the velocity, position and acceleration
//!   limits, on nalgebra and the solvers' `dense` kernels (no Clarabel).

#![warn(missing_docs)]

#[cfg(feature = "collision")]
mod collision;
mod config;
mod context;
pub mod de;
pub mod limits;
mod objectives;
pub mod tasks;

#[cfg(feature = "collision")]
pub use collision::{
    ALWAYS_SHARE, Body, CollisionData, CollisionModel, CollisionView, DisableReason, GeneratedPair,
    GeneratedSrdf, HullInfo, Obstacle, ObstacleConfig, ObstacleShape, PairDistance, Proximity,
    SelfClearance, SelfPair, SelfPairs, SelfProximity, THICKENING, WitnessScratch, generate_srdf,
};
pub use config::{BuildContext, ConstantEvaluator, LimitConfig, ObjectiveConfig, Scalar, finite};
pub use context::StepContext;
pub use limits::{
    AccelerationLimit, AccelerationLimitConfig, JerkLimit, JerkLimitConfig, Limit, LimitSpecs,
    PositionLimit, PositionLimitConfig, RateLimitConfig, VelocityLimit, WheelSpeedLimit,
    WheelSpeedLimitConfig, braking_speed, jerk_braking_speed,
};
#[cfg(feature = "collision")]
pub use limits::{
    CollisionDamper, CollisionDamperConfig, DEFAULT_SELF_COLLISION_DISTANCES,
    DEFAULT_SELF_COLLISION_GAIN, SELF_DAMPER_MANIFOLD_ROWS, SelfCollisionDamper,
    SelfCollisionDamperConfig,
};
#[cfg(feature = "collision")]
pub use objectives::{
    BodyRepulsion, BodyRepulsionConfig, DEFAULT_SIDE_HYSTERESIS, DEFAULT_SIDE_SWITCH_TIME,
    DEFAULT_WITNESS_SPREAD, Distances, PlatformAvoidance, PlatformAvoidanceConfig, SelfRepulsion,
    SelfRepulsionConfig,
};
pub use objectives::{
    JointLimitAvoidance, JointLimitsConfig, ManipulabilityConfig, ManipulabilityGradient,
    ObjectiveSpec, Posture, PostureConfig, PostureTarget,
};

use nalgebra::DVector;
use nullspace_kinematics::KinematicsError;

/// Why an objective could not be built or evaluated.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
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
    #[error("{objective}: {field} is {}; it must be finite", nullspace_fmt::Number(*.value))]
    NonFinite {
        /// What computed it: ``objective `posture` `` or ``task `tool` ``.
        objective: String,
        /// The field at fault.
        field: String,
        /// The value.
        value: f64,
    },
    /// An obstacle has a non-finite pose or a size that is not positive.
    #[error("obstacle `{obstacle}`: {field} is {}; sizes must be positive and poses finite", nullspace_fmt::Number(*.value))]
    InvalidObstacle {
        /// The obstacle.
        obstacle: String,
        /// The field at fault.
        field: String,
        /// The value.
        value: f64,
    },
    /// A mesh collision shape of the robot has no points to build a hull from.
    #[error("link `{link}`: mesh {} has no points to build a collision hull from", path.display())]
    InvalidMesh {
        /// The link.
        link: String,
        /// The mesh file.
        path: std::path::PathBuf,
    },
    /// A mesh obstacle has no points (or none with volume) to build a collision hull from.
    #[error("obstacle `{obstacle}`: mesh {} has no points to build a collision hull from", path.display())]
    InvalidObstacleMesh {
        /// The obstacle.
        obstacle: String,
        /// The mesh file.
        path: std::path::PathBuf,
    },
    /// A collision shape reaches farther than
    /// [`MAX_GEOMETRY_EXTENT`](nullspace_kinematics::MAX_GEOMETRY_EXTENT).
    #[error(
        "{what} reaches {} from its frame's origin (its offset plus its size), beyond the {} m \
         collision geometry may reach; check its size and position",
        if extent.is_finite() { format!("{} m", nullspace_fmt::Number(*.extent)) } else { "farther than any number".into() },
        nullspace_fmt::Number(nullspace_kinematics::MAX_GEOMETRY_EXTENT)
    )]
    GeometryOutOfRange {
        /// `link `turret`` or `obstacle `first``.
        what: String,
        /// How far it reaches.
        extent: f64,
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
    #[error("objective `{objective}`: {field} is {}; {expected}", nullspace_fmt::Number(*.value))]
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
    /// A field of an objective's config is wrong (`field` is relative to the entry, e.g.
    /// `targets.q2`; empty when the entry as a whole is).
    #[error("{}{message}", if field.is_empty() { String::new() } else { format!("{field}: ") })]
    Config {
        /// The field.
        field: String,
        /// What is wrong.
        message: String,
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

    /// How far (m) this objective needs collision proximities, if it reads them.
    fn collision_reach(&self) -> Option<f64> {
        None
    }

    /// Writes the preferred velocity of this objective at the state in `ctx`.
    fn preferred_velocity(
        &mut self,
        ctx: &StepContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError>;
}

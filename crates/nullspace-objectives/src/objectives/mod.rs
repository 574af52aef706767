//! Secondary objectives, one file each: preferred input velocities served in the null space.

mod joint_limits;
mod manipulability;
mod platform;
mod posture;
mod repulsion;

pub use joint_limits::{JointLimitAvoidance, JointLimitsConfig};
pub use manipulability::{ManipulabilityConfig, ManipulabilityGradient};
pub use platform::{PlatformAvoidance, PlatformAvoidanceConfig};
pub use posture::{Posture, PostureConfig, PostureTarget};
pub use repulsion::{BodyRepulsion, BodyRepulsionConfig, Distances};

// The registry: one line per objective kind a scenario can name.
crate::config::objective_registry! {
    "posture" => Posture(PostureConfig),
    "manipulability" => Manipulability(ManipulabilityConfig),
    "joint-limits" => JointLimits(JointLimitsConfig),
    "platform-avoidance" => PlatformAvoidance(PlatformAvoidanceConfig),
    "body-repulsion" => BodyRepulsion(BodyRepulsionConfig),
}

//! Secondary objectives, one file each: preferred input velocities served in the null space.

mod joint_limits;
mod manipulability;
#[cfg(feature = "collision")]
mod platform;
mod posture;
#[cfg(feature = "collision")]
mod repulsion;
#[cfg(feature = "collision")]
mod self_repulsion;

pub use joint_limits::{JointLimitAvoidance, JointLimitsConfig};
pub use manipulability::{ManipulabilityConfig, ManipulabilityGradient};
#[cfg(feature = "collision")]
pub use platform::{
    DEFAULT_SIDE_HYSTERESIS, DEFAULT_SIDE_SWITCH_TIME, PlatformAvoidance, PlatformAvoidanceConfig,
};
pub use posture::{Posture, PostureConfig, PostureTarget};
#[cfg(feature = "collision")]
pub use repulsion::{BodyRepulsion, BodyRepulsionConfig, DEFAULT_WITNESS_SPREAD, Distances};
#[cfg(feature = "collision")]
pub use self_repulsion::{SelfRepulsion, SelfRepulsionConfig};

// The registry: one line per objective kind a scenario can name (a kind that needs a feature
// says so with its `#[cfg]`).
crate::config::objective_registry! {
    "posture" => Posture(PostureConfig),
    "manipulability" => Manipulability(ManipulabilityConfig),
    "joint-limits" => JointLimits(JointLimitsConfig),
    #[cfg(feature = "collision")]
    "platform-avoidance" => PlatformAvoidance(PlatformAvoidanceConfig),
    #[cfg(feature = "collision")]
    "body-repulsion" => BodyRepulsion(BodyRepulsionConfig),
    #[cfg(feature = "collision")]
    "self-repulsion" => SelfRepulsion(SelfRepulsionConfig),
}

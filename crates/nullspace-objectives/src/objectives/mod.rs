//! Secondary objectives, one file each: preferred input velocities served in the null space.

mod joint_limits;
mod manipulability;
#[cfg(feature = "collision")]
mod platform;
mod posture;
#[cfg(feature = "collision")]
mod repulsion;

pub use joint_limits::JointLimitAvoidance;
pub use manipulability::ManipulabilityGradient;
#[cfg(feature = "collision")]
pub use platform::PlatformAvoidance;
pub use posture::{Posture, PostureTarget};
#[cfg(feature = "collision")]
pub use repulsion::{BodyRepulsion, Distances};

//! Secondary objectives, one file each: preferred input velocities served in the null space.

mod joint_limits;
mod manipulability;
mod platform;
mod posture;
mod repulsion;

pub use joint_limits::JointLimitAvoidance;
pub use manipulability::ManipulabilityGradient;
pub use platform::PlatformAvoidance;
pub use posture::{Posture, PostureTarget};
pub use repulsion::{BodyRepulsion, Distances};

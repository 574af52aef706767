//! What loading a robot could do without, said once: [`Robot::warnings`](crate::Robot::warnings).

use crate::MeshIssue;

/// Something a robot was loaded without: the robot works, but not as its files describe.
///
/// Commands print these to standard error; a library user reads
/// [`Robot::warnings`](crate::Robot::warnings).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoadWarning {
    /// A mesh collision shape was skipped: collision avoidance does not see it.
    #[error(
        "{0}; skipped: collision avoidance does not see it (collision.strict_geometry = true \
         in robot.toml makes this an error)"
    )]
    MeshSkipped(Box<MeshIssue>),
}

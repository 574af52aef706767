//! Robot models for nullspace: URDF chains on mobile bases, forward kinematics and Jacobians.
//!
//! * [`Robot`] — immutable model (`Send + Sync`): a [`BaseKind`] and an arm [`Chain`] loaded
//!   from URDF, with names and [`Limits`]; built from a `robot.toml` manifest
//!   (`RobotManifest`) or from a bare URDF (feature `urdf`), or from a [`Chain`] by hand. The
//!   chain may be a tree with several tips (two arms on one torso, [`Chain::parents`]); every
//!   link is a frame by name ([`KinematicModel::link_index`]).
//! * [`KinematicsData`] — the per-step buffers; [`KinematicModel::compute`] writes forward
//!   kinematics and the 6 x nv Jacobian into it without allocating, and
//!   [`KinematicModel::compute_frames`] the pose and Jacobian of every frame requested with
//!   [`KinematicModel::new_data_with_frames`].
//! * [`AkashaModel`] — the paper's robot in closed form, for cross-checking the URDF path.
//!
//! Coordinates `q` are the base pose then the arm joints; inputs `v` are the base velocity
//! inputs then the joint rates; `q_dot = S(q) v` and the Jacobian is always with respect to `v`.
//!
//! # Features
//!
//! * `urdf` (default): the URDF loader (`UrdfDocument`, urdf-rs), mesh collision shapes
//!   (`MeshOptions`, `MeshPoints::read`, mesh-loader: STL, OBJ, COLLADA), the `robot.toml`
//!   manifest (`RobotManifest`, toml), `load_robot` and `Robot::from_urdf*` / `from_manifest*`. Without
//!   it a [`Robot`] is built from a [`Chain`] with [`Robot::new`], and [`AkashaModel`], FK,
//!   Jacobians and limits are all there, on nalgebra alone.

#![warn(missing_docs)]

mod akasha;
mod base;
mod chain;
mod data;
mod error;
mod files;
mod geometry;
#[cfg(feature = "urdf")]
mod joint_limits_file;
#[cfg(feature = "urdf")]
mod manifest;
mod model;
mod robot;
mod self_collision;
#[cfg(feature = "urdf")]
mod urdf;
mod warning;
mod wheels;

pub use akasha::{AkashaDimensions, AkashaModel};
pub use base::BaseKind;
pub use chain::{Chain, ChainLink, Joint, JointKind};
pub use error::{KinematicsError, MeshIssue, MeshProblem, XmlProblem};
pub use files::{
    FileError, MAX_MESH_BYTES, MAX_TEXT_BYTES, MAX_URDF_BYTES, check_regular_file, read_bytes,
    read_text,
};
pub use geometry::{
    CollisionShape, MAX_GEOMETRY_EXTENT, MeshPoints, Primitive, ShapeSource, UnusedCollision,
    UnusedReason,
};
#[cfg(feature = "urdf")]
pub use joint_limits_file::JointLimitsFile;
#[cfg(feature = "urdf")]
pub use manifest::{
    BaseSpec, CapsuleSpec, CollisionSpec, FootprintSpec, JointLimitOverride, RobotManifest,
};
pub use model::{Configuration, KinematicModel, KinematicsData, Limits};
pub use robot::{JointLimitUpdate, Robot};
pub use self_collision::{PairExclusion, SelfCollision};
#[cfg(feature = "urdf")]
pub use urdf::{
    CollisionGeometry, DEFAULT_MAX_HULL_VERTICES, DisabledPair, MAX_XML_DEPTH, MeshOptions,
    SrdfDocument, UrdfDocument,
};
pub use warning::LoadWarning;
pub use wheels::{DifferentialDrive, WheelsSpec};

/// Loads a robot from a `robot.toml` manifest or a bare `.urdf` (fixed base, chain from
/// `base_link` or the root to `tip_link`, which a bare URDF requires). For a manifest, given
/// links replace the manifest's own.
#[cfg(feature = "urdf")]
pub fn load_robot(
    path: impl AsRef<std::path::Path>,
    base_link: Option<&str>,
    tip_link: Option<&str>,
) -> Result<Robot, KinematicsError> {
    let path = path.as_ref();
    let is_urdf = path
        .extension()
        .is_some_and(|ext| ext.eq_ignore_ascii_case("urdf") || ext.eq_ignore_ascii_case("xml"));
    if is_urdf {
        // A missing file says so before a missing tip link does.
        check_regular_file(path)?;
        let tip = tip_link.ok_or_else(|| KinematicsError::MissingTipLink {
            path: path.to_path_buf(),
        })?;
        Robot::from_urdf_file(path, base_link, tip)
    } else {
        Robot::from_manifest_with(path, base_link, tip_link)
    }
}

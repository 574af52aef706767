//! Building chains from URDF, exactly as URDF defines origins and axes.
//!
//! URDF places each joint frame at `origin` (translation `xyz`, then fixed-axis roll-pitch-yaw
//! `rpy`, i.e. `Rz(yaw) Ry(pitch) Rx(roll)`) in its parent link frame; the child link frame is the
//! joint frame moved by the joint's motion about or along `axis` (given in the joint frame).
//! Meshes, inertias, transmissions, gazebo and unknown tags play no part in kinematics; mesh
//! `<collision>` shapes are read for collision geometry (`mesh`).

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::{KinematicsError, XmlProblem};

mod collision;
mod diagnose;
mod mesh;
mod srdf;
mod tree;
pub(crate) mod validate;
mod xml_depth;
mod xml_scan;

pub use collision::CollisionGeometry;
pub use mesh::{DEFAULT_MAX_HULL_VERTICES, MeshOptions};
pub use srdf::{DisabledPair, SrdfDocument};
pub use xml_scan::MAX_XML_DEPTH;

/// A parsed URDF together with the file it came from (for error messages).
#[derive(Debug, Clone)]
pub struct UrdfDocument {
    /// The parsed robot description.
    pub robot: urdf_rs::Robot,
    /// Where it was read from (`<string>` for in-memory documents).
    pub path: PathBuf,
}

impl UrdfDocument {
    /// Reads and parses a URDF file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, KinematicsError> {
        let path = path.as_ref();
        let text = crate::read_text(path, crate::MAX_URDF_BYTES, "a URDF")?;
        Self::parse(&text, path)
    }

    /// Parses URDF text; `path` is only used to name the source in errors.
    ///
    /// Before urdf-rs sees the text, a scan rejects nesting deeper than [`MAX_XML_DEPTH`],
    /// mis-nested or unclosed tags and anything after the root element, each with its line and
    /// column. After parsing, the document must be one tree of uniquely named links and joints
    /// whose parent and child links are all declared.
    pub fn parse(text: &str, path: impl AsRef<Path>) -> Result<Self, KinematicsError> {
        let path = path.as_ref().to_path_buf();
        xml_scan::scan(text, MAX_XML_DEPTH).map_err(|issue| KinematicsError::Xml {
            path: path.clone(),
            line: issue.line,
            column: issue.column,
            problem: issue.problem,
        })?;
        let robot = urdf_rs::read_from_string(text).map_err(|err| KinematicsError::UrdfParse {
            path: path.clone(),
            message: {
                // urdf-rs prefixes its own messages with `custom: `, which says nothing.
                let theirs = err.to_string();
                let theirs = theirs
                    .strip_prefix("custom: ")
                    .unwrap_or(&theirs)
                    .to_string();
                match diagnose::diagnose(text) {
                    Some((line, column, ours)) => {
                        format!("line {line}, column {column}: {ours} (urdf-rs: {theirs})")
                    }
                    None => theirs,
                }
            },
        })?;
        let doc = UrdfDocument { robot, path };
        validate::validate(&doc)?;
        Ok(doc)
    }

    /// The root link: the one link that is no joint's child.
    pub fn root_link(&self) -> Result<&str, KinematicsError> {
        let children: std::collections::HashSet<&str> = self
            .robot
            .joints
            .iter()
            .map(|j| j.child.link.as_str())
            .collect();
        let roots: Vec<&str> = self
            .robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|name| !children.contains(name))
            .collect();
        match roots.as_slice() {
            [root] => Ok(root),
            [] => Err(self.malformed("no root link (every link is some joint's child)".into())),
            many => Err(self.malformed(format!(
                "several root links ({}); name the base link explicitly",
                many.join(", ")
            ))),
        }
    }

    fn origin(&self, joint: &urdf_rs::Joint) -> Result<Isometry3<f64>, KinematicsError> {
        pose(&self.joint_context(joint), &joint.origin)
    }

    fn axis(&self, joint: &urdf_rs::Joint) -> Result<Unit<Vector3<f64>>, KinematicsError> {
        let axis = Vector3::from(*joint.axis.xyz);
        for value in axis.iter() {
            self.finite(joint, "axis xyz", *value)?;
        }
        // Scaled first: the norm of an axis of 1e-200 underflows, but its direction is fine.
        let largest = axis.amax();
        if largest == 0.0 {
            return Err(self.invalid(joint, "axis xyz", 0.0, "a non-zero axis"));
        }
        Unit::try_new(axis / largest, 1e-12)
            .ok_or_else(|| self.invalid(joint, "axis xyz", largest, "a non-zero axis"))
    }

    fn limits(&self, joint: &urdf_rs::Joint) -> Result<(f64, f64, f64), KinematicsError> {
        let limit = &joint.limit;
        let velocity = self.not_nan(joint, "limit velocity", limit.velocity)?;
        if velocity < 0.0 {
            return Err(self.invalid(
                joint,
                "limit velocity",
                velocity,
                "a non-negative velocity limit",
            ));
        }
        // urdf-rs reports an omitted <limit> as 0 (or infinity in URDF 1.2); neither can mean a
        // blocked joint on a chain we control: both mean "not limited".
        let max_velocity = if velocity > 0.0 {
            velocity
        } else {
            f64::INFINITY
        };
        let lower = self.not_nan(joint, "limit lower", limit.lower)?;
        let upper = self.not_nan(joint, "limit upper", limit.upper)?;
        if joint.joint_type == urdf_rs::JointType::Continuous || (lower == 0.0 && upper == 0.0) {
            // Continuous joints have no range; 0..0 is what an omitted <limit> parses to.
            return Ok((f64::NEG_INFINITY, f64::INFINITY, max_velocity));
        }
        // URDF 1.2 reads an omitted bound as -inf (lower) or +inf (upper), which means "not
        // limited" on that side; any other infinity was written (or overflowed) in the file,
        // and a range at infinity (`lower = upper = inf`) limits nothing sensibly.
        let omitted_means_infinite = self.urdf_version_at_least_1_2();
        for (field, value, omitted) in [
            ("limit lower", lower, f64::NEG_INFINITY),
            ("limit upper", upper, f64::INFINITY),
        ] {
            let from_omission = omitted_means_infinite && value == omitted;
            if value.is_infinite() && !from_omission {
                return Err(self.invalid(
                    joint,
                    field,
                    value,
                    "a finite bound; for a joint without position limits omit `lower` and `upper` \
                     from <limit>, or make it a continuous joint",
                ));
            }
        }
        if lower > upper {
            return Err(self.invalid(
                joint,
                "limit lower",
                lower,
                "a lower limit not above the upper limit",
            ));
        }
        Ok((lower, upper, max_velocity))
    }

    /// URDF 1.2 changed how omitted limits read; `version="1.2"` or later opts in.
    fn urdf_version_at_least_1_2(&self) -> bool {
        let Some(version) = self.robot.version.as_deref() else {
            return false;
        };
        let mut parts = version.trim().splitn(2, '.').map(|p| p.parse::<u32>().ok());
        match (parts.next().flatten(), parts.next().flatten()) {
            (Some(major), Some(minor)) => (major, minor) >= (1, 2),
            _ => false,
        }
    }

    fn invalid(
        &self,
        joint: &urdf_rs::Joint,
        field: &str,
        value: f64,
        expected: &'static str,
    ) -> KinematicsError {
        KinematicsError::InvalidValue {
            context: self.joint_context(joint),
            field: field.into(),
            value,
            expected,
        }
    }

    fn finite(
        &self,
        joint: &urdf_rs::Joint,
        field: &str,
        value: f64,
    ) -> Result<f64, KinematicsError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(joint, field, value, "a finite number"))
        }
    }

    fn not_nan(
        &self,
        joint: &urdf_rs::Joint,
        field: &str,
        value: f64,
    ) -> Result<f64, KinematicsError> {
        if value.is_nan() {
            Err(self.invalid(joint, field, value, "a number"))
        } else {
            Ok(value)
        }
    }

    fn joint_context(&self, joint: &urdf_rs::Joint) -> String {
        format!("{}: joint `{}`", self.path.display(), joint.name)
    }

    fn malformed(&self, message: String) -> KinematicsError {
        KinematicsError::MalformedTree {
            path: self.path.clone(),
            message,
        }
    }

    fn unsupported(
        &self,
        joint: &urdf_rs::Joint,
        kind: &str,
        base: &str,
        tip: &str,
    ) -> KinematicsError {
        KinematicsError::UnsupportedJoint {
            path: self.path.clone(),
            joint: joint.name.clone(),
            kind: kind.to_string(),
            base: base.to_string(),
            tip: tip.to_string(),
        }
    }
}

/// A URDF pose, required to be finite.
fn pose(context: &str, pose: &urdf_rs::Pose) -> Result<Isometry3<f64>, KinematicsError> {
    let values = pose
        .xyz
        .iter()
        .map(|v| ("origin xyz", *v))
        .chain(pose.rpy.iter().map(|v| ("origin rpy", *v)));
    for (field, value) in values {
        if !value.is_finite() {
            return Err(KinematicsError::InvalidValue {
                context: context.to_string(),
                field: field.into(),
                value,
                expected: "a finite number",
            });
        }
    }
    let [x, y, z] = *pose.xyz;
    let [roll, pitch, yaw] = *pose.rpy;
    Ok(Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    ))
}

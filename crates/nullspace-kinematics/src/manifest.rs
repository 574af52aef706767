//! The robot manifest `robot.toml`: what URDF cannot say (which link is a mobile base, and of what kind).
//!
//! ```toml
//! name = "akasha"
//! urdf = "akasha.urdf"        # relative to this file
//! tip_link = "tool"
//! # tips = ["left_flange", "right_flange"]  # optional: a tree with several tips
//! # mesh_paths = ["../ros_ws/src"]          # optional: where package:// meshes are found
//!
//! [base]
//! kind = "unicycle"           # fixed | unicycle | omnidirectional
//! link = "base_link"
//! max_linear_velocity = 0.6   # m/s (u, or vx and vy each)
//! max_angular_velocity = 1.5  # rad/s
//! max_linear_acceleration = 1.0   # m/s^2, optional
//! max_angular_acceleration = 3.0  # rad/s^2, optional
//! # max_linear_jerk = 20.0        # m/s^3, optional (and max_angular_jerk, rad/s^3)
//! # wheels = { radius = 0.1, track_width = 0.5, max_speed = 12.0 }  # optional (unicycle)
//!
//! # joint_limits_file = "joint_limits.yaml"  # optional: a ros2_control joint_limits.yaml
//!
//! [joint_limits.q2]           # optional overrides of the URDF limits (and of that file)
//! lower = -0.35
//! upper = 2.8
//! velocity = 1.5
//! acceleration = 5.0          # rad/s^2, optional (none by default)
//! jerk = 100.0                # rad/s^3, optional (none by default)
//!
//! [collision]                 # optional
//! strict_geometry = false     # true: a mesh that cannot be used is an error, not a warning
//! max_hull_vertices = 32      # optional cap on each mesh's collision hull
//! # self-collision (off unless srdf or self_exclude is given, or self_collision = true):
//! srdf = "akasha.srdf"        # <disable_collisions> pairs, relative to this file
//! self_exclude = [["link2", "tool"]]  # further link pairs never checked
//! # self_collision = true     # on without an SRDF (adjacent links still excluded)
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::{BaseKind, KinematicsError, WheelsSpec};

/// The parsed `robot.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotManifest {
    /// Robot name (defaults to the URDF's robot name).
    pub name: Option<String>,
    /// Path of the URDF, relative to the manifest.
    pub urdf: PathBuf,
    /// The link whose origin is the tool point.
    pub tip_link: String,
    /// Further tip links: the robot is the tree of the chains from the base link to
    /// `tip_link` and to each of these (shared links once). Default: `tip_link` alone.
    #[serde(default)]
    pub tips: Vec<String>,
    /// Folders where mesh files are looked for (relative to the manifest; resolved by
    /// [`RobotManifest::read`]), before those of `ROS_PACKAGE_PATH`: see
    /// [`MeshOptions`](crate::MeshOptions).
    #[serde(default)]
    pub mesh_paths: Vec<PathBuf>,
    /// The platform.
    #[serde(default)]
    pub base: BaseSpec,
    /// A ros2_control `joint_limits.yaml` (relative to the manifest): its position, velocity,
    /// acceleration and jerk limits replace the URDF's, and `joint_limits` replaces them in
    /// turn ([`JointLimitsFile`](crate::JointLimitsFile)).
    pub joint_limits_file: Option<PathBuf>,
    /// Overrides of joint limits, by joint name.
    #[serde(default)]
    pub joint_limits: BTreeMap<String, JointLimitOverride>,
    /// Collision geometry beyond the URDF's `<collision>` primitives.
    #[serde(default)]
    pub collision: CollisionSpec,
}

/// The `[collision]` table of a manifest.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionSpec {
    /// The platform's footprint: a vertical cylinder standing on the floor, centred under the
    /// base reference point (plus `offset`). It replaces the base link's URDF shapes.
    pub footprint: Option<FootprintSpec>,
    /// Capsules on chain links (for links whose URDF geometry has no collision shape).
    #[serde(default)]
    pub capsules: Vec<CapsuleSpec>,
    /// A mesh collision shape that cannot be used (missing, unreadable, corrupt) is an error
    /// instead of a warning.
    #[serde(default)]
    pub strict_geometry: bool,
    /// The most vertices a mesh's collision hull keeps (at least 4); default: the exact hull.
    pub max_hull_vertices: Option<usize>,
    /// Whether pairs of the robot's own bodies are checked (self-collision); default: on
    /// when `srdf` or `self_exclude` is given, off otherwise.
    pub self_collision: Option<bool>,
    /// An SRDF file (relative to the manifest) whose `<disable_collisions>` pairs are never
    /// checked for self-collision.
    pub srdf: Option<PathBuf>,
    /// Further link pairs never checked for self-collision, e.g. `[["arm_1_link", "arm_3_link"]]`.
    #[serde(default)]
    pub self_exclude: Vec<[String; 2]>,
}

impl CollisionSpec {
    /// Whether self-collision is on: `self_collision`, or by default whether an `srdf` or a
    /// `self_exclude` list is given.
    pub fn self_collision_enabled(&self) -> bool {
        self.self_collision
            .unwrap_or(self.srdf.is_some() || !self.self_exclude.is_empty())
    }
}

/// A platform footprint.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FootprintSpec {
    /// Radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
    /// Offset of its axis from the base reference point in the base frame (m).
    #[serde(default)]
    pub offset: [f64; 2],
}

/// A capsule attached to a link.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapsuleSpec {
    /// The link it is attached to.
    pub link: String,
    /// One end, in the link frame (m).
    pub from: [f64; 3],
    /// The other end, in the link frame (m).
    pub to: [f64; 3],
    /// Radius (m).
    pub radius: f64,
}

/// The `[base]` table of a manifest.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    /// Kind of platform.
    pub kind: BaseKind,
    /// Link that is the base reference frame (defaults to the URDF root link).
    pub link: Option<String>,
    /// Largest forward (and, for omnidirectional bases, sideways) speed in m/s.
    pub max_linear_velocity: Option<f64>,
    /// Largest turn rate in rad/s.
    pub max_angular_velocity: Option<f64>,
    /// Largest forward (and sideways) acceleration in m/s^2: `|u(k) - u(k-1)| <= a T0`.
    pub max_linear_acceleration: Option<f64>,
    /// Largest angular acceleration in rad/s^2.
    pub max_angular_acceleration: Option<f64>,
    /// Largest forward (and sideways) jerk in m/s^3: `|u(k) - 2 u(k-1) + u(k-2)| <= j T0^2`.
    pub max_linear_jerk: Option<f64>,
    /// Largest angular jerk in rad/s^3.
    pub max_angular_jerk: Option<f64>,
    /// The wheels of a differential-drive (`unicycle`) base: wheel speeds beside `(u, w)` in
    /// the output, and wheel speed limits.
    pub wheels: Option<WheelsSpec>,
}

impl Default for BaseSpec {
    fn default() -> Self {
        BaseSpec {
            kind: BaseKind::Fixed,
            link: None,
            max_linear_velocity: None,
            max_angular_velocity: None,
            max_linear_acceleration: None,
            max_angular_acceleration: None,
            max_linear_jerk: None,
            max_angular_jerk: None,
            wheels: None,
        }
    }
}

/// Overrides of one joint's limits; absent fields keep the URDF's values.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimitOverride {
    /// Lower position limit.
    pub lower: Option<f64>,
    /// Upper position limit.
    pub upper: Option<f64>,
    /// Largest absolute velocity.
    pub velocity: Option<f64>,
    /// Largest absolute acceleration (rad/s^2 or m/s^2); none by default.
    pub acceleration: Option<f64>,
    /// Largest absolute jerk (rad/s^3 or m/s^3); none by default.
    pub jerk: Option<f64>,
}

impl JointLimitOverride {
    /// The same values as a [`JointLimitUpdate`](crate::JointLimitUpdate).
    pub fn update(&self) -> crate::JointLimitUpdate {
        crate::JointLimitUpdate {
            lower: self.lower,
            upper: self.upper,
            velocity: self.velocity,
            acceleration: self.acceleration,
            jerk: self.jerk,
        }
    }
}

/// `path` without `.` components and with `folder/..` pairs dropped where `folder` is a real
/// folder (not a symlink, whose `..` leads elsewhere): `robots/tiago-like/..` reads `robots`.
fn tidy(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_)))
                    && !out.is_symlink() =>
            {
                out.pop();
            }
            other => out.push(other),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

impl RobotManifest {
    /// The tips of the robot's tree, the tool link first: `tip_link`, then each entry of
    /// `tips` other than `tip_link`, in order, once.
    pub fn tip_list(&self) -> Vec<String> {
        let mut list = vec![self.tip_link.clone()];
        for tip in &self.tips {
            if !list.contains(tip) {
                list.push(tip.clone());
            }
        }
        list
    }

    /// Reads a manifest; relative paths inside it are resolved against its folder.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, KinematicsError> {
        let path = path.as_ref();
        let text = crate::read_text(path, crate::MAX_TEXT_BYTES, "a robot manifest")?;
        let table: toml::Table =
            toml::from_str(&text).map_err(|err| KinematicsError::Manifest {
                path: path.to_path_buf(),
                message: nullspace_fmt::parse_error_at(
                    &text,
                    err.span().map(|s| s.start),
                    err.message(),
                ),
            })?;
        // Read from the parsed value, as scenarios are: fixed-size arrays keep their length
        // (the document reader drops extra elements) and errors name the field.
        let mut manifest: RobotManifest =
            serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|err| {
                let field = err.path().to_string();
                let message = err.inner().to_string();
                let message =
                    nullspace_fmt::plain_message(message.lines().next().unwrap_or_default());
                KinematicsError::Manifest {
                    path: path.to_path_buf(),
                    message: format!("field `{field}`: {message}"),
                }
            })?;
        if manifest.urdf.is_relative() {
            let folder = path.parent().unwrap_or_else(|| Path::new("."));
            manifest.urdf = folder.join(&manifest.urdf);
        }
        let folder = path.parent().unwrap_or_else(|| Path::new("."));
        if let Some(srdf) = manifest.collision.srdf.as_mut().filter(|p| p.is_relative()) {
            *srdf = folder.join(&*srdf);
        }
        if let Some(file) = manifest
            .joint_limits_file
            .as_mut()
            .filter(|p| p.is_relative())
        {
            *file = folder.join(&*file);
        }
        for dir in &mut manifest.mesh_paths {
            if dir.is_relative() {
                *dir = tidy(&folder.join(&*dir));
            }
        }
        manifest.validate(path)?;
        Ok(manifest)
    }

    fn validate(&self, path: &Path) -> Result<(), KinematicsError> {
        let context = path.display().to_string();
        let positive = |field: &str, value: Option<f64>| match value {
            Some(v) if v.is_nan() || v <= 0.0 => Err(KinematicsError::InvalidValue {
                context: context.clone(),
                field: field.to_string(),
                value: v,
                expected: "a positive number (or +inf, or omit it)",
            }),
            _ => Ok(()),
        };
        positive("base.max_linear_velocity", self.base.max_linear_velocity)?;
        let size = |field: &str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(KinematicsError::InvalidValue {
                    context: context.clone(),
                    field: field.to_string(),
                    value,
                    expected: "a positive, finite size",
                })
            }
        };
        if let Some(footprint) = &self.collision.footprint {
            size("collision.footprint.radius", footprint.radius)?;
            size("collision.footprint.height", footprint.height)?;
            if let Some(&value) = footprint.offset.iter().find(|x| !x.is_finite()) {
                return Err(KinematicsError::InvalidValue {
                    context: context.clone(),
                    field: "collision.footprint.offset".into(),
                    value,
                    expected: "finite coordinates",
                });
            }
        }
        for (i, capsule) in self.collision.capsules.iter().enumerate() {
            size(&format!("collision.capsules[{i}].radius"), capsule.radius)?;
            if capsule
                .from
                .iter()
                .chain(&capsule.to)
                .any(|x| !x.is_finite())
            {
                return Err(KinematicsError::InvalidValue {
                    context: context.clone(),
                    field: format!("collision.capsules[{i}]"),
                    value: f64::NAN,
                    expected: "finite end points",
                });
            }
        }
        if let Some(max) = self
            .collision
            .max_hull_vertices
            .filter(|m| (1..4).contains(m))
        {
            return Err(KinematicsError::InvalidValue {
                context: context.clone(),
                field: "collision.max_hull_vertices".into(),
                value: max as f64,
                expected: "at least 4 (a hull needs four vertices), 0 for exact hulls, or omit it \
                           for the default cap (64)",
            });
        }
        positive("base.max_angular_velocity", self.base.max_angular_velocity)?;
        positive(
            "base.max_linear_acceleration",
            self.base.max_linear_acceleration,
        )?;
        positive(
            "base.max_angular_acceleration",
            self.base.max_angular_acceleration,
        )?;
        positive("base.max_linear_jerk", self.base.max_linear_jerk)?;
        positive("base.max_angular_jerk", self.base.max_angular_jerk)?;
        for (joint, limits) in &self.joint_limits {
            positive(&format!("joint_limits.{joint}.velocity"), limits.velocity)?;
            positive(
                &format!("joint_limits.{joint}.acceleration"),
                limits.acceleration,
            )?;
            positive(&format!("joint_limits.{joint}.jerk"), limits.jerk)?;
            for (field, value) in [("lower", limits.lower), ("upper", limits.upper)] {
                if let Some(v) = value.filter(|v| v.is_nan()) {
                    return Err(KinematicsError::InvalidValue {
                        context: context.clone(),
                        field: format!("joint_limits.{joint}.{field}"),
                        value: v,
                        expected: "a number",
                    });
                }
            }
        }
        Ok(())
    }
}

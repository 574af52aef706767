//! A ros2_control `joint_limits.yaml`: the limits a manifest's `joint_limits_file` points at.
//!
//! ```yaml
//! joint_limits:                 # or under `<node>: ros__parameters:`, as ROS 2 parameter files
//!   panda_joint1:
//!     has_position_limits: true
//!     min_position: -2.8973
//!     max_position: 2.8973
//!     has_velocity_limits: true
//!     max_velocity: 2.175
//!     has_acceleration_limits: true
//!     max_acceleration: 15.0
//!     has_jerk_limits: true
//!     max_jerk: 7500.0
//! ```
//!
//! A value counts only where its `has_*_limits` flag is `true`, as in ros2_control; a flag that
//! is `false` declares nothing, so the URDF's position and velocity limits stay. A deceleration
//! limit smaller than the acceleration limit replaces it (the band is symmetric). Effort and
//! soft limits are read and checked but not used: the controller commands velocities.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_saphyr::Tagged;

use crate::KinematicsError;
use crate::robot::JointLimitUpdate;

/// One joint's entry, with ros2_control's field names.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Ros2JointLimits {
    has_position_limits: Option<bool>,
    min_position: Option<Tagged<f64>>,
    max_position: Option<Tagged<f64>>,
    has_velocity_limits: Option<bool>,
    max_velocity: Option<Tagged<f64>>,
    has_acceleration_limits: Option<bool>,
    max_acceleration: Option<Tagged<f64>>,
    has_deceleration_limits: Option<bool>,
    max_deceleration: Option<Tagged<f64>>,
    has_jerk_limits: Option<bool>,
    max_jerk: Option<Tagged<f64>>,
    has_effort_limits: Option<bool>,
    max_effort: Option<Tagged<f64>>,
    angle_wraps: Option<bool>,
    /// Read so that the file's own keys are accepted; soft limits are not used.
    #[allow(dead_code)]
    has_soft_limits: Option<bool>,
    k_position: Option<Tagged<f64>>,
    k_velocity: Option<Tagged<f64>>,
    soft_lower_limit: Option<Tagged<f64>>,
    soft_upper_limit: Option<Tagged<f64>>,
}

/// The parameters of one ROS 2 node.
#[derive(Debug, Deserialize)]
struct NodeParameters {
    #[serde(default, rename = "ros__parameters")]
    parameters: Option<LimitsSection>,
}

#[derive(Debug, Default, Deserialize)]
struct LimitsSection {
    #[serde(default)]
    joint_limits: Option<BTreeMap<String, Ros2JointLimits>>,
}

/// The whole file: `joint_limits` at the top (MoveIt's layout, with its scaling factors beside
/// it), or in the `ros__parameters` of one node.
#[derive(Debug, Deserialize)]
struct LimitsDocument {
    #[serde(default)]
    joint_limits: Option<BTreeMap<String, Ros2JointLimits>>,
    /// MoveIt's scaling factors: accepted, not used.
    #[serde(default)]
    #[allow(dead_code)]
    default_velocity_scaling_factor: Option<Tagged<f64>>,
    #[serde(default)]
    #[allow(dead_code)]
    default_acceleration_scaling_factor: Option<Tagged<f64>>,
    #[serde(flatten)]
    nodes: BTreeMap<String, NodeParameters>,
}

/// The joint limits of a ros2_control `joint_limits.yaml`, by joint name, in file order of
/// names (sorted).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimitsFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// The limits each named joint declares (`None` where the file declares none).
    pub joints: BTreeMap<String, JointLimitUpdate>,
}

impl JointLimitsFile {
    /// Reads and checks a `joint_limits.yaml` (at most [`MAX_TEXT_BYTES`](crate::MAX_TEXT_BYTES)).
    pub fn read(path: impl AsRef<Path>) -> Result<Self, KinematicsError> {
        let path = path.as_ref();
        let text = crate::read_text(path, crate::MAX_TEXT_BYTES, "a joint limits file")?;
        Self::parse(path, &text)
    }

    /// Parses the text of a `joint_limits.yaml` read from `path` (named in errors).
    pub fn parse(path: &Path, text: &str) -> Result<Self, KinematicsError> {
        let error = |message: String| KinematicsError::JointLimitsFile {
            path: path.to_path_buf(),
            message,
        };
        let document: LimitsDocument = serde_saphyr::from_str(text).map_err(|err| {
            let message = err.to_string();
            let first = message.lines().next().unwrap_or_default();
            error(nullspace_fmt::plain_message(
                first.strip_prefix("error: ").unwrap_or(first),
            ))
        })?;
        let mut sections: Vec<(String, BTreeMap<String, Ros2JointLimits>)> = Vec::new();
        if let Some(limits) = document.joint_limits {
            sections.push(("joint_limits".into(), limits));
        }
        for (node, parameters) in document.nodes {
            if let Some(limits) = parameters.parameters.and_then(|p| p.joint_limits) {
                sections.push((format!("{node}.ros__parameters.joint_limits"), limits));
            }
        }
        let (prefix, entries) = match sections.len() {
            1 => sections.pop().expect("one section"),
            0 => {
                return Err(error(
                    "no `joint_limits` table (at the top, or under `<node>: ros__parameters:`)"
                        .into(),
                ));
            }
            _ => {
                let names: Vec<String> = sections.into_iter().map(|(name, _)| name).collect();
                return Err(error(format!(
                    "{} `joint_limits` tables ({}): which one is meant is ambiguous",
                    names.len(),
                    names.join(", ")
                )));
            }
        };
        let mut joints = BTreeMap::new();
        for (joint, entry) in entries {
            let update = entry
                .update()
                .map_err(|(field, why)| error(format!("`{prefix}.{joint}.{field}`: {why}")))?;
            joints.insert(joint, update);
        }
        Ok(JointLimitsFile {
            path: path.to_path_buf(),
            joints,
        })
    }
}

impl Ros2JointLimits {
    /// What this entry declares, checked: `Err((field, why))`.
    fn update(&self) -> Result<JointLimitUpdate, (&'static str, String)> {
        let number = |field: &'static str,
                      value: &Option<Tagged<f64>>|
         -> Result<Option<f64>, (&'static str, String)> {
            value
                .as_ref()
                .map(|Tagged(x, tag)| tagged_number(*x, tag.as_deref()).map_err(|why| (field, why)))
                .transpose()
        };
        let min_position = number("min_position", &self.min_position)?;
        let max_position = number("max_position", &self.max_position)?;
        let max_velocity = number("max_velocity", &self.max_velocity)?;
        let max_acceleration = number("max_acceleration", &self.max_acceleration)?;
        let max_deceleration = number("max_deceleration", &self.max_deceleration)?;
        let max_jerk = number("max_jerk", &self.max_jerk)?;
        let max_effort = number("max_effort", &self.max_effort)?;
        for (field, value) in [
            ("k_position", &self.k_position),
            ("k_velocity", &self.k_velocity),
            ("soft_lower_limit", &self.soft_lower_limit),
            ("soft_upper_limit", &self.soft_upper_limit),
        ] {
            number(field, value)?;
        }
        let flagged = |flag: Option<bool>, field: &'static str, value: Option<f64>| {
            if flag != Some(true) {
                return Ok(None);
            }
            value
                .map(Some)
                .ok_or((field, "missing, but its `has_*_limits` flag is true".into()))
        };
        let rate = |field: &'static str, value: Option<f64>| match value {
            Some(v) if v.is_nan() || v <= 0.0 => Err((
                field,
                format!("is {}; it must be positive", nullspace_fmt::Number(v)),
            )),
            other => Ok(other),
        };
        let wraps = self.angle_wraps == Some(true);
        let (lower, upper) = if wraps {
            (None, None)
        } else {
            (
                flagged(self.has_position_limits, "min_position", min_position)?,
                flagged(self.has_position_limits, "max_position", max_position)?,
            )
        };
        for (field, value) in [("min_position", lower), ("max_position", upper)] {
            if let Some(v) = value.filter(|v| !v.is_finite()) {
                return Err((
                    field,
                    format!("is {}; it must be finite", nullspace_fmt::Number(v)),
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (lower, upper)
            && lo > hi
        {
            return Err((
                "min_position",
                format!(
                    "{} is above max_position {}",
                    nullspace_fmt::Number(lo),
                    nullspace_fmt::Number(hi)
                ),
            ));
        }
        let velocity = rate(
            "max_velocity",
            flagged(self.has_velocity_limits, "max_velocity", max_velocity)?,
        )?;
        let acceleration = rate(
            "max_acceleration",
            flagged(
                self.has_acceleration_limits,
                "max_acceleration",
                max_acceleration,
            )?,
        )?;
        let deceleration = rate(
            "max_deceleration",
            flagged(
                self.has_deceleration_limits,
                "max_deceleration",
                max_deceleration,
            )?,
        )?;
        let jerk = rate(
            "max_jerk",
            flagged(self.has_jerk_limits, "max_jerk", max_jerk)?,
        )?;
        rate(
            "max_effort",
            flagged(self.has_effort_limits, "max_effort", max_effort)?,
        )?;
        let acceleration = match (acceleration, deceleration) {
            (Some(a), Some(d)) => Some(a.min(d)),
            (a, d) => a.or(d),
        };
        Ok(JointLimitUpdate {
            lower,
            upper,
            velocity,
            acceleration,
            jerk,
        })
    }
}

/// A number as xacro's YAML reader takes it: plain (or `!!float`, `!!int`), `!radians` as it
/// is, `!degrees` converted to radians; any other tag is refused rather than read as radians.
fn tagged_number(value: f64, tag: Option<&str>) -> Result<f64, String> {
    match tag {
        None | Some("!radians") => Ok(value),
        Some(t) if t.starts_with("tag:yaml.org,2002:") || t.starts_with("!!") => Ok(value),
        Some("!degrees") => Ok(value.to_radians()),
        Some(other) => Err(format!(
            "has the tag `{other}`, which is not read (`!degrees` and `!radians` are)"
        )),
    }
}

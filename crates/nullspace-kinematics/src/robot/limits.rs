//! A robot's limits set after loading: the platform's, and one joint's at a time (a manifest's
//! `[joint_limits]`, a ros2_control `joint_limits.yaml`).

use super::Robot;
use crate::{BaseKind, KinematicsError};

/// New limits of one moving joint ([`Robot::override_joint_limits`]); `None` keeps the
/// current value.
///
/// ```
/// use nullspace_kinematics::JointLimitUpdate;
/// let update = JointLimitUpdate { acceleration: Some(15.0), jerk: Some(7500.0), ..Default::default() };
/// assert_eq!(update.lower, None);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct JointLimitUpdate {
    /// Lower position limit (rad or m).
    pub lower: Option<f64>,
    /// Upper position limit.
    pub upper: Option<f64>,
    /// Largest absolute velocity (rad/s or m/s).
    pub velocity: Option<f64>,
    /// Largest absolute acceleration `|v(k) - v(k-1)| / T0` (rad/s^2 or m/s^2).
    pub acceleration: Option<f64>,
    /// Largest absolute jerk `|v(k) - 2 v(k-1) + v(k-2)| / T0^2` (rad/s^3 or m/s^3).
    pub jerk: Option<f64>,
}

impl JointLimitUpdate {
    /// `other`'s values where it has them, this one's elsewhere.
    pub fn then(self, other: JointLimitUpdate) -> JointLimitUpdate {
        JointLimitUpdate {
            lower: other.lower.or(self.lower),
            upper: other.upper.or(self.upper),
            velocity: other.velocity.or(self.velocity),
            acceleration: other.acceleration.or(self.acceleration),
            jerk: other.jerk.or(self.jerk),
        }
    }
}

/// Sets entry `index` of a per-input rate limit, kept `None` while nothing is finite.
fn set_rate(limits: &mut Option<Vec<f64>>, nv: usize, index: usize, value: f64) {
    let all = limits.get_or_insert_with(|| vec![f64::INFINITY; nv]);
    all[index] = value;
    if all.iter().all(|a| a.is_infinite()) {
        *limits = None;
    }
}

impl Robot {
    /// The base inputs a linear and an angular platform limit apply to.
    fn base_inputs(&self) -> (&'static [usize], &'static [usize]) {
        match self.base {
            BaseKind::Fixed => (&[], &[]),
            BaseKind::Unicycle => (&[0], &[1]),
            BaseKind::Omnidirectional => (&[0, 1], &[2]),
        }
    }

    /// Sets the platform's velocity limits (linear applies to `u`, or to `vx` and `vy` each).
    pub fn set_base_limits(&mut self, max_linear: f64, max_angular: f64) {
        let (linear, angular) = self.base_inputs();
        for &i in linear {
            self.limits.velocity[i] = max_linear;
        }
        for &i in angular {
            self.limits.velocity[i] = max_angular;
        }
    }

    /// Sets the platform's acceleration limits (m/s^2 for `u`, or `vx` and `vy` each; rad/s^2
    /// for the turn rate; `+inf` for none), read by
    /// [`KinematicModel::acceleration_limits`](crate::KinematicModel::acceleration_limits);
    /// the joints' limits stay. Nothing is limited on a fixed base.
    pub fn set_base_acceleration_limits(&mut self, max_linear: f64, max_angular: f64) {
        let nv = self.inputs.len();
        let (linear, angular) = self.base_inputs();
        for (inputs, value) in [(linear, max_linear), (angular, max_angular)] {
            for &i in inputs {
                set_rate(&mut self.acceleration, nv, i, value);
            }
        }
    }

    /// Sets the platform's jerk limits (m/s^3, rad/s^3; `+inf` for none), read by
    /// [`KinematicModel::jerk_limits`](crate::KinematicModel::jerk_limits).
    pub fn set_base_jerk_limits(&mut self, max_linear: f64, max_angular: f64) {
        let nv = self.inputs.len();
        let (linear, angular) = self.base_inputs();
        for (inputs, value) in [(linear, max_linear), (angular, max_angular)] {
            for &i in inputs {
                set_rate(&mut self.jerk, nv, i, value);
            }
        }
    }

    /// The index of the moving joint `joint` in the chain, or an error naming the known ones.
    pub(crate) fn moving_joint(
        &self,
        context: &str,
        joint: &str,
    ) -> Result<usize, KinematicsError> {
        self.chain
            .joints
            .iter()
            .position(|j| j.name == joint)
            .ok_or_else(|| KinematicsError::UnknownJoint {
                context: context.to_string(),
                joint: joint.to_string(),
                known: self
                    .chain
                    .joints
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Replaces some limits of the moving joint `joint` (`None` keeps the current value);
    /// `context` (a file, a table) names where they come from in errors. Velocity,
    /// acceleration and jerk limits must be positive (`+inf` for none).
    pub fn override_joint_limits(
        &mut self,
        context: &str,
        joint: &str,
        update: &JointLimitUpdate,
    ) -> Result<(), KinematicsError> {
        let index = self.moving_joint(context, joint)?;
        let invalid = |field: &str, value: f64, expected: &'static str| {
            Err(KinematicsError::InvalidValue {
                context: format!("{context}.{joint}"),
                field: field.into(),
                value,
                expected,
            })
        };
        for (field, value) in [
            ("velocity", update.velocity),
            ("acceleration", update.acceleration),
            ("jerk", update.jerk),
        ] {
            if let Some(v) = value.filter(|v| v.is_nan() || *v <= 0.0) {
                return invalid(field, v, "a positive number (or +inf, or omit it)");
            }
        }
        for (field, value) in [("lower", update.lower), ("upper", update.upper)] {
            if let Some(v) = value.filter(|v| v.is_nan()) {
                return invalid(field, v, "a number");
            }
        }
        let (qi, vi) = (
            self.base.coordinate_count() + index,
            self.base.input_count() + index,
        );
        let lo = update.lower.unwrap_or(self.limits.position_lower[qi]);
        let hi = update.upper.unwrap_or(self.limits.position_upper[qi]);
        if lo > hi {
            return invalid("lower", lo, "a lower limit not above the upper limit");
        }
        self.limits.position_lower[qi] = lo;
        self.limits.position_upper[qi] = hi;
        if let Some(v) = update.velocity {
            self.limits.velocity[vi] = v;
        }
        let nv = self.inputs.len();
        if let Some(a) = update.acceleration {
            set_rate(&mut self.acceleration, nv, vi, a);
        }
        if let Some(j) = update.jerk {
            set_rate(&mut self.jerk, nv, vi, j);
        }
        let j = &mut self.chain.joints[index];
        (j.lower, j.upper, j.max_velocity) = (lo, hi, self.limits.velocity[vi]);
        Ok(())
    }
}

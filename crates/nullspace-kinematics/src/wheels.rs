//! The wheels of a differential-drive base: what its motor controllers take instead of `(u, w)`.

use serde::Deserialize;

use crate::KinematicsError;

/// Two driven wheels on one axle, `track_width` apart, of radius `radius`: the unicycle inputs
/// `(u, w)` map to wheel speeds
///
/// ```text
/// omega_left  = (u - w b / 2) / r,    omega_right = (u + w b / 2) / r
/// ```
///
/// (rad/s, positive forward), with `b` the track width and `r` the radius. The manifest's
/// `[base.wheels]` table gives them, with an optional `max_speed` per wheel that the controller
/// installs as the `wheel-speed` limit.
///
/// ```
/// use nullspace_kinematics::DifferentialDrive;
/// let drive = DifferentialDrive::new(0.1, 0.5, None).unwrap();
/// let (left, right) = drive.wheel_speeds(1.0, 2.0);
/// assert!((left - 5.0).abs() < 1e-12 && (right - 15.0).abs() < 1e-12);
/// let (u, w) = drive.body_velocity(left, right);
/// assert!((u - 1.0).abs() < 1e-12 && (w - 2.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DifferentialDrive {
    radius: f64,
    track_width: f64,
    max_speed: Option<f64>,
}

/// The manifest's `[base.wheels]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsSpec {
    /// Wheel radius (m).
    pub radius: f64,
    /// Distance between the two wheels' contact points (m).
    pub track_width: f64,
    /// Largest wheel speed, either direction (rad/s); none by default.
    pub max_speed: Option<f64>,
}

impl DifferentialDrive {
    /// A drive with wheels of `radius` (m), `track_width` apart (m), at most `max_speed`
    /// (rad/s) each; every value positive and finite.
    pub fn new(
        radius: f64,
        track_width: f64,
        max_speed: Option<f64>,
    ) -> Result<Self, KinematicsError> {
        Self::checked("[base.wheels]", radius, track_width, max_speed)
    }

    /// The drive of a manifest's `[base.wheels]` table; errors name `context` (the manifest).
    pub fn from_spec(context: &str, spec: &WheelsSpec) -> Result<Self, KinematicsError> {
        Self::checked(context, spec.radius, spec.track_width, spec.max_speed)
    }

    fn checked(
        context: &str,
        radius: f64,
        track_width: f64,
        max_speed: Option<f64>,
    ) -> Result<Self, KinematicsError> {
        // Within a physical range, so that the wheel speeds (divided by the radius, multiplied
        // by the track) stay representable.
        let check = |field: &str, value: f64, range: std::ops::RangeInclusive<f64>, expected| {
            if range.contains(&value) {
                Ok(value)
            } else {
                Err(KinematicsError::InvalidValue {
                    context: context.into(),
                    field: format!("base.wheels.{field}"),
                    value,
                    expected,
                })
            }
        };
        let length = 1e-6..=crate::MAX_GEOMETRY_EXTENT;
        let length_expected = "a length from 1e-6 m to 1e6 m";
        Ok(DifferentialDrive {
            radius: check("radius", radius, length.clone(), length_expected)?,
            track_width: check("track_width", track_width, length, length_expected)?,
            max_speed: max_speed
                .map(|s| check("max_speed", s, 1e-9..=1e9, "a speed from 1e-9 to 1e9 rad/s"))
                .transpose()?,
        })
    }

    /// Wheel radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Track width (m).
    pub fn track_width(&self) -> f64 {
        self.track_width
    }

    /// Largest wheel speed (rad/s), if the manifest gives one.
    pub fn max_speed(&self) -> Option<f64> {
        self.max_speed
    }

    /// `(omega_left, omega_right)` in rad/s for forward speed `u` (m/s) and turn rate `w` (rad/s).
    pub fn wheel_speeds(&self, u: f64, w: f64) -> (f64, f64) {
        let half = 0.5 * self.track_width * w;
        ((u - half) / self.radius, (u + half) / self.radius)
    }

    /// `(u, w)` of the wheel speeds `(omega_left, omega_right)`: the inverse of
    /// [`wheel_speeds`](Self::wheel_speeds).
    pub fn body_velocity(&self, left: f64, right: f64) -> (f64, f64) {
        (
            0.5 * self.radius * (left + right),
            self.radius * (right - left) / self.track_width,
        )
    }

    /// The rows of the wheel speeds in `(u, w)`: `omega_left = a . (u, w)`, `omega_right =
    /// b . (u, w)`, returned as `[a, b]`.
    pub fn rows(&self) -> [[f64; 2]; 2] {
        let (inverse_radius, half_track) = (1.0 / self.radius, 0.5 * self.track_width);
        [
            [inverse_radius, -half_track * inverse_radius],
            [inverse_radius, half_track * inverse_radius],
        ]
    }
}

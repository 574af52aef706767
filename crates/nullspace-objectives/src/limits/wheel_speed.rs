//! Wheel speed limits of a differential-drive base: `|omega_left|, |omega_right| <= omega_max`,
//! four rows of `G v <= h` in the base inputs `(u, w)`.

use nalgebra::{DMatrix, DVector};
use nullspace_kinematics::{DifferentialDrive, KinematicModel};
use serde::Deserialize;

use crate::{BuildContext, Limit, LimitConfig, ObjectiveError, StepContext};

/// `[limits.wheel-speed]`: `max` (rad/s) for both wheels; default the manifest's
/// `[base.wheels] max_speed`.
///
/// ```
/// let config: nullspace_objectives::WheelSpeedLimitConfig = toml::from_str("max = 8.0").unwrap();
/// assert_eq!(config.max, Some(8.0));
/// ```
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelSpeedLimitConfig {
    /// Largest wheel speed, either direction (rad/s).
    pub max: Option<f64>,
}

impl LimitConfig for WheelSpeedLimitConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Limit>, ObjectiveError> {
        let robot = ctx.robot;
        let drive = robot
            .differential_drive()
            .ok_or_else(|| ObjectiveError::Config {
                field: String::new(),
                message: format!(
                    "robot `{}` declares no wheels: give its manifest a `[base.wheels]` table \
                     (radius, track_width) on a unicycle base",
                    robot.name()
                ),
            })?;
        let max = self
            .max
            .or(drive.max_speed())
            .ok_or_else(|| ObjectiveError::Config {
                field: "max".into(),
                message: format!(
                    "is not given, and robot `{}` has no `[base.wheels] max_speed`",
                    robot.name()
                ),
            })?;
        let drive = DifferentialDrive::new(drive.radius(), drive.track_width(), Some(max))
            .map_err(|_| ObjectiveError::Config {
                field: "max".into(),
                message: format!(
                    "is {}; it must be positive and finite (rad/s)",
                    nullspace_fmt::Number(max)
                ),
            })?;
        Ok(Box::new(WheelSpeedLimit::new(robot, drive)?))
    }
}

/// `-omega_max <= omega_left, omega_right <= omega_max` for the wheel speeds of
/// [`DifferentialDrive::wheel_speeds`], as rows on the inputs `u` (0) and `w` (1). The
/// controller installs it by default when the robot's wheels have a `max_speed`.
#[derive(Debug, Clone)]
pub struct WheelSpeedLimit {
    rows: [[f64; 2]; 2],
    max: f64,
}

impl WheelSpeedLimit {
    /// The limit of `drive` (which must have a `max_speed`) on `robot`, a unicycle base.
    pub fn new(
        robot: &dyn KinematicModel,
        drive: DifferentialDrive,
    ) -> Result<Self, ObjectiveError> {
        let invalid = |message: String| ObjectiveError::Config {
            field: String::new(),
            message,
        };
        if robot.base_kind() != nullspace_kinematics::BaseKind::Unicycle {
            return Err(invalid(format!(
                "robot `{}` has a {:?} base; wheel speeds are those of a unicycle base",
                robot.name(),
                robot.base_kind()
            )));
        }
        let max = drive
            .max_speed()
            .ok_or_else(|| invalid("the wheels have no max_speed".into()))?;
        Ok(WheelSpeedLimit {
            rows: drive.rows(),
            max,
        })
    }

    /// The limit of the robot's own wheels and their `max_speed`, if it declares both.
    pub fn of_model(robot: &dyn KinematicModel) -> Option<Self> {
        let drive = *robot.differential_drive()?;
        drive.max_speed()?;
        WheelSpeedLimit::new(robot, drive).ok()
    }

    /// The largest wheel speed (rad/s).
    pub fn max(&self) -> f64 {
        self.max
    }
}

impl Limit for WheelSpeedLimit {
    fn name(&self) -> &str {
        "wheel-speed"
    }

    fn rows(&self) -> usize {
        4
    }

    fn write_rows(
        &mut self,
        _ctx: &StepContext<'_>,
        g: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        // omega <= max and -omega <= max for each wheel; only u and w columns are non-zero.
        for (wheel, row) in self.rows.iter().enumerate() {
            for (sign, k) in [(1.0, 2 * wheel), (-1.0, 2 * wheel + 1)] {
                g[(k, 0)] = sign * row[0];
                g[(k, 1)] = sign * row[1];
                h[k] = self.max;
            }
        }
        Ok(())
    }
}

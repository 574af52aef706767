//! The frame a task's targets are written in: the world, the odometry frame, or the robot's base.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use nullspace_kinematics::{BaseKind, KinematicModel};
use serde::Deserialize;

/// Where a task's target trajectory is expressed (a task's `frame_of_reference`). Real robots
/// often get targets relative to themselves: "0.6 m ahead of the base, 0.5 m up".
///
/// - `world`: as written (the default).
/// - `odometry`: in the frame where the base started, the `odom` frame of a ROS robot whose
///   odometry was reset at the start of the run: `T_world = T_base(0) T_target`, placed
///   before the law sees it.
/// - `base`: in the base frame of each step, `T_world = T_base(k) T_target`: the target moves
///   with the robot. Placing it in the world each step and tracking that would chase it (the
///   law would drive the base toward a point that its motion carries away, for ever), so
///   the law gets it as written and the task must be written in the base link
///   ([`FrameTaskConfig::build_in`](nullspace_objectives::tasks::FrameTaskConfig::build_in),
///   what a scenario does): the base's motion drops out of it and the arm holds the point.
///
/// The base frame of a mobile base is `(x, y, 0)` turned by `psi`, with the base pose the
/// controller sees (measured, under faults); of a fixed base, the world. `hd`, `h` and the
/// metrics are logged in the world.
///
/// ```
/// use nalgebra::{Isometry3, Translation3};
/// use nullspace_kinematics::AkashaModel;
/// use nullspace_sim::TargetFrame;
/// let base = TargetFrame::base_pose(&AkashaModel::default(), &[1.0, 2.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0]);
/// let ahead = Isometry3::from_parts(Translation3::new(0.5, 0.0, 0.9), Default::default());
/// let world = base * ahead;
/// assert!((world.translation.x - 1.0).abs() < 1e-12 && (world.translation.y - 2.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetFrame {
    /// The world frame.
    #[default]
    World,
    /// The base frame at the start of the run.
    #[serde(alias = "odom")]
    Odometry,
    /// The base frame of the current step.
    Base,
}

impl TargetFrame {
    /// The name a scenario gives it.
    pub fn name(self) -> &'static str {
        match self {
            TargetFrame::World => "world",
            TargetFrame::Odometry => "odometry",
            TargetFrame::Base => "base",
        }
    }

    /// The world pose of `model`'s base frame at coordinates `q`.
    pub fn base_pose(model: &dyn KinematicModel, q: &[f64]) -> Isometry3<f64> {
        match model.base_kind() {
            BaseKind::Fixed => Isometry3::identity(),
            _ => Isometry3::from_parts(
                Translation3::new(q[0], q[1], 0.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, q[2]),
            ),
        }
    }

    /// The target the task's law receives: placed in the world for `world` and `odometry`
    /// (`start` is the base pose at the start of the run), as written for `base`, whose task
    /// is written in the base link.
    pub fn for_law(self, target: &Isometry3<f64>, start: &Isometry3<f64>) -> Isometry3<f64> {
        match self {
            TargetFrame::World | TargetFrame::Base => *target,
            TargetFrame::Odometry => start * target,
        }
    }

    /// The pose `T_world` of a target written in this frame, with `start` the base pose at the
    /// start of the run and `now` the base pose of this step.
    pub fn to_world(
        self,
        target: &Isometry3<f64>,
        start: &Isometry3<f64>,
        now: &Isometry3<f64>,
    ) -> Isometry3<f64> {
        match self {
            TargetFrame::World => *target,
            TargetFrame::Odometry => start * target,
            TargetFrame::Base => now * target,
        }
    }
}

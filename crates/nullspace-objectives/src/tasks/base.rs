//! Platform tasks on mobile bases: the planar position `(x, y)` and the heading `psi`.

use nalgebra::{Matrix6xX, Vector3};
use nullspace_kinematics::{BaseKind, KinematicModel};
use serde::Deserialize;

use super::law::scalar_law;
use super::{Frame, Task, TaskConfig, TaskRows, TaskTarget, gains};
use crate::{BuildContext, ObjectiveError, StepContext};

fn mobile_base(robot: &dyn KinematicModel, kind: &str) -> Result<BaseKind, ObjectiveError> {
    match robot.base_kind() {
        BaseKind::Fixed => Err(ObjectiveError::Config {
            field: "kind".into(),
            message: format!(
                "`{kind}` needs a mobile base; robot `{}` has a fixed one",
                robot.name()
            ),
        }),
        base => Ok(base),
    }
}

/// Writes row `row` (0 `vx`, 1 `vy`, 5 `wz`) of the base columns at the base origin.
fn base_row(ctx: &StepContext<'_>, row: usize, mut out: impl FnMut(usize, f64)) {
    let q = ctx.q();
    let base = ctx.model().base_kind();
    let pose = &q[..base.coordinate_count()];
    let origin = Vector3::new(pose[0], pose[1], 0.0);
    base.jacobian_columns(pose, &origin, |i, column| out(i, column[row]));
}

/// A `base_position` entry of `[[tasks]]`: the base reference point's `(x, y)` follows the
/// trajectory's `x(t)`, `y(t)`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BasePositionConfig {
    /// Gains `W` of `x` and `y`: one value or two.
    pub gains: Vec<f64>,
}

impl TaskConfig for BasePositionConfig {
    fn build(&self, name: &str, ctx: &BuildContext<'_>) -> Result<Box<dyn Task>, ObjectiveError> {
        mobile_base(ctx.robot, "base_position")?;
        let gains = gains(&self.gains, 2)?;
        Ok(Box::new(BasePositionTask {
            name: name.into(),
            gains: [gains[0], gains[1]],
        }))
    }

    fn gains(&self) -> &[f64] {
        &self.gains
    }

    fn trajectory_axes(&self) -> &'static [&'static str] {
        &["x", "y"]
    }
}

/// The base reference point `(x, y)` on the floor (world axes). A unicycle moves it only along
/// its heading (its two rows have rank 1): the sideways part of an error is then reported as
/// not met until the base has turned.
pub struct BasePositionTask {
    name: String,
    gains: [f64; 2],
}

impl Task for BasePositionTask {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> &'static str {
        "base_position"
    }

    fn rows(&self) -> usize {
        2
    }

    fn axis(&self, row: usize) -> &str {
        ["x", "y"][row]
    }

    fn write(
        &mut self,
        ctx: &StepContext<'_>,
        target: &TaskTarget,
        mut out: TaskRows<'_>,
    ) -> Result<(), ObjectiveError> {
        let q = ctx.q();
        out.jacobian.fill(0.0);
        for axis in 0..2 {
            let (now, next) = (
                target.now.translation.vector,
                target.next.translation.vector,
            );
            let (b, e) = scalar_law(
                q[axis],
                now[axis],
                next[axis],
                self.gains[axis],
                ctx.period,
                false,
            );
            out.velocity[axis] = b;
            out.error[axis] = e;
            base_row(ctx, axis, |i, value| out.jacobian[(axis, i)] = value);
        }
        Ok(())
    }
}

/// A `base_heading` entry of `[[tasks]]`: the heading `psi` follows the trajectory's `yaw(t)`,
/// or, with `toward`, turns the base to face a link.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseHeadingConfig {
    /// Gain `W` of `psi`.
    pub gains: Vec<f64>,
    /// A link to face (its origin's bearing from the base reference point) instead of a
    /// trajectory.
    pub toward: Option<String>,
}

impl TaskConfig for BaseHeadingConfig {
    fn build(&self, name: &str, ctx: &BuildContext<'_>) -> Result<Box<dyn Task>, ObjectiveError> {
        mobile_base(ctx.robot, "base_heading")?;
        let gains = gains(&self.gains, 1)?;
        let toward = match &self.toward {
            Some(link) if link == "tool" => Some(Frame::Tool),
            Some(link) => {
                let frame = Frame::resolve(ctx, Some(link), "toward")?;
                if frame.link().is_some_and(|i| ctx.robot.link_on_platform(i)) {
                    return Err(ObjectiveError::Config {
                        field: "toward".into(),
                        message: format!(
                            "`{link}` moves with the base, so its bearing turns with the \
                             heading and the base would chase it; name a link the arm moves, or \
                             `tool`"
                        ),
                    });
                }
                Some(frame)
            }
            None => None,
        };
        Ok(Box::new(BaseHeadingTask {
            name: name.into(),
            gain: gains[0],
            toward,
            jacobian: Matrix6xX::zeros(ctx.robot.nv()),
        }))
    }

    fn gains(&self) -> &[f64] {
        &self.gains
    }

    fn trajectory_axes(&self) -> &'static [&'static str] {
        if self.toward.is_some() { &[] } else { &["yaw"] }
    }
}

/// The base heading `psi` (angles wrapped into `(-pi, pi]`), following the yaw of its target
/// or the bearing of a link (`toward`; the bearing is then held constant over the step).
pub struct BaseHeadingTask {
    name: String,
    gain: f64,
    toward: Option<Frame>,
    jacobian: Matrix6xX<f64>,
}

impl Task for BaseHeadingTask {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> &'static str {
        "base_heading"
    }

    fn follows_target(&self) -> bool {
        self.toward.is_none()
    }

    fn rows(&self) -> usize {
        1
    }

    fn frames(&self) -> Vec<usize> {
        self.toward.and_then(|f| f.link()).into_iter().collect()
    }

    fn axis(&self, _row: usize) -> &str {
        "psi"
    }

    fn write(
        &mut self,
        ctx: &StepContext<'_>,
        target: &TaskTarget,
        mut out: TaskRows<'_>,
    ) -> Result<(), ObjectiveError> {
        let q = ctx.q();
        let psi = q[2];
        let (now, next) = match self.toward {
            Some(frame) => {
                let p = frame
                    .pose_and_jacobian(ctx, &mut self.jacobian)?
                    .translation
                    .vector;
                let (dx, dy) = (p.x - q[0], p.y - q[1]);
                // A link straight above the base has no bearing: hold the heading.
                let bearing = if dx.hypot(dy) > 1e-9 {
                    dy.atan2(dx)
                } else {
                    psi
                };
                (bearing, bearing)
            }
            None => (yaw(&target.now), yaw(&target.next)),
        };
        let (b, e) = scalar_law(psi, now, next, self.gain, ctx.period, true);
        out.velocity[0] = b;
        out.error[0] = e;
        out.jacobian.fill(0.0);
        base_row(ctx, 5, |i, value| out.jacobian[(0, i)] = value);
        Ok(())
    }
}

fn yaw(pose: &nalgebra::Isometry3<f64>) -> f64 {
    pose.rotation.euler_angles().2
}

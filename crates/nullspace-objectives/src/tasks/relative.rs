//! The relative pose of frame A in frame B: both grippers around a box, a camera on a gripper.

use nalgebra::{Matrix3, Matrix6xX, Vector6};
use serde::Deserialize;

use super::law::pose_law;
use super::{
    Frame, POSE_AXES, Task, TaskConfig, TaskRows, TaskTarget, gains, select_axes, spread_gains,
    write_pose_rows,
};
use crate::{BuildContext, ObjectiveError, StepContext};

/// A `relative_pose` entry of `[[tasks]]`: `frame` (A) in `relative_to` (B).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelativePoseConfig {
    /// Frame A (default: the tool).
    pub frame: Option<String>,
    /// Frame B, in whose axes the pose of A is written.
    pub relative_to: String,
    /// Gains `W`: one for every row, or one per row kept by `axes`.
    pub gains: Vec<f64>,
    /// The rows kept (`x y z rx ry rz`); default all six.
    pub axes: Option<Vec<String>>,
}

impl TaskConfig for RelativePoseConfig {
    fn build(&self, name: &str, ctx: &BuildContext<'_>) -> Result<Box<dyn Task>, ObjectiveError> {
        let a = Frame::resolve(ctx, self.frame.as_deref(), "frame")?;
        let b = Frame::resolve(ctx, Some(&self.relative_to), "relative_to")?;
        if a == b {
            return Err(ObjectiveError::Config {
                field: "relative_to".into(),
                message: "is the task's own frame; a frame's pose in itself never changes".into(),
            });
        }
        let rows = select_axes(self.axes.as_deref(), &[0, 1, 2, 3, 4, 5])?;
        let gains = gains(&self.gains, rows.len())?;
        Ok(Box::new(RelativePoseTask::new(
            name,
            a,
            b,
            &rows,
            &gains,
            ctx.robot.nv(),
        )))
    }

    fn gains(&self) -> &[f64] {
        &self.gains
    }

    fn trajectory_axes(&self) -> &'static [&'static str] {
        &["x", "y", "z", "roll", "pitch", "yaw"]
    }
}

/// The pose `T_B^-1 T_A` of frame A in frame B following a target written in B, with the
/// Jacobian of the relative motion in B's axes:
///
/// ```text
/// d/dt p_AB = R_B^T (v_A - v_B + [p_A - p_B]x w_B)
/// w_AB      = R_B^T (w_A - w_B)
/// ```
///
/// (`d/dt R_AB = [w_AB]x R_AB` with `R_AB = R_B^T R_A`), so the pose law of the frame tasks
/// applies unchanged in B's axes.
pub struct RelativePoseTask {
    name: String,
    kind: &'static str,
    a: Frame,
    b: Frame,
    rows: Vec<usize>,
    gains: Vector6<f64>,
    jacobian_a: Matrix6xX<f64>,
    jacobian_b: Matrix6xX<f64>,
    relative: Matrix6xX<f64>,
}

impl RelativePoseTask {
    /// Frame `a` in frame `b`, keeping the pose-law rows `rows` with their gains.
    pub fn new(name: &str, a: Frame, b: Frame, rows: &[usize], gains: &[f64], nv: usize) -> Self {
        RelativePoseTask {
            name: name.into(),
            kind: "relative_pose",
            a,
            b,
            rows: rows.to_vec(),
            gains: spread_gains(rows, gains),
            jacobian_a: Matrix6xX::zeros(nv),
            jacobian_b: Matrix6xX::zeros(nv),
            relative: Matrix6xX::zeros(nv),
        }
    }

    /// The same task under the kind a scenario gave it: a `position`, `orientation` or `pose`
    /// task whose target is written in a moving frame (`frame_of_reference = "base"`) is
    /// this task, and reports and logs as the kind its user wrote.
    pub fn reported_as(mut self, kind: &'static str) -> Self {
        self.kind = kind;
        self
    }
}

impl Task for RelativePoseTask {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> &'static str {
        self.kind
    }

    fn rows(&self) -> usize {
        self.rows.len()
    }

    fn frames(&self) -> Vec<usize> {
        self.a.link().into_iter().chain(self.b.link()).collect()
    }

    fn axis(&self, row: usize) -> &str {
        POSE_AXES[self.rows[row]]
    }

    fn write(
        &mut self,
        ctx: &StepContext<'_>,
        target: &TaskTarget,
        mut out: TaskRows<'_>,
    ) -> Result<(), ObjectiveError> {
        let pose_a = self.a.pose_and_jacobian(ctx, &mut self.jacobian_a)?;
        let pose_b = self.b.pose_and_jacobian(ctx, &mut self.jacobian_b)?;
        let relative_pose = pose_b.inverse() * pose_a;
        let rb_t: Matrix3<f64> = pose_b
            .rotation
            .to_rotation_matrix()
            .into_inner()
            .transpose();
        let r = pose_a.translation.vector - pose_b.translation.vector;
        let r_cross = r.cross_matrix();
        for j in 0..self.relative.ncols() {
            let va = self.jacobian_a.fixed_view::<3, 1>(0, j);
            let wa = self.jacobian_a.fixed_view::<3, 1>(3, j);
            let vb = self.jacobian_b.fixed_view::<3, 1>(0, j);
            let wb = self.jacobian_b.fixed_view::<3, 1>(3, j);
            let linear = rb_t * (va - vb + r_cross * wb);
            let angular = rb_t * (wa - wb);
            self.relative
                .fixed_view_mut::<3, 1>(0, j)
                .copy_from(&linear);
            self.relative
                .fixed_view_mut::<3, 1>(3, j)
                .copy_from(&angular);
        }
        let (b, e) = pose_law(
            &relative_pose,
            &target.now,
            &target.next,
            &self.gains,
            ctx.period,
            self.rows.iter().any(|&r| r >= 3),
        );
        write_pose_rows(&self.rows, &self.relative, &b, &e, &mut out);
        Ok(())
    }
}

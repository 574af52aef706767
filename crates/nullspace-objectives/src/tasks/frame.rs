//! Frame tasks: the position, orientation or pose of any link (the tool by default).

use std::marker::PhantomData;

use nalgebra::{Isometry3, Matrix6xX, Translation3, Vector3, Vector6};
use serde::Deserialize;

use super::law::pose_law;
use super::relative::RelativePoseTask;
use super::{
    POSE_AXES, Task, TaskConfig, TaskRows, TaskTarget, gains, select_axes, spread_gains,
    write_pose_rows,
};
use crate::{BuildContext, ObjectiveError, StepContext};

/// Which frame a task follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// The model's tool (its tip link): the pose and Jacobian every compute writes.
    Tool,
    /// A link of the model, by its index ([`KinematicModel::link_index`]).
    ///
    /// [`KinematicModel::link_index`]: nullspace_kinematics::KinematicModel::link_index
    Link(usize),
}

impl Frame {
    /// The link it is, if it is not the tool.
    pub fn link(&self) -> Option<usize> {
        match *self {
            Frame::Tool => None,
            Frame::Link(link) => Some(link),
        }
    }

    /// The frame named `name` on the robot (`None`: the tool), or an error naming `field`.
    pub fn resolve(
        ctx: &BuildContext<'_>,
        name: Option<&str>,
        field: &str,
    ) -> Result<Frame, ObjectiveError> {
        let Some(name) = name else {
            return Ok(Frame::Tool);
        };
        ctx.robot
            .link_index(name)
            .map(Frame::Link)
            .ok_or_else(|| ObjectiveError::Config {
                field: field.into(),
                message: format!(
                    "robot `{}` has no link `{name}` (links: {})",
                    ctx.robot.name(),
                    ctx.robot.link_names().join(", ")
                ),
            })
    }

    /// Its world pose (for the tool, the measured one when the step has it), and its 6 x nv
    /// Jacobian written into `jacobian` (rows `vx vy vz wx wy
    /// wz`, world axes, at the frame origin).
    pub fn pose_and_jacobian(
        &self,
        ctx: &StepContext<'_>,
        jacobian: &mut Matrix6xX<f64>,
    ) -> Result<Isometry3<f64>, ObjectiveError> {
        let config = ctx.config();
        match *self {
            Frame::Tool => {
                jacobian.copy_from(config.data().jacobian());
                Ok(ctx.measured_tool.unwrap_or(*config.data().tool()))
            }
            Frame::Link(link) => {
                let data = config.data();
                // A frame the controller requested is already computed, in one pass with the
                // others; any other link is computed here.
                let slot = data.frame_links().iter().position(|&l| l == link);
                if let Some(slot) = slot
                    && let (Some(pose), Some(frame_jacobian)) =
                        (data.frame_pose(slot), data.frame_jacobian(slot))
                {
                    jacobian.copy_from(frame_jacobian);
                    return Ok(*pose);
                }
                let model = ctx.model();
                model.link_jacobian(data, config.q(), link, jacobian)?;
                let pose = model.link_pose(data, config.q(), link);
                pose.ok_or_else(|| ObjectiveError::Unsupported {
                    objective: "frame task".into(),
                    message: format!("robot `{}` exposes no link {link}", model.name()),
                })
            }
        }
    }
}

/// The rows a frame task kind may use, and their names.
pub trait FrameTaskKind: Send + Sync + 'static {
    /// The kind as a scenario names it.
    const KIND: &'static str;
    /// Rows of the 6-row pose law it may use (`0..3` position, `3..6` orientation).
    const ROWS: &'static [usize];
    /// The trajectory axes it reads.
    const TRAJECTORY: &'static [&'static str];
}

/// `kind = "position"`: rows `x y z`.
#[derive(Debug, Clone, Copy)]
pub struct PositionRows;
/// `kind = "orientation"`: rows `rx ry rz`.
#[derive(Debug, Clone, Copy)]
pub struct OrientationRows;
/// `kind = "pose"`: all six rows.
#[derive(Debug, Clone, Copy)]
pub struct PoseRows;

impl FrameTaskKind for PositionRows {
    const KIND: &'static str = "position";
    const ROWS: &'static [usize] = &[0, 1, 2];
    const TRAJECTORY: &'static [&'static str] = &["x", "y", "z"];
}
impl FrameTaskKind for OrientationRows {
    const KIND: &'static str = "orientation";
    const ROWS: &'static [usize] = &[3, 4, 5];
    const TRAJECTORY: &'static [&'static str] = &["roll", "pitch", "yaw"];
}
impl FrameTaskKind for PoseRows {
    const KIND: &'static str = "pose";
    const ROWS: &'static [usize] = &[0, 1, 2, 3, 4, 5];
    const TRAJECTORY: &'static [&'static str] = &["x", "y", "z", "roll", "pitch", "yaw"];
}

/// A `position`, `orientation` or `pose` entry of `[[tasks]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, bound = "")]
pub struct FrameTaskConfig<K: FrameTaskKind> {
    /// The link whose origin and axes follow the target (default: the tool).
    pub frame: Option<String>,
    /// Gains `W`: one for every row, or one per row kept by `axes`.
    pub gains: Vec<f64>,
    /// The rows kept, by name (`x y z`, `rx ry rz` or `roll pitch yaw`); default all of the kind.
    pub axes: Option<Vec<String>>,
    /// A point fixed in the frame (m, frame axes) whose position is tracked instead of the
    /// frame origin (a box held between two grippers, a tool tip); default the origin.
    #[serde(default)]
    pub offset: [f64; 3],
    #[serde(skip)]
    kind: PhantomData<K>,
}

impl<K: FrameTaskKind> TaskConfig for FrameTaskConfig<K> {
    fn build(&self, name: &str, ctx: &BuildContext<'_>) -> Result<Box<dyn Task>, ObjectiveError> {
        let frame = Frame::resolve(ctx, self.frame.as_deref(), "frame")?;
        let rows = select_axes(self.axes.as_deref(), K::ROWS)?;
        let gains = gains(&self.gains, rows.len())?;
        if let Some(i) = self.offset.iter().position(|x| !x.is_finite()) {
            return Err(ObjectiveError::Config {
                field: format!("offset[{i}]"),
                message: format!("is {}; it must be finite", self.offset[i]),
            });
        }
        let task = FrameTask::new(name, K::KIND, frame, &rows, &gains, ctx.robot.nv());
        Ok(Box::new(task.with_offset(Vector3::from(self.offset))))
    }

    fn gains(&self) -> &[f64] {
        &self.gains
    }

    fn trajectory_axes(&self) -> &'static [&'static str] {
        K::TRAJECTORY
    }
}

impl<K: FrameTaskKind> FrameTaskConfig<K> {
    /// The task with its target written in the moving link `relative_to` (a scenario's
    /// `frame_of_reference = "base"`, with the base link): the rows of this kind of the
    /// [`RelativePoseTask`] of `frame` in `relative_to`, so that the law sees the target move
    /// with that link and the link's own motion drops out of the task, instead of chasing a
    /// target that the link's motion keeps moving. Reported as this kind.
    pub fn build_in(
        &self,
        name: &str,
        ctx: &BuildContext<'_>,
        relative_to: &str,
    ) -> Result<Box<dyn Task>, ObjectiveError> {
        if self.offset != [0.0; 3] {
            return Err(ObjectiveError::Config {
                field: "offset".into(),
                message: "is not supported for a target in the base frame; track the link's \
                          origin, or a link placed at the point"
                    .into(),
            });
        }
        let a = Frame::resolve(ctx, self.frame.as_deref(), "frame")?;
        let b = Frame::resolve(ctx, Some(relative_to), "frame_of_reference")?;
        if a == b {
            return Err(ObjectiveError::Config {
                field: "frame_of_reference".into(),
                message: format!(
                    "is the task's own frame `{relative_to}`, which never moves in itself"
                ),
            });
        }
        let rows = select_axes(self.axes.as_deref(), K::ROWS)?;
        let gains = gains(&self.gains, rows.len())?;
        let task = RelativePoseTask::new(name, a, b, &rows, &gains, ctx.robot.nv());
        Ok(Box::new(task.reported_as(K::KIND)))
    }
}

/// A frame following a pose target on chosen rows of the pose law (docs/design.md section
/// 4): position rows in world axes, orientation rows as rotation vectors in world axes.
pub struct FrameTask {
    name: String,
    kind: &'static str,
    frame: Frame,
    rows: Vec<usize>,
    gains: Vector6<f64>,
    offset: Vector3<f64>,
    jacobian: Matrix6xX<f64>,
}

impl FrameTask {
    /// The same task on the point `offset` (frame axes) fixed in the frame, instead of its
    /// origin: `p = o + R offset`, with Jacobian rows `v_p = v_o - [R offset]x w`.
    pub fn with_offset(mut self, offset: Vector3<f64>) -> Self {
        self.offset = offset;
        self
    }

    /// A task on `frame` keeping the pose-law rows `rows` (indices into `x y z rx ry rz`, in
    /// increasing order) with their gains, for a model of `nv` inputs.
    pub fn new(
        name: &str,
        kind: &'static str,
        frame: Frame,
        rows: &[usize],
        gains: &[f64],
        nv: usize,
    ) -> Self {
        FrameTask {
            name: name.into(),
            kind,
            frame,
            rows: rows.to_vec(),
            gains: spread_gains(rows, gains),
            offset: Vector3::zeros(),
            jacobian: Matrix6xX::zeros(nv),
        }
    }

    /// The frame it follows.
    pub fn frame(&self) -> Frame {
        self.frame
    }
}

impl Task for FrameTask {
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
        self.frame.link().into_iter().collect()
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
        let orientation = self.rows.iter().any(|&r| r >= 3);
        if self.frame == Frame::Tool && self.offset == Vector3::zeros() {
            // The tool's Jacobian is already in the data: its rows go straight to the block.
            let config = ctx.config();
            let pose = ctx.measured_tool.unwrap_or(*config.data().tool());
            let (now, next) = (&target.now, &target.next);
            let (b, e) = pose_law(&pose, now, next, &self.gains, ctx.period, orientation);
            write_pose_rows(&self.rows, config.data().jacobian(), &b, &e, &mut out);
            return Ok(());
        }
        let mut pose = self.frame.pose_and_jacobian(ctx, &mut self.jacobian)?;
        if self.offset != Vector3::zeros() {
            let r = pose.rotation * self.offset;
            pose.translation = Translation3::from(pose.translation.vector + r);
            let r_cross = r.cross_matrix();
            for j in 0..self.jacobian.ncols() {
                let w = self.jacobian.fixed_view::<3, 1>(3, j).into_owned();
                let v = self.jacobian.fixed_view::<3, 1>(0, j) - r_cross * w;
                self.jacobian.fixed_view_mut::<3, 1>(0, j).copy_from(&v);
            }
        }
        let (now, next) = (&target.now, &target.next);
        let (b, e) = pose_law(&pose, now, next, &self.gains, ctx.period, orientation);
        write_pose_rows(&self.rows, &self.jacobian, &b, &e, &mut out);
        Ok(())
    }
}

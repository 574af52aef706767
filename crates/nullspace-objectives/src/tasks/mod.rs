//! Tasks, one file each: what the robot must do, stacked by priority (the paper's `J v = b`,
//! generalised to several tasks on any frames).
//!
//! A task writes its rows of the stacked task Jacobian `J`, of the task velocity `b` (the
//! paper's discrete law with the task's own gains `W`) and of the error `e = h_d - h`. The
//! controller stacks the tasks of one priority level and solves level 1 first, each lower
//! level in the null space of the levels above, the objectives in the null space of them all.

mod base;
mod frame;
pub mod law;
mod posture;
mod relative;

pub use base::{BaseHeadingConfig, BaseHeadingTask, BasePositionConfig, BasePositionTask};
pub use frame::{Frame, FrameTask, FrameTaskConfig, FrameTaskKind};
pub use posture::{PostureTask, PostureTaskConfig};
pub use relative::{RelativePoseConfig, RelativePoseTask};

use nalgebra::{DMatrixViewMut, DVectorViewMut, Isometry3, Matrix6xX, Vector6};

use crate::{BuildContext, ObjectiveError, StepContext};

/// What a task follows in one step: the desired value now, `h_d(k)`, and at the next step,
/// `h_d(k+1)`, as poses. A position task reads the translations, an orientation task the
/// rotations, a base heading the yaw about `z`; a posture task has its targets in its config
/// and reads neither.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskTarget {
    /// `h_d(k)`.
    pub now: Isometry3<f64>,
    /// `h_d(k+1)`.
    pub next: Isometry3<f64>,
}

impl TaskTarget {
    /// A target that does not move.
    pub fn fixed(pose: Isometry3<f64>) -> Self {
        TaskTarget {
            now: pose,
            next: pose,
        }
    }
}

/// A task's block of the stacked problem in one step (`rows()` rows each).
pub struct TaskRows<'a> {
    /// Its rows of `J` (`rows() x nv`).
    pub jacobian: DMatrixViewMut<'a, f64>,
    /// Its rows of `b`.
    pub velocity: DVectorViewMut<'a, f64>,
    /// Its error `e = h_d(k) - h(k)`, one entry per row.
    pub error: &'a mut [f64],
}

/// A task: rows of `J v = b` with the paper's law.
///
/// Implementations keep whatever scratch space they need (a frame Jacobian), so that a step
/// allocates nothing.
pub trait Task: Send {
    /// The task's name (the scenario's `name`; columns `e.<name>.<axis>`).
    fn name(&self) -> &str;

    /// Its kind as a scenario names it (`position`, `base_heading`, ...).
    fn kind(&self) -> &'static str;

    /// Number of rows (after masking axes).
    fn rows(&self) -> usize;

    /// The name of row `row`'s axis (`x y z` positions, `rx ry rz` orientations, `psi` a
    /// heading, coordinate names for a posture).
    fn axis(&self, row: usize) -> &str;

    /// The links whose pose and Jacobian it reads (the controller requests them, so that the
    /// model computes them in one pass with the rest); none by default.
    fn frames(&self) -> Vec<usize> {
        Vec::new()
    }

    /// Whether it follows the target of each step (a trajectory); `false` for a task whose
    /// targets are in its config (a posture, a heading toward a link), which ignores it.
    fn follows_target(&self) -> bool {
        true
    }

    /// Writes its rows at the state in `ctx`, following `target`.
    fn write(
        &mut self,
        ctx: &StepContext<'_>,
        target: &TaskTarget,
        rows: TaskRows<'_>,
    ) -> Result<(), ObjectiveError>;
}

/// A config that builds one kind of [`Task`]: a scenario `[[tasks]]` entry's own fields.
pub trait TaskConfig {
    /// Builds the task named `name`.
    fn build(&self, name: &str, ctx: &BuildContext<'_>) -> Result<Box<dyn Task>, ObjectiveError>;

    /// The trajectory axes the task reads (`x y z` of a position, `roll pitch yaw` of an
    /// orientation, `x y` of a base position, `yaw` of a heading); empty for a task whose
    /// targets are in its config (a posture, a heading toward a link).
    fn trajectory_axes(&self) -> &'static [&'static str];

    /// The gains `W` as given (one value, or one per row).
    fn gains(&self) -> &[f64];
}

// The registry: one line per task kind a scenario's `[[tasks]]` entry can name.
crate::config::task_registry! {
    "position" => Position(FrameTaskConfig<frame::PositionRows>),
    "orientation" => Orientation(FrameTaskConfig<frame::OrientationRows>),
    "pose" => Pose(FrameTaskConfig<frame::PoseRows>),
    "relative_pose" => RelativePose(RelativePoseConfig),
    "base_position" => BasePosition(BasePositionConfig),
    "base_heading" => BaseHeading(BaseHeadingConfig),
    "posture" => Posture(PostureTaskConfig),
}

/// Names of the six rows of a pose law, positions then rotations.
pub(crate) const POSE_AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// The gains `W` of `count` rows: one value for all, or one per row, each in (0, 1).
pub(crate) fn gains(values: &[f64], count: usize) -> Result<Vec<f64>, ObjectiveError> {
    if values.len() != 1 && values.len() != count {
        return Err(ObjectiveError::Config {
            field: "gains".into(),
            message: format!(
                "has {} values; give one for every row or one per row ({count})",
                values.len()
            ),
        });
    }
    (0..count)
        .map(|i| {
            let w = if values.len() == 1 {
                values[0]
            } else {
                values[i]
            };
            if w > 0.0 && w < 1.0 {
                Ok(w)
            } else {
                Err(ObjectiveError::Config {
                    field: format!("gains[{i}]"),
                    message: format!(
                        "is {}; each gain w must lie in (0, 1)",
                        nullspace_fmt::Number(w)
                    ),
                })
            }
        })
        .collect()
}

/// Selects rows of a 6-row pose law: the chosen rows' indices (into `x y z rx ry rz`) from an
/// `axes` mask given by name, or `default` when the mask is absent.
pub(crate) fn select_axes(
    axes: Option<&[String]>,
    allowed: &[usize],
) -> Result<Vec<usize>, ObjectiveError> {
    let Some(names) = axes else {
        return Ok(allowed.to_vec());
    };
    let allowed_names: Vec<&str> = allowed.iter().map(|&i| POSE_AXES[i]).collect();
    let mut rows = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let alias = match name.as_str() {
            "roll" => "rx",
            "pitch" => "ry",
            "yaw" => "rz",
            other => other,
        };
        let row = allowed
            .iter()
            .copied()
            .find(|&i| POSE_AXES[i] == alias)
            .ok_or_else(|| ObjectiveError::Config {
                field: format!("axes[{k}]"),
                message: format!(
                    "`{name}` is not an axis of this task (axes: {})",
                    allowed_names.join(", ")
                ),
            })?;
        if rows.contains(&row) {
            return Err(ObjectiveError::Config {
                field: format!("axes[{k}]"),
                message: format!("`{name}` is listed twice"),
            });
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(ObjectiveError::Config {
            field: "axes".into(),
            message: "is empty; name at least one axis".into(),
        });
    }
    rows.sort_unstable();
    Ok(rows)
}

/// Writes the chosen `rows` (indices into `x y z rx ry rz`) of a 6-row pose law: its Jacobian,
/// task velocity `b` and error `e`, into a task's block.
pub(crate) fn write_pose_rows(
    rows: &[usize],
    jacobian: &Matrix6xX<f64>,
    b: &Vector6<f64>,
    e: &Vector6<f64>,
    out: &mut TaskRows<'_>,
) {
    // Column by column: both matrices are column-major, so each column is a few contiguous
    // values, where a row is strided.
    let first = rows.first().copied().unwrap_or_default();
    let contiguous = rows.iter().enumerate().all(|(k, &row)| row == first + k);
    for (j, from) in jacobian.as_slice().chunks_exact(6).enumerate() {
        let mut to = out.jacobian.column_mut(j);
        if contiguous {
            // x y z, rx ry rz or all six: a slice copy.
            to.as_mut_slice()
                .copy_from_slice(&from[first..first + rows.len()]);
        } else {
            for (k, &row) in rows.iter().enumerate() {
                to[k] = from[row];
            }
        }
    }
    for (k, &row) in rows.iter().enumerate() {
        out.velocity[k] = b[row];
        out.error[k] = e[row];
    }
}

/// Gains of the selected `rows` of a 6-row law, spread into a 6-vector (unused rows 0.5).
pub(crate) fn spread_gains(rows: &[usize], gains: &[f64]) -> Vector6<f64> {
    let mut all = Vector6::from_element(0.5);
    for (&row, &w) in rows.iter().zip(gains) {
        all[row] = w;
    }
    all
}

//! Joint posture as a task: named coordinates held at targets, with the task's priority.

use std::collections::BTreeMap;

use nalgebra::Vector3;
use serde::Deserialize;

use super::law::scalar_law;
use super::{Task, TaskConfig, TaskRows, TaskTarget, gains};
use crate::{BuildContext, ObjectiveError, Scalar, StepContext};

/// A `posture` entry of `[[tasks]]`: `targets = { q2 = 1.2, q3 = "-pi/4" }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostureTaskConfig {
    /// Target of each named coordinate (numbers or expressions).
    pub targets: BTreeMap<String, Scalar>,
    /// Gains `W`: one for every coordinate, or one per coordinate in name order.
    pub gains: Vec<f64>,
}

impl TaskConfig for PostureTaskConfig {
    fn build(&self, name: &str, ctx: &BuildContext<'_>) -> Result<Box<dyn Task>, ObjectiveError> {
        if self.targets.is_empty() {
            return Err(ObjectiveError::Config {
                field: "targets".into(),
                message: "is empty; name at least one coordinate".into(),
            });
        }
        let robot = ctx.robot;
        let names = robot.coordinate_names();
        let gains = gains(&self.gains, self.targets.len())?;
        let mut rows = Vec::with_capacity(self.targets.len());
        let mut axes = Vec::with_capacity(self.targets.len());
        for ((coordinate, value), gain) in self.targets.iter().zip(gains) {
            let field = format!("targets.{coordinate}");
            let index = names.iter().position(|n| n == coordinate).ok_or_else(|| {
                ObjectiveError::Config {
                    field: field.clone(),
                    message: format!(
                        "robot `{}` has no coordinate `{coordinate}` (coordinates: {})",
                        robot.name(),
                        names.join(", ")
                    ),
                }
            })?;
            rows.push(PostureRow {
                coordinate: index,
                target: ctx.scalar(value, &field)?,
                gain,
            });
            axes.push(coordinate.clone());
        }
        Ok(Box::new(PostureTask {
            name: name.into(),
            rows,
            axes,
        }))
    }

    fn gains(&self) -> &[f64] {
        &self.gains
    }

    fn trajectory_axes(&self) -> &'static [&'static str] {
        &[]
    }
}

#[derive(Debug, Clone, Copy)]
struct PostureRow {
    coordinate: usize,
    target: f64,
    gain: f64,
}

/// Coordinates `q_c` held at targets `q_c*` with the law `b = (1 - w) (q_c* - q_c) / T0`. An
/// arm coordinate's row selects its joint rate; a base coordinate's row is its row of the
/// base's input map (a unicycle's `x`, `y` move only along its heading; `psi` is wrapped).
pub struct PostureTask {
    name: String,
    rows: Vec<PostureRow>,
    axes: Vec<String>,
}

impl Task for PostureTask {
    fn name(&self) -> &str {
        &self.name
    }

    fn kind(&self) -> &'static str {
        "posture"
    }

    fn follows_target(&self) -> bool {
        false
    }

    fn rows(&self) -> usize {
        self.rows.len()
    }

    fn axis(&self, row: usize) -> &str {
        &self.axes[row]
    }

    fn write(
        &mut self,
        ctx: &StepContext<'_>,
        _target: &TaskTarget,
        mut out: TaskRows<'_>,
    ) -> Result<(), ObjectiveError> {
        let q = ctx.q();
        let base = ctx.model().base_kind();
        let (nqb, nvb) = (base.coordinate_count(), base.input_count());
        out.jacobian.fill(0.0);
        for (k, row) in self.rows.iter().enumerate() {
            let c = row.coordinate;
            let heading = nqb == 3 && c == 2;
            let (b, e) = scalar_law(q[c], row.target, row.target, row.gain, ctx.period, heading);
            out.velocity[k] = b;
            out.error[k] = e;
            if c >= nqb {
                out.jacobian[(k, nvb + c - nqb)] = 1.0;
            } else {
                let pose = &q[..nqb];
                let origin = Vector3::new(pose[0], pose[1], 0.0);
                let motion_row = if heading { 5 } else { c };
                base.jacobian_columns(pose, &origin, |i, column| {
                    out.jacobian[(k, i)] = column[motion_row];
                });
            }
        }
        Ok(())
    }
}

//! The task stack: tasks with strict priorities, stacked into the rows of one problem.

use nalgebra::DVector;
use nullspace_objectives::tasks::{Task, TaskRows, TaskTarget};
use nullspace_objectives::{ObjectiveError, StepContext};
use nullspace_solvers::{
    LEVEL_TOLERANCE, LevelStatus, MAX_LEVELS, MIN_WEIGHT, SolveReport, VelocityProblem,
};

use crate::ControlError;

/// A task with its priority (1 is the highest) and its weight among the tasks of its level.
pub struct StackEntry {
    /// The task.
    pub task: Box<dyn Task>,
    /// Its priority level, 1 (highest) and up.
    pub priority: usize,
    /// Its weight within the level (positive, finite; default 1): a level that cannot be met
    /// exactly is met in the weighted least squares of its tasks' rows.
    pub weight: f64,
    /// Weights of its rows, multiplying `weight` (one per row; empty for all 1).
    pub row_weights: Vec<f64>,
}

impl StackEntry {
    /// `task` at `priority` with weight 1.
    pub fn new(task: Box<dyn Task>, priority: usize) -> Self {
        StackEntry {
            task,
            priority,
            weight: 1.0,
            row_weights: Vec::new(),
        }
    }

    /// The same entry with weight `weight`.
    pub fn weighted(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }

    /// The same entry with one weight per row (an axis that matters less, e.g. `z` of a
    /// position), multiplying its weight.
    pub fn with_row_weights(mut self, weights: Vec<f64>) -> Self {
        self.row_weights = weights;
        self
    }
}

/// How one task fared in one step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TaskStatus {
    /// Its priority level.
    pub priority: usize,
    /// `|e|`, the norm of its error `h_d(k) - h(k)`.
    pub error_norm: f64,
    /// `|J_t v - b_t|` for the command returned: how far the command is from asking the task's
    /// law exactly.
    pub residual_norm: f64,
    /// Whether the residual is within the solvers' level tolerance,
    /// `residual <= LEVEL_TOLERANCE (1 + |b_t|)`.
    pub met: bool,
    /// Smallest singular value of its level's Jacobian projected into the null space of the
    /// levels above (small: a higher level took the freedom this level needs).
    pub projected_min_singular_value: f64,
    /// Norm of its level's QP slack (0 for the closed form).
    pub slack_norm: f64,
    /// Whether its level is at its optimum (the solver's [`LevelStatus`]).
    pub level_status: LevelStatus,
}

pub(crate) struct StackedTask {
    pub(crate) task: Box<dyn Task>,
    pub(crate) priority: usize,
    pub(crate) weight: f64,
    pub(crate) row_weights: Vec<f64>,
    /// First row in the stacked problem.
    pub(crate) offset: usize,
}

/// The tasks in the order given (`tasks`), their rows stacked by priority (`order`).
pub(crate) struct TaskStack {
    pub(crate) tasks: Vec<StackedTask>,
    /// Indices into `tasks`, by priority (stable within a level).
    order: Vec<usize>,
    /// Rows per level, level 1 first.
    levels: Vec<usize>,
    /// Level index (0-based) of each task.
    level_of: Vec<usize>,
    /// Whether each task is the only one of its level.
    alone: Vec<bool>,
    pub(crate) errors: DVector<f64>,
    pub(crate) statuses: Vec<TaskStatus>,
    pub(crate) rows: usize,
}

/// What a task's weight and each row weight must be: their inverse must not overflow.
const WEIGHTS_ARE: &str =
    "weights must be finite and at least 2.2250738585072014e-308 (the smallest normal number)";

fn usable_weight(w: f64) -> bool {
    w.is_finite() && w >= MIN_WEIGHT
}

/// The most tasks a stack may have.
pub const MAX_TASKS: usize = 64;

/// The longest task name.
pub const MAX_TASK_NAME: usize = 64;

/// Whether `name` can name a task: it names the columns `e.<name>.<axis>` of `trajectory.csv`,
/// the keys of `summary.json`'s `tasks` and the figures `task_<name>_error`, so it is 1 to
/// [`MAX_TASK_NAME`] ASCII letters, digits, `_` and `-`.
///
/// ```
/// use nullspace_control::check_task_name;
/// assert!(check_task_name("left_arm-2").is_ok());
/// for bad in ["", "a,b", "tool.x", "my task", "é"] {
///     assert!(check_task_name(bad).is_err(), "{bad:?}");
/// }
/// ```
pub fn check_task_name(name: &str) -> Result<(), String> {
    let allowed = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
    if name.is_empty() {
        return Err("has an empty name; give it one (it names its columns and figures)".into());
    }
    if name.len() > MAX_TASK_NAME || !name.chars().all(allowed) {
        return Err(format!(
            "name `{}` is not allowed: a task name is 1 to {MAX_TASK_NAME} ASCII letters, digits, \
             `_` and `-` (it names the columns `e.<name>.<axis>`, summary keys and figures)",
            name.chars().take(MAX_TASK_NAME + 8).collect::<String>()
        ));
    }
    Ok(())
}

impl TaskStack {
    pub(crate) fn new(entries: Vec<StackEntry>, nv: usize) -> Result<Self, ControlError> {
        if entries.is_empty() {
            return Err(ControlError::EmptyStack);
        }
        if entries.len() > MAX_TASKS {
            let last = entries.len() - 1;
            return Err(ControlError::InvalidTask {
                index: last,
                task: entries[last].task.name().into(),
                message: format!(
                    "the stack has {} tasks; at most {MAX_TASKS} are supported (each costs every \
                     step: group rows into fewer tasks)",
                    entries.len()
                ),
            });
        }
        for (index, entry) in entries.iter().enumerate() {
            let name = entry.task.name();
            if entry.priority == 0 {
                return Err(ControlError::InvalidTask {
                    index,
                    task: name.into(),
                    message: "priority is 0; levels count from 1 (the highest)".into(),
                });
            }
            if let Err(message) = check_task_name(name) {
                return Err(ControlError::InvalidTask {
                    index,
                    task: name.into(),
                    message,
                });
            }
            if !usable_weight(entry.weight) {
                return Err(ControlError::InvalidTask {
                    index,
                    task: name.into(),
                    message: format!(
                        "weight is {}; {WEIGHTS_ARE}",
                        nullspace_fmt::Number(entry.weight)
                    ),
                });
            }
            let rows = entry.task.rows();
            if !entry.row_weights.is_empty() && entry.row_weights.len() != rows {
                return Err(ControlError::InvalidTask {
                    index,
                    task: name.into(),
                    message: format!(
                        "has {rows} rows but {} row weights",
                        entry.row_weights.len()
                    ),
                });
            }
            if let Some(w) = entry.row_weights.iter().find(|w| !usable_weight(**w)) {
                return Err(ControlError::InvalidTask {
                    index,
                    task: name.into(),
                    message: format!(
                        "a row weight is {}; {WEIGHTS_ARE}",
                        nullspace_fmt::Number(*w)
                    ),
                });
            }
            if entry.task.rows() == 0 {
                return Err(ControlError::InvalidTask {
                    index,
                    task: name.into(),
                    message: "has no rows".into(),
                });
            }
        }
        if let Some((i, entry)) = entries
            .iter()
            .enumerate()
            .find(|(i, e)| entries[..*i].iter().any(|o| o.task.name() == e.task.name()))
        {
            return Err(ControlError::InvalidTask {
                index: i,
                task: entry.task.name().into(),
                message: "is also the name of an earlier task; names must be unique".into(),
            });
        }
        let mut order: Vec<usize> = (0..entries.len()).collect();
        order.sort_by_key(|&i| entries[i].priority);
        let mut priorities: Vec<usize> = order.iter().map(|&i| entries[i].priority).collect();
        priorities.dedup();
        if priorities.len() > MAX_LEVELS {
            let last = order[order.len() - 1];
            return Err(ControlError::InvalidTask {
                index: last,
                task: entries[last].task.name().into(),
                message: format!(
                    "the stack has {} priority levels; at most {MAX_LEVELS} are supported",
                    priorities.len()
                ),
            });
        }
        let mut tasks: Vec<StackedTask> = entries
            .into_iter()
            .map(|e| StackedTask {
                task: e.task,
                priority: e.priority,
                weight: e.weight,
                row_weights: e.row_weights,
                offset: 0,
            })
            .collect();
        let mut levels = vec![0; priorities.len()];
        let mut level_of = vec![0; tasks.len()];
        let mut offset = 0;
        for &i in &order {
            let level = priorities
                .iter()
                .position(|&p| p == tasks[i].priority)
                .unwrap_or_default();
            level_of[i] = level;
            tasks[i].offset = offset;
            let rows = tasks[i].task.rows();
            levels[level] += rows;
            offset += rows;
        }
        if levels[0] > nv {
            // Level 1 is what must hold; with more rows than inputs it never can.
            return Err(ControlError::InvalidTask {
                index: order[0],
                task: tasks[order[0]].task.name().into(),
                message: format!(
                    "level 1 has {} rows but the robot has only {nv} inputs",
                    levels[0]
                ),
            });
        }
        let alone = level_of
            .iter()
            .map(|l| level_of.iter().filter(|o| *o == l).count() == 1)
            .collect();
        let statuses = tasks
            .iter()
            .map(|t| TaskStatus {
                priority: t.priority,
                error_norm: 0.0,
                residual_norm: 0.0,
                met: true,
                projected_min_singular_value: f64::NAN,
                slack_norm: 0.0,
                level_status: LevelStatus::Optimal,
            })
            .collect();
        Ok(TaskStack {
            tasks,
            order,
            levels,
            level_of,
            alone,
            errors: DVector::zeros(offset),
            statuses,
            rows: offset,
        })
    }

    /// Sets the levels and task weights of `problem` (sized for the stack), once.
    pub(crate) fn shape(&self, problem: &mut VelocityProblem) -> Result<(), ControlError> {
        if self.levels.len() == 1 {
            problem.clear_levels();
        } else {
            problem.set_levels(&self.levels)?;
        }
        for task in &self.tasks {
            for r in 0..task.task.rows() {
                let row = task.row_weights.get(r).copied().unwrap_or(1.0);
                problem.task_weights[task.offset + r] = task.weight * row;
            }
        }
        Ok(())
    }

    /// Every task writes its rows of `J`, `b` and `e`; `targets` in the order tasks were given.
    pub(crate) fn write(
        &mut self,
        ctx: &StepContext<'_>,
        targets: &[TaskTarget],
        problem: &mut VelocityProblem,
    ) -> Result<(), ControlError> {
        if targets.len() != self.tasks.len() {
            return Err(ControlError::TargetCount {
                tasks: self.tasks.len(),
                found: targets.len(),
            });
        }
        let nv = problem.inputs();
        for (task, target) in self.tasks.iter_mut().zip(targets) {
            let (offset, rows) = (task.offset, task.task.rows());
            let out = TaskRows {
                jacobian: problem.jacobian.view_mut((offset, 0), (rows, nv)),
                velocity: problem.task_velocity.rows_mut(offset, rows),
                error: &mut self.errors.as_mut_slice()[offset..offset + rows],
            };
            task.task.write(ctx, target, out)?;
            if let Some(k) = (offset..offset + rows)
                .find(|&k| !(problem.task_velocity[k].is_finite() && self.errors[k].is_finite()))
            {
                return Err(ObjectiveError::NonFinite {
                    objective: format!("task `{}`", task.task.name()),
                    field: format!("task row `{}`", task.task.axis(k - offset)),
                    value: problem.task_velocity[k],
                }
                .into());
            }
        }
        Ok(())
    }

    /// Each task's status for the command `v` that answered `problem`. When `v` is the
    /// solver's answer (`solved`), a task alone in its level takes its residual from the
    /// solver's level report (the same `|J_t v - b_t|`); other tasks get theirs computed.
    pub(crate) fn assess(
        &mut self,
        problem: &VelocityProblem,
        v: &DVector<f64>,
        report: &SolveReport,
        solved: bool,
    ) {
        let levels = report.levels.as_slice();
        let (m, v) = (problem.task_rows(), v.as_slice());
        let (jacobian, b) = (
            problem.jacobian.as_slice(),
            problem.task_velocity.as_slice(),
        );
        for (i, task) in self.tasks.iter().enumerate() {
            let rows = task.offset..task.offset + task.task.rows();
            let level = levels.get(self.level_of[i]);
            let velocity = norm(&b[rows.clone()]);
            let residual = match level {
                Some(level) if solved && self.alone[i] => level.residual_norm,
                _ => {
                    let mut squares = 0.0;
                    for k in rows.clone() {
                        let jv: f64 = (0..v.len()).map(|j| jacobian[k + j * m] * v[j]).sum();
                        squares += (jv - b[k]) * (jv - b[k]);
                    }
                    squares.sqrt()
                }
            };
            self.statuses[i] = TaskStatus {
                priority: task.priority,
                error_norm: norm(&self.errors.as_slice()[rows]),
                residual_norm: residual,
                met: residual <= LEVEL_TOLERANCE * (1.0 + velocity),
                projected_min_singular_value: level
                    .map_or(f64::NAN, |l| l.projected_min_singular_value),
                slack_norm: level.map_or(0.0, |l| l.slack_norm),
                level_status: level.map_or(LevelStatus::Optimal, |l| l.status),
            };
        }
    }

    /// The task rows of task `i` (in the order given) within the stacked problem.
    pub(crate) fn rows_of(&self, i: usize) -> std::ops::Range<usize> {
        let task = &self.tasks[i];
        task.offset..task.offset + task.task.rows()
    }

    /// Task indices by priority.
    pub(crate) fn by_priority(&self) -> &[usize] {
        &self.order
    }
}

/// Euclidean norm of a few values.
fn norm(values: &[f64]) -> f64 {
    values.iter().map(|x| x * x).sum::<f64>().sqrt()
}

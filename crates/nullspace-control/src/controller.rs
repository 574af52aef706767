//! The tracking controller: one control step is the data path of docs/design.md section 3.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use nullspace_kinematics::{KinematicModel, KinematicsData};
use nullspace_objectives::tasks::{Frame, FrameTask};
use nullspace_objectives::{
    AccelerationLimit, JerkLimit, Limit, Objective, PositionLimit, VelocityLimit, WheelSpeedLimit,
};
#[cfg(feature = "collision")]
use nullspace_objectives::{CollisionData, CollisionModel, SelfCollisionDamper};
use nullspace_solvers::{
    MIN_WEIGHT, PseudoInverse, RedundancySolver, SolveReport, VelocityProblem,
};

use crate::stack::{StackEntry, TaskStack, TaskStatus};
use crate::{ControlError, Task, TaskKind};

/// A limit with its own block of rows, so that writing it allocates nothing.
pub(crate) struct LimitBlock {
    pub(crate) limit: Box<dyn Limit>,
    pub(crate) rows: DMatrix<f64>,
    pub(crate) bounds: DVector<f64>,
}

/// An objective with its weight `H_i` in `v0 = sum_i H_i objective_i`.
pub(crate) struct WeightedObjective {
    pub(crate) weight: f64,
    pub(crate) objective: Box<dyn Objective>,
}

/// The paper's controller, generalised: task law (eq. 4-5), objectives in the null space, a
/// pluggable solver (eq. 7 or a QP), and limits (velocity and position by default).
///
/// Everything a step needs is allocated when the controller is built; [`step`](Self::step)
/// allocates nothing (given allocation-free objectives, limits and solver).
///
/// ```
/// use std::sync::Arc;
/// use nalgebra::{Isometry3, Translation3, UnitQuaternion};
/// use nullspace_control::{Task, TaskKind, TrackingController};
/// use nullspace_kinematics::AkashaModel;
/// use nullspace_solvers::PseudoInverse;
///
/// let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
/// let mut controller = TrackingController::new(
///     Arc::new(AkashaModel::default()), task, 0.1, Box::new(PseudoInverse::default())).unwrap();
/// let target = Isometry3::from_parts(Translation3::new(0.7, 0.1, 0.4), UnitQuaternion::identity());
/// let q = [0.0, 0.0, 0.0, 0.0, 0.5, -0.5];
/// let output = controller.step(&q, None, &target, &target).unwrap();
/// assert_eq!(output.command.len(), 5);
/// assert_eq!(output.error.len(), 3);
/// assert!(output.fallback.is_none());
/// ```
pub struct TrackingController {
    pub(crate) model: Arc<dyn KinematicModel>,
    /// The one tool task of a controller built by [`new`](Self::new).
    pub(crate) task: Option<Task>,
    pub(crate) stack: TaskStack,
    pub(crate) period: f64,
    pub(crate) solver: Box<dyn RedundancySolver>,
    pub(crate) fallback: PseudoInverse,
    pub(crate) objectives: Vec<WeightedObjective>,
    pub(crate) limits: Vec<LimitBlock>,
    #[cfg(feature = "collision")]
    pub(crate) collision: Option<(Arc<CollisionModel>, CollisionData)>,
    pub(crate) data: KinematicsData,
    pub(crate) problem: VelocityProblem,
    pub(crate) objective_velocity: DVector<f64>,
    pub(crate) command: DVector<f64>,
    pub(crate) previous_command: DVector<f64>,
    /// The command before that, `v(k-2)` (jerk limits read it).
    pub(crate) command_before_previous: DVector<f64>,
    /// The acceleration limits a limit publishes ([`Limit::acceleration_limits`]), for the
    /// jerk band's braking; refreshed whenever the limits change.
    pub(crate) acceleration_limits: Option<DVector<f64>>,
    /// Whether any objective or limit reads collision proximities (the step skips the queries
    /// otherwise); refreshed whenever they change.
    pub(crate) proximities_read: bool,
    /// The report of the last step.
    pub(crate) report: SolveReport,
}

impl TrackingController {
    /// A controller for `task` on `model` with period `period` (seconds) and `solver`, with the
    /// model's velocity limits and its position limits over one period (gain 1): the paper's
    /// controller, one task on the tool.
    pub fn new(
        model: Arc<dyn KinematicModel>,
        task: Task,
        period: f64,
        solver: Box<dyn RedundancySolver>,
    ) -> Result<Self, ControlError> {
        let (m, nv) = (task.rows(), model.nv());
        if m > nv {
            return Err(ControlError::TaskTooLarge {
                kind: task.kind().name(),
                rows: m,
                robot: model.name().to_string(),
                inputs: nv,
                names: model.input_names().join(", "),
            });
        }
        let rows: &[usize] = match task.kind() {
            TaskKind::Position => &[0, 1, 2],
            TaskKind::Pose => &[0, 1, 2, 3, 4, 5],
        };
        let tool = FrameTask::new(
            "tool",
            task.kind().name(),
            Frame::Tool,
            rows,
            &task.gains().as_slice()[..m],
            nv,
        );
        let mut controller = Self::with_tasks(
            model,
            vec![StackEntry::new(Box::new(tool), 1)],
            period,
            solver,
        )?;
        controller.task = Some(task);
        Ok(controller)
    }

    /// A controller for a stack of tasks with strict priorities (each [`StackEntry`] has its
    /// level, 1 the highest, and its weight within the level), on `model` with period `period`
    /// and `solver`, with the model's velocity limits, its position limits over one period, its
    /// wheel speed limits when it declares wheels with a `max_speed`, and its acceleration
    /// limits when it declares any ([`KinematicModel::acceleration_limits`]).
    /// Level 1 is solved first; each lower level in the null space of the levels above; the
    /// objectives in the null space of them all.
    pub fn with_tasks(
        model: Arc<dyn KinematicModel>,
        tasks: Vec<StackEntry>,
        period: f64,
        solver: Box<dyn RedundancySolver>,
    ) -> Result<Self, ControlError> {
        if !crate::valid_period(period) {
            return Err(ControlError::InvalidPeriod(period));
        }
        let nv = model.nv();
        let stack = TaskStack::new(tasks, nv)?;
        let mut frames: Vec<usize> = stack.tasks.iter().flat_map(|t| t.task.frames()).collect();
        frames.sort_unstable();
        frames.dedup();
        let mut problem = VelocityProblem::new(stack.rows, nv);
        stack.shape(&mut problem)?;
        let mut controller = TrackingController {
            data: model.new_data_with_frames(&frames)?,
            problem,
            objective_velocity: DVector::zeros(nv),
            command: DVector::zeros(nv),
            previous_command: DVector::zeros(nv),
            command_before_previous: DVector::zeros(nv),
            acceleration_limits: None,
            proximities_read: false,
            report: SolveReport::uncomputed(),
            model,
            task: None,
            stack,
            period,
            solver,
            fallback: PseudoInverse::default(),
            objectives: Vec::new(),
            limits: Vec::new(),
            #[cfg(feature = "collision")]
            collision: None,
        };
        controller.add_limit(Box::new(VelocityLimit))?;
        controller.add_limit(Box::new(PositionLimit::default()))?;
        if let Some(wheels) = WheelSpeedLimit::of_model(controller.model.as_ref()) {
            controller.add_limit(Box::new(wheels))?;
        }
        // The rate bands take their tier after the limits that protect the robot.
        if let Some(limits) = controller.model.acceleration_limits() {
            let limit = AccelerationLimit::new(limits)?;
            controller.add_limit(Box::new(limit))?;
        }
        if let Some(limits) = controller.model.jerk_limits() {
            let limit = JerkLimit::new(limits)?;
            controller.add_limit(Box::new(limit))?;
        }
        Ok(controller)
    }

    /// Gives the controller the collision bodies and obstacles that objectives and limits
    /// reading proximities see. Set it before adding them. When the model has self-collision
    /// pairs, the controller guards them with [`SelfCollisionDamper::guard`] (0.01 m kept, rows
    /// from 0.1 m), which [`set_limit`](Self::set_limit) with another `self-collision` damper
    /// replaces ([`SelfCollisionDamper::disabled`] turns it off).
    #[cfg(feature = "collision")]
    pub fn set_collision_model(&mut self, model: Arc<CollisionModel>) -> Result<(), ControlError> {
        if model.nv() != self.model.nv() {
            return Err(ControlError::InvalidParameter {
                field: "collision model (inputs)",
                value: model.nv() as f64,
                expected: "a collision model of the controller's robot",
            });
        }
        let guard = !model.self_pairs().pairs().is_empty()
            && !self
                .limits
                .iter()
                .any(|l| l.limit.name() == "self-collision");
        let data = CollisionData::new(&model, self.collision_reach());
        self.collision = Some((model.clone(), data));
        // A robot with self-collision pairs is guarded by default, as wheels get their speed
        // limits: `set_limit` with another damper (or a disabled one) replaces the guard.
        if guard {
            self.add_limit(Box::new(SelfCollisionDamper::guard(&model)))?;
        }
        Ok(())
    }

    /// The collision model, if any.
    #[cfg(feature = "collision")]
    pub fn collision_model(&self) -> Option<&Arc<CollisionModel>> {
        self.collision.as_ref().map(|(model, _)| model)
    }

    /// The largest distance any objective or limit reads proximities at.
    #[cfg(feature = "collision")]
    fn collision_reach(&self) -> f64 {
        let objectives = self
            .objectives
            .iter()
            .map(|o| o.objective.collision_reach());
        let limits = self.limits.iter().map(|l| l.limit.collision_reach());
        objectives.chain(limits).flatten().fold(0.0, f64::max)
    }

    /// Makes the collision data look as far as the objectives and limits need, or refuses a
    /// reader of proximities when there is no collision model.
    #[cfg(feature = "collision")]
    fn require_collision(&mut self, who: &str, reach: Option<f64>) -> Result<(), ControlError> {
        let Some(reach) = reach else { return Ok(()) };
        match &mut self.collision {
            None => Err(ControlError::MissingCollisionModel { who: who.into() }),
            Some((model, data)) => {
                if reach > data.reach() {
                    *data = CollisionData::new(model, reach);
                }
                Ok(())
            }
        }
    }

    /// Without the `collision` feature there is never a collision model: a reader of
    /// proximities is refused.
    #[cfg(not(feature = "collision"))]
    fn require_collision(&mut self, who: &str, reach: Option<f64>) -> Result<(), ControlError> {
        match reach {
            None => Ok(()),
            Some(_) => Err(ControlError::MissingCollisionModel { who: who.into() }),
        }
    }

    /// Notes whether anything reads proximities, and lets the data look no farther than the
    /// readers need (a guard replaced by a disabled one leaves no reach behind).
    fn refresh_proximity_readers(&mut self) {
        let objectives = self
            .objectives
            .iter()
            .map(|o| o.objective.collision_reach());
        let limits = self.limits.iter().map(|l| l.limit.collision_reach());
        let reaches: Vec<f64> = objectives.chain(limits).flatten().collect();
        self.proximities_read = !reaches.is_empty();
        #[cfg(feature = "collision")]
        if let Some((model, data)) = &mut self.collision {
            let reach = reaches.iter().copied().fold(0.0, f64::max);
            if reach < data.reach() {
                *data = CollisionData::new(model, reach);
            }
        }
    }

    /// Adds an objective with weight `H_i`.
    pub fn add_objective(
        &mut self,
        weight: f64,
        objective: Box<dyn Objective>,
    ) -> Result<(), ControlError> {
        if !weight.is_finite() {
            return Err(ControlError::InvalidParameter {
                field: "objective weight",
                value: weight,
                expected: "it must be finite",
            });
        }
        self.require_collision(objective.name(), objective.collision_reach())?;
        self.objectives
            .push(WeightedObjective { weight, objective });
        self.refresh_proximity_readers();
        Ok(())
    }

    /// Adds a limit (a box the QP enforces, and/or rows; the closed form reports what it
    /// breaks) after the others of its [`Limit::tier`] and before those of higher tiers, which
    /// give way to it. The problem grows by its `rows()` rows here, once.
    pub fn add_limit(&mut self, limit: Box<dyn Limit>) -> Result<(), ControlError> {
        self.require_collision(limit.name(), limit.collision_reach())?;
        let slot = self
            .limits
            .iter()
            .position(|l| l.limit.tier() > limit.tier())
            .unwrap_or(self.limits.len());
        let block = LimitBlock {
            rows: DMatrix::zeros(limit.rows(), self.model.nv()),
            bounds: DVector::zeros(limit.rows()),
            limit,
        };
        self.limits.insert(slot, block);
        self.resize_rows()
    }

    /// Sizes the problem's rows for the limits, and checks the shape once (a step does not).
    fn resize_rows(&mut self) -> Result<(), ControlError> {
        self.refresh_proximity_readers();
        self.acceleration_limits = self
            .limits
            .iter()
            .find_map(|l| l.limit.acceleration_limits())
            .map(DVector::from_column_slice);
        let total = self.limits.iter().map(|l| l.bounds.len()).sum();
        self.problem.set_constraint_rows(total);
        Ok(self.problem.validate_shape()?)
    }

    /// Sets the input weights `M` of `1/2 (v - v0)^T M (v - v0)` (default ones).
    pub fn set_input_weights(&mut self, weights: &[f64]) -> Result<(), ControlError> {
        if weights.len() != self.model.nv() {
            return Err(ControlError::InvalidParameter {
                field: "input weights (count)",
                value: weights.len() as f64,
                expected: "one weight per input",
            });
        }
        if let Some(i) = weights
            .iter()
            .position(|w| !(*w >= MIN_WEIGHT && w.is_finite()))
        {
            return Err(ControlError::InvalidWeight {
                input: self.model.input_names()[i].clone(),
                value: weights[i],
            });
        }
        self.problem.weights.copy_from_slice(weights);
        Ok(())
    }

    /// Sets the gain `g` in (0, 1] that turns position limits into velocity bounds over one
    /// period: `lo_i = max(-vmax_i, g (qmin_i - q_i) / T0)`, `hi_i` likewise.
    pub fn set_position_limit_gain(&mut self, gain: f64) -> Result<(), ControlError> {
        self.set_limit(Box::new(PositionLimit::new(gain)?))
    }

    /// Sets acceleration limits `|v_i(k) - v_i(k-1)| <= amax_i T0` (one per input; `inf` for
    /// none), for drives that cannot jump. The command before the first step is zero.
    pub fn set_acceleration_limits(&mut self, limits: &[f64]) -> Result<(), ControlError> {
        self.check_one_per_input(limits, "acceleration limits (count)")?;
        self.set_limit(Box::new(AccelerationLimit::new(limits)?))
    }

    /// Sets jerk limits `|v_i(k) - 2 v_i(k-1) + v_i(k-2)| <= jmax_i T0^2` (one per input;
    /// `inf` for none), after the acceleration limits, which they yield to. The commands
    /// before the first step are zero.
    pub fn set_jerk_limits(&mut self, limits: &[f64]) -> Result<(), ControlError> {
        self.check_one_per_input(limits, "jerk limits (count)")?;
        self.set_limit(Box::new(JerkLimit::new(limits)?))
    }

    fn check_one_per_input(&self, limits: &[f64], field: &'static str) -> Result<(), ControlError> {
        if limits.len() == self.model.nv() {
            return Ok(());
        }
        Err(ControlError::InvalidParameter {
            field,
            value: limits.len() as f64,
            expected: "one limit per input",
        })
    }

    /// Replaces the installed limit with the same [`Limit::name`] (e.g. the default
    /// `"position"` limit), keeping its place, or adds it as [`add_limit`](Self::add_limit)
    /// does, by its [`Limit::tier`]: the acceleration and jerk bands give way to the limits that
    /// protect the robot whenever those are added.
    pub fn set_limit(&mut self, limit: Box<dyn Limit>) -> Result<(), ControlError> {
        match self
            .limits
            .iter()
            .position(|l| l.limit.name() == limit.name())
        {
            Some(slot) => {
                self.require_collision(limit.name(), limit.collision_reach())?;
                self.limits[slot] = LimitBlock {
                    rows: DMatrix::zeros(limit.rows(), self.model.nv()),
                    bounds: DVector::zeros(limit.rows()),
                    limit,
                };
                self.resize_rows()
            }
            None => self.add_limit(limit),
        }
    }

    /// Sets the closed form used for the safe fallback command (default damping otherwise).
    pub fn set_fallback(&mut self, fallback: PseudoInverse) {
        self.fallback = fallback;
    }

    /// The robot model.
    pub fn model(&self) -> &Arc<dyn KinematicModel> {
        &self.model
    }

    /// The one tool task of a controller built by [`new`](Self::new); `None` for a stack
    /// built by [`with_tasks`](Self::with_tasks).
    pub fn task(&self) -> Option<&Task> {
        self.task.as_ref()
    }

    /// Number of tasks in the stack.
    pub fn task_count(&self) -> usize {
        self.stack.tasks.len()
    }

    /// Task `i` (in the order given) and its priority.
    pub fn stacked_task(
        &self,
        i: usize,
    ) -> Option<(&dyn nullspace_objectives::tasks::Task, usize)> {
        self.stack
            .tasks
            .get(i)
            .map(|t| (t.task.as_ref(), t.priority))
    }

    /// The error `e = h_d - h` of task `i` (in the order given) at the last step.
    pub fn task_error(&self, i: usize) -> &[f64] {
        let rows = self.stack.rows_of(i);
        &self.stack.errors.as_slice()[rows]
    }

    /// How each task (in the order given) fared in the last step.
    pub fn task_statuses(&self) -> &[TaskStatus] {
        &self.stack.statuses
    }

    /// Task indices ordered by priority (the order of their rows in the problem).
    pub fn tasks_by_priority(&self) -> &[usize] {
        self.stack.by_priority()
    }

    /// The control period `T0`.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The solver's name.
    pub fn solver_name(&self) -> &'static str {
        self.solver.name()
    }

    /// The command `v(k)` of the last step.
    pub fn command(&self) -> &DVector<f64> {
        &self.command
    }

    /// Sets the command history the acceleration and jerk limits read, as if the inputs had
    /// been held at `command` for the last two steps: the velocities a robot measured when the
    /// controller takes over, or zeros to start again from rest (a new controller starts so).
    ///
    /// ```
    /// # use std::sync::Arc;
    /// # use nullspace_control::{Task, TaskKind, TrackingController};
    /// # use nullspace_kinematics::AkashaModel;
    /// # use nullspace_solvers::PseudoInverse;
    /// let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
    /// let mut controller = TrackingController::new(
    ///     Arc::new(AkashaModel::default()), task, 0.1, Box::new(PseudoInverse::default())).unwrap();
    /// controller.set_command_history(&[0.2, 0.0, 0.0, 0.0, 0.0]).unwrap();
    /// assert_eq!(controller.command()[0], 0.2);
    /// ```
    pub fn set_command_history(&mut self, command: &[f64]) -> Result<(), ControlError> {
        if command.len() != self.model.nv() || command.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::InvalidParameter {
                field: "command history",
                value: command.len() as f64,
                expected: "one finite velocity per input",
            });
        }
        self.command.copy_from_slice(command);
        self.previous_command.copy_from_slice(command);
        self.command_before_previous.copy_from_slice(command);
        Ok(())
    }

    /// Kinematics at the last step's `q(k)`.
    pub fn kinematics(&self) -> &KinematicsData {
        &self.data
    }

    /// The solver's report of the last step (of the fallback when the step fell back).
    pub fn last_report(&self) -> &SolveReport {
        &self.report
    }

    /// The velocity problem of the last step (with its bounds).
    pub fn problem(&self) -> &VelocityProblem {
        &self.problem
    }

    /// The proximities of the last step, when there is a collision model.
    #[cfg(feature = "collision")]
    pub fn collision_data(&self) -> Option<&CollisionData> {
        self.collision.as_ref().map(|(_, data)| data)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TaskKind;
    use nullspace_kinematics::AkashaModel;

    #[test]
    fn a_task_with_more_rows_than_inputs_is_refused_by_name() {
        // AKASHA has 5 inputs; a pose task has 6 rows.
        let task = Task::new(TaskKind::Pose, &[0.9]).unwrap();
        let solver = Box::new(PseudoInverse::default());
        let err = TrackingController::new(Arc::new(AkashaModel::default()), task, 0.1, solver)
            .err()
            .unwrap();
        assert!(
            matches!(
                err,
                ControlError::TaskTooLarge {
                    rows: 6,
                    inputs: 5,
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("u, w, q1, q2, q3"), "{err}");
    }

    /// The rate bands give way to the limits that protect the robot whatever the order they
    /// are added in: the box is tightened tier by tier.
    #[test]
    fn limits_are_tightened_tier_by_tier() {
        let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
        let solver = Box::new(PseudoInverse::default());
        let mut controller =
            TrackingController::new(Arc::new(AkashaModel::default()), task, 0.1, solver).unwrap();
        controller.set_jerk_limits(&[50.0; 5]).unwrap();
        controller.set_acceleration_limits(&[5.0; 5]).unwrap();
        controller
            .set_limit(Box::new(PositionLimit::new(0.5).unwrap()))
            .unwrap();
        controller.add_limit(Box::new(VelocityLimit)).unwrap();
        let names: Vec<&str> = controller.limits.iter().map(|l| l.limit.name()).collect();
        assert_eq!(
            names,
            ["velocity", "position", "velocity", "acceleration", "jerk"]
        );
    }

    #[test]
    fn a_bad_weight_names_its_input() {
        let task = Task::new(TaskKind::Position, &[0.9]).unwrap();
        let solver = Box::new(PseudoInverse::default());
        let mut controller =
            TrackingController::new(Arc::new(AkashaModel::default()), task, 0.1, solver).unwrap();
        let err = controller
            .set_input_weights(&[1.0, 1e-320, 1.0, 1.0, 1.0])
            .unwrap_err();
        assert!(
            matches!(err, ControlError::InvalidWeight { ref input, .. } if input == "w"),
            "{err}"
        );
    }
}

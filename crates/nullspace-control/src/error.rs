//! Typed errors of control and simulation.

use nullspace_kinematics::KinematicsError;
use nullspace_objectives::ObjectiveError;
use nullspace_solvers::SolverError;

/// Why a controller, trajectory or simulation could not be built or stepped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// Kinematics rejected a state (wrong size, NaN).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The solver rejected the problem.
    #[error("solver: {0}")]
    Solver(#[from] SolverError),
    /// An objective failed.
    #[error(transparent)]
    Objective(#[from] ObjectiveError),
    /// The control period is outside `[MIN_PERIOD, MAX_PERIOD]` (or not a number).
    #[error(
        "period T0 is {} s; it must lie from {} s to {} s (a control rate from 1 MHz to one step an hour)",
        nullspace_fmt::Number(*.0), nullspace_fmt::Number(crate::MIN_PERIOD), nullspace_fmt::Number(crate::MAX_PERIOD)
    )]
    InvalidPeriod(f64),
    /// The task has more rows than the robot has inputs: it cannot be tracked.
    #[error(
        "a {kind} task has {rows} rows but robot `{robot}` has only {inputs} inputs ({names}): it cannot be tracked"
    )]
    TaskTooLarge {
        /// Task kind.
        kind: &'static str,
        /// Task rows.
        rows: usize,
        /// The robot.
        robot: String,
        /// Its inputs.
        inputs: usize,
        /// Their names.
        names: String,
    },
    /// An input weight is not finite or so small that `1/w` overflows.
    #[error(
        "input weight of `{input}` is {}; it must be finite and at least 2.2e-308 (the smallest normal number), so that 1/w is finite",
        nullspace_fmt::Number(*.value)
    )]
    InvalidWeight {
        /// The input.
        input: String,
        /// The weight.
        value: f64,
    },
    /// A tracking gain is outside (0, 1).
    #[error("task gain {index} is {}; every gain w_i must satisfy 0 < w_i < 1", nullspace_fmt::Number(*.value))]
    InvalidGain {
        /// Which gain.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The number of gains matches neither 1 nor the task rows.
    #[error("the {kind} task has {rows} rows but {found} gains were given (give 1 or {rows})")]
    GainCount {
        /// Task kind.
        kind: &'static str,
        /// Task rows.
        rows: usize,
        /// Gains given.
        found: usize,
    },
    /// A numeric parameter is outside its range.
    #[error("{field} is {}; {expected}", nullspace_fmt::Number(*.value))]
    InvalidParameter {
        /// Field.
        field: &'static str,
        /// Value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
    /// An objective or limit reads collision proximities, and the controller has no collision
    /// model.
    #[error(
        "`{who}` reads collision proximities: give the controller a collision model first (set_collision_model; in a scenario, [[obstacles]])"
    )]
    MissingCollisionModel {
        /// The objective or limit.
        who: String,
    },
    /// A controller needs at least one task.
    #[error("the task stack is empty; give at least one task")]
    EmptyStack,
    /// A task of the stack is unusable (priority, weight, name, size).
    #[error("task `{task}`: {message}")]
    InvalidTask {
        /// Its place in the stack as given (0-based).
        index: usize,
        /// The task.
        task: String,
        /// What is wrong.
        message: String,
    },
    /// A step got a different number of targets than the stack has tasks.
    #[error(
        "the stack has {tasks} tasks but the step got {found} targets (one per task, in the order given)"
    )]
    TargetCount {
        /// Tasks in the stack.
        tasks: usize,
        /// Targets given.
        found: usize,
    },
}

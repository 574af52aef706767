//! The one step context every objective and limit reads.

use nalgebra::{DVector, Isometry3};
use nullspace_kinematics::{Configuration, KinematicModel, KinematicsData};

#[cfg(feature = "collision")]
use crate::{CollisionView, ObjectiveError};

/// What an objective or a limit may read in one control step: the configuration (model, `q`
/// and the kinematics computed at it, tied together), the control period, the task's row
/// count, the command of the previous step, and this step's collision proximities (feature
/// `collision`).
///
/// ```
/// use nalgebra::{DVector, Isometry3};
/// use nullspace_kinematics::{AkashaModel, Configuration, KinematicModel};
/// use nullspace_objectives::{Objective, Posture, StepContext};
/// let model = AkashaModel::default();
/// let q = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
/// let mut data = model.new_data();
/// let config = Configuration::compute(&model, &q, &mut data).unwrap();
/// let previous = DVector::zeros(5);
/// let ctx = StepContext::new(config, 0.1, 3, &previous);
/// let mut posture = Posture::new(&model, &[("q2", 1.22, 1.0)]).unwrap();
/// let mut v0 = DVector::zeros(5);
/// posture.preferred_velocity(&ctx, &mut v0).unwrap();
/// assert!((v0[3] - 0.22).abs() < 1e-12); // inputs u, w, q1, q2, q3
/// ```
#[derive(Clone, Copy)]
pub struct StepContext<'a> {
    config: Configuration<'a>,
    /// Control period `T0` in seconds.
    pub period: f64,
    /// Rows of the task (3: position, 6: pose); the Jacobian's first `task_rows` rows.
    pub task_rows: usize,
    /// The command `v(k-1)` of the previous step (zero before the first).
    pub previous_command: &'a DVector<f64>,
    /// The command `v(k-2)` before it (zero before the second step; `previous_command` in a
    /// context made by [`StepContext::new`], as if the input had been steady).
    pub command_before_previous: &'a DVector<f64>,
    /// The acceleration limits in force (one per input, `inf` for none), which a limit holding
    /// them publishes ([`Limit::acceleration_limits`](crate::Limit::acceleration_limits)), so
    /// that the jerk band brakes within them; `None` where no limit holds any.
    pub acceleration_limits: Option<&'a DVector<f64>>,
    /// The tool pose a sensor measured this step, when it replaces forward kinematics (a
    /// tool task reads it).
    pub measured_tool: Option<Isometry3<f64>>,
    /// This step's collision proximities, when the controller has a collision model.
    #[cfg(feature = "collision")]
    pub collision: Option<CollisionView<'a>>,
}

impl<'a> StepContext<'a> {
    /// A context without collision data.
    pub fn new(
        config: Configuration<'a>,
        period: f64,
        task_rows: usize,
        previous_command: &'a DVector<f64>,
    ) -> Self {
        StepContext {
            config,
            period,
            task_rows,
            previous_command,
            command_before_previous: previous_command,
            acceleration_limits: None,
            measured_tool: None,
            #[cfg(feature = "collision")]
            collision: None,
        }
    }

    /// The same context with the command `v(k-2)` (jerk limits read it).
    pub fn with_command_before_previous(mut self, command: &'a DVector<f64>) -> Self {
        self.command_before_previous = command;
        self
    }

    /// The same context with the acceleration limits in force.
    pub fn with_acceleration_limits(mut self, limits: Option<&'a DVector<f64>>) -> Self {
        self.acceleration_limits = limits;
        self
    }

    /// The same context with this step's collision proximities.
    #[cfg(feature = "collision")]
    pub fn with_collision(mut self, collision: CollisionView<'a>) -> Self {
        self.collision = Some(collision);
        self
    }

    /// The configuration.
    pub fn config(&self) -> &Configuration<'a> {
        &self.config
    }

    /// The robot model.
    pub fn model(&self) -> &'a dyn KinematicModel {
        self.config.model()
    }

    /// The coordinates `q`.
    pub fn q(&self) -> &'a [f64] {
        self.config.q()
    }

    /// Forward kinematics and the tool Jacobian at `q`.
    pub fn data(&self) -> &'a KinematicsData {
        self.config.data()
    }

    /// The collision view, or an error naming `who` when the controller has no collision model.
    #[cfg(feature = "collision")]
    pub fn require_collision(&self, who: &str) -> Result<CollisionView<'a>, ObjectiveError> {
        self.collision.ok_or_else(|| ObjectiveError::Unsupported {
            objective: who.into(),
            message: "it needs a collision model (obstacles), and the controller has none".into(),
        })
    }
}

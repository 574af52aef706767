//! Closed-loop simulation: controller, trajectory and plant stepped together, logged.

use std::time::Instant;

use std::sync::Arc;

use nullspace_objectives::{CollisionScene, Proximity};
use nullspace_solvers::Manipulability;

use crate::log::StepRecord;
use crate::{
    Actuator, ControlError, Plant, PlantKind, SimulationLog, TrackingController, Trajectory,
};

/// A closed-loop run: `duration / T0` control periods from `q0`.
///
/// Step `k` samples `h_d(k T0)` and `h_d((k+1) T0)`, asks the controller for `v(k)` and lets
/// the plant move under it for one period. Row `k` of the log holds the state at step `k` and
/// the input applied from `k` to `k + 1`; the last row is the final state with the command the
/// controller would apply next.
pub struct Simulation {
    controller: TrackingController,
    trajectory: Box<dyn Trajectory>,
    plant: Plant,
    steps: usize,
    manipulability: Manipulability,
    scene: Option<(Arc<CollisionScene>, Vec<Proximity>)>,
}

/// How far the clearance monitor looks (m); farther obstacles read as this distance.
pub const CLEARANCE_HORIZON: f64 = 100.0;

/// The most control steps a simulation runs unless told otherwise: 1,000,000 (about 17 min
/// of simulated time at 1 kHz). Every step is logged in memory (a few hundred bytes per step
/// for a small robot), so the count is checked before anything is allocated.
pub const DEFAULT_MAX_STEPS: usize = 1_000_000;

/// The number of control periods in `duration` seconds at period `period`, checked against
/// `max_steps` before anything is allocated for them.
///
/// ```
/// use nullspace_control::step_count;
/// assert_eq!(step_count(30.0, 0.1, 1_000).unwrap(), 300);
/// assert!(step_count(1e9, 0.1, 1_000_000).is_err());
/// assert!(step_count(30.0, 1e-300, usize::MAX).is_err());
/// ```
pub fn step_count(duration: f64, period: f64, max_steps: usize) -> Result<usize, ControlError> {
    if !(duration >= 0.0 && duration.is_finite()) {
        return Err(ControlError::InvalidDuration(duration));
    }
    if !(period > 0.0 && period.is_finite()) {
        return Err(ControlError::InvalidPeriod(period));
    }
    let steps = (duration / period).round();
    // Compared as floats: a count past usize::MAX (period 1e-300) must not saturate into range.
    if steps > max_steps as f64 || !steps.is_finite() {
        return Err(ControlError::TooManySteps {
            duration,
            period,
            steps,
            max_steps,
        });
    }
    Ok(steps as usize)
}

impl Simulation {
    /// A simulation of `duration` seconds, of at most [`DEFAULT_MAX_STEPS`] control periods.
    pub fn new(
        controller: TrackingController,
        trajectory: Box<dyn Trajectory>,
        plant: PlantKind,
        actuator: Actuator,
        q0: &[f64],
        duration: f64,
    ) -> Result<Self, ControlError> {
        Simulation::with_max_steps(
            controller,
            trajectory,
            plant,
            actuator,
            q0,
            duration,
            DEFAULT_MAX_STEPS,
        )
    }

    /// A simulation of `duration` seconds that may run up to `max_steps` control periods.
    pub fn with_max_steps(
        controller: TrackingController,
        trajectory: Box<dyn Trajectory>,
        plant: PlantKind,
        actuator: Actuator,
        q0: &[f64],
        duration: f64,
        max_steps: usize,
    ) -> Result<Self, ControlError> {
        let steps = step_count(duration, controller.period(), max_steps)?;
        if controller.task().kind() == crate::TaskKind::Pose && !trajectory.has_orientation() {
            return Err(ControlError::MissingOrientation);
        }
        let plant = Plant::new(plant, controller.model().as_ref(), q0, actuator)?;
        Ok(Simulation {
            controller,
            trajectory,
            plant,
            steps,
            manipulability: Manipulability::default(),
            scene: None,
        })
    }

    /// Logs the clearance between the robot bodies and the obstacles of `scene` at every step.
    pub fn monitor_clearance(&mut self, scene: Arc<CollisionScene>) {
        let capacity = scene.pairs();
        self.scene = Some((scene, Vec::with_capacity(capacity)));
    }

    /// Number of control periods.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The controller.
    pub fn controller(&self) -> &TrackingController {
        &self.controller
    }

    /// Runs to the end; `progress(k, steps)` is called after every step.
    pub fn run(
        mut self,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<SimulationLog, ControlError> {
        let model = self.controller.model().clone();
        let period = self.controller.period();
        let mut log = SimulationLog::new(
            model.as_ref(),
            self.controller.task().kind(),
            period,
            self.steps + 1,
        );
        let mut desired_next = self.trajectory.sample(0.0)?;
        for k in 0..=self.steps {
            let t = k as f64 * period;
            let desired_now = desired_next;
            desired_next = self.trajectory.sample((k + 1) as f64 * period)?;
            let measured = self.plant.measured_output().copied();
            let started = Instant::now();
            let outcome = self.controller.step(
                self.plant.state(),
                measured.as_ref(),
                &desired_now,
                &desired_next,
            )?;
            let elapsed_us = started.elapsed().as_secs_f64() * 1e6;
            let actual = measured.unwrap_or(*self.controller.kinematics().tool());
            // A metric of the run, not part of the control step: computed outside its timing.
            let manipulability = self
                .manipulability
                .compute(&self.controller.problem().jacobian);
            let clearance = self.scene.as_mut().and_then(|(scene, scratch)| {
                scene.clearance(
                    self.controller.kinematics(),
                    self.plant.state(),
                    CLEARANCE_HORIZON,
                    scratch,
                )
            });
            let record = StepRecord {
                clearance,
                t,
                actual: &actual,
                desired: &desired_now,
                outcome: &outcome,
                manipulability,
                solve_us: elapsed_us,
            };
            log.push(self.plant.state(), self.controller.command(), &record);
            if k < self.steps {
                self.plant.advance(
                    model.as_ref(),
                    self.controller.kinematics(),
                    self.controller.command(),
                    period,
                )?;
            }
            progress(k, self.steps);
        }
        Ok(log)
    }
}

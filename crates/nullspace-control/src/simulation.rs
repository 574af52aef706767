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

impl Simulation {
    /// A simulation of `duration` seconds.
    pub fn new(
        controller: TrackingController,
        trajectory: Box<dyn Trajectory>,
        plant: PlantKind,
        actuator: Actuator,
        q0: &[f64],
        duration: f64,
    ) -> Result<Self, ControlError> {
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(ControlError::InvalidDuration(duration));
        }
        if controller.task().kind() == crate::TaskKind::Pose && !trajectory.has_orientation() {
            return Err(ControlError::MissingOrientation);
        }
        let plant = Plant::new(plant, controller.model().as_ref(), q0, actuator)?;
        let steps = (duration / controller.period()).round() as usize;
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

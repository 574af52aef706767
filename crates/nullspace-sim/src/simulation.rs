//! Closed-loop simulation: controller, trajectory and plant stepped together, logged.

use std::sync::Arc;
use std::time::Instant;

use nalgebra::{DMatrix, Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use nullspace_kinematics::{Configuration, KinematicModel, KinematicsData};
use nullspace_objectives::tasks::TaskTarget;

use crate::TargetFrame;
use nullspace_objectives::{CollisionData, CollisionModel};
use nullspace_solvers::Manipulability;

use crate::log::{ExtraColumns, StepRecord, TaskColumns};
use crate::{
    Actuator, FaultInjector, Faults, Plant, PlantKind, SimError, SimulationLog, Trajectory,
};
use nullspace_control::{ControlError, TaskKind, TrackingController};

/// A closed-loop run: `duration / T0` control periods from `q0`.
///
/// Step `k` samples `h_d(k T0)` and `h_d((k+1) T0)`, asks the controller for `v(k)` and lets
/// the plant move under it for one period. Row `k` of the log holds the state at step `k` and
/// the input applied from `k` to `k + 1`; the last row is the final state with the command the
/// controller would apply next.
///
/// With [`inject_faults`](Self::inject_faults) the harness stands between plant and
/// controller: the controller gets the measured state, the drives get the delivered command,
/// the plant integrates over a jittered period. The log keeps the motion (what the plant
/// did) in `q`, `h` and `e`, the command in `v`, and the rest in its extra columns.
pub struct Simulation {
    controller: TrackingController,
    /// One per task, in the order given; `None` for a task whose targets are in its config.
    trajectories: Vec<Option<Box<dyn Trajectory>>>,
    /// The frame each task's trajectory is written in, in the order given.
    frames: Vec<TargetFrame>,
    plant: Plant,
    actuator: Actuator,
    steps: usize,
    manipulability: Manipulability,
    scene: Option<(Arc<CollisionModel>, CollisionData, KinematicsData)>,
    faults: Option<FaultHarness>,
}

/// The injector and the buffers for the true state, which the controller no longer computes.
struct FaultHarness {
    injector: FaultInjector,
    truth: KinematicsData,
    truth_jacobian: DMatrix<f64>,
}

/// How far the clearance monitor looks (m); farther obstacles read as this distance.
pub const CLEARANCE_HORIZON: f64 = 100.0;

/// The most control steps a simulation runs unless told otherwise: 1,000,000 (about 17 min
/// of simulated time at 1 kHz). Every step is logged in memory (a few hundred bytes per step
/// for a small robot), so the count is checked before anything is allocated.
pub const DEFAULT_MAX_STEPS: usize = 1_000_000;

/// The most memory a run's log and its `trajectory.csv` may take together: 8 GiB. A run is
/// logged in memory, so [`Simulation::with_tasks`] checks its estimate
/// ([`SimulationLog::memory_estimate`]) against this before anything is allocated.
pub const MAX_LOG_BYTES: u64 = 8 << 30;

/// The number of control periods in `duration` seconds at period `period`, checked against
/// `max_steps` before anything is allocated for them.
///
/// ```
/// use nullspace_sim::step_count;
/// assert_eq!(step_count(30.0, 0.1, 1_000).unwrap(), 300);
/// assert!(step_count(1e9, 0.1, 1_000_000).is_err());
/// assert!(step_count(30.0, 1e-300, usize::MAX).is_err());
/// ```
pub fn step_count(duration: f64, period: f64, max_steps: usize) -> Result<usize, SimError> {
    if !(duration >= 0.0 && duration.is_finite()) {
        return Err(SimError::InvalidDuration(duration));
    }
    if !nullspace_control::valid_period(period) {
        return Err(ControlError::InvalidPeriod(period).into());
    }
    let steps = (duration / period).round();
    // Compared as floats: a count past usize::MAX (period 1e-300) must not saturate into range.
    if steps > max_steps as f64 || !steps.is_finite() {
        return Err(SimError::TooManySteps {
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
    ) -> Result<Self, SimError> {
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
    ) -> Result<Self, SimError> {
        if controller
            .task()
            .is_some_and(|t| t.kind() == TaskKind::Pose)
            && !trajectory.has_orientation()
        {
            return Err(SimError::MissingOrientation);
        }
        Simulation::with_tasks(
            controller,
            vec![Some(trajectory)],
            plant,
            actuator,
            q0,
            duration,
            max_steps,
        )
    }

    /// A simulation of a task stack: `trajectories` holds one trajectory per task of the
    /// controller, in the order the tasks were given (`None` for a task whose targets are in
    /// its config, such as a posture).
    pub fn with_tasks(
        controller: TrackingController,
        trajectories: Vec<Option<Box<dyn Trajectory>>>,
        plant: PlantKind,
        actuator: Actuator,
        q0: &[f64],
        duration: f64,
        max_steps: usize,
    ) -> Result<Self, SimError> {
        if trajectories.len() != controller.task_count() {
            return Err(SimError::WrongLength {
                what: "trajectories (one per task)",
                expected: controller.task_count(),
                found: trajectories.len(),
            });
        }
        let steps = step_count(duration, controller.period(), max_steps)?;
        let model = controller.model();
        let task_rows = (0..controller.task_count())
            .filter_map(|i| controller.stacked_task(i))
            .map(|(task, _)| task.rows())
            .sum();
        let bytes = SimulationLog::memory_estimate(
            model.nq(),
            model.nv(),
            task_rows,
            steps.saturating_add(1),
        );
        if bytes > MAX_LOG_BYTES {
            return Err(SimError::LogTooLarge {
                steps,
                bytes,
                max: MAX_LOG_BYTES,
            });
        }
        let plant = Plant::new(plant, controller.model().as_ref(), q0, actuator)?;
        Ok(Simulation {
            frames: vec![TargetFrame::World; trajectories.len()],
            controller,
            trajectories,
            plant,
            actuator,
            steps,
            manipulability: Manipulability::default(),
            scene: None,
            faults: None,
        })
    }

    /// Sets the frame each task's trajectory is written in (one per task, in the order given;
    /// all [`TargetFrame::World`] by default).
    pub fn set_target_frames(&mut self, frames: Vec<TargetFrame>) -> Result<(), SimError> {
        if frames.len() != self.trajectories.len() {
            return Err(SimError::WrongLength {
                what: "target frames (one per task)",
                expected: self.trajectories.len(),
                found: frames.len(),
            });
        }
        self.frames = frames;
        Ok(())
    }

    /// Injects `faults` into the run (validated against the robot and the period).
    pub fn inject_faults(&mut self, faults: Faults) -> Result<(), SimError> {
        let Some(task) = self.controller.task() else {
            return Err(SimError::Unsupported(
                "faults are injected into runs of the one tool task ([task]), not yet into task stacks",
            ));
        };
        let rows = task.rows();
        let model = self.controller.model().clone();
        let injector =
            FaultInjector::new(faults, model.as_ref(), self.controller.period(), self.steps)?;
        self.plant.set_traction(injector.traction())?;
        self.faults = Some(FaultHarness {
            injector,
            truth: model.new_data(),
            truth_jacobian: DMatrix::zeros(rows, model.nv()),
        });
        Ok(())
    }

    /// Logs the clearance between the robot bodies and the obstacles of `model`, and between
    /// the bodies of its self-collision pairs, at every step.
    ///
    /// The monitor has collision data of its own, looking [`CLEARANCE_HORIZON`] out: the
    /// controller's queries look only as far as its objectives and limits need.
    pub fn monitor_clearance(&mut self, model: Arc<CollisionModel>) {
        let data = CollisionData::new(&model, CLEARANCE_HORIZON);
        let kinematics = self.controller.model().new_data();
        self.scene = Some((model, data, kinematics));
    }

    /// Number of control periods.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The controller.
    pub fn controller(&self) -> &TrackingController {
        &self.controller
    }

    /// The controller and the trajectories (one per task), without running: for tools that
    /// drive the scenario's own controller themselves, such as `nullspace bench`, which times
    /// its steps along a recorded run.
    pub fn into_parts(self) -> (TrackingController, Vec<Option<Box<dyn Trajectory>>>) {
        (self.controller, self.trajectories)
    }

    /// The optional log columns this run keeps.
    fn extra_columns(&self) -> ExtraColumns {
        let lagged = self.actuator.time_constant.is_some_and(|tau| tau > 0.0);
        let faults = self.faults.as_ref().map(|h| h.injector.faults());
        ExtraColumns {
            applied: self.actuator.saturate
                || lagged
                || faults.is_some_and(|f| !f.delivers_exactly()),
            dropped: faults.is_some_and(Faults::drops_cycles),
            measured: faults.is_some_and(|f| !f.measures_exactly()),
            plant_time: faults.is_some_and(|f| f.period_jitter > 0.0),
        }
    }

    /// Runs to the end; `progress(k, steps)` is called after every step.
    pub fn run(self, mut progress: impl FnMut(usize, usize)) -> Result<SimulationLog, SimError> {
        let steps = self.steps;
        self.run_inspecting(|k, _| progress(k, steps))
    }

    /// Runs to the end; `inspect(k, controller)` is called after every step, when the
    /// controller still holds step `k`'s problem (bounds included) and command.
    pub fn run_inspecting(
        self,
        mut inspect: impl FnMut(usize, &TrackingController),
    ) -> Result<SimulationLog, SimError> {
        let extra = self.extra_columns();
        let Simulation {
            mut controller,
            trajectories,
            frames,
            mut plant,
            steps,
            mut manipulability,
            mut scene,
            mut faults,
            ..
        } = self;
        let model = controller.model().clone();
        let period = controller.period();
        // The first level-1 task: its rows come first in the problem.
        let primary = controller.tasks_by_priority()[0];
        let stack = controller.task().is_none();
        let Some((primary_task, _)) = controller.stacked_task(primary) else {
            return Err(SimError::Unsupported("a controller without tasks"));
        };
        let rows = primary_task.rows();
        let axes: Vec<String> = (0..rows)
            .map(|r| primary_task.axis(r).to_string())
            .collect();
        let kind = match controller.task() {
            Some(task) => task.kind(),
            None if axes.iter().any(|a| a.starts_with('r')) => TaskKind::Pose,
            None => TaskKind::Position,
        };
        let settings = faults.as_ref().map(|h| h.injector.faults().clone());
        let mut log = SimulationLog::new(model.as_ref(), kind, period, steps.saturating_add(1))
            .with_extra(extra, settings);
        if stack {
            log = log.with_tasks(task_columns(&controller));
        }
        if let Some((collision, _, _)) = &scene {
            log.self_pairs = self_pair_names(collision, model.as_ref());
        }
        let mut primary_jacobian = DMatrix::zeros(rows, model.nv());
        let mut plant_time = 0.0;
        let sample = |t: f64, out: &mut Vec<Isometry3<f64>>| -> Result<(), SimError> {
            out.clear();
            for trajectory in &trajectories {
                out.push(match trajectory {
                    Some(trajectory) => trajectory.sample(t)?,
                    None => Isometry3::identity(),
                });
            }
            Ok(())
        };
        let base_start = TargetFrame::base_pose(model.as_ref(), plant.state());
        let (mut now, mut next) = (Vec::new(), Vec::new());
        sample(0.0, &mut next)?;
        let mut targets = Vec::with_capacity(trajectories.len());
        for k in 0..=steps {
            let t = k as f64 * period;
            std::mem::swap(&mut now, &mut next);
            sample((k + 1) as f64 * period, &mut next)?;
            // The design plant's own output is its true h; the others are measured by FK.
            let plant_output = plant.measured_output().copied();
            let (seen_q, measured) = match faults.as_mut() {
                None => (plant.state(), plant_output),
                Some(h) => {
                    let measured = h
                        .injector
                        .measure(model.as_ref(), plant.state(), plant_output.as_ref())?
                        .copied();
                    (h.injector.measured_q(), measured)
                }
            };
            let base_now = TargetFrame::base_pose(model.as_ref(), seen_q);
            targets.clear();
            targets.extend(
                now.iter()
                    .zip(&next)
                    .zip(&frames)
                    .map(|((now, next), frame)| TaskTarget {
                        now: frame.for_law(now, &base_start),
                        next: frame.for_law(next, &base_start),
                    }),
            );
            let desired_now = frames[primary].to_world(&now[primary], &base_start, &base_now);
            let started = Instant::now();
            let stepped = controller.step_tasks(seen_q, measured.as_ref(), &targets)?;
            let step_us = started.elapsed().as_secs_f64() * 1e6;
            let (report, fallback) = (*stepped.report, stepped.fallback.is_some());
            let mut error = Vector6::zeros();
            let seen_h = if stack {
                // A stack logs its first level-1 task as h, h_d and e, by its axes.
                for (axis, &e) in axes.iter().zip(controller.task_error(primary)) {
                    if let Some(i) = ["x", "y", "z", "rx", "ry", "rz"]
                        .iter()
                        .position(|a| a == axis)
                    {
                        error[i] = e;
                    }
                }
                let seen = value_from_error(&targets[primary].now, &error);
                match frames[primary] {
                    TargetFrame::Base => base_now * seen,
                    _ => seen,
                }
            } else {
                error
                    .rows_mut(0, rows)
                    .copy_from_slice(controller.task_error(0));
                measured.unwrap_or(*controller.kinematics().tool())
            };
            if stack {
                let errors = (0..controller.task_count())
                    .flat_map(|i| controller.task_error(i).iter().copied());
                let met = controller.task_statuses().iter().map(|s| s.met);
                log.push_tasks(errors, met);
            }
            log.push_measured(seen_q, &seen_h, plant_time);
            // The log holds the motion: with faults it is no longer what the controller saw.
            let (actual, jacobian) = match faults.as_mut() {
                None => {
                    primary_jacobian.copy_from(&controller.problem().jacobian.rows(0, rows));
                    (seen_h, &primary_jacobian)
                }
                Some(h) => {
                    model.compute(plant.state(), &mut h.truth)?;
                    h.truth_jacobian
                        .copy_from(&h.truth.jacobian().rows(0, rows));
                    let actual = plant_output.unwrap_or(*h.truth.tool());
                    if let Some(task) = controller.task() {
                        error = task.error(&desired_now, &actual);
                    }
                    (actual, &h.truth_jacobian)
                }
            };
            // Metrics of the run, not part of the control step: computed outside its timing.
            let manipulability = manipulability.compute(jacobian);
            let (clearance, self_clearance) = match scene.as_mut() {
                None => (None, None),
                Some((collision, data, monitor)) => {
                    let config = Configuration::compute(model.as_ref(), plant.state(), monitor)?;
                    data.update(collision, &config);
                    let own = data.self_clearance(collision);
                    let own = own.map(|c| (c.distance, c.pair.map(|p| p as u32)));
                    (data.clearance(collision), own)
                }
            };
            let record = StepRecord {
                clearance,
                self_clearance,
                t,
                actual: &actual,
                desired: &desired_now,
                report: &report,
                error: &error,
                fallback,
                manipulability,
                step_us,
            };
            log.push(plant.state(), controller.command(), &record);
            let mut dropped = false;
            if k < steps {
                let (command, dt, kinematics) = match faults.as_mut() {
                    None => (controller.command(), period, controller.kinematics()),
                    Some(h) => {
                        let dt = h.injector.integration_step(period);
                        let command = h.injector.deliver(k, controller.command());
                        (command, dt, &h.truth)
                    }
                };
                plant.advance(model.as_ref(), kinematics, command, dt)?;
                plant_time += dt;
                dropped = faults.as_ref().is_some_and(|h| h.injector.dropped());
            }
            log.push_applied(plant.applied().as_slice(), dropped);
            inspect(k, &controller);
        }
        Ok(log)
    }
}

/// The log's columns of every task of the controller's stack, in the order given.
fn task_columns(controller: &TrackingController) -> Vec<TaskColumns> {
    (0..controller.task_count())
        .filter_map(|i| controller.stacked_task(i))
        .map(|(task, priority)| TaskColumns {
            name: task.name().to_string(),
            kind: task.kind().to_string(),
            priority,
            axes: (0..task.rows()).map(|r| task.axis(r).to_string()).collect(),
        })
        .collect()
}

/// The value `h` a task had, from its target `h_d` and error `e = h_d - h`: `p = p_d - e_p`,
/// `R = exp(-e_r) R_d` (the inverse of the law's `e_r = log(R_d R^T)`).
fn value_from_error(desired: &Isometry3<f64>, error: &Vector6<f64>) -> Isometry3<f64> {
    let position = desired.translation.vector - error.fixed_rows::<3>(0);
    let rotation = UnitQuaternion::from_scaled_axis(-Vector3::from(error.fixed_rows::<3>(3)))
        * desired.rotation;
    Isometry3::from_parts(Translation3::from(position), rotation)
}

/// The self-collision pairs of `collision` by the link names of their two bodies.
fn self_pair_names(collision: &CollisionModel, model: &dyn KinematicModel) -> Vec<[String; 2]> {
    let name = |body: usize| {
        let link = collision.bodies()[body].link;
        model
            .link_names()
            .get(link)
            .cloned()
            .unwrap_or_else(|| format!("link {link}"))
    };
    let pairs = collision.self_pairs().pairs();
    pairs.iter().map(|p| [name(p.a), name(p.b)]).collect()
}

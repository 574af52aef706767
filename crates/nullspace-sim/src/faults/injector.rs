//! The per-run state of the faults: generators, the delay line and the drives' held command.

use nalgebra::{DVector, Isometry3};
use nullspace_kinematics::{KinematicModel, KinematicsData};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;

use crate::{Faults, SimError};

/// Separate streams, so that switching one fault on does not reshuffle the draws of another
/// (a study over noise levels keeps the same dropped cycles).
const MEASUREMENT_STREAM: u64 = 0x6d65_6173_7572_6521;
const DROP_STREAM: u64 = 0x6472_6f70_7065_6421;
const JITTER_STREAM: u64 = 0x6a69_7474_6572_2121;

/// Applies [`Faults`] to one run. Everything is allocated in [`FaultInjector::new`]; the
/// per-step calls allocate nothing.
///
/// Each step the harness calls, in order, [`measure`](Self::measure) with the true state,
/// the controller with what it returned, [`deliver`](Self::deliver) with the command, and
/// [`integration_step`](Self::integration_step) for the plant's `dt`.
pub struct FaultInjector {
    faults: Faults,
    measurement: Xoshiro256PlusPlus,
    drops: Xoshiro256PlusPlus,
    jitter: Xoshiro256PlusPlus,
    /// True states of the last `depth` steps, oldest overwritten first.
    history_q: Vec<f64>,
    history_h: Vec<Isometry3<f64>>,
    depth: usize,
    recorded: usize,
    measured_q: Vec<f64>,
    measured_h: Isometry3<f64>,
    data: KinematicsData,
    held: DVector<f64>,
    traction: Vec<f64>,
    dropped: bool,
    dropped_cycles: usize,
}

impl FaultInjector {
    /// Validates `faults` against `model` and `period` and prepares a run of `steps` periods.
    pub fn new(
        faults: Faults,
        model: &dyn KinematicModel,
        period: f64,
        steps: usize,
    ) -> Result<Self, SimError> {
        faults.validate(model, period)?;
        // A delay longer than the run only ever shows the initial state: no need to store more.
        let depth = faults.delay.min(steps) + 1;
        let stream = |salt: u64| Xoshiro256PlusPlus::seed_from_u64(faults.seed ^ salt);
        Ok(FaultInjector {
            measurement: stream(MEASUREMENT_STREAM),
            drops: stream(DROP_STREAM),
            jitter: stream(JITTER_STREAM),
            history_q: vec![0.0; depth * model.nq()],
            history_h: vec![Isometry3::identity(); depth],
            depth,
            recorded: 0,
            measured_q: vec![0.0; model.nq()],
            measured_h: Isometry3::identity(),
            data: model.new_data(),
            held: DVector::zeros(model.nv()),
            traction: faults.traction(model.nv()),
            dropped: false,
            dropped_cycles: 0,
            faults,
        })
    }

    /// The settings.
    pub fn faults(&self) -> &Faults {
        &self.faults
    }

    /// Records the true state of the current step (`output`: the design plant's own output,
    /// `None` for plants measured by forward kinematics) and returns the tool pose the
    /// controller must be given, `None` meaning forward kinematics of
    /// [`measured_q`](Self::measured_q).
    ///
    /// The sensors deliver the state of `delay` steps ago (the initial state before that),
    /// plus independent Gaussian noise on each coordinate and on each axis of `h`. Noise on
    /// `h` adds to whatever `h` the controller would otherwise use, so noise on `q` already
    /// reaches `h` through forward kinematics.
    pub fn measure(
        &mut self,
        model: &dyn KinematicModel,
        q: &[f64],
        output: Option<&Isometry3<f64>>,
    ) -> Result<Option<&Isometry3<f64>>, SimError> {
        let nq = self.measured_q.len();
        if q.len() != nq {
            return Err(SimError::WrongLength {
                what: "measured state q",
                expected: nq,
                found: q.len(),
            });
        }
        let slot = self.recorded % self.depth;
        self.history_q[slot * nq..(slot + 1) * nq].copy_from_slice(q);
        if let Some(h) = output {
            self.history_h[slot] = *h;
        }
        let seen = self.recorded.saturating_sub(self.faults.delay) % self.depth;
        self.recorded += 1;
        self.measured_q
            .copy_from_slice(&self.history_q[seen * nq..(seen + 1) * nq]);
        for (qi, &sigma) in self.measured_q.iter_mut().zip(&self.faults.q_noise) {
            if sigma > 0.0 {
                *qi += sigma * self.measurement.sample::<f64, _>(StandardNormal);
            }
        }
        let h_noise = self.faults.h_noise;
        let noisy_h = h_noise.iter().any(|&s| s > 0.0);
        if output.is_some() {
            self.measured_h = self.history_h[seen];
        } else if noisy_h {
            model.compute(&self.measured_q, &mut self.data)?;
            self.measured_h = *self.data.tool();
        } else {
            return Ok(None);
        }
        for (i, &sigma) in h_noise.iter().enumerate() {
            if sigma > 0.0 {
                self.measured_h.translation.vector[i] +=
                    sigma * self.measurement.sample::<f64, _>(StandardNormal);
            }
        }
        Ok(Some(&self.measured_h))
    }

    /// The coordinates the controller sees at this step (after [`measure`](Self::measure)).
    pub fn measured_q(&self) -> &[f64] {
        &self.measured_q
    }

    /// Decides whether step `k`'s command reaches the drives and returns the command they
    /// act on: `command`, or on a dropped cycle the last one that arrived (zero before any).
    pub fn deliver(&mut self, k: usize, command: &DVector<f64>) -> &DVector<f64> {
        self.dropped = match &self.faults.drop_pattern {
            Some(pattern) => pattern.as_bytes()[k % pattern.len()] == b'x',
            None if self.faults.drop_rate > 0.0 => {
                self.drops.random::<f64>() < self.faults.drop_rate
            }
            None => false,
        };
        if self.dropped {
            self.dropped_cycles += 1;
        } else {
            self.held.copy_from(command);
        }
        &self.held
    }

    /// Whether the last [`deliver`](Self::deliver) dropped its command.
    pub fn dropped(&self) -> bool {
        self.dropped
    }

    /// Cycles dropped so far.
    pub fn dropped_cycles(&self) -> usize {
        self.dropped_cycles
    }

    /// The plant's integration step for this period: `T0 + sigma z`, `z` standard normal,
    /// clamped to `[0, 2 T0]` so that time never runs backwards.
    pub fn integration_step(&mut self, period: f64) -> f64 {
        let sigma = self.faults.period_jitter;
        if sigma > 0.0 {
            let z: f64 = self.jitter.sample(StandardNormal);
            (period + sigma * z).clamp(0.0, 2.0 * period)
        } else {
            period
        }
    }

    /// Fraction of each input that reaches the motion, for [`crate::Plant::set_traction`].
    pub fn traction(&self) -> &[f64] {
        &self.traction
    }
}

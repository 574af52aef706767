//! Faults the offline simulation can inject: the ways a real robot differs from the design
//! model. The controller never sees this module; [`crate::Simulation`] applies it between the
//! plant and the controller (docs/faults.md).
//!
//! * Measurement side: Gaussian noise on `q` (per coordinate) and on `h` (per axis), and a
//!   delay of whole steps: at step `k` the controller sees `q(k - d)` and `h(k - d)`.
//! * Command side: dropped control cycles (the drives hold the last command that reached
//!   them) and wheel slip on unicycle bases (a fixed fraction of `u` and `w` lost at the
//!   ground, after the actuator model).
//! * Timing: period jitter on the plant's integration step; the controller still uses `T0`.
//!
//! Every random draw comes from a seeded generator (one stream per fault kind), so the same
//! [`Faults`] give the same run bit for bit.

mod injector;

pub use injector::FaultInjector;

use nullspace_kinematics::{BaseKind, KinematicModel};
use serde::Serialize;

use crate::SimError;

/// The fault settings of one run; [`Faults::default`] injects nothing.
///
/// ```
/// use nullspace_sim::Faults;
/// use nullspace_kinematics::AkashaModel;
///
/// let faults = Faults { h_noise: [0.002; 3], drop_rate: 0.1, seed: 7, ..Faults::default() };
/// assert!(faults.validate(&AkashaModel::default(), 0.1).is_ok());
/// let bad = Faults { drop_rate: 1.5, ..Faults::default() };
/// let message = bad.validate(&AkashaModel::default(), 0.1).unwrap_err().to_string();
/// assert_eq!(message, "faults.drop_rate is 1.5; it must lie in [0, 1)");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Faults {
    /// Seed of every random draw.
    pub seed: u64,
    /// Standard deviation of the noise on each coordinate of `q` (m or rad, robot order);
    /// empty for none.
    pub q_noise: Vec<f64>,
    /// Standard deviation of the noise on each axis of the tool position `h` (m).
    pub h_noise: [f64; 3],
    /// Measurement delay in whole control periods.
    pub delay: usize,
    /// Probability in [0, 1) that a control cycle's command never reaches the drives.
    pub drop_rate: f64,
    /// A repeating pattern of cycles from step 0: `x` dropped, `.` delivered (instead of a rate).
    pub drop_pattern: Option<String>,
    /// Standard deviation of the plant's integration step around `T0` (s).
    pub period_jitter: f64,
    /// Fractions of the unicycle inputs `u` and `w` lost to wheel slip, each in [0, 1].
    pub slip: Option<[f64; 2]>,
}

impl Default for Faults {
    fn default() -> Self {
        Faults {
            seed: 0,
            q_noise: Vec::new(),
            h_noise: [0.0; 3],
            delay: 0,
            drop_rate: 0.0,
            drop_pattern: None,
            period_jitter: 0.0,
            slip: None,
        }
    }
}

impl Faults {
    /// Checks every field against `model` and the control period `period`; the error names
    /// the field as a scenario writes it (`faults.drop_rate`, `faults.q_noise.psi`).
    pub fn validate(&self, model: &dyn KinematicModel, period: f64) -> Result<(), SimError> {
        let fail = |field: String, message: String| Err(SimError::InvalidFault { field, message });
        if !self.q_noise.is_empty() && self.q_noise.len() != model.nq() {
            return fail(
                "q_noise".into(),
                format!(
                    "has {} entries; give one per coordinate ({})",
                    self.q_noise.len(),
                    model.coordinate_names().join(", ")
                ),
            );
        }
        for (name, &sigma) in model.coordinate_names().iter().zip(&self.q_noise) {
            if !(sigma >= 0.0 && sigma.is_finite()) {
                return fail(
                    format!("q_noise.{name}"),
                    format!(
                        "is {}; a standard deviation must be finite and >= 0",
                        nullspace_fmt::Number(sigma)
                    ),
                );
            }
        }
        for (axis, &sigma) in ["x", "y", "z"].iter().zip(&self.h_noise) {
            if !(sigma >= 0.0 && sigma.is_finite()) {
                return fail(
                    format!("h_noise.{axis}"),
                    format!(
                        "is {} m; a standard deviation must be finite and >= 0",
                        nullspace_fmt::Number(sigma)
                    ),
                );
            }
        }
        if !(self.drop_rate >= 0.0 && self.drop_rate < 1.0) {
            return fail(
                "drop_rate".into(),
                format!(
                    "is {}; it must lie in [0, 1)",
                    nullspace_fmt::Number(self.drop_rate)
                ),
            );
        }
        if let Some(pattern) = &self.drop_pattern {
            if self.drop_rate > 0.0 {
                return fail(
                    "drop_pattern".into(),
                    "is given with a non-zero drop_rate; give one or the other".into(),
                );
            }
            if pattern.is_empty() || pattern.chars().any(|c| c != 'x' && c != '.') {
                return fail(
                    "drop_pattern".into(),
                    format!(
                        "is {pattern:?}; it must be a non-empty string of `x` (dropped) and `.` (delivered)"
                    ),
                );
            }
        }
        if !(self.period_jitter >= 0.0 && self.period_jitter < period) {
            return fail(
                "period_jitter".into(),
                format!(
                    "is {} s; it must be finite, >= 0 and below the period T0 = {} s",
                    nullspace_fmt::Number(self.period_jitter),
                    nullspace_fmt::Number(period)
                ),
            );
        }
        if let Some(slip) = self.slip {
            if model.base_kind() != BaseKind::Unicycle {
                return fail(
                    "slip".into(),
                    format!(
                        "wheel slip is modelled on unicycle bases only; the base of robot `{}` is {}",
                        model.name(),
                        model.base_kind()
                    ),
                );
            }
            for (input, &s) in ["u", "w"].iter().zip(&slip) {
                if !(0.0..=1.0).contains(&s) {
                    return fail(
                        format!("slip.{input}"),
                        format!(
                            "is {}; the fraction lost must lie in [0, 1]",
                            nullspace_fmt::Number(s)
                        ),
                    );
                }
            }
        }
        Ok(())
    }

    /// Whether the controller sees the true state: no noise and no delay.
    pub fn measures_exactly(&self) -> bool {
        self.delay == 0
            && self.q_noise.iter().all(|&s| s == 0.0)
            && self.h_noise.iter().all(|&s| s == 0.0)
    }

    /// Whether any control cycle can be dropped.
    pub fn drops_cycles(&self) -> bool {
        self.drop_rate > 0.0
            || self
                .drop_pattern
                .as_deref()
                .is_some_and(|p| p.contains('x'))
    }

    /// Whether every command reaches the motion unchanged: no drops and no slip.
    pub fn delivers_exactly(&self) -> bool {
        !self.drops_cycles() && self.slip.is_none_or(|s| s == [0.0, 0.0])
    }

    /// The fraction of each input that reaches the motion (1 except slipping wheels).
    pub(crate) fn traction(&self, nv: usize) -> Vec<f64> {
        let mut traction = vec![1.0; nv];
        if let Some([u, w]) = self.slip {
            traction[0] = 1.0 - u;
            traction[1] = 1.0 - w;
        }
        traction
    }
}

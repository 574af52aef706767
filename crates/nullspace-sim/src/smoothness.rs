//! How smooth a run's commands are, per input and for the run (docs/motion.md): what a drive
//! asked to follow them would feel.
//!
//! With `v(k)` an input's command at step `k`, `T0` the period, and `L` the input's velocity
//! limit (the run's largest `|v|` where it has none):
//!
//! - acceleration `|v(k) - v(k-1)| / T0`, from rest (`v(-1) = 0`, as the acceleration limit
//!   takes it);
//! - jerk `|v(k) - 2 v(k-1) + v(k-2)| / T0^2` over the commands sent (`k >= 2`);
//! - a **reversal**: consecutive commands of opposite sign whose difference exceeds `L / 2`;
//! - an **oscillation**: consecutive changes `v(k) - v(k-1)` and `v(k-1) - v(k-2)` of opposite
//!   sign, each larger than `L / 10` (a zigzag at any offset);
//! - **roughness**: `rms(v(k) - 2 v(k-1) + v(k-2)) / (4 max(rms(v - mean v), L / 1000))`, the
//!   share of the command at the highest frequency the period carries: 1 for a zigzag of
//!   alternating sign, `(2 sin(pi f T0))^2 / 4` for a sine of frequency `f`, near 0 for smooth
//!   commands.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::metrics::{real, real_or_null};
use crate::{SimulationLog, root_mean_square};

/// Share of `L` two consecutive commands of opposite sign must differ by to be a reversal.
pub const REVERSAL_SHARE: f64 = 0.5;
/// Share of `L` each of two opposite consecutive changes must exceed to be an oscillation.
pub const OSCILLATION_SHARE: f64 = 0.1;
/// Share of `L` below which a command's spread is too small for its roughness to mean much.
const ROUGHNESS_FLOOR: f64 = 1e-3;

/// The smoothness of one input's commands over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct InputSmoothness {
    /// Largest `|v(k) - v(k-1)| / T0` (m/s^2 or rad/s^2), from rest.
    #[serde(serialize_with = "real")]
    pub max_acceleration: f64,
    /// The input's acceleration limit, `null` when the robot gives none.
    #[serde(serialize_with = "real_or_null")]
    pub acceleration_limit: Option<f64>,
    /// Largest `|v(k) - 2 v(k-1) + v(k-2)| / T0^2` (m/s^3 or rad/s^3).
    #[serde(serialize_with = "real")]
    pub max_jerk: f64,
    /// The input's jerk limit, `null` when the robot gives none.
    #[serde(serialize_with = "real_or_null")]
    pub jerk_limit: Option<f64>,
    /// Root mean square of the jerk.
    #[serde(serialize_with = "real")]
    pub rms_jerk: f64,
    /// Consecutive commands of opposite sign more than half the scale apart.
    pub reversals: usize,
    /// Consecutive changes of opposite sign, each over a tenth of the scale.
    pub oscillations: usize,
    /// Share of the command at the period's highest frequency (0 smooth, 1 a pure zigzag).
    #[serde(serialize_with = "real")]
    pub roughness: f64,
    /// The scale `L`: the velocity limit, or the run's largest `|v|` without one.
    #[serde(serialize_with = "real")]
    pub scale: f64,
}

/// One figure of the run and the input it comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Worst {
    /// The figure (the input's units).
    #[serde(serialize_with = "real")]
    pub value: f64,
    /// The input, `null` for a run without inputs.
    pub input: Option<String>,
}

/// The run's figures: the counts summed over the inputs, the rest the worst input's.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct RunSmoothness {
    /// Reversals over every input.
    pub reversals: usize,
    /// Oscillations over every input.
    pub oscillations: usize,
    /// The input with the most reversals and their count (`null` without any).
    pub most_reversals: Option<(String, usize)>,
    /// The input with the most oscillations and their count (`null` without any).
    pub most_oscillations: Option<(String, usize)>,
    /// The largest acceleration.
    pub max_acceleration: Worst,
    /// The largest acceleration as a share of its limit, over the inputs that have one
    /// (`null` without acceleration limits); above 1 the limit was broken.
    #[serde(serialize_with = "real_or_null")]
    pub max_acceleration_share: Option<f64>,
    /// The largest jerk.
    pub max_jerk: Worst,
    /// The largest jerk as a share of its limit, over the inputs that have one (`null`
    /// without jerk limits); above 1 the limit was broken.
    #[serde(serialize_with = "real_or_null")]
    pub max_jerk_share: Option<f64>,
    /// The largest RMS jerk.
    pub rms_jerk: Worst,
    /// The largest roughness.
    pub roughness: Worst,
}

/// The smoothness of a run: `summary.json`'s `smoothness`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Smoothness {
    /// The run's figures.
    pub worst: RunSmoothness,
    /// Each input by name.
    pub inputs: BTreeMap<String, InputSmoothness>,
}

impl Smoothness {
    /// The smoothness of `log`'s commands, with `velocity_limits` per input (infinite: none).
    pub fn from_log(log: &SimulationLog, velocity_limits: &[f64]) -> Self {
        let rows = log.rows();
        let mut inputs = BTreeMap::new();
        let mut series = Vec::with_capacity(rows);
        for (i, name) in log.input_names.iter().enumerate() {
            series.clear();
            series.extend((0..rows).map(|k| log.v_row(k)[i]));
            let limit = velocity_limits.get(i).copied().unwrap_or(f64::INFINITY);
            let acceleration_limit = log
                .acceleration_limits
                .as_ref()
                .and_then(|a| a.get(i).copied())
                .filter(|a| a.is_finite());
            let mut stats = input_smoothness(&series, log.period, limit, acceleration_limit);
            stats.jerk_limit = log
                .jerk_limits
                .as_ref()
                .and_then(|j| j.get(i).copied())
                .filter(|j| j.is_finite());
            inputs.insert(name.clone(), stats);
        }
        Smoothness {
            worst: run_smoothness(&inputs),
            inputs,
        }
    }
}

/// The scale `L` of commands `v` under `velocity_limit`.
pub fn command_scale(v: &[f64], velocity_limit: f64) -> f64 {
    if velocity_limit.is_finite() {
        velocity_limit
    } else {
        v.iter().map(|x| x.abs()).fold(0.0, f64::max)
    }
}

/// The steps `k` at which `v(k)` reverses `v(k-1)` (opposite signs, more than half the
/// scale apart): what the figures mark.
pub fn reversal_steps(v: &[f64], velocity_limit: f64) -> Vec<usize> {
    let threshold = REVERSAL_SHARE * command_scale(v, velocity_limit);
    (1..v.len())
        .filter(|&k| threshold > 0.0 && is_reversal(v[k - 1], v[k], threshold))
        .collect()
}

fn is_reversal(before: f64, now: f64, threshold: f64) -> bool {
    before * now < 0.0 && (now - before).abs() > threshold
}

fn input_smoothness(
    v: &[f64],
    period: f64,
    velocity_limit: f64,
    acceleration_limit: Option<f64>,
) -> InputSmoothness {
    let scale = command_scale(v, velocity_limit);
    let at = |k: isize| if k < 0 { 0.0 } else { v[k as usize] };
    let max_acceleration = (0..v.len() as isize)
        .map(|k| (at(k) - at(k - 1)).abs() / period)
        .fold(0.0, f64::max);
    let second: Vec<f64> = (2..v.len())
        .map(|k| v[k] - 2.0 * v[k - 1] + v[k - 2])
        .collect();
    let jerk = || second.iter().map(|d| d.abs() / (period * period));
    let (reversal, oscillation) = (REVERSAL_SHARE * scale, OSCILLATION_SHARE * scale);
    let reversals = if scale > 0.0 {
        (1..v.len())
            .filter(|&k| is_reversal(v[k - 1], v[k], reversal))
            .count()
    } else {
        0
    };
    let oscillations = if scale > 0.0 {
        (2..v.len())
            .filter(|&k| {
                let (a, b) = (v[k - 1] - v[k - 2], v[k] - v[k - 1]);
                a * b < 0.0 && a.abs() > oscillation && b.abs() > oscillation
            })
            .count()
    } else {
        0
    };
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    let spread = root_mean_square(v.iter().map(|x| x - mean)).max(ROUGHNESS_FLOOR * scale);
    let roughness = if second.is_empty() || spread <= 0.0 || !spread.is_finite() {
        0.0
    } else {
        root_mean_square(second.iter().copied()) / (4.0 * spread)
    };
    InputSmoothness {
        max_acceleration,
        acceleration_limit,
        max_jerk: jerk().fold(0.0, f64::max),
        jerk_limit: None,
        rms_jerk: root_mean_square(jerk()),
        reversals,
        oscillations,
        roughness,
        scale,
    }
}

fn run_smoothness(inputs: &BTreeMap<String, InputSmoothness>) -> RunSmoothness {
    let worst = |figure: fn(&InputSmoothness) -> f64| {
        let top = inputs
            .iter()
            .max_by(|a, b| figure(a.1).total_cmp(&figure(b.1)));
        Worst {
            value: top.map_or(0.0, |(_, s)| figure(s)),
            input: top.map(|(name, _)| name.clone()),
        }
    };
    let most = |count: fn(&InputSmoothness) -> usize| {
        inputs
            .iter()
            .filter(|(_, s)| count(s) > 0)
            // The first of equal counts, by name.
            .max_by(|a, b| count(a.1).cmp(&count(b.1)).then(b.0.cmp(a.0)))
            .map(|(name, s)| (name.clone(), count(s)))
    };
    RunSmoothness {
        reversals: inputs.values().map(|s| s.reversals).sum(),
        oscillations: inputs.values().map(|s| s.oscillations).sum(),
        most_reversals: most(|s| s.reversals),
        most_oscillations: most(|s| s.oscillations),
        max_acceleration: worst(|s| s.max_acceleration),
        max_acceleration_share: inputs
            .values()
            .filter_map(|s| s.acceleration_limit.map(|a| s.max_acceleration / a))
            .reduce(f64::max),
        max_jerk: worst(|s| s.max_jerk),
        max_jerk_share: inputs
            .values()
            .filter_map(|s| s.jerk_limit.map(|j| s.max_jerk / j))
            .reduce(f64::max),
        rms_jerk: worst(|s| s.rms_jerk),
        roughness: worst(|s| s.roughness),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_zigzag_between_the_limits_reverses_and_oscillates_every_step() {
        let v: Vec<f64> = (0..100)
            .map(|k| if k % 2 == 0 { 2.0 } else { -2.0 })
            .collect();
        let s = input_smoothness(&v, 0.05, 2.175, None);
        assert_eq!(s.reversals, 99);
        assert_eq!(s.oscillations, 98);
        assert!((s.max_acceleration - 4.0 / 0.05).abs() < 1e-9);
        assert!((s.max_jerk - 8.0 / 0.0025).abs() < 1e-6);
        assert!((s.roughness - 1.0).abs() < 0.02, "{}", s.roughness);
        assert_eq!(reversal_steps(&v, 2.175).len(), 99);
    }

    #[test]
    fn a_zigzag_at_an_offset_oscillates_without_reversing() {
        let v: Vec<f64> = (0..50)
            .map(|k| 1.0 + if k % 2 == 0 { 0.2 } else { -0.2 })
            .collect();
        let s = input_smoothness(&v, 0.1, 1.5, None);
        assert_eq!(s.reversals, 0);
        assert_eq!(s.oscillations, 48);
    }

    #[test]
    fn a_slow_sine_is_smooth() {
        let period = 0.05;
        let v: Vec<f64> = (0..400)
            .map(|k| 1.5 * (2.0 * std::f64::consts::PI * 0.2 * k as f64 * period).sin())
            .collect();
        let s = input_smoothness(&v, period, 2.0, Some(10.0));
        assert_eq!((s.reversals, s.oscillations), (0, 0));
        let expected = (2.0 * (std::f64::consts::PI * 0.2 * period).sin()).powi(2) / 4.0;
        assert!(
            (s.roughness - expected).abs() < 1e-2 * expected,
            "{}",
            s.roughness
        );
        // The peak acceleration of a sine: a w, and the start from rest is 0 at sin(0).
        let peak = 1.5 * 2.0 * std::f64::consts::PI * 0.2;
        assert!((s.max_acceleration - peak).abs() < 0.02 * peak);
        assert_eq!(s.acceleration_limit, Some(10.0));
    }

    #[test]
    fn a_sign_change_through_zero_is_not_a_reversal() {
        // Crossing zero by small steps, and a small flip: neither is a reversal.
        let v = [0.3, 0.1, -0.1, -0.3, 0.05, -0.04];
        let s = input_smoothness(&v, 0.1, 1.0, None);
        assert_eq!(s.reversals, 0);
        // The turn at -0.3 (a change of -0.2, then +0.35) is an oscillation; the one at 0.05
        // (+0.35, then -0.09) is under a tenth of the limit.
        assert_eq!(s.oscillations, 1);
    }

    #[test]
    fn without_a_limit_the_scale_is_the_runs_largest_command() {
        let v = [0.0, 0.4, -0.4, 0.4];
        let s = input_smoothness(&v, 0.1, f64::INFINITY, None);
        assert_eq!(s.scale, 0.4);
        assert_eq!(s.reversals, 2);
        let still = input_smoothness(&[0.0; 10], 0.1, f64::INFINITY, None);
        assert_eq!((still.reversals, still.oscillations), (0, 0));
        assert_eq!(still.roughness, 0.0);
    }
}

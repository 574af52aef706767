//! The figures of `summary.json` (docs/design.md section 6), computed from a log.

use std::collections::BTreeMap;

use nullspace_kinematics::Limits;
use serde::Serialize;

pub use crate::acceleration::AccelerationStats;
use crate::acceleration::acceleration_stats;
use crate::{Faults, SimulationLog, Smoothness, euclidean_norm, root_mean_square};
use nullspace_control::TaskKind;

/// Tolerance below which an excursion past a limit is rounding, not a violation.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// Max, root-mean-square and final value of an error norm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Largest value over the run.
    #[serde(serialize_with = "real")]
    pub max: f64,
    /// Root mean square over the run.
    #[serde(serialize_with = "real")]
    pub rms: f64,
    /// Value at the last step.
    #[serde(serialize_with = "real")]
    pub r#final: f64,
    /// Largest value from `settle_time` on (`null` when the run ends before it).
    #[serde(serialize_with = "real_or_null")]
    pub max_after_settling: Option<f64>,
    /// Time (s) by which the designed error decay `w^k` has fallen to 1e-3 (`k = ln 1e-3 / ln w_max`).
    #[serde(serialize_with = "real")]
    pub settle_time: f64,
}

/// Limit violations over a run: samples (step x coordinate or input) beyond a limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitStats {
    /// Samples of a coordinate outside its position limits.
    pub position_violations: usize,
    /// Largest excursion beyond a position limit.
    #[serde(serialize_with = "real")]
    pub max_position_violation: f64,
    /// Samples of an input beyond its velocity limit.
    pub velocity_violations: usize,
    /// Largest excess over a velocity limit.
    #[serde(serialize_with = "real")]
    pub max_velocity_violation: f64,
    /// Position violations per coordinate (only those with any).
    pub position_violations_by_coordinate: BTreeMap<String, usize>,
    /// Velocity violations per input (only those with any).
    pub velocity_violations_by_input: BTreeMap<String, usize>,
}

/// Minimum and mean of a series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MinMean {
    /// Minimum.
    #[serde(serialize_with = "real")]
    pub min: f64,
    /// Mean.
    #[serde(serialize_with = "real")]
    pub mean: f64,
}

/// Median, 99th percentile and maximum of step times.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timing {
    /// Median.
    #[serde(serialize_with = "real")]
    pub median: f64,
    /// 99th percentile (nearest rank).
    #[serde(serialize_with = "real")]
    pub p99: f64,
    /// Maximum.
    #[serde(serialize_with = "real")]
    pub max: f64,
}

/// Minimum clearance between robot and obstacles (`null` without obstacles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Clearance {
    /// Smallest signed distance, metres.
    #[serde(serialize_with = "real_or_null")]
    pub min: Option<f64>,
}

/// Minimum distance between two of the robot's own bodies over the run, and the pair at it
/// (both `null` without self-collision pairs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SelfClearanceStats {
    /// Smallest signed distance, metres.
    #[serde(serialize_with = "real_or_null")]
    pub min: Option<f64>,
    /// The links of the two bodies at that distance.
    pub pair: Option<[String; 2]>,
    /// Samples at which two of the robot's own bodies overlap (a negative self clearance):
    /// violations, as a position past its limit is.
    pub penetrations: usize,
}

/// The metrics of one run, serialised as the body of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Metrics {
    /// Norm of the position error `|h_d - h|` (metres).
    pub tracking_error: ErrorStats,
    /// Norm of the orientation error `|log(R_d R^T)|` (radians), pose tasks only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_error: Option<ErrorStats>,
    /// Limit violations.
    pub limits: LimitStats,
    /// Manipulability of the task rows.
    pub manipulability: MinMean,
    /// Clearance to obstacles.
    pub clearance: Clearance,
    /// Clearance between the robot's own bodies.
    pub self_clearance: SelfClearanceStats,
    /// Control step wall time in microseconds.
    pub solve_time_us: Timing,
    /// Fraction of steps answered by the closed form.
    #[serde(serialize_with = "real")]
    pub closed_form_share: f64,
    /// Steps on which the solver damped a near-singular task.
    pub damped_steps: usize,
    /// Steps on which the solver's answer broke the step's velocity bounds (which combine the
    /// velocity limits and the position limits over one period); the closed form reports
    /// these, it does not clamp.
    pub bound_violation_steps: usize,
    /// Steps on which the command broke a constraint row (a collision damper): the closed form
    /// reports these, the QP enforces them.
    pub row_violation_steps: usize,
    /// Steps on which the solver failed and the safe fallback command was sent.
    pub fallback_steps: usize,
    /// Steps on which the solver left a priority level without a certified optimum (its answer
    /// was used: the levels above it stand).
    pub unsolved_level_steps: usize,
    /// How much the QP relaxed the task because the bounds made it impossible.
    pub task_relaxation: Relaxation,
    /// Whether any coordinate ever left its initial value (a run whose every command was
    /// zero, or whose every step fell back to a stop, did not move).
    pub robot_moved: bool,
    /// The faults injected and what they did (absent without faults).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faults: Option<FaultStats>,
    /// Each task of a stack by name (absent for the one tool task of `[task]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tasks: Option<BTreeMap<String, TaskMetrics>>,
    /// The wheel speeds of a differential-drive base (absent without `[base.wheels]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_speed: Option<WheelSpeedStats>,
    /// The commanded accelerations of each input the robot limits, by input name (absent
    /// when it declares no acceleration limits).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<BTreeMap<String, AccelerationStats>>,
    /// How smooth the commands were: accelerations, jerk, reversals, oscillations.
    pub smoothness: Smoothness,
}

/// The wheel speeds a run commanded.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct WheelSpeedStats {
    /// Largest `|omega|` of either wheel (rad/s).
    #[serde(serialize_with = "real")]
    pub max: f64,
    /// The wheels' `max_speed` (rad/s), null when the robot gives none.
    #[serde(serialize_with = "real_or_null")]
    pub limit: Option<f64>,
    /// Steps on which a wheel went over `max_speed` by more than 1e-9 (relative).
    pub violations: usize,
}

/// The wheel speed statistics of `log`, if its robot has wheels.
fn wheel_speed_stats(log: &SimulationLog) -> Option<WheelSpeedStats> {
    let drive = log.wheels.as_ref()?;
    let speeds: Vec<f64> = (0..log.rows())
        .map(|k| {
            let (left, right) = log.wheel_speeds(drive, k);
            left.abs().max(right.abs())
        })
        .collect();
    let limit = drive.max_speed();
    Some(WheelSpeedStats {
        max: speeds.iter().copied().fold(0.0, f64::max),
        limit,
        violations: limit.map_or(0, |m| {
            speeds.iter().filter(|&&s| s > m * (1.0 + 1e-9)).count()
        }),
    })
}

/// How one task of a stack fared over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct TaskMetrics {
    /// Its priority level (1 highest).
    pub priority: usize,
    /// Its kind.
    pub kind: String,
    /// Norm of its error `|h_d - h|` (its units: m, rad, or a mix for a pose).
    pub error: ErrorStats,
    /// Fraction of steps on which it was met (its rows of `J v = b` held).
    #[serde(serialize_with = "real")]
    pub met_share: f64,
}

/// The faults of a run: their settings and counts.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct FaultStats {
    /// The settings used.
    pub settings: Faults,
    /// Control cycles whose command never reached the drives.
    pub dropped_cycles: usize,
    /// Largest distance between the measured and the true tool position (m).
    #[serde(serialize_with = "real")]
    pub max_measurement_error: f64,
    /// The plant's own clock at the end of the run (s); `steps * T0` without jitter.
    #[serde(serialize_with = "real")]
    pub plant_duration: f64,
    /// Largest `|dt - T0|` of the plant's integration steps (s).
    #[serde(serialize_with = "real")]
    pub max_period_deviation: f64,
}

/// Task relaxation through the QP slack.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Relaxation {
    /// Steps with a slack norm above 1e-6 (task velocity not met).
    pub steps: usize,
    /// Largest slack norm (task-velocity units, m/s for position rows).
    #[serde(serialize_with = "real")]
    pub max_slack: f64,
}

impl Metrics {
    /// Computes the metrics of `log` against `limits`; `gains` are the task gains `w_i`.
    pub fn from_log(log: &SimulationLog, limits: &Limits, max_gain: f64) -> Self {
        let rows = log.rows();
        let settle_steps = ((1e-3f64).ln() / max_gain.ln()).ceil().max(0.0) as usize;
        let settle_time = settle_steps as f64 * log.period;
        let position: Vec<f64> = (0..rows).map(|k| log.position_error(k)).collect();
        let orientation = (log.task == TaskKind::Pose).then(|| {
            (0..rows)
                .map(|k| log.orientation_error(k))
                .collect::<Vec<_>>()
        });
        Metrics {
            tracking_error: error_stats(&position, settle_steps, settle_time),
            orientation_error: orientation.map(|o| error_stats(&o, settle_steps, settle_time)),
            limits: limit_stats(log, limits),
            manipulability: min_mean(&log.manipulability),
            clearance: Clearance {
                min: (!log.clearance.is_empty())
                    .then(|| log.clearance.iter().copied().fold(f64::INFINITY, f64::min)),
            },
            self_clearance: self_clearance(log),
            solve_time_us: timing(&log.solve_us),
            closed_form_share: share(&log.closed_form),
            damped_steps: log.damping.iter().filter(|&&d| d > 0.0).count(),
            bound_violation_steps: log
                .solver_bound_violations
                .iter()
                .filter(|&&n| n > 0)
                .count(),
            row_violation_steps: log.solver_row_violations.iter().filter(|&&n| n > 0).count(),
            fallback_steps: log.fallback.iter().filter(|&&f| f).count(),
            unsolved_level_steps: log.unsolved_levels.iter().filter(|&&u| u > 0).count(),
            task_relaxation: Relaxation {
                steps: log.slack.iter().filter(|&&s| s > 1e-6).count(),
                max_slack: log.slack.iter().copied().fold(0.0, f64::max),
            },
            robot_moved: (1..rows).any(|k| log.q_row(k) != log.q_row(0)),
            faults: log
                .faults
                .as_ref()
                .map(|settings| fault_stats(log, settings)),
            wheel_speed: wheel_speed_stats(log),
            acceleration: acceleration_stats(log),
            smoothness: Smoothness::from_log(log, limits.velocity.as_slice()),
            tasks: (!log.tasks.is_empty()).then(|| {
                log.tasks
                    .iter()
                    .enumerate()
                    .map(|(i, task)| {
                        let norms: Vec<f64> = (0..rows)
                            .map(|k| euclidean_norm(log.task_error(k, i).iter().copied()))
                            .collect();
                        let met: Vec<bool> = (0..rows).map(|k| log.task_met(k, i)).collect();
                        let metrics = TaskMetrics {
                            priority: task.priority,
                            kind: task.kind.clone(),
                            error: error_stats(&norms, settle_steps, settle_time),
                            met_share: share(&met),
                        };
                        (task.name.clone(), metrics)
                    })
                    .collect()
            }),
        }
    }
}

fn fault_stats(log: &SimulationLog, settings: &Faults) -> FaultStats {
    let measurement = log
        .measured_h
        .iter()
        .zip(&log.h)
        .map(|(m, h)| euclidean_norm((0..3).map(|i| m[i] - h[i])))
        .fold(0.0, f64::max);
    let steps = log.rows().saturating_sub(1);
    let clock = &log.plant_time;
    FaultStats {
        settings: settings.clone(),
        dropped_cycles: log.dropped.iter().filter(|&&d| d).count(),
        max_measurement_error: measurement,
        plant_duration: clock.last().copied().unwrap_or(steps as f64 * log.period),
        max_period_deviation: clock
            .windows(2)
            .map(|w| (w[1] - w[0] - log.period).abs())
            .fold(0.0, f64::max),
    }
}

/// A metric as JSON: finite numbers as numbers, and the non-finite ones as the strings
/// `"inf"`, `"-inf"` and `"NaN"`, exactly as the printed summary shows them (JSON has no
/// infinity, and serde_json would silently write `null`).
pub fn real<S: serde::Serializer>(x: &f64, serializer: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        serializer.serialize_f64(*x)
    } else {
        serializer.serialize_str(&x.to_string())
    }
}

/// [`real`] for a metric that may be absent (`null`).
pub fn real_or_null<S: serde::Serializer>(
    x: &Option<f64>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match x {
        Some(x) => real(x, serializer),
        None => serializer.serialize_none(),
    }
}

fn error_stats(values: &[f64], settle_steps: usize, settle_time: f64) -> ErrorStats {
    ErrorStats {
        max: values.iter().copied().fold(0.0, f64::max),
        rms: root_mean_square(values.iter().copied()),
        r#final: values.last().copied().unwrap_or(0.0),
        max_after_settling: (values.len() > settle_steps)
            .then(|| values[settle_steps..].iter().copied().fold(0.0, f64::max)),
        settle_time,
    }
}

fn limit_stats(log: &SimulationLog, limits: &Limits) -> LimitStats {
    let mut stats = LimitStats {
        position_violations: 0,
        max_position_violation: 0.0,
        velocity_violations: 0,
        max_velocity_violation: 0.0,
        position_violations_by_coordinate: BTreeMap::new(),
        velocity_violations_by_input: BTreeMap::new(),
    };
    for k in 0..log.rows() {
        for (i, &qi) in log.q_row(k).iter().enumerate() {
            let excess = (limits.position_lower[i] - qi).max(qi - limits.position_upper[i]);
            if excess > LIMIT_TOLERANCE {
                stats.position_violations += 1;
                stats.max_position_violation = stats.max_position_violation.max(excess);
                *stats
                    .position_violations_by_coordinate
                    .entry(log.coordinate_names[i].clone())
                    .or_default() += 1;
            }
        }
        for (i, &vi) in log.v_row(k).iter().enumerate() {
            let excess = vi.abs() - limits.velocity[i];
            if excess > LIMIT_TOLERANCE {
                stats.velocity_violations += 1;
                stats.max_velocity_violation = stats.max_velocity_violation.max(excess);
                *stats
                    .velocity_violations_by_input
                    .entry(log.input_names[i].clone())
                    .or_default() += 1;
            }
        }
    }
    stats
}

fn min_mean(values: &[f64]) -> MinMean {
    MinMean {
        min: values.iter().copied().fold(f64::INFINITY, f64::min),
        mean: values.iter().sum::<f64>() / values.len().max(1) as f64,
    }
}

fn timing(values: &[f64]) -> Timing {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = |p: f64| {
        sorted
            .get(((p * sorted.len() as f64).ceil() as usize).saturating_sub(1))
            .copied()
            .unwrap_or(0.0)
    };
    Timing {
        median: rank(0.5),
        p99: rank(0.99),
        max: sorted.last().copied().unwrap_or(0.0),
    }
}

fn share(flags: &[bool]) -> f64 {
    flags.iter().filter(|&&f| f).count() as f64 / flags.len().max(1) as f64
}

fn self_clearance(log: &SimulationLog) -> SelfClearanceStats {
    let closest = log
        .self_clearance
        .iter()
        .copied()
        .min_by(|a, b| a.0.total_cmp(&b.0));
    SelfClearanceStats {
        penetrations: log.self_clearance.iter().filter(|(d, _)| *d < 0.0).count(),
        min: closest.map(|(d, _)| d),
        pair: closest
            .and_then(|(_, pair)| log.self_pairs.get(pair? as usize))
            .cloned(),
    }
}

//! How hard a run accelerated the inputs the robot limits: `|v_i(k) - v_i(k-1)| / T0`.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::SimulationLog;
use crate::metrics::real;

/// The commanded acceleration of one input over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct AccelerationStats {
    /// Largest `|v(k) - v(k-1)| / T0` (m/s^2 or rad/s^2), the command before the first step
    /// being zero, as the acceleration limit takes it.
    #[serde(serialize_with = "real")]
    pub max: f64,
    /// The robot's limit (m/s^2 or rad/s^2).
    #[serde(serialize_with = "real")]
    pub limit: f64,
    /// Steps on which the command changed faster than the limit by more than 1e-9 (relative).
    pub violations: usize,
}

/// The acceleration statistics of each input `log`'s robot limits, by input name.
pub(crate) fn acceleration_stats(
    log: &SimulationLog,
) -> Option<BTreeMap<String, AccelerationStats>> {
    let limits = log.acceleration_limits.as_ref()?;
    let nv = log.input_names.len();
    let rows = log.v.len() / nv.max(1);
    let stats = limits
        .iter()
        .enumerate()
        .filter(|(_, limit)| limit.is_finite())
        .map(|(i, &limit)| {
            let rates: Vec<f64> = (0..rows)
                .map(|k| {
                    let before = if k == 0 { 0.0 } else { log.v[(k - 1) * nv + i] };
                    (log.v[k * nv + i] - before).abs() / log.period
                })
                .collect();
            let stats = AccelerationStats {
                max: rates.iter().copied().fold(0.0, f64::max),
                limit,
                violations: rates.iter().filter(|&&a| a > limit * (1.0 + 1e-9)).count(),
            };
            (log.input_names[i].clone(), stats)
        })
        .collect();
    Some(stats)
}

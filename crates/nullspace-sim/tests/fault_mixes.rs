//! Under any mix of faults, from none to severe, experiment 1 with the QP produces no NaN and
//! never a command outside the step's bounds.

mod support;

use nullspace_sim::{Faults, PlantKind};
use nullspace_solvers::ClarabelQp;
use proptest::prelude::*;
use support::experiment1;

/// Exact arithmetic on a clamped answer; the margin only absorbs the fallback's scaling.
const BOUND_TOLERANCE: f64 = 1e-9;

fn fault_mix() -> impl Strategy<Value = Faults> {
    (
        any::<u64>(),
        prop::array::uniform6(0.0..0.05f64),
        prop::array::uniform3(0.0..0.05f64),
        0usize..6,
        0.0..0.9f64,
        prop::option::of("[x.]{1,6}"),
        0.0..0.09f64,
        prop::array::uniform2(0.0..=1.0f64),
    )
        .prop_map(
            |(seed, q_noise, h_noise, delay, rate, pattern, jitter, slip)| Faults {
                seed,
                q_noise: q_noise.to_vec(),
                h_noise,
                delay,
                // A pattern replaces the rate (both at once is refused).
                drop_rate: if pattern.is_some() { 0.0 } else { rate },
                drop_pattern: pattern,
                period_jitter: jitter,
                slip: Some(slip),
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn no_nan_and_no_command_outside_its_bounds(faults in fault_mix(), design in any::<bool>()) {
        let plant = if design { PlantKind::Design } else { PlantKind::Exact };
        let mut simulation = experiment1(Box::new(ClarabelQp::default()), plant, 3.0);
        simulation.inject_faults(faults).unwrap();
        let mut worst: f64 = 0.0;
        let log = simulation
            .run_inspecting(|k, controller| {
                let problem = controller.problem();
                for (i, &v) in controller.command().iter().enumerate() {
                    assert!(v.is_finite(), "step {k}: v[{i}] = {v}");
                    worst = worst
                        .max(problem.lower[i] - v)
                        .max(v - problem.upper[i]);
                }
            })
            .unwrap();
        prop_assert!(worst <= BOUND_TOLERANCE, "a command left its bounds by {worst:e}");
        let series = log
            .q
            .iter()
            .chain(&log.v)
            .chain(log.h.as_flattened())
            .chain(log.error.as_flattened())
            .chain(&log.manipulability)
            .chain(&log.slack)
            .chain(&log.applied)
            .chain(&log.measured_q)
            .chain(log.measured_h.as_flattened())
            .chain(&log.plant_time);
        for x in series {
            prop_assert!(x.is_finite(), "a logged value is {x}");
        }
    }
}

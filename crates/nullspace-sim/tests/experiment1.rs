//! The paper's experiment 1 on AKASHA: the stability result e(k+1) = W e(k) under the design
//! plant, and convergence of the honest (exact) plant as T0 shrinks.

mod support;

use std::sync::Arc;

use nullspace_kinematics::{AkashaModel, KinematicModel, Robot};
use nullspace_sim::{PlantKind, SimulationLog};
use nullspace_solvers::PseudoInverse;

fn experiment1(
    model: Arc<dyn KinematicModel>,
    plant: PlantKind,
    period: f64,
    gain: f64,
    duration: f64,
) -> SimulationLog {
    let solver = Box::new(PseudoInverse::default());
    support::experiment1_on(model, solver, plant, period, gain, duration)
        .run(|_, _| {})
        .unwrap()
}

#[test]
fn design_plant_error_obeys_e_next_equals_w_e() {
    for model in [
        Arc::new(AkashaModel::default()) as Arc<dyn KinematicModel>,
        Arc::new(
            Robot::from_manifest(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../robots/akasha/robot.toml"
            ))
            .unwrap(),
        ),
    ] {
        let w = 0.9;
        let log = experiment1(model, PlantKind::Design, 0.1, w, 30.0);
        assert_eq!(log.rows(), 301);
        assert!(
            log.position_error(0) > 0.1,
            "experiment 1 starts far from the path"
        );
        for k in 0..log.rows() - 1 {
            for axis in 0..3 {
                let predicted = w * log.error[k][axis];
                let residual = (log.error[k + 1][axis] - predicted).abs();
                assert!(
                    residual < 1e-12,
                    "step {k} axis {axis}: e(k+1) - W e(k) = {residual:e}"
                );
            }
        }
        assert!(
            log.damping.iter().all(|&d| d == 0.0),
            "no damping on experiment 1"
        );
    }
}

#[test]
fn exact_plant_tracks_within_a_centimetre_and_improves_with_smaller_period() {
    // Same continuous decay rate for every period: w(T0) = 0.9^(T0 / 0.1).
    let mut previous = f64::INFINITY;
    for period in [0.1, 0.05, 0.025] {
        let gain = 0.9f64.powf(period / 0.1);
        let log = experiment1(
            Arc::new(AkashaModel::default()),
            PlantKind::Exact,
            period,
            gain,
            30.0,
        );
        let after_10s = (0..log.rows())
            .filter(|&k| log.time[k] >= 10.0 - 1e-9)
            .map(|k| log.position_error(k))
            .fold(0.0, f64::max);
        assert!(
            after_10s < 0.01,
            "T0 = {period}: error after 10 s is {after_10s} m"
        );
        assert!(
            after_10s < 0.75 * previous,
            "T0 = {period}: {after_10s} m did not shrink from {previous} m"
        );
        previous = after_10s;
    }
}

#[test]
fn euler_plant_matches_design_plant_positions_to_first_order() {
    let design = experiment1(
        Arc::new(AkashaModel::default()),
        PlantKind::Design,
        0.01,
        0.99,
        2.0,
    );
    let euler = experiment1(
        Arc::new(AkashaModel::default()),
        PlantKind::Euler,
        0.01,
        0.99,
        2.0,
    );
    let last = design.rows() - 1;
    let gap: f64 = (0..3)
        .map(|i| (design.h[last][i] - euler.h[last][i]).abs())
        .fold(0.0, f64::max);
    assert!(
        gap < 0.01,
        "design and Euler plants drift apart by {gap} m in 2 s at T0 = 0.01"
    );
}

//! A reused QP keeps solving for a million problems with a deployment's wall-clock limit.
//!
//! Clarabel 0.11 keeps counting its post-processing time across the solves of a reused
//! solver and compares the sum with `time_limit`: at the 20 ms limit we once defaulted to, every
//! solve after some 150k-270k returned `MaxTime` with no iteration and the controller silently
//! sent its fallback. `ClarabelQp` restarts that clock before each solve; this check proves it
//! on problems of AKASHA's shape (3 task rows, 5 inputs, velocity limits active), new numbers
//! every solve.
//!
//! A million Clarabel solves take about half a minute in release and far too long in debug,
//! so the test is ignored by `cargo test` and run by `.ci/run`:
//! `cargo test --release -p nullspace-solvers --test qp_endurance -- --ignored`.

use nalgebra::DVector;
use nullspace_solvers::{ClarabelQp, QpSettings, RedundancySolver, VelocityProblem};

const SOLVES: usize = 1_000_000;

#[test]
#[ignore = "a million Clarabel solves: run in release (see the module docs)"]
fn a_reused_qp_solves_a_million_times_within_its_time_limit() {
    // Fast path off: Clarabel answers every solve. 50 ms is over a thousand times a solve, so
    // only a drifting clock can reach it; without the restart it is reached near 670k solves.
    let settings = QpSettings::default()
        .with_fast_path(false)
        .with_time_limit(0.05);
    let mut solver = ClarabelQp::new(settings);
    let mut problem = VelocityProblem::new(3, 5);
    problem
        .lower
        .copy_from(&DVector::from_row_slice(&[-0.6, -1.5, -1.5, -1.5, -1.5]));
    problem.upper.copy_from(&-problem.lower.clone());
    let mut v = DVector::zeros(5);
    let mut failures = Vec::new();
    for k in 0..SOLVES {
        let phase = (k % 997) as f64 * 0.01;
        for (i, x) in problem.jacobian.iter_mut().enumerate() {
            *x = (0.7 * i as f64 + phase).sin();
        }
        for (i, b) in problem.task_velocity.iter_mut().enumerate() {
            // Far enough that the unbounded answer breaks the limits.
            *b = 3.0 * (phase + i as f64).cos();
        }
        problem.preferred[3] = 0.5 * phase.sin();
        match solver.solve(&problem, &mut v) {
            Ok(report) if report.iterations > 0 => {}
            outcome => failures.push((k, format!("{outcome:?}"))),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {SOLVES} solves failed; the first: {:?}",
        failures.len(),
        &failures[..failures.len().min(5)]
    );
}

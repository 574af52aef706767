//! Properties of the active-set hierarchy (`ActiveSetQp` with priority levels): strictness to
//! the band, warm starts along a control loop, typed infeasibility of a hard level 1.

use nalgebra::DVector;
use nullspace_solvers::{
    ActiveSetQp, ClarabelQp, QpFailure, QpFormulation, QpSettings, RedundancySolver, SolverError,
    VelocityProblem,
};

mod levels_support;

use levels_support::{Rng, Verdict, lexicographic, polished, random_problem};

/// The problem with its last level removed.
fn without_last_level(p: &VelocityProblem) -> VelocityProblem {
    let count = p.level_count();
    let keep = p.level_rows(count - 2).end;
    let mut q = p.clone();
    q.jacobian = p.jacobian.rows(0, keep).into_owned();
    q.task_velocity = p.task_velocity.rows(0, keep).into_owned();
    q.task_weights = p.task_weights.rows(0, keep).into_owned();
    let levels: Vec<usize> = (0..count - 1).map(|k| p.level_rows(k).len()).collect();
    q.set_levels(&levels).unwrap();
    q
}

/// Strictness: the last level moves no task row above it by more than the band. Each level's
/// answer keeps the slack of every row above within `BAND (1 + |b_r|)` (BAND = 1e-7) of the
/// slack it reached at its own level, and the solver is deterministic, so the problem without
/// its last level reaches the same slacks: a row's `J_r v` differs between the two answers by
/// at most twice the band (once for each answer, rows above the second-last level), plus the
/// certificate's tolerance. When the polish replaced an answer (it removes the `O(1/rho)`
/// slack bias: up to about 5e-5 on these problems, whose weights span 0.2-5), the bound is
/// that bias, 1e-4.
#[test]
fn lower_levels_move_higher_ones_by_at_most_the_band() {
    let mut rng = Rng(21);
    let settings = QpSettings::default()
        .with_formulation(QpFormulation::Penalised)
        .with_fast_path(false);
    let (mut unpolished, mut worst_band_ratio, mut worst_polished) = (0, 0.0f64, 0.0f64);
    for index in 0..600 {
        let settings = settings.with_hard(index % 2 == 1);
        let p = random_problem(&mut rng);
        if p.level_count() < 2 {
            continue;
        }
        let q = without_last_level(&p);
        let mut solver = ActiveSetQp::new(settings);
        let (mut v, mut w) = (DVector::zeros(p.inputs()), DVector::zeros(p.inputs()));
        let (Ok(full), Ok(truncated)) = (solver.solve(&p, &mut v), solver.solve(&q, &mut w)) else {
            continue;
        };
        let both_unpolished = !polished(&full) && !polished(&truncated);
        for r in 0..q.task_rows() {
            let jv: f64 = (0..v.len()).map(|j| p.jacobian[(r, j)] * v[j]).sum();
            let jw: f64 = (0..w.len()).map(|j| p.jacobian[(r, j)] * w[j]).sum();
            let change = (jv - jw).abs();
            let band = 1e-7 * (1.0 + p.task_velocity[r].abs());
            if both_unpolished {
                let scale = 1.0
                    + (0..v.len())
                        .map(|j| (p.jacobian[(r, j)] * v[j]).abs())
                        .sum::<f64>();
                assert!(
                    change <= 2.0 * band + 1e-8 * scale,
                    "problem {index}, row {r}: moved by {change:e}, band {band:e}"
                );
                worst_band_ratio = worst_band_ratio.max(change / band);
            } else {
                assert!(
                    change <= 1e-4,
                    "problem {index}, row {r}: moved by {change:e}"
                );
                worst_polished = worst_polished.max(change);
            }
        }
        unpolished += usize::from(both_unpolished);
    }
    println!(
        "unpolished pairs {unpolished}: worst change {worst_band_ratio:.3} bands; polished: {worst_polished:e}"
    );
    assert!(unpolished > 50, "too few unpolished pairs: {unpolished}");
}

/// A control loop's sequence of a 3-level stack: nearly identical problems, the same bounds
/// active. Each level's warm start (its active set of the previous step) keeps the iterations
/// low, and the answers are those of cold starts.
#[test]
fn warm_started_hierarchy_matches_cold_starts() {
    let mut rng = Rng(31);
    let n = 9;
    let mut base = VelocityProblem::new(6, n);
    for value in base.jacobian.iter_mut() {
        *value = rng.uniform(-1.0, 1.0);
    }
    for value in base.task_velocity.iter_mut() {
        *value = rng.uniform(-0.5, 0.5);
    }
    base.lower.fill(-0.25);
    base.upper.fill(0.25);
    base.set_levels(&[3, 2, 1]).unwrap();
    let settings = QpSettings::default()
        .with_formulation(QpFormulation::Penalised)
        .with_fast_path(false);
    let mut warm = ActiveSetQp::new(settings);
    let mut clarabel = ClarabelQp::new(settings);
    let (mut v, mut w, mut cold_v) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
    let (mut warm_iterations, mut cold_iterations) = (0, 0);
    for step in 0..100 {
        let mut p = base.clone();
        let phase = step as f64 * 0.01;
        p.task_velocity
            .iter_mut()
            .enumerate()
            .for_each(|(i, b)| *b += 0.01 * (phase + i as f64).sin());
        let report = warm.solve(&p, &mut v).unwrap();
        assert!(!report.closed_form && report.bound_violations == 0);
        warm_iterations += report.iterations;
        cold_iterations += ActiveSetQp::new(settings)
            .solve(&p, &mut cold_v)
            .unwrap()
            .iterations;
        clarabel.solve(&p, &mut w).unwrap();
        assert!(
            (&v - &cold_v).amax() < 1e-10,
            "step {step}: warm differs from cold"
        );
        let gap = (&v - &w).amax() / (1.0 + w.amax());
        assert!(
            gap < 1e-6 || lexicographic(&p, &v, &w, 1e-6) == Verdict::Better,
            "step {step}: differs from Clarabel by {gap:e}"
        );
    }
    println!("iterations over 100 steps: warm {warm_iterations}, cold {cold_iterations}");
    assert!(warm_iterations < cold_iterations);
}

/// A hard level 1 that the bounds forbid is a typed infeasibility for both hierarchies; with
/// slack it is met as well as the bounds allow, and level 2 keeps it.
#[test]
fn a_hard_level_one_beyond_the_bounds_is_infeasible() {
    let mut p = VelocityProblem::new(2, 3);
    // Level 1: v0 + v1 = 2 (at most 1 within the bounds); level 2: v2 = 0.1.
    p.jacobian.copy_from_slice(&[1.0, 0.0, 1.0, 0.0, 0.0, 1.0]); // column-major
    p.task_velocity.copy_from_slice(&[2.0, 0.1]);
    p.upper.fill(0.5);
    p.lower.fill(-0.5);
    p.set_levels(&[1, 1]).unwrap();
    let hard = QpSettings::default()
        .with_formulation(QpFormulation::Penalised)
        .with_hard(true);
    let mut v = DVector::zeros(3);
    for solver in [
        &mut ActiveSetQp::new(hard) as &mut dyn RedundancySolver,
        &mut ClarabelQp::new(hard),
    ] {
        let error = solver.solve(&p, &mut v).unwrap_err();
        assert!(
            matches!(
                error,
                SolverError::QpFailed {
                    status: QpFailure::PrimalInfeasible,
                    ..
                }
            ),
            "{}: {error:?}",
            solver.name()
        );
    }
    let report = ActiveSetQp::new(QpSettings::default().with_formulation(QpFormulation::Penalised))
        .solve(&p, &mut v)
        .unwrap();
    assert!(
        (v[0] - 0.5).abs() < 1e-12 && (v[1] - 0.5).abs() < 1e-12,
        "{v}"
    );
    assert!(!report.levels[0].met && report.levels[1].met, "{report:?}");
}

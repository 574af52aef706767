//! The Clarabel QP certified against the closed form, and its behaviour at active bounds, with
//! impossible tasks and when Clarabel fails.

use nalgebra::{DMatrix, DVector};
use nullspace_solvers::{
    ActiveSetQp, ClarabelQp, PseudoInverse, QpFailure, QpFormulation, QpSettings, RedundancySolver,
    SolveStatus, SolverError, VelocityProblem,
};
use proptest::prelude::*;

fn random_problem(m: usize, n: usize, values: &[f64]) -> VelocityProblem {
    let mut it = values.iter().copied().cycle();
    let mut p = VelocityProblem::new(m, n);
    p.jacobian = DMatrix::from_fn(m, n, |i, j| {
        it.next().unwrap() + if i == j { 1.5 } else { 0.0 }
    });
    p.task_velocity = DVector::from_fn(m, |_, _| it.next().unwrap());
    p.preferred = DVector::from_fn(n, |_, _| it.next().unwrap());
    p.weights = DVector::from_fn(n, |_, _| 0.5 + it.next().unwrap().abs());
    p
}

fn forced() -> ClarabelQp {
    ClarabelQp::new(QpSettings::default().with_fast_path(false))
}

fn cost(p: &VelocityProblem, v: &DVector<f64>) -> f64 {
    let d = v - &p.preferred;
    0.5 * d.component_mul(&p.weights).dot(&d)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn equals_the_closed_form_when_bounds_are_inactive(
        m in 1usize..=6, extra in 1usize..=3, values in prop::collection::vec(-1.0..1.0f64, 97),
    ) {
        let mut p = random_problem(m, m + extra, &values);
        let mut closed = DVector::zeros(p.inputs());
        let closed_report = PseudoInverse::default().solve(&p, &mut closed).unwrap();
        // Near a singularity the closed form is damped and no longer the QP optimum.
        prop_assume!(closed_report.status == SolveStatus::Solved);
        // Finite bounds well outside the answer: present in the QP, but inactive.
        let wide = closed.amax() * 10.0 + 1.0;
        p.lower.fill(-wide);
        p.upper.fill(wide);
        for (mut solver, expect_closed_form) in [(ClarabelQp::default(), true), (forced(), false)] {
            let mut v = DVector::zeros(p.inputs());
            let report = solver.solve(&p, &mut v).unwrap();
            prop_assert_eq!(report.closed_form, expect_closed_form);
            let gap = (&v - &closed).amax();
            prop_assert!(gap < 1e-6 * (1.0 + closed.amax()), "QP differs from closed form by {gap:e}");
        }
    }

    #[test]
    fn active_bounds_hold_and_the_answer_is_optimal(
        m in 1usize..=3, extra in 2usize..=4, values in prop::collection::vec(-1.0..1.0f64, 97),
        z in prop::collection::vec(-1.0..1.0f64, 8),
    ) {
        let mut p = random_problem(m, m + extra, &values);
        let n = p.inputs();
        let mut closed = DVector::zeros(n);
        PseudoInverse::default().solve(&p, &mut closed).unwrap();
        // Cut the box through the closed form so that some bounds bind.
        let limit = 0.6 * closed.amax();
        p.lower.fill(-limit);
        p.upper.fill(limit);
        let mut solver = ClarabelQp::default();
        let mut v = DVector::zeros(n);
        let report = solver.solve(&p, &mut v).unwrap();
        prop_assert!(!report.closed_form);
        prop_assert_eq!(report.bound_violations, 0);
        prop_assert!(v.iter().all(|x| x.abs() <= limit));
        if report.slack_norm < 1e-9 {
            // Task met: no feasible move along the null space of J lowers the cost.
            let j = &p.jacobian;
            let projector = DMatrix::identity(n, n) - j.transpose() * (j * j.transpose()).try_inverse().unwrap() * j;
            let direction = projector * DVector::from_iterator(n, z.iter().copied().cycle().take(n));
            for step in [1e-3, 1e-2, 1e-1] {
                let other = &v + &direction * step;
                if other.iter().all(|x| x.abs() <= limit) {
                    prop_assert!(cost(&p, &other) >= cost(&p, &v) - 1e-6, "a feasible point is cheaper");
                }
            }
        }
    }
}

#[test]
fn impossible_task_relaxes_through_the_slack() {
    let mut p = VelocityProblem::new(1, 2);
    p.jacobian.copy_from_slice(&[1.0, 1.0]);
    p.task_velocity[0] = 3.0;
    p.lower.fill(-1.0);
    p.upper.fill(1.0);
    let mut v = DVector::zeros(2);
    let report = ClarabelQp::default().solve(&p, &mut v).unwrap();
    assert!(
        (v[0] - 1.0).abs() < 1e-6 && (v[1] - 1.0).abs() < 1e-6,
        "{v}"
    );
    assert!(
        (report.slack_norm - 1.0).abs() < 1e-4,
        "slack {}",
        report.slack_norm
    );
    assert!((report.residual_norm - 1.0).abs() < 1e-4);
}

#[test]
fn hard_mode_reports_infeasibility() {
    let mut p = VelocityProblem::new(1, 2);
    p.jacobian.copy_from_slice(&[1.0, 1.0]);
    p.task_velocity[0] = 3.0;
    p.lower.fill(-1.0);
    p.upper.fill(1.0);
    let mut solver = ClarabelQp::new(QpSettings::default().with_hard(true));
    let mut v = DVector::zeros(2);
    let err = solver.solve(&p, &mut v).unwrap_err();
    assert!(
        matches!(
            err,
            SolverError::QpFailed {
                status: QpFailure::PrimalInfeasible | QpFailure::AlmostPrimalInfeasible,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.is_solver_failure());
}

#[test]
fn iteration_limit_is_a_typed_failure() {
    let mut p = random_problem(3, 5, &[0.3, -0.7, 0.1, 0.9, -0.4, 0.2, 0.5]);
    p.lower.fill(-0.05);
    p.upper.fill(0.05);
    let settings = QpSettings::default().with_max_iter(1).with_fast_path(false);
    let penalised = settings.with_formulation(QpFormulation::Penalised);
    let mut solver = ClarabelQp::new(penalised);
    let mut v = DVector::zeros(5);
    let err = solver.solve(&p, &mut v).unwrap_err();
    assert_eq!(
        err,
        SolverError::QpFailed {
            status: QpFailure::MaxIterations,
            iterations: 1
        }
    );
    // The exact levels hand a stage Clarabel did not finish to the active set's, which certify
    // the same answer the active set gives alone.
    let report = ClarabelQp::new(settings).solve(&p, &mut v).unwrap();
    assert_eq!(report.status, SolveStatus::Solved);
    let mut alone = DVector::zeros(5);
    ActiveSetQp::new(settings).solve(&p, &mut alone).unwrap();
    assert!((&v - &alone).amax() < 1e-9, "{v} {alone}");
}

#[test]
fn reused_solver_matches_a_fresh_one_and_rows_are_enforced() {
    let base = random_problem(2, 4, &[0.3, -0.7, 0.1, 0.9, -0.4, 0.2, 0.5, -0.8]);
    let mut reused = forced();
    for k in 0..5 {
        let mut p = base.clone();
        p.task_velocity *= 1.0 + k as f64;
        p.set_constraint_rows(1);
        p.constraint_matrix.copy_from_slice(&[1.0, 1.0, 0.0, 0.0]);
        p.constraint_bound[0] = 0.1;
        let (mut a, mut b) = (DVector::zeros(4), DVector::zeros(4));
        let ra = reused.solve(&p, &mut a).unwrap();
        forced().solve(&p, &mut b).unwrap();
        assert!((&a - &b).amax() < 1e-7, "step {k}: reused {a} fresh {b}");
        assert!(a[0] + a[1] <= 0.1 + 1e-7);
        assert_eq!(ra.row_violations, 0);
        assert!(matches!(
            ra.status,
            SolveStatus::Solved | SolveStatus::AlmostSolved
        ));
    }
}

#[test]
fn bad_settings_are_named() {
    let p = VelocityProblem::new(1, 2);
    let mut v = DVector::zeros(2);
    let err = ClarabelQp::new(QpSettings::default().with_rho(-1.0))
        .solve(&p, &mut v)
        .unwrap_err();
    assert!(err.to_string().contains("`rho`"), "{err}");
}

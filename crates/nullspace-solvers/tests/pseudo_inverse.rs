//! The closed form on random problems: it solves the task, its homogeneous part lies in the null
//! space, it is the weighted minimiser, and it stays finite and bounded at singularities.

use nalgebra::{DMatrix, DVector};
use nullspace_solvers::{PseudoInverse, RedundancySolver, SolveStatus, VelocityProblem};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    problem: VelocityProblem,
}

fn problem(m: usize, n: usize, values: &[f64], weighted: bool) -> VelocityProblem {
    let mut it = values.iter().copied().cycle();
    let mut p = VelocityProblem::new(m, n);
    p.jacobian = DMatrix::from_fn(m, n, |_, _| it.next().unwrap());
    p.task_velocity = DVector::from_fn(m, |_, _| it.next().unwrap());
    p.preferred = DVector::from_fn(n, |_, _| it.next().unwrap());
    if weighted {
        p.weights = DVector::from_fn(n, |_, _| 0.2 + it.next().unwrap().abs() * 4.0);
    }
    p
}

fn well_conditioned() -> impl Strategy<Value = Case> {
    (
        1usize..=6,
        1usize..=6,
        prop::collection::vec(-1.0..1.0f64, 97),
        any::<bool>(),
    )
        .prop_map(|(m, extra, values, weighted)| Case {
            problem: problem(m, m + extra, &values, weighted),
        })
        .prop_filter("well-conditioned", |case| {
            let j = &case.problem.jacobian;
            let sv = j.clone().svd(false, false).singular_values;
            sv.min() > 0.2 * sv.max().max(1.0)
        })
}

/// Weighted pseudo-inverse solution `M^-1 J^T (J M^-1 J^T)^-1 b` by nalgebra, independently.
fn particular_solution(p: &VelocityProblem) -> DVector<f64> {
    let minv = DMatrix::from_diagonal(&p.weights.map(|w| 1.0 / w));
    let gram = &p.jacobian * &minv * p.jacobian.transpose();
    &minv * p.jacobian.transpose() * gram.try_inverse().unwrap() * &p.task_velocity
}

fn cost(p: &VelocityProblem, v: &DVector<f64>) -> f64 {
    let d = v - &p.preferred;
    0.5 * d.component_mul(&p.weights).dot(&d)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn solves_the_task_when_well_conditioned(case in well_conditioned()) {
        let p = &case.problem;
        let mut v = DVector::zeros(p.inputs());
        let report = PseudoInverse::default().solve(p, &mut v).unwrap();
        prop_assert_eq!(report.status, SolveStatus::Solved);
        let residual = (&p.jacobian * &v - &p.task_velocity).amax();
        prop_assert!(residual < 1e-10, "J v - b = {residual:e}");
        prop_assert!(report.residual_norm < 1e-10);
    }

    #[test]
    fn homogeneous_part_lies_in_the_null_space(case in well_conditioned()) {
        let p = &case.problem;
        let mut v = DVector::zeros(p.inputs());
        PseudoInverse::default().solve(p, &mut v).unwrap();
        let homogeneous = &v - particular_solution(p);
        prop_assert!((&p.jacobian * homogeneous).amax() < 1e-9);
    }

    #[test]
    fn minimises_weighted_distance_to_preferred(case in well_conditioned(), z in prop::collection::vec(-1.0..1.0f64, 12)) {
        let p = &case.problem;
        let n = p.inputs();
        let mut v = DVector::zeros(n);
        PseudoInverse::default().solve(p, &mut v).unwrap();
        // Any other solution of J v = b is v + P z, with P the projector onto the null space of J.
        let j = &p.jacobian;
        let projector = DMatrix::identity(n, n) - j.transpose() * (j * j.transpose()).try_inverse().unwrap() * j;
        let z = DVector::from_iterator(n, z.iter().copied().take(n));
        let other = &v + projector * z;
        prop_assert!((&p.jacobian * &other - &p.task_velocity).amax() < 1e-9);
        prop_assert!(cost(p, &other) >= cost(p, &v) - 1e-12);
    }

    #[test]
    fn never_nan_and_bounded_near_singularities(
        m in 1usize..=6, extra in 0usize..=4, values in prop::collection::vec(-1.0..1.0f64, 97),
        rank_drop in 1usize..=3, zero_row in any::<bool>(),
    ) {
        let mut p = problem(m, m + extra, &values, false);
        // Make J rank deficient: repeat rows, or zero one.
        let drop = rank_drop.min(m);
        for r in (m - drop)..m {
            if zero_row {
                p.jacobian.row_mut(r).fill(0.0);
            } else {
                let copy = p.jacobian.row(0).clone_owned() * 0.5;
                p.jacobian.row_mut(r).copy_from(&copy);
            }
        }
        let mut v = DVector::zeros(p.inputs());
        let report = PseudoInverse::default().solve(&p, &mut v).unwrap();
        prop_assert!(v.iter().all(|x| x.is_finite()));
        // v - v0 = J^T (J J^T + lambda^2 I)^-1 r with r = b - J v0. Each singular value s of J
        // contributes at most s / (s^2 + lambda^2) |r|: 1/s <= 1/eps above the threshold and, with
        // lambda^2 = lambda_max^2 (1 - s_min^2 / eps^2) below it, s / lambda_max^2 <= eps / lambda_max^2.
        let damping = nullspace_solvers::Damping::default();
        let gain = (1.0 / damping.epsilon).max(damping.epsilon / (damping.lambda_max * damping.lambda_max));
        let r = &p.task_velocity - &p.jacobian * &p.preferred;
        let step = (&v - &p.preferred).norm();
        prop_assert!(step <= gain * r.norm() * (1.0 + 1e-9) + 1e-12, "|v - v0| = {step} > {gain} |r| = {}", gain * r.norm());
        if m > 1 || zero_row {
            prop_assert_eq!(report.status, SolveStatus::Damped);
            prop_assert!(report.damping > 0.0);
        }
    }
}

#[test]
fn exact_singularity_gives_lambda_max_damping() {
    let mut p = VelocityProblem::new(2, 3);
    p.jacobian.copy_from_slice(&[1.0, 2.0, 1.0, 2.0, 1.0, 2.0]); // two parallel rows
    p.task_velocity.copy_from_slice(&[1.0, -1.0]); // inconsistent: no exact solution
    let mut solver = PseudoInverse::default();
    let mut v = DVector::zeros(3);
    let report = solver.solve(&p, &mut v).unwrap();
    let lambda_max = solver.damping().lambda_max;
    assert!((report.damping - lambda_max * lambda_max).abs() < 1e-12);
    assert!(v.iter().all(|x| x.is_finite()) && v.norm() < 10.0, "{v}");
}

#[test]
fn zero_jacobian_returns_the_preferred_velocity() {
    let mut p = VelocityProblem::new(3, 4);
    p.task_velocity.fill(1.0);
    p.preferred.copy_from_slice(&[0.1, -0.2, 0.3, 0.0]);
    let mut v = DVector::zeros(4);
    PseudoInverse::default().solve(&p, &mut v).unwrap();
    assert!((&v - &p.preferred).amax() < 1e-15);
}

#[test]
fn reports_broken_bounds_without_clamping() {
    let mut p = VelocityProblem::new(1, 2);
    p.jacobian.copy_from_slice(&[1.0, 1.0]);
    p.task_velocity[0] = 4.0;
    p.upper.fill(1.5);
    let mut solver = PseudoInverse::default();
    let mut v = DVector::zeros(2);
    let report = solver.solve(&p, &mut v).unwrap();
    assert!((v[0] - 2.0).abs() < 1e-12 && (v[1] - 2.0).abs() < 1e-12);
    assert_eq!(report.bound_violations, 2);
    assert!((report.worst_bound_violation - 0.5).abs() < 1e-12);
    assert_eq!(solver.violated_bounds(), &[0, 1]);

    p.set_constraint_rows(1);
    p.constraint_matrix.copy_from_slice(&[1.0, 0.0]);
    p.constraint_bound[0] = 1.0;
    let report = solver.solve(&p, &mut v).unwrap();
    assert_eq!(report.row_violations, 1);
    assert!((report.worst_row_violation - 1.0).abs() < 1e-12);
}

#[test]
fn bad_problems_are_typed_errors() {
    let mut solver = PseudoInverse::default();
    let mut v = DVector::zeros(2);
    let mut p = VelocityProblem::new(1, 2);
    p.task_velocity[0] = f64::NAN;
    assert!(
        solver
            .solve(&p, &mut v)
            .unwrap_err()
            .to_string()
            .contains("task velocity b[0] is NaN")
    );
    let mut p = VelocityProblem::new(1, 2);
    p.weights[1] = 0.0;
    assert!(
        solver
            .solve(&p, &mut v)
            .unwrap_err()
            .to_string()
            .contains("weight 1 is 0")
    );
    let p = VelocityProblem::new(1, 3);
    assert!(
        solver
            .solve(&p, &mut v)
            .unwrap_err()
            .to_string()
            .contains("output v")
    );
}

#[test]
fn empty_task_returns_the_preferred_velocity() {
    let mut p = VelocityProblem::new(0, 3);
    p.preferred.copy_from_slice(&[0.1, -0.2, 0.3]);
    let mut v = DVector::zeros(3);
    PseudoInverse::default().solve(&p, &mut v).unwrap();
    assert_eq!(v, p.preferred);
}

//! The fixed-size closed form (3 and 6 task rows, up to 16 inputs) against an independent
//! computation by nalgebra, on both sides of its size limits, and its eigenvalue bound against
//! the exact eigenvalue; and the shape-validated entry point on non-finite data.

use nalgebra::{DMatrix, DVector};
use nullspace_solvers::{
    PseudoInverse, RedundancySolver, SolveStatus, SolverError, VelocityProblem,
};
use proptest::prelude::*;

fn problem(m: usize, n: usize, values: &[f64], weighted: bool) -> VelocityProblem {
    let mut it = values.iter().copied().cycle();
    let mut p = VelocityProblem::new(m, n);
    p.jacobian = DMatrix::from_fn(m, n, |i, j| {
        it.next().unwrap() + if i == j { 1.0 } else { 0.0 }
    });
    p.task_velocity = DVector::from_fn(m, |_, _| it.next().unwrap());
    p.preferred = DVector::from_fn(n, |_, _| it.next().unwrap());
    if weighted {
        p.weights = DVector::from_fn(n, |_, _| 0.2 + it.next().unwrap().abs() * 4.0);
    }
    p
}

/// `v0 + M^-1 J^T (J M^-1 J^T)^-1 (b - J v0)` and the Gram matrix, by nalgebra.
fn minimiser(p: &VelocityProblem) -> (DVector<f64>, DMatrix<f64>) {
    let minv = DMatrix::from_diagonal(&p.weights.map(|w| 1.0 / w));
    let gram = &p.jacobian * &minv * p.jacobian.transpose();
    let y = gram.clone().try_inverse().unwrap() * (&p.task_velocity - &p.jacobian * &p.preferred);
    (&p.preferred + &minv * p.jacobian.transpose() * y, gram)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn equals_the_minimiser_and_bounds_the_smallest_eigenvalue(
        six in any::<bool>(),
        extra in 0usize..=13,
        values in prop::collection::vec(-1.0..1.0f64, 151),
        weighted in any::<bool>(),
    ) {
        let m = if six { 6 } else { 3 };
        // Up to 19 inputs: past the fixed path's 16 too, where the general path answers.
        let p = problem(m, m + extra, &values, weighted);
        let (expected, gram) = minimiser(&p);
        let lambda_min = gram.symmetric_eigenvalues().min();
        prop_assume!(lambda_min > 0.01);
        let mut v = DVector::zeros(p.inputs());
        let report = PseudoInverse::default().solve(&p, &mut v).unwrap();
        prop_assert_eq!(report.status, SolveStatus::Solved);
        let scale = 1.0 + expected.amax();
        prop_assert!((&v - &expected).amax() <= 1e-9 * scale, "v {} expected {}", v, expected);
        // A certified lower bound: never above the smallest eigenvalue, never below it / m.
        prop_assert!(report.min_eigenvalue <= lambda_min * (1.0 + 1e-9));
        prop_assert!(report.min_eigenvalue >= lambda_min / m as f64 * (1.0 - 1e-9));
        let residual = (&p.jacobian * &v - &p.task_velocity).norm();
        prop_assert!((report.residual_norm - residual).abs() <= 1e-9 * (1.0 + p.task_velocity.norm()));
    }
}

#[test]
fn shape_validated_solves_refuse_non_finite_data_as_overflow() {
    let values: Vec<f64> = (0..40).map(|i| (i as f64 * 0.7).sin()).collect();
    for m in [3, 6] {
        for poison in ["J", "b", "v0"] {
            let mut p = problem(m, m + 2, &values, false);
            match poison {
                "J" => p.jacobian[(1, 2)] = f64::NAN,
                "b" => p.task_velocity[0] = f64::INFINITY,
                _ => p.preferred[1] = f64::NAN,
            }
            let mut v = DVector::zeros(p.inputs());
            let mut solver = PseudoInverse::default();
            let failure = solver.solve_shape_validated(&p, &mut v).unwrap_err();
            assert!(
                matches!(failure, SolverError::Overflow { .. }),
                "{poison}: {failure}"
            );
            // The full check names the value at fault.
            assert!(matches!(
                solver.solve(&p, &mut v).unwrap_err(),
                SolverError::NonFinite { .. }
            ));
        }
    }
}

//! Strict priorities: the closed-form hierarchy against an independent recursive formula,
//! strictness of both solvers, the hierarchical QP against the closed form, one level against
//! the original solvers, and the per-level diagnostics.

use nalgebra::{DMatrix, DVector};
use nullspace_solvers::{
    ActiveSetQp, ClarabelQp, Damping, PseudoInverse, QpFormulation, QpSettings, RedundancySolver,
    SolveStatus, VelocityProblem,
};
use proptest::prelude::*;

/// A random prioritised problem: `levels` rows per level, n inputs, values in [-1, 1].
#[derive(Debug, Clone)]
struct Case {
    problem: VelocityProblem,
    /// Spare values for perturbations.
    spare: Vec<f64>,
}

fn build(n: usize, levels: &[usize], values: &[f64], weighted: bool) -> VelocityProblem {
    let m: usize = levels.iter().sum();
    let mut it = values.iter().copied().cycle();
    let mut p = VelocityProblem::new(m, n);
    p.jacobian = DMatrix::from_fn(m, n, |_, _| it.next().unwrap());
    p.task_velocity = DVector::from_fn(m, |_, _| it.next().unwrap());
    p.preferred = DVector::from_fn(n, |_, _| it.next().unwrap());
    if weighted {
        p.weights = DVector::from_fn(n, |_, _| 0.3 + 2.0 * it.next().unwrap().abs());
        p.task_weights = DVector::from_fn(m, |_, _| 0.3 + 2.0 * it.next().unwrap().abs());
    }
    p.set_levels(levels).unwrap();
    p
}

fn cases(max_rows: usize) -> impl Strategy<Value = Case> {
    (
        4usize..12,
        prop::collection::vec(1usize..=max_rows, 2..=3),
        prop::collection::vec(-1.0..1.0f64, 211),
        prop::collection::vec(-1.0..1.0f64, 64),
        any::<bool>(),
    )
        .prop_map(|(n, levels, values, spare, weighted)| Case {
            problem: build(n, &levels, &values, weighted),
            spare,
        })
}

/// `X^#_M = M^-1/2 (X M^-1/2)^+`, the Moore-Penrose inverse from nalgebra's symmetric
/// eigen-decomposition: `Y^+ = Y^T (Y Y^T)^+`. (nalgebra's `pseudo_inverse` returned a
/// generalised inverse whose range leaves the row space for a rank-deficient 2 x 5 `Y`, which
/// breaks the recursion's projectors; the eigen-decomposition of `Y Y^T` does not.)
fn weighted_pinv(x: &DMatrix<f64>, weights: &DVector<f64>) -> DMatrix<f64> {
    let inv_half = DMatrix::from_diagonal(&weights.map(|w| 1.0 / w.sqrt()));
    let y = x * &inv_half;
    let eigen = (&y * y.transpose()).symmetric_eigen();
    let inverse = eigen
        .eigenvalues
        .map(|l| if l > 1e-12 { 1.0 / l } else { 0.0 });
    let gram_pinv =
        &eigen.eigenvectors * DMatrix::from_diagonal(&inverse) * eigen.eigenvectors.transpose();
    &inv_half * y.transpose() * gram_pinv
}

/// The recursive formula, written independently: `v_k = v_{k-1} + (W^1/2 J_k P)^#_M W^1/2 (b_k
/// - J_k v_{k-1})`, `P_k = P_{k-1} - (J_k P_{k-1})^#_M J_k P_{k-1}`; undamped.
fn reference(p: &VelocityProblem) -> DVector<f64> {
    let n = p.inputs();
    let mut v = p.preferred.clone();
    let mut projector = DMatrix::<f64>::identity(n, n);
    for k in 0..p.level_count() {
        let rows = p.level_rows(k);
        let j = p.jacobian.rows(rows.start, rows.len()).into_owned();
        let b = p.task_velocity.rows(rows.start, rows.len()).into_owned();
        let w_half = DMatrix::from_diagonal(
            &p.task_weights
                .rows(rows.start, rows.len())
                .map(|w| w.sqrt()),
        );
        let jp = &j * &projector;
        v += weighted_pinv(&(&w_half * &jp), &p.weights) * &w_half * (b - &j * &v);
        projector -= weighted_pinv(&jp, &p.weights) * jp;
    }
    v
}

/// `J_k v` of level k.
fn achieved(p: &VelocityProblem, k: usize, v: &DVector<f64>) -> DVector<f64> {
    let rows = p.level_rows(k);
    p.jacobian.rows(rows.start, rows.len()) * v
}

/// The problem with a lower level changed, removed or added (level `k` and below affected).
fn perturbed(case: &Case, how: usize) -> (VelocityProblem, usize) {
    let p = &case.problem;
    let count = p.level_count();
    let mut spare = case.spare.iter().copied().cycle();
    let levels: Vec<usize> = (0..count).map(|k| p.level_rows(k).len()).collect();
    match how % 3 {
        // Change every row of the last level.
        0 => {
            let mut q = p.clone();
            for r in p.level_rows(count - 1) {
                for j in 0..p.inputs() {
                    q.jacobian[(r, j)] = spare.next().unwrap();
                }
                q.task_velocity[r] = 2.0 * spare.next().unwrap();
            }
            (q, count - 1)
        }
        // Remove the last level.
        1 => {
            let keep = p.level_rows(count - 2).end;
            let mut q = VelocityProblem::new(keep, p.inputs());
            q.jacobian.copy_from(&p.jacobian.rows(0, keep));
            q.task_velocity.copy_from(&p.task_velocity.rows(0, keep));
            q.task_weights.copy_from(&p.task_weights.rows(0, keep));
            q.preferred.copy_from(&p.preferred);
            q.weights.copy_from(&p.weights);
            q.lower.copy_from(&p.lower);
            q.upper.copy_from(&p.upper);
            q.set_levels(&levels[..count - 1]).unwrap();
            (q, count - 1)
        }
        // Add a level of two rows.
        _ => {
            let (m, n) = (p.task_rows(), p.inputs());
            let mut q = VelocityProblem::new(m + 2, n);
            q.jacobian.view_mut((0, 0), (m, n)).copy_from(&p.jacobian);
            for r in m..m + 2 {
                for j in 0..n {
                    q.jacobian[(r, j)] = spare.next().unwrap();
                }
                q.task_velocity[r] = spare.next().unwrap();
            }
            q.task_velocity.rows_mut(0, m).copy_from(&p.task_velocity);
            q.task_weights.rows_mut(0, m).copy_from(&p.task_weights);
            q.preferred.copy_from(&p.preferred);
            q.weights.copy_from(&p.weights);
            q.lower.copy_from(&p.lower);
            q.upper.copy_from(&p.upper);
            let mut more = levels.clone();
            more.push(2);
            q.set_levels(&more).unwrap();
            (q, count)
        }
    }
}

/// Largest change of `J_i v` over the levels above `k`.
fn change_above(p: &VelocityProblem, k: usize, v: &DVector<f64>, w: &DVector<f64>) -> f64 {
    (0..k)
        .map(|i| (achieved(p, i, v) - achieved(p, i, w)).amax())
        .fold(0.0, f64::max)
}

fn solve(solver: &mut dyn RedundancySolver, p: &VelocityProblem) -> DVector<f64> {
    let mut v = DVector::zeros(p.inputs());
    solver.solve(p, &mut v).unwrap();
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// (a) A lower level never moves a higher level's task velocity (closed form), whatever
    /// the levels' sizes, damping or feasibility.
    #[test]
    fn closed_form_is_strict(case in cases(5), how in 0usize..3) {
        let mut solver = PseudoInverse::default();
        let v = solve(&mut solver, &case.problem);
        let (q, k) = perturbed(&case, how);
        let w = solve(&mut solver, &q);
        let change = change_above(&case.problem, k, &v, &w);
        prop_assert!(change <= 1e-9, "a lower level moved a higher one by {change:e}");
    }

    /// (a) The same for the hierarchical QP with active bounds (fast path off), for the feasible
    /// levels above. Polishing removes the `O(1/rho)` slack bias from one answer and not from
    /// the other when it succeeds for only one of them: that bias sets the tolerance.
    #[test]
    fn qp_is_strict_with_active_bounds(case in cases(4), how in 0usize..3, limit in 0.2..1.0f64) {
        let mut case = case;
        case.problem.lower.fill(-limit);
        case.problem.upper.fill(limit);
        let settings = QpSettings::default().with_formulation(QpFormulation::Penalised).with_fast_path(false);
        let mut solver = ClarabelQp::new(settings);
        let mut v = DVector::zeros(case.problem.inputs());
        let r1 = solver.solve(&case.problem, &mut v).unwrap();
        let (q, k) = perturbed(&case, how);
        let mut w = DVector::zeros(q.inputs());
        let r2 = solver.solve(&q, &mut w).unwrap();
        prop_assert!(v.iter().chain(w.iter()).all(|x| x.abs() <= limit));
        // Strictness is promised for the levels above that are feasible (met).
        let feasible = r1.levels.iter().take_while(|l| l.met).count();
        let change = change_above(&case.problem, k.min(feasible), &v, &w);
        prop_assert!(change <= 2e-5, "a lower level moved a higher one by {change:e}\n{r1:?}\n{r2:?}");
    }

    /// (b) The closed form is the recursive formula, well-conditioned and undamped.
    #[test]
    fn closed_form_is_the_recursive_formula(case in cases(4)) {
        let p = &case.problem;
        prop_assume!(p.task_rows() <= p.inputs());
        let mut solver = PseudoInverse::default();
        let mut v = DVector::zeros(p.inputs());
        let report = solver.solve(p, &mut v).unwrap();
        prop_assume!(report.levels.iter().all(|l| l.projected_min_singular_value > 0.1));
        prop_assert_eq!(report.status, SolveStatus::Solved);
        prop_assert!(report.levels.all_met());
        let gap = (&v - reference(p)).amax();
        prop_assert!(gap <= 1e-9, "closed form differs from the formula by {gap:e}");
    }

    /// (b) Without damping (lambda_max = 0) it is the formula on any shape, including levels
    /// with more rows than freedom left (weighted least squares within the level).
    #[test]
    fn undamped_closed_form_is_the_formula_on_any_shape(case in cases(6)) {
        let p = &case.problem;
        let damping = Damping::new(0.05, 0.0);
        let mut v = DVector::zeros(p.inputs());
        let r = PseudoInverse::with_damping(damping).solve(p, &mut v).unwrap();
        let expected = reference(p);
        let gap = (&v - &expected).amax();
        prop_assert!(gap <= 1e-9 * (1.0 + expected.amax()), "differs by {gap:e}\n{r:?}\n{v}\n{expected}");
    }

    /// (c) With no limit active, the hierarchical QP is the closed form.
    #[test]
    fn qp_is_the_closed_form_when_nothing_is_active(case in cases(4)) {
        let p = &case.problem;
        prop_assume!(p.task_rows() <= p.inputs());
        let mut v = DVector::zeros(p.inputs());
        let report = PseudoInverse::default().solve(p, &mut v).unwrap();
        prop_assume!(report.status == SolveStatus::Solved);
        let settings = QpSettings::default().with_formulation(QpFormulation::Penalised).with_fast_path(false);
        let mut qp = ClarabelQp::new(settings);
        let mut w = DVector::zeros(p.inputs());
        let qp_report = qp.solve(p, &mut w).unwrap();
        prop_assert!(!qp_report.closed_form);
        let gap = (&v - &w).amax();
        prop_assert!(gap <= 1e-6 * (1.0 + v.amax()), "QP differs from the closed form by {gap:e}");
        // The fast path gives the closed form itself.
        let fast = solve(&mut ClarabelQp::default(), p);
        prop_assert_eq!(fast, v);
    }

    /// (d) One level is the original solvers, bit for bit.
    #[test]
    fn one_level_is_the_original_solver(case in cases(6), limit in 0.2..3.0f64) {
        let mut plain = case.problem.clone();
        plain.clear_levels();
        plain.task_weights.fill(1.0);
        let mut levelled = plain.clone();
        levelled.set_levels(&[plain.task_rows()]).unwrap();
        prop_assert_eq!(
            solve(&mut PseudoInverse::default(), &plain),
            solve(&mut PseudoInverse::default(), &levelled)
        );
        plain.upper.fill(limit);
        levelled.upper.fill(limit);
        let mut a = DVector::zeros(plain.inputs());
        let mut b = DVector::zeros(plain.inputs());
        let ra = ClarabelQp::default().solve(&plain, &mut a).unwrap();
        let rb = ClarabelQp::default().solve(&levelled, &mut b).unwrap();
        prop_assert_eq!(a, b);
        prop_assert_eq!(ra, rb);
        prop_assert_eq!(ra.levels.len(), 1);
    }
}

/// Level 1: v0 + v1 = 1 and v2 = 0. Level 2 asks for v0 + v1 = 3: conflicting.
fn conflicting() -> VelocityProblem {
    let mut p = VelocityProblem::new(3, 4);
    p.jacobian = DMatrix::from_row_slice(
        3,
        4,
        &[1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0],
    );
    p.task_velocity = DVector::from_column_slice(&[1.0, 0.0, 3.0]);
    p.set_levels(&[2, 1]).unwrap();
    p
}

/// (e) An infeasible level 2 is reported not met; level 1 still is. (f) Its projected singular
/// value is zero: level 1 took its freedom.
#[test]
fn a_conflicting_level_is_not_met_and_has_no_freedom() {
    let p = conflicting();
    let qp_settings = QpSettings::default()
        .with_formulation(QpFormulation::Penalised)
        .with_fast_path(false);
    let mut solvers: [Box<dyn RedundancySolver>; 5] = [
        Box::new(PseudoInverse::default()),
        Box::new(ClarabelQp::default()),
        Box::new(ClarabelQp::new(qp_settings)),
        Box::new(ActiveSetQp::new(
            QpSettings::default().with_formulation(QpFormulation::Penalised),
        )),
        Box::new(ActiveSetQp::new(qp_settings)),
    ];
    for solver in solvers.iter_mut() {
        let mut v = DVector::zeros(4);
        let report = solver.solve(&p, &mut v).unwrap();
        let name = solver.name();
        assert_eq!(report.levels.len(), 2, "{name}");
        assert!(report.levels[0].met, "{name}: {:?}", report.levels[0]);
        assert!(!report.levels[1].met, "{name}: {:?}", report.levels[1]);
        assert!(
            (report.levels[1].residual_norm - 2.0).abs() < 1e-6,
            "{name}"
        );
        assert!(
            report.levels[1].projected_min_singular_value < 1e-12,
            "{name}: {:?}",
            report.levels[1]
        );
        assert!(report.levels[0].projected_min_singular_value > 0.5);
        assert!(
            (v[0] + v[1] - 1.0).abs() < 1e-6 && v[2].abs() < 1e-6,
            "{name}: {v}"
        );
    }
}

/// (f) A level 2 in the span of level 1 has (numerically) zero projected singular value.
#[test]
fn a_level_in_the_span_of_level_one_has_zero_projected_singular_value() {
    let mut p = VelocityProblem::new(3, 5);
    p.jacobian = DMatrix::from_row_slice(
        3,
        5,
        &[
            1.0, 2.0, 0.0, -1.0, 0.5, 0.0, 1.0, 1.0, 0.0, -2.0, 2.0, 5.0, 1.0, -2.0, -1.0,
        ],
    );
    // Row 3 = 2 row 1 + row 2, and consistent: level 2 is met for free.
    p.task_velocity = DVector::from_column_slice(&[0.3, -0.2, 0.4]);
    p.weights = DVector::from_column_slice(&[1.0, 2.0, 0.5, 1.0, 3.0]);
    p.set_levels(&[2, 1]).unwrap();
    let mut v = DVector::zeros(5);
    let report = PseudoInverse::default().solve(&p, &mut v).unwrap();
    assert!(
        report.levels[1].projected_min_singular_value < 1e-12,
        "{report:?}"
    );
    assert!(report.levels.all_met(), "{report:?}");
}

/// Levels are validated, naming the rule.
#[test]
fn bad_levels_and_task_weights_are_typed_errors() {
    let mut p = VelocityProblem::new(3, 4);
    for bad in [&[1, 1][..], &[3, 0], &[1, 1, 1, 0], &[1; 7]] {
        let error = p.set_levels(bad).unwrap_err().to_string();
        assert!(error.contains("priority levels"), "{error}");
    }
    assert!(p.set_levels(&[1, 2]).is_ok());
    p.task_weights[2] = 0.0;
    let error = p.validate().unwrap_err().to_string();
    assert!(error.contains("task weight 2"), "{error}");
    p.task_weights[2] = 1.0;
    p.task_weights = DVector::zeros(2);
    assert!(p.validate().is_err());
}

/// `hard`: level 1 is an equality (an impossible level 1 is a failure), lower levels are soft;
/// for both QP methods.
#[test]
fn a_hard_qp_makes_level_one_hard_and_lower_levels_soft() {
    let mut p = conflicting();
    p.upper.fill(0.6);
    let settings = QpSettings::default()
        .with_formulation(QpFormulation::Penalised)
        .with_hard(true);
    let solvers = || -> [Box<dyn RedundancySolver>; 2] {
        [
            Box::new(ClarabelQp::new(settings)),
            Box::new(ActiveSetQp::new(settings)),
        ]
    };
    let mut v = DVector::zeros(4);
    for mut solver in solvers() {
        let report = solver.solve(&p, &mut v).unwrap();
        assert!(
            report.levels[0].met && report.levels[0].slack_norm == 0.0,
            "{}: {report:?}",
            solver.name()
        );
        assert!(!report.levels[1].met, "{report:?}");
        assert!(v.iter().all(|&x| x <= 0.6));
    }
    // Level 1 needs v0 + v1 = 1: impossible below 0.4 each, a failure when hard.
    p.upper.fill(0.4);
    for mut solver in solvers() {
        let error = solver.solve(&p, &mut v).unwrap_err();
        assert!(error.is_solver_failure(), "{}: {error}", solver.name());
    }
}

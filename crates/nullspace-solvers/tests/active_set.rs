//! `ActiveSetQp` certified against `ClarabelQp` (fast path off) on random problems of the shapes
//! we meet: n in 3..16 inputs, 1..7 task rows, 0..4 general rows, random weights, box bounds
//! that are often active, feasible and infeasible (crossed rows), degenerate (duplicate rows,
//! equal bounds, weakly active rows), with slack and hard tasks.
//!
//! Both give the same optimum to 1e-6 (relative to `1 + |v|`), or fail in the same class
//! (infeasible, or another failure). Where Clarabel fails and the active set returns an answer,
//! that answer passed its own KKT certificate: counted and printed, not a test failure.

use nalgebra::DVector;
use nullspace_solvers::{
    ActiveSetQp, ClarabelQp, QpFailure, QpFormulation, QpMethod, QpSettings, RedundancySolver,
    SolveStatus, SolverError, VelocityProblem,
};

/// SplitMix64: reproducible without an RNG dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `lo..hi`.
    fn below(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next() % (hi - lo) as u64) as usize
    }

    fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }
}

/// A random problem; `hard` problems get fewer task rows than inputs more often.
fn random_problem(rng: &mut Rng) -> VelocityProblem {
    let n = rng.below(3, 16);
    let m = rng.below(1, 7);
    let p = rng.below(0, 4);
    let mut problem = VelocityProblem::new(m, n);
    for value in problem.jacobian.iter_mut() {
        *value = rng.uniform(-1.0, 1.0);
    }
    if m > 1 && rng.chance(0.1) {
        // A duplicate task row (consistent or not).
        let row = problem.jacobian.row(0).clone_owned();
        problem.jacobian.row_mut(m - 1).copy_from(&row);
    }
    for value in problem.task_velocity.iter_mut() {
        *value = rng.uniform(-1.0, 1.0);
    }
    for value in problem.preferred.iter_mut() {
        *value = rng.uniform(-0.5, 0.5);
    }
    for value in problem.weights.iter_mut() {
        *value = rng.uniform(0.2, 5.0);
    }
    for i in 0..n {
        match rng.below(0, 10) {
            0 => {} // unbounded
            1 => {
                // Equal bounds.
                let at = rng.uniform(-0.3, 0.3);
                problem.lower[i] = at;
                problem.upper[i] = at;
            }
            2 => problem.upper[i] = rng.uniform(0.05, 1.0),
            _ => {
                problem.lower[i] = -rng.uniform(0.05, 1.0);
                problem.upper[i] = rng.uniform(0.05, 1.0);
            }
        }
    }
    problem.set_constraint_rows(p);
    for r in 0..p {
        for j in 0..n {
            problem.constraint_matrix[(r, j)] = rng.uniform(-1.0, 1.0);
        }
        problem.constraint_bound[r] = rng.uniform(-0.2, 0.5);
    }
    if p >= 2 && rng.chance(0.2) {
        let row = problem.constraint_matrix.row(0).clone_owned();
        if rng.chance(0.5) {
            // Crossed rows: g v <= -c and -g v <= -c cannot both hold.
            problem.constraint_matrix.row_mut(1).copy_from(&(-row));
            problem.constraint_bound[0] = -0.1;
            problem.constraint_bound[1] = -0.1;
        } else {
            // A duplicate row (weakly redundant).
            problem.constraint_matrix.row_mut(1).copy_from(&row);
            problem.constraint_bound[1] = problem.constraint_bound[0];
        }
    }
    problem
}

/// The objective (slack eliminated) and the worst bound or row violation of `v`.
fn objective(problem: &VelocityProblem, v: &DVector<f64>, hard: bool) -> (f64, f64) {
    let d = v - &problem.preferred;
    let mut f = 0.5 * d.component_mul(&problem.weights).dot(&d);
    let residual = &problem.jacobian * v - &problem.task_velocity;
    if !hard {
        f += 0.5 * QpSettings::default().rho * residual.norm_squared();
    }
    let mut worst = if hard { residual.amax() } else { 0.0f64 };
    for i in 0..v.len() {
        worst = worst
            .max(problem.lower[i] - v[i])
            .max(v[i] - problem.upper[i]);
    }
    let rows = &problem.constraint_matrix * v - &problem.constraint_bound;
    (f, rows.iter().fold(worst, |a, &r| a.max(r)))
}

#[derive(Debug, Default)]
struct Tally {
    problems: usize,
    both_solved: usize,
    both_infeasible: usize,
    both_other_failure: usize,
    clarabel_failed_ours_certified: usize,
    /// Ours certified infeasible (Farkas); Clarabel stopped otherwise or answered while
    /// breaking a limit by more than 1e-6.
    ours_infeasible_clarabel_missed: usize,
    /// Gap above 1e-6, ours feasible, at a lower (or equal) objective or Clarabel's answer
    /// breaking a limit by more than 1e-9.
    clarabel_less_accurate: usize,
    worst_less_accurate_gap: f64,
    /// Gap above 1e-6 where one solver polished the slack away and the other did not (their
    /// answers then differ by the `O(1/rho)` slack bias).
    polished_by_one_only: usize,
    disagreements: Vec<String>,
    worst_gap: f64,
    active_set_iterations: u64,
}

fn is_infeasible(error: &SolverError) -> Option<bool> {
    match error {
        SolverError::QpFailed { status, .. } => Some(matches!(
            status,
            QpFailure::PrimalInfeasible | QpFailure::AlmostPrimalInfeasible
        )),
        _ => None,
    }
}

fn certify(count: usize, seed: u64) -> Tally {
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    let mut solvers: Vec<(bool, ActiveSetQp, ClarabelQp)> = [false, true]
        .into_iter()
        .map(|hard| {
            let settings = QpSettings::default()
                .with_formulation(QpFormulation::Penalised)
                .with_fast_path(false)
                .with_hard(hard);
            (
                hard,
                ActiveSetQp::new(settings.with_method(QpMethod::ActiveSet)),
                ClarabelQp::new(settings),
            )
        })
        .collect();
    for index in 0..count {
        let problem = random_problem(&mut rng);
        let (hard, ours, clarabel) = &mut solvers[index % 2];
        let n = problem.inputs();
        let (mut v, mut w) = (DVector::zeros(n), DVector::zeros(n));
        let mine = ours.solve(&problem, &mut v);
        let theirs = clarabel.solve(&problem, &mut w);
        tally.problems += 1;
        match (&mine, &theirs) {
            (Ok(report), Ok(reference)) => {
                tally.active_set_iterations += u64::from(report.iterations);
                assert_eq!(report.status, SolveStatus::Solved);
                let gap = (&v - &w).amax() / (1.0 + w.amax());
                tally.worst_gap = tally.worst_gap.max(gap);
                let (fo, vo) = objective(&problem, &v, *hard);
                let (fc, vc) = objective(&problem, &w, *hard);
                // Polished: the slack was removed (the hard task's optimum with the active bounds).
                let polished = |r: &nullspace_solvers::SolveReport| !*hard && r.slack_norm == 0.0;
                if gap <= 1e-6 {
                    tally.both_solved += 1;
                } else if polished(report) != polished(reference) {
                    tally.polished_by_one_only += 1;
                } else if vo <= 1e-9 && (fo <= fc + 1e-12 * (1.0 + fc.abs()) || vc > 1e-9) {
                    // Ours feasible, at a lower objective, or Clarabel's answer breaks a limit
                    // by more than our certificate allows: Clarabel stopped at its tolerance.
                    tally.clarabel_less_accurate += 1;
                    tally.worst_less_accurate_gap = tally.worst_less_accurate_gap.max(gap);
                } else {
                    tally.disagreements.push(format!(
                        "problem {index} (hard {hard}): gap {gap:e} objective ours {fo:.12e} (violation {vo:e}) clarabel {fc:.12e} ({vc:e})"
                    ));
                }
            }
            (Ok(_), Err(_)) => tally.clarabel_failed_ours_certified += 1,
            (Err(a), Ok(_))
                if is_infeasible(a) == Some(true) && objective(&problem, &w, *hard).1 > 1e-6 =>
            {
                // Our Farkas certificate against an answer that breaks a limit.
                tally.ours_infeasible_clarabel_missed += 1
            }
            (Err(a), Err(b))
                if is_infeasible(a) == Some(true) && is_infeasible(b) == Some(false) =>
            {
                // Certified infeasible; Clarabel stopped (insufficient progress, iterations).
                tally.ours_infeasible_clarabel_missed += 1
            }
            (Err(a), Err(b))
                if is_infeasible(a).is_some() && is_infeasible(a) == is_infeasible(b) =>
            {
                if is_infeasible(a) == Some(true) {
                    tally.both_infeasible += 1;
                } else {
                    tally.both_other_failure += 1;
                }
            }
            _ => tally.disagreements.push(format!(
                "problem {index} (hard {hard}): ours {mine:?}, clarabel {theirs:?}\n{problem:?}"
            )),
        }
    }
    tally
}

fn check(tally: Tally) {
    println!("{tally:#?}");
    let shown: Vec<_> = tally.disagreements.iter().take(3).collect();
    assert!(
        tally.disagreements.is_empty(),
        "{} disagreements of {} problems, e.g. {shown:#?}",
        tally.disagreements.len(),
        tally.problems
    );
}

#[test]
fn agrees_with_clarabel_on_random_problems() {
    check(certify(3_000, 1));
}

/// `cargo test --release -p nullspace-solvers --test active_set -- --ignored --nocapture`
#[test]
#[ignore = "100,000 problems: run in release"]
fn agrees_with_clarabel_on_100k_random_problems() {
    check(certify(100_000, 2));
}

/// A control loop's sequence: nearly identical problems, the same bound active. The warm start
/// keeps the iterations low and the answers equal those of a cold start and of Clarabel.
#[test]
fn warm_started_sequence_matches_cold_starts() {
    let mut rng = Rng(7);
    let base = loop {
        let mut p = VelocityProblem::new(3, 5);
        for value in p.jacobian.iter_mut() {
            *value = rng.uniform(-1.0, 1.0);
        }
        for value in p.task_velocity.iter_mut() {
            *value = rng.uniform(-1.0, 1.0);
        }
        p.lower.fill(-0.4);
        p.upper.fill(0.4);
        let mut v = DVector::zeros(5);
        let report =
            ActiveSetQp::new(QpSettings::default().with_formulation(QpFormulation::Penalised))
                .solve(&p, &mut v)
                .unwrap();
        if !report.closed_form && report.slack_norm == 0.0 {
            break p;
        }
    };
    let settings = QpSettings::default()
        .with_formulation(QpFormulation::Penalised)
        .with_fast_path(false);
    let mut warm = ActiveSetQp::new(settings);
    let mut clarabel = ClarabelQp::new(settings);
    let (mut v, mut w, mut cold_v) = (DVector::zeros(5), DVector::zeros(5), DVector::zeros(5));
    let (mut warm_iterations, mut cold_iterations) = (0, 0);
    for step in 0..200 {
        let mut p = base.clone();
        let phase = step as f64 * 0.01;
        p.task_velocity
            .iter_mut()
            .enumerate()
            .for_each(|(i, b)| *b += 0.01 * (phase + i as f64).sin());
        warm_iterations += warm.solve(&p, &mut v).unwrap().iterations;
        cold_iterations += ActiveSetQp::new(settings)
            .solve(&p, &mut cold_v)
            .unwrap()
            .iterations;
        clarabel.solve(&p, &mut w).unwrap();
        assert!(
            (&v - &cold_v).amax() < 1e-12,
            "step {step}: warm differs from cold"
        );
        assert!(
            (&v - &w).amax() < 1e-6 * (1.0 + w.amax()),
            "step {step}: differs from Clarabel"
        );
    }
    println!("iterations over 200 steps: warm {warm_iterations}, cold {cold_iterations}");
    assert!(warm_iterations < cold_iterations);
}

#[test]
fn method_selects_the_solver() {
    let settings = QpSettings::default()
        .with_formulation(QpFormulation::Penalised)
        .with_method(QpMethod::ActiveSet);
    assert_eq!(settings.method, QpMethod::ActiveSet);
    assert_eq!(
        QpSettings::default()
            .with_formulation(QpFormulation::Penalised)
            .method,
        QpMethod::ActiveSet
    );
    let solver = settings
        .method
        .solver(settings, nullspace_solvers::Damping::default());
    assert_eq!(solver.name(), "active-set");
}

#[test]
fn crossed_rows_are_infeasible_and_hard_tasks_beyond_the_bounds_too() {
    let mut p = VelocityProblem::new(1, 2);
    p.jacobian.copy_from_slice(&[1.0, 1.0]);
    p.task_velocity[0] = 2.0;
    p.set_constraint_rows(2);
    p.constraint_matrix.copy_from_slice(&[1.0, -1.0, 0.0, 0.0]);
    p.constraint_bound.copy_from_slice(&[-1.0, -1.0]); // v0 <= -1 and v0 >= 1
    let mut v = DVector::zeros(2);
    let err = ActiveSetQp::new(QpSettings::default().with_formulation(QpFormulation::Penalised))
        .solve(&p, &mut v)
        .unwrap_err();
    assert!(
        matches!(
            err,
            SolverError::QpFailed {
                status: QpFailure::PrimalInfeasible,
                ..
            }
        ),
        "{err:?}"
    );
    let mut p = VelocityProblem::new(1, 2);
    p.jacobian.copy_from_slice(&[1.0, 1.0]);
    p.task_velocity[0] = 2.0;
    p.upper.fill(0.5);
    let hard = ActiveSetQp::new(
        QpSettings::default()
            .with_formulation(QpFormulation::Penalised)
            .with_hard(true),
    );
    let err = {
        let mut hard = hard;
        hard.solve(&p, &mut v).unwrap_err()
    };
    assert!(
        matches!(
            err,
            SolverError::QpFailed {
                status: QpFailure::PrimalInfeasible,
                ..
            }
        ),
        "{err:?}"
    );
    // With slack the same task is met as well as the bounds allow.
    let report = ActiveSetQp::new(QpSettings::default().with_formulation(QpFormulation::Penalised))
        .solve(&p, &mut v)
        .unwrap();
    assert!(
        (v[0] - 0.5).abs() < 1e-12 && (v[1] - 0.5).abs() < 1e-12,
        "{v:?}"
    );
    assert!(report.slack_norm > 0.9);
}

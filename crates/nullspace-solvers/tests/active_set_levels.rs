//! The active-set hierarchy (`ActiveSetQp` with priority levels or task weights) certified
//! against Clarabel's (`ClarabelQp`), fast path off, on random problems: 2-3 levels (and one
//! weighted level), 5-15 inputs, 1-4 rows per level, box bounds that are often active, 0-3
//! rows `G v <= h` (sometimes crossed: infeasible), conflicting and infeasible levels, soft and
//! hard level 1.
//!
//! Both give the same `v` to 1e-6 (relative to `1 + |v|`), or fail in the same class
//! (infeasible, or another failure). Where they differ by more, the active set's answer must
//! be at least as good, and the case is counted by why:
//!
//! - Clarabel's hierarchy dropped a lower level (it failed, or its answer left the band) and
//!   the active set certified every level: the levels Clarabel kept agree (`J_i v` to 1e-4),
//!   or the active set's answer is lexicographically better on them (below).
//! - Clarabel is less accurate: the active set's answer is lexicographically better (a level's
//!   weighted residual lower by more than `1e-6 (1 + |b_k|)`, the levels above tied to that),
//!   or every level tied and it is closer to `v0`. Clarabel's stopping rule is relative to an
//!   objective that `rho |s|^2` dominates when a level is infeasible, so the freedom left to
//!   `v0` is resolved only to about `1e-8 rho |s|^2`.
//! - Clarabel's answer breaks a bound, a row or a hard level 1 by more than 1e-9, or it left
//!   its own band: at a level above the last, `| |J_k v - b_k| - |s*_k| |` (both in its report)
//!   exceeds the band's norm. Clarabel's feasibility tolerance is relative to the largest entry
//!   of its constraint data, which holds `unbounded = 1e4` for every infinite bound, so its
//!   constraints hold only to about 1e-4 there, and what a lower level gains from the extra
//!   room shows in `v`.
//! - The polish (which removes the `O(1/rho)` slack bias) succeeded for one answer and not the
//!   other, and no level of the active set's answer is worse by more than `1e-5 (1 + |b_k|)`.
//!   A polished answer meets the feasible levels exactly, in the closed form of the levels with
//!   the active bounds fixed; where the last level has no freedom left (projected singular
//!   value 0), the slack QP's answer still moves in the null space of every level, so the two
//!   can differ by up to a few 1e-4 in `v` for equal level residuals.
//! - Tied: every level's residual within `1e-5 (1 + |b_k|)`, and `v` within 1e-5.
//!
//! Where Clarabel fails and the active set answers, the answer passed its own KKT
//! certificates: counted, not a failure; so are the active set's Farkas certificates of an
//! infeasible level 1 where Clarabel stopped otherwise or answered while breaking a limit by
//! more than 1e-6. Every answer of the active set keeps every bound and row.

use nalgebra::DVector;
use nullspace_solvers::{
    ActiveSetQp, ClarabelQp, QpFailure, QpFormulation, QpSettings, RedundancySolver, SolveReport,
    SolverError, VelocityProblem,
};

mod levels_support;

use levels_support::{Rng, Verdict, lexicographic, polished, random_problem, reached};

#[derive(Debug, Default)]
struct Tally {
    problems: usize,
    compared: usize,
    both_solved: usize,
    both_infeasible: usize,
    both_other_failure: usize,
    clarabel_failed_ours_certified: usize,
    clarabel_dropped_level: usize,
    /// Largest change of `J_i v` (relative to `1 + |b_i|`) over the levels Clarabel kept.
    worst_kept_level_gap: f64,
    clarabel_less_accurate: usize,
    worst_less_accurate_gap: f64,
    clarabel_breaks_limit: usize,
    clarabel_left_band: usize,
    worst_beyond_limits_gap: f64,
    /// Ours certified infeasible (Farkas); Clarabel stopped otherwise or answered while breaking
    /// a limit by more than 1e-6.
    ours_infeasible_clarabel_missed: usize,
    polished_by_one_only: usize,
    worst_polish_gap: f64,
    tied: usize,
    worst_tied_gap: f64,
    /// Largest gap among the answers that agree (at most 1e-6).
    worst_gap: f64,
    active_set_iterations: u64,
    /// Levels the active set could not certify, answered by Clarabel.
    clarabel_levels: usize,
    ours_time: std::time::Duration,
    clarabel_time: std::time::Duration,
    disagreements: Vec<String>,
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

/// The largest amount by which `x` breaks a bound, a row `G v <= h` or (`hard`) a row of level 1.
fn violation(p: &VelocityProblem, x: &DVector<f64>, hard: bool) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..x.len() {
        worst = worst.max(p.lower[i] - x[i]).max(x[i] - p.upper[i]);
    }
    let rows = &p.constraint_matrix * x - &p.constraint_bound;
    worst = rows.iter().fold(worst, |a, &r| a.max(r));
    if hard {
        let level = p.level_rows(0);
        let residual = p.jacobian.rows(level.start, level.len()) * x
            - p.task_velocity.rows(level.start, level.len());
        worst = worst.max(residual.amax());
    }
    worst
}

/// Whether the answer of `report` left its own band at a level above the last: each row's
/// `b_r - J_r v` within `1e-7 (1 + |b_r|)` of the slack `s*_r` its level reached means
/// `| |J_k v - b_k| - |s*_k| | <= |delta_k|` (polished answers and a hard level 1 have no band).
fn left_band(p: &VelocityProblem, report: &SolveReport, hard: bool) -> bool {
    if polished(report) && !hard {
        return false;
    }
    (usize::from(hard)..p.level_count() - 1).any(|k| {
        let level = report.levels[k];
        let band: f64 = p
            .level_rows(k)
            .map(|r| (1e-7 * (1.0 + p.task_velocity[r].abs())).powi(2))
            .sum::<f64>()
            .sqrt();
        (level.residual_norm - level.slack_norm).abs() > band * (1.0 + 1e-6) + 1e-12
    })
}

/// Both answers of `problem` (index `index`), classified into `tally`.
fn compare(
    tally: &mut Tally,
    index: usize,
    hard: bool,
    problem: &VelocityProblem,
    (mine, v): (&Result<SolveReport, SolverError>, &DVector<f64>),
    (theirs, w): (&Result<SolveReport, SolverError>, &DVector<f64>),
) {
    tally.compared += 1;
    let count = problem.level_count();
    match (mine, theirs) {
        (Ok(report), Ok(reference)) => {
            let gap = (v - w).amax() / (1.0 + w.amax());
            let kept = reached(reference);
            if kept < count && reached(report) == count {
                tally.clarabel_dropped_level += 1;
                let level_gap = (0..kept)
                    .map(|k| {
                        let rows = problem.level_rows(k);
                        let j = problem.jacobian.rows(rows.start, rows.len());
                        let b = problem.task_velocity.rows(rows.start, rows.len());
                        (j * (v - w)).amax() / (1.0 + b.amax())
                    })
                    .fold(0.0, f64::max);
                tally.worst_kept_level_gap = tally.worst_kept_level_gap.max(level_gap);
                // Beyond the slack bias, Clarabel's kept answer must be the less accurate one.
                let mut kept_problem = problem.clone();
                let rows: Vec<usize> = (0..count).map(|k| problem.level_rows(k).len()).collect();
                let kept_rows = problem.level_rows(kept - 1).end;
                kept_problem.jacobian = problem.jacobian.rows(0, kept_rows).into_owned();
                kept_problem.task_velocity = problem.task_velocity.rows(0, kept_rows).into_owned();
                kept_problem.task_weights = problem.task_weights.rows(0, kept_rows).into_owned();
                kept_problem.set_levels(&rows[..kept]).unwrap();
                let better = lexicographic(&kept_problem, v, w, 1e-6) == Verdict::Better;
                if level_gap > 1e-4 && !better {
                    tally.disagreements.push(format!(
                        "problem {index} (hard {hard}): a kept level moved by {level_gap:e}"
                    ));
                }
            } else if gap <= 1e-6 {
                tally.both_solved += 1;
                tally.worst_gap = tally.worst_gap.max(gap);
            } else if lexicographic(problem, v, w, 1e-6) == Verdict::Better {
                tally.clarabel_less_accurate += 1;
                tally.worst_less_accurate_gap = tally.worst_less_accurate_gap.max(gap);
            } else if violation(problem, w, hard) > 1e-9 && violation(problem, v, hard) <= 1e-9 {
                tally.clarabel_breaks_limit += 1;
                tally.worst_beyond_limits_gap = tally.worst_beyond_limits_gap.max(gap);
            } else if left_band(problem, reference, hard) && !left_band(problem, report, hard) {
                tally.clarabel_left_band += 1;
                tally.worst_beyond_limits_gap = tally.worst_beyond_limits_gap.max(gap);
            } else if polished(report) != polished(reference)
                && lexicographic(problem, v, w, 1e-5) != Verdict::Worse
            {
                tally.polished_by_one_only += 1;
                tally.worst_polish_gap = tally.worst_polish_gap.max(gap);
            } else if gap <= 1e-5 && lexicographic(problem, v, w, 1e-5) != Verdict::Worse {
                tally.tied += 1;
                tally.worst_tied_gap = tally.worst_tied_gap.max(gap);
            } else {
                tally.disagreements.push(format!(
                    "problem {index} (hard {hard}): gap {gap:e}\nours {report:?}\nclarabel {reference:?}"
                ));
            }
        }
        (Ok(_), Err(_)) => tally.clarabel_failed_ours_certified += 1,
        (Err(a), Ok(_)) if is_infeasible(a) == Some(true) && violation(problem, w, hard) > 1e-6 => {
            tally.ours_infeasible_clarabel_missed += 1
        }
        (Err(a), Err(b)) if is_infeasible(a) == Some(true) && is_infeasible(b) == Some(false) => {
            tally.ours_infeasible_clarabel_missed += 1
        }
        (Err(a), Err(b)) if is_infeasible(a).is_some() && is_infeasible(a) == is_infeasible(b) => {
            if is_infeasible(a) == Some(true) {
                tally.both_infeasible += 1;
            } else {
                tally.both_other_failure += 1;
            }
        }
        _ => tally.disagreements.push(format!(
            "problem {index} (hard {hard}): ours {mine:?}, clarabel {theirs:?}"
        )),
    }
}

/// `count` random problems; Clarabel answers every `compare_every`-th too (debug builds run
/// Clarabel about ten times slower than the active set).
fn certify(count: usize, seed: u64, compare_every: usize) -> Tally {
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    let mut solvers: Vec<(bool, ActiveSetQp, ClarabelQp)> = [false, true]
        .into_iter()
        .map(|hard| {
            let settings = QpSettings::default()
                .with_formulation(QpFormulation::Penalised)
                .with_fast_path(false)
                .with_hard(hard);
            (hard, ActiveSetQp::new(settings), ClarabelQp::new(settings))
        })
        .collect();
    for index in 0..count {
        let problem = random_problem(&mut rng);
        let (hard, ours, clarabel) = &mut solvers[index % 2];
        let n = problem.inputs();
        let (mut v, mut w) = (DVector::zeros(n), DVector::zeros(n));
        let start = std::time::Instant::now();
        let mine = ours.solve(&problem, &mut v);
        tally.ours_time += start.elapsed();
        tally.problems += 1;
        tally.clarabel_levels += ours.clarabel_levels();
        match &mine {
            Ok(report) => {
                tally.active_set_iterations += u64::from(report.iterations);
                assert_eq!(report.levels.len(), problem.level_count());
                assert_eq!((report.bound_violations, report.row_violations), (0, 0));
            }
            Err(error) => assert!(error.is_solver_failure(), "{error}"),
        }
        if index % compare_every != 0 {
            continue;
        }
        let start = std::time::Instant::now();
        let theirs = clarabel.solve(&problem, &mut w);
        tally.clarabel_time += start.elapsed();
        compare(
            &mut tally,
            index,
            *hard,
            &problem,
            (&mine, &v),
            (&theirs, &w),
        );
    }
    tally
}

fn check(tally: Tally) {
    println!("{tally:#?}");
    let shown: Vec<_> = tally.disagreements.iter().take(5).collect();
    assert!(
        tally.disagreements.is_empty(),
        "{} disagreements of {} problems compared, e.g. {shown:#?}",
        tally.disagreements.len(),
        tally.compared
    );
    // The explained differences stay a minority.
    let explained = tally.polished_by_one_only + tally.tied;
    assert!(explained * 20 <= tally.compared, "{tally:?}");
}

#[test]
fn agrees_with_clarabel_on_random_hierarchies() {
    // Every 5th (odd: soft and hard alike) is compared with Clarabel, to stay within seconds in
    // debug builds; the ignored test below compares every one.
    check(certify(1_000, 11, 5));
}

/// `cargo test --release -p nullspace-solvers --test active_set_levels -- --ignored --nocapture`
#[test]
#[ignore = "20,000 problems: run in release"]
fn agrees_with_clarabel_on_20k_random_hierarchies() {
    check(certify(20_000, 12, 1));
}

//! The exact formulation (the default) against an exact lexicographic reference written for
//! the tests (`levels_support::reference`): on random prioritised problems with limits active,
//! every level's residual is at most the reference's plus the tolerance, lexicographically, and
//! the command equals the reference's where the optimum is unique (always: the last stage is
//! strictly convex).

mod levels_support;

use nalgebra::DVector;
use nullspace_solvers::{
    ActiveSetQp, ClarabelQp, LevelStatus, QpSettings, RedundancySolver, SolverError,
    VelocityProblem,
};

use levels_support::reference::exact_reference;
use levels_support::{Rng, Verdict, lexicographic, random_problem};

/// The comparison tolerance of a level's residual, relative to `1 + |b_k|`: the reference is
/// accurate to about that (Clarabel at 1e-10, or its reduced tolerance when almost solved).
const TOLERANCE: f64 = 1e-6;

/// Ours (`v`, exact to rounding) against the reference (`w`, exact to Clarabel's accuracy),
/// level by level: ours is better at the first level where it is lower by more than rounding
/// (1e-9 of the level's scale; the reference may trade a little of a level for a lower one),
/// worse where it is higher by more than the reference's accuracy ([`TOLERANCE`]); levels
/// between tie, and then the distance to `v0` decides.
fn against_reference(p: &VelocityProblem, v: &DVector<f64>, w: &DVector<f64>) -> Verdict {
    for k in 0..p.level_count() {
        let (ours, b) = levels_support::level_residual(p, k, v);
        let (theirs, _) = levels_support::level_residual(p, k, w);
        if ours < theirs - 1e-9 * (1.0 + b) {
            return Verdict::Better;
        }
        if ours > theirs + TOLERANCE * (1.0 + b) {
            return Verdict::Worse;
        }
    }
    lexicographic(p, v, w, TOLERANCE)
}

struct Tally {
    compared: usize,
    equal: usize,
    better: usize,
    no_reference: usize,
    infeasible: usize,
    unsolved: usize,
    worst_difference: f64,
}

fn run(seed: u64, cases: usize) -> Tally {
    run_with(seed, cases, |settings| Box::new(ActiveSetQp::new(settings)))
}

fn run_with(
    seed: u64,
    cases: usize,
    solver: impl Fn(QpSettings) -> Box<dyn RedundancySolver>,
) -> Tally {
    let mut rng = Rng(seed);
    let mut tally = Tally {
        compared: 0,
        equal: 0,
        better: 0,
        no_reference: 0,
        infeasible: 0,
        unsolved: 0,
        worst_difference: 0.0,
    };
    let settings = QpSettings::default().with_fast_path(false);
    let mut failures = Vec::new();
    for case in 0..cases {
        let p: VelocityProblem = random_problem(&mut rng);
        let mut v = DVector::zeros(p.inputs());
        let outcome = solver(settings).solve(&p, &mut v);
        let reference = exact_reference(&p);
        let report = match outcome {
            Ok(report) => report,
            Err(SolverError::QpFailed { .. }) => {
                tally.infeasible += 1;
                assert!(
                    reference.is_none(),
                    "case {case}: the reference solves what the active set refused: {p:?}"
                );
                continue;
            }
            Err(e) => panic!("case {case}: {e}"),
        };
        if report
            .levels
            .iter()
            .any(|l| l.status != LevelStatus::Optimal)
        {
            tally.unsolved += 1;
        }
        let Some(w) = reference else {
            tally.no_reference += 1;
            continue;
        };
        tally.compared += 1;
        match against_reference(&p, &v, &w) {
            Verdict::Worse => {
                let levels: Vec<String> = (0..p.level_count())
                    .map(|k| {
                        let (ours, b) = levels_support::level_residual(&p, k, &v);
                        let (theirs, _) = levels_support::level_residual(&p, k, &w);
                        format!(
                            "level {}: ours {ours:.9}, reference {theirs:.9} (|b| {b:.3})",
                            k + 1
                        )
                    })
                    .collect();
                failures.push(format!(
                    "case {case}: worse than the reference; {}; reference breaks a limit by {:.2e}",
                    levels.join("; "),
                    levels_support::worst_violation(&p, &w)
                ))
            }
            Verdict::Better | Verdict::Tied => {
                let difference = (&v - &w).amax();
                tally.worst_difference = tally.worst_difference.max(difference);
                if difference <= 1e-6 * (1.0 + w.amax()) {
                    tally.equal += 1;
                } else {
                    tally.better += 1;
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{}\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
    tally
}

fn report(tally: &Tally) {
    println!(
        "compared {} (equal commands {}, ours lexicographically better {}), reference \
         unavailable {}, infeasible {}, unsolved levels {}, worst command difference {:.2e}",
        tally.compared,
        tally.equal,
        tally.better,
        tally.no_reference,
        tally.infeasible,
        tally.unsolved,
        tally.worst_difference
    );
}

/// Holds for a run of `cases` problems: no level unsolved, most compared, the same command.
fn holds(tally: &Tally, cases: usize) {
    report(tally);
    assert_eq!(tally.unsolved, 0);
    assert!(
        tally.compared * 10 >= cases * 8,
        "only {} compared",
        tally.compared
    );
    // Where both find the optimum, it is the same command.
    assert!(
        tally.equal * 100 >= tally.compared * 98,
        "{} of {}",
        tally.equal,
        tally.compared
    );
}

#[test]
fn every_level_at_least_as_good_as_the_exact_reference() {
    holds(&run(0x1e5e_1e5e, 1000), 1000);
}

/// Clarabel's exact levels (`ClarabelQp`, whose stages fall back to the active set's when
/// Clarabel does not solve one to its tolerance) hold the same: every level at least the
/// reference's, the same command.
#[test]
fn clarabels_exact_levels_are_at_least_as_good_as_the_exact_reference() {
    holds(
        &run_with(0xc1a2_abe1, 300, |s| Box::new(ClarabelQp::new(s))),
        300,
    );
}

/// The certification run of `.ci/run` (release): 20,000 random hierarchies.
#[test]
#[ignore = "20,000 hierarchies against the reference: run in release (.ci/run)"]
fn every_level_of_20000_hierarchies_at_least_as_good_as_the_exact_reference() {
    holds(&run(0x2000_0000, 20_000), 20_000);
}

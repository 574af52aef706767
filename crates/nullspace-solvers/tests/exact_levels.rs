//! The exact formulation (the default) against an exact lexicographic reference written for
//! the tests (`levels_support::reference`): on random prioritised problems with limits active,
//! every level's residual is at most the reference's plus the tolerance, lexicographically, and
//! the command equals the reference's where the optimum is unique (always: the last stage is
//! strictly convex).

mod levels_support;

use nalgebra::DVector;
use nullspace_solvers::{
    ActiveSetQp, ClarabelQp, LevelStatus, PseudoInverse, QpSettings, RedundancySolver, SolverError,
    VelocityProblem,
};

use levels_support::reference::damped_reference;
use levels_support::{Rng, Verdict, lexicographic, random_problem};

/// The comparison tolerance of a level's residual, relative to `1 + |b_k|`: the reference is
/// accurate to about that (Clarabel at 1e-10, or its reduced tolerance when almost solved).
const TOLERANCE: f64 = 1e-6;
/// The same at and below a damped level: a damped stage's optimum is flat to second order, so
/// the reference's accuracy in its objective (1e-10) places its command only to about 1e-5, and
/// the levels below, held on what it reached, inherit that.
const DAMPED_TOLERANCE: f64 = 1e-5;

/// Ours (`v`, exact to rounding) against the reference (`w`, exact to Clarabel's accuracy),
/// level by level: ours is better at the first level where it is lower by more than rounding
/// (1e-9 of the level's scale; the reference may trade a little of a level for a lower one),
/// worse where it is higher by more than the reference's accuracy ([`TOLERANCE`]); levels
/// between tie, and then the distance to `v0` decides. A damped level (`damping[k]`, its
/// `lambda^2`) is compared by what its stage minimises, `|W^(1/2) (J_k v - b_k)|^2 + lambda^2
/// |v - v0|_M^2`: its residual alone may trade against the distance to `v0` within tolerance.
fn against_reference(
    p: &VelocityProblem,
    v: &DVector<f64>,
    w: &DVector<f64>,
    damping: &[f64],
) -> Verdict {
    let mut tolerance = TOLERANCE;
    for k in 0..p.level_count() {
        let lambda2 = damping.get(k).copied().unwrap_or(0.0);
        if lambda2 > 0.0 {
            tolerance = DAMPED_TOLERANCE;
        }
        let (ours, b) = stage_objective(p, k, v, lambda2);
        let (theirs, _) = stage_objective(p, k, w, lambda2);
        if ours < theirs - 1e-9 * (1.0 + b) {
            return Verdict::Better;
        }
        if ours > theirs + tolerance * (1.0 + b) {
            return Verdict::Worse;
        }
    }
    lexicographic(p, v, w, tolerance)
}

/// The square root of level `k`'s stage objective at `x`, and `|b_k|`.
fn stage_objective(p: &VelocityProblem, k: usize, x: &DVector<f64>, lambda2: f64) -> (f64, f64) {
    let (residual, b) = levels_support::level_residual(p, k, x);
    if lambda2 <= 0.0 {
        return (residual, b);
    }
    let distance: f64 = (0..x.len())
        .map(|j| p.weights[j] * (x[j] - p.preferred[j]).powi(2))
        .sum();
    ((residual * residual + lambda2 * distance).sqrt(), b)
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
    run_with(seed, cases, 1e-6, |settings| {
        Box::new(ActiveSetQp::new(settings))
    })
}

/// `equal`: the relative difference of commands counted equal (the active set answers to
/// rounding; Clarabel's interior point, whose damped stages end about 1e-8 from their optimum
/// in the objective, to about 1e-5 in the command).
fn run_with(
    seed: u64,
    cases: usize,
    equal: f64,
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
        // A level near a singularity is damped as the closed form damps it (the report says
        // by how much): the reference's stage carries the same term.
        let damping: Vec<f64> = outcome
            .as_ref()
            .map_or(Vec::new(), |r| r.levels.iter().map(|l| l.damping).collect());
        let reference = damped_reference(&p, &damping);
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
        match against_reference(&p, &v, &w, &damping) {
            Verdict::Worse => {
                let levels: Vec<String> = (0..p.level_count())
                    .map(|k| {
                        let lambda2 = damping.get(k).copied().unwrap_or(0.0);
                        let (ours, b) = stage_objective(&p, k, &v, lambda2);
                        let (theirs, _) = stage_objective(&p, k, &w, lambda2);
                        format!(
                            "level {}: ours {ours:.9}, reference {theirs:.9} (|b| {b:.3}, \
                             lambda^2 {lambda2:.2e})",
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
                if difference <= equal * (1.0 + w.amax()) {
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
        &run_with(0xc1a2_abe1, 300, 1e-5, |s| Box::new(ClarabelQp::new(s))),
        300,
    );
}

/// The certification run of `.ci/run` (release): 20,000 random hierarchies.
#[test]
#[ignore = "20,000 hierarchies against the reference: run in release (.ci/run)"]
fn every_level_of_20000_hierarchies_at_least_as_good_as_the_exact_reference() {
    holds(&run(0x2000_0000, 20_000), 20_000);
}

/// A level near a singularity with no limit active: the QP's answer is the damped closed form,
/// bit for bit through the fast path, and to rounding from the exact stages themselves (fast
/// path off), for one level and for a damped level below another, with both methods.
#[test]
fn damped_levels_without_active_limits_are_the_damped_closed_form() {
    let mut rng = Rng(0xda4_9ed);
    let mut damped = 0;
    for case in 0..200 {
        let (m, n, levels): (usize, usize, &[usize]) = if case % 2 == 0 {
            (3, 6, &[3])
        } else {
            (5, 7, &[3, 2])
        };
        let mut p = VelocityProblem::new(m, n);
        for i in 0..m {
            for j in 0..n {
                p.jacobian[(i, j)] = rng.uniform(-1.0, 1.0);
            }
            p.task_velocity[i] = rng.uniform(-0.5, 0.5);
        }
        // The last row nearly a combination of the others: its singular value near 0.01,
        // inside the damping band (epsilon 0.05).
        let near = rng.uniform(0.002, 0.03);
        for j in 0..n {
            let combination = 0.6 * p.jacobian[(0, j)] - 0.8 * p.jacobian[(1, j)];
            p.jacobian[(m - 1, j)] = combination + near * rng.uniform(-1.0, 1.0);
        }
        for j in 0..n {
            p.preferred[j] = rng.uniform(-0.2, 0.2);
            p.weights[j] = rng.uniform(0.5, 2.0);
        }
        p.set_levels(levels).unwrap();
        let mut closed = DVector::zeros(n);
        let report = PseudoInverse::default().solve(&p, &mut closed).unwrap();
        if report.damping == 0.0 {
            continue;
        }
        damped += 1;
        // Bounds far from the damped answer: no limit active.
        let reach = 10.0 * (1.0 + closed.amax());
        p.lower.fill(-reach);
        p.upper.fill(reach);
        for name in ["active set", "clarabel"] {
            let solver = |s: QpSettings| -> Box<dyn RedundancySolver> {
                if name == "clarabel" {
                    Box::new(ClarabelQp::new(s))
                } else {
                    Box::new(ActiveSetQp::new(s))
                }
            };
            let mut v = DVector::zeros(n);
            let fast = solver(QpSettings::default()).solve(&p, &mut v).unwrap();
            assert!(fast.closed_form, "{name}, case {case}");
            assert_eq!(v, closed, "{name}, case {case}: the fast path");
            let staged = solver(QpSettings::default().with_fast_path(false))
                .solve(&p, &mut v)
                .unwrap();
            assert!(!staged.closed_form && staged.damping > 0.0, "{name}");
            let tolerance = if name == "clarabel" { 1e-6 } else { 1e-9 };
            let difference = (&v - &closed).amax();
            assert!(
                difference <= tolerance * (1.0 + closed.amax()),
                "{name}, case {case}: the damped stages are {difference:.2e} from the closed form"
            );
        }
    }
    assert!(damped >= 100, "only {damped} damped cases");
}

//! Prioritised solves allocate nothing after the first solve of a shape.
//!
//! `allocation-counter` brings a counting global allocator into this test binary only; it counts
//! the calling thread's allocations.

use nalgebra::{DMatrix, DVector};
use nullspace_solvers::{
    ActiveSetQp, ClarabelQp, PseudoInverse, QpFormulation, QpSettings, RedundancySolver,
    VelocityProblem,
};

fn problem(step: usize) -> VelocityProblem {
    let mut p = VelocityProblem::new(5, 8);
    let phase = step as f64 * 0.01;
    // Well-conditioned levels: a varied pattern, not a low-rank one.
    p.jacobian = DMatrix::from_fn(5, 8, |i, j| {
        let x = ((i * 8 + j) as f64 * 12.9898 + 78.233).sin() * 43758.5453;
        x - x.floor() - 0.5 + if i == j { 1.0 } else { 0.0 } + 0.01 * phase
    });
    p.task_velocity = DVector::from_fn(5, |i, _| 0.1 * (i as f64 + phase).cos());
    p.preferred = DVector::from_fn(8, |i, _| 0.05 * (i as f64 - phase));
    p.task_weights = DVector::from_fn(5, |i, _| 1.0 + i as f64);
    p.set_levels(&[3, 2]).unwrap();
    p
}

fn allocations_of(solver: &mut dyn RedundancySolver, limit: f64) -> u64 {
    // Built before measuring: only the solves are counted.
    let mut problems: Vec<VelocityProblem> = (0..50).map(problem).collect();
    for p in &mut problems {
        p.lower.fill(-limit);
        p.upper.fill(limit);
    }
    let mut v = DVector::zeros(8);
    let first = solver.solve(&problems[0], &mut v).unwrap();
    assert_eq!(first.levels.len(), 2);
    allocation_counter::measure(|| {
        for p in &problems {
            solver.solve(p, &mut v).unwrap();
        }
    })
    .count_total
}

#[test]
fn closed_form_hierarchy_allocates_nothing() {
    assert_eq!(
        allocations_of(&mut PseudoInverse::default(), f64::INFINITY),
        0
    );
}

#[test]
fn qp_hierarchy_on_its_fast_path_allocates_nothing() {
    let mut v = DVector::zeros(8);
    assert!(
        ClarabelQp::default()
            .solve(&problem(0), &mut v)
            .unwrap()
            .closed_form
    );
    assert_eq!(allocations_of(&mut ClarabelQp::default(), f64::INFINITY), 0);
}

#[test]
fn qp_hierarchy_with_active_bounds_allocates_only_in_clarabel() {
    // Clarabel's solve allocates once per call (a single-level QP with active bounds does the
    // same); the exact levels add nothing of their own: one per stage, each level's and the
    // preferred velocity's, and a level's second stage where the inputs its limits leave free
    // ask for more damping. The same levels by the active set allocate nothing.
    let mut v = DVector::zeros(8);
    let mut p = problem(0);
    p.lower.fill(-0.05);
    p.upper.fill(0.05);
    let mut qp = ClarabelQp::default();
    let report = qp.solve(&p, &mut v).unwrap();
    assert!(!report.closed_form);
    let allocations = allocations_of(&mut qp, 0.05);
    assert!(
        allocations <= 5 * 50,
        "{allocations} allocations in 50 solves"
    );
    let mut active_set = ActiveSetQp::default();
    assert!(!active_set.solve(&p, &mut v).unwrap().closed_form);
    assert_eq!(allocations_of(&mut active_set, 0.05), 0);
    // The penalised levels: one Clarabel call per level.
    let penalised = QpSettings::default().with_formulation(QpFormulation::Penalised);
    let mut qp = ClarabelQp::new(penalised);
    qp.solve(&p, &mut v).unwrap();
    let allocations = allocations_of(&mut qp, 0.05);
    assert!(
        allocations <= 2 * 50,
        "{allocations} allocations in 50 solves"
    );
}

#[test]
fn active_set_qp_with_active_bounds_allocates_nothing() {
    // One level, unit task weights: the dense active set itself (not the Clarabel hierarchy).
    let mut problems: Vec<VelocityProblem> = (0..50).map(problem).collect();
    for p in &mut problems {
        p.clear_levels();
        p.task_weights.fill(1.0);
        p.lower.fill(-0.05);
        p.upper.fill(0.05);
        p.set_constraint_rows(1);
        p.constraint_matrix.fill(1.0);
        p.constraint_bound[0] = 0.1;
    }
    let mut solver =
        ActiveSetQp::new(QpSettings::default().with_formulation(QpFormulation::Penalised));
    let mut v = DVector::zeros(8);
    let first = solver.solve(&problems[0], &mut v).unwrap();
    assert!(!first.closed_form && first.bound_violations == 0);
    // The polish step sizes its own buffers on its first polish (not every solve polishes):
    // one pass first, then every solve is counted.
    for p in &problems {
        solver.solve(p, &mut v).unwrap();
    }
    let counts: Vec<u64> = problems
        .iter()
        .map(|p| {
            allocation_counter::measure(|| {
                assert!(!solver.solve(p, &mut v).unwrap().closed_form);
            })
            .count_total
        })
        .collect();
    assert!(
        counts.iter().all(|&c| c == 0),
        "allocations per solve: {counts:?}"
    );
}

#[test]
fn active_set_hierarchy_with_active_bounds_allocates_nothing() {
    // Two levels and task weights: the active set's own hierarchy (one engine per level), with
    // bounds and a row active. Its first solve sizes every level's buffers, and the polish sizes
    // its own on its first polish: one pass first, then every solve is counted.
    let mut problems: Vec<VelocityProblem> = (0..50).map(problem).collect();
    for p in &mut problems {
        p.lower.fill(-0.05);
        p.upper.fill(0.05);
        p.set_constraint_rows(1);
        p.constraint_matrix.fill(1.0);
        p.constraint_bound[0] = 0.1;
    }
    let mut solver =
        ActiveSetQp::new(QpSettings::default().with_formulation(QpFormulation::Penalised));
    let mut v = DVector::zeros(8);
    let first = solver.solve(&problems[0], &mut v).unwrap();
    assert!(!first.closed_form && first.bound_violations == 0);
    assert_eq!(first.levels.len(), 2);
    for p in &problems {
        solver.solve(p, &mut v).unwrap();
    }
    let counts: Vec<u64> = problems
        .iter()
        .map(|p| {
            allocation_counter::measure(|| {
                assert!(!solver.solve(p, &mut v).unwrap().closed_form);
            })
            .count_total
        })
        .collect();
    assert_eq!(solver.clarabel_levels(), 0);
    assert!(
        counts.iter().all(|&c| c == 0),
        "allocations per solve: {counts:?}"
    );
}

//! An exact lexicographic reference written for the tests, independent of the production
//! code: per level one Clarabel QP in `v` alone (objective `1/2 |W^(1/2) (J_k v - b_k)|^2`,
//! the levels above as equalities on what this reference reached for them, the limits), then
//! `1/2 (v - v0)^T M (v - v0)` with every level held. Dense, slow and obviously correct; it
//! shares no code with the solvers under test. The active set uses no Clarabel at all; the
//! Clarabel QP's exact stages use the same method (its own matrices, warm-started solvers and
//! certificate), so for them the test checks the assembly, not the method.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};
use nullspace_solvers::VelocityProblem;

/// The reference's answer, or `None` when Clarabel could not solve a stage to its tolerance
/// (infeasible limits, or a degenerate stage).
pub fn exact_reference(p: &VelocityProblem) -> Option<DVector<f64>> {
    damped_reference(p, &[])
}

/// The reference with level `k` damped by `damping[k]` (`lambda^2`; missing: 0): its stage
/// minimises `|W^(1/2) (J_k v - b_k)|^2 + lambda^2 |v - v0|_M^2`, which is what the closed
/// form's damped correction of that level minimises when no limit binds.
pub fn damped_reference(p: &VelocityProblem, damping: &[f64]) -> Option<DVector<f64>> {
    let n = p.inputs();
    let mut held: Vec<(usize, f64)> = Vec::new();
    for k in 0..p.level_count() {
        let rows = p.level_rows(k);
        let lambda2 = damping.get(k).copied().unwrap_or(0.0);
        let extra = if lambda2 > 0.0 { n } else { 0 };
        let mut a = DMatrix::zeros(rows.len() + extra, n);
        let mut c = DVector::zeros(rows.len() + extra);
        for (i, r) in rows.clone().enumerate() {
            let w = p.task_weights[r].sqrt();
            for j in 0..n {
                a[(i, j)] = w * p.jacobian[(r, j)];
            }
            c[i] = w * p.task_velocity[r];
        }
        for j in 0..extra {
            let w = (lambda2 * p.weights[j]).sqrt();
            a[(rows.len() + j, j)] = w;
            c[rows.len() + j] = w * p.preferred[j];
        }
        let x = stage(p, &a, &c, &held)?;
        for r in rows {
            held.push((r, (0..n).map(|j| p.jacobian[(r, j)] * x[j]).sum()));
        }
    }
    let a = DMatrix::from_diagonal(&p.weights.map(f64::sqrt));
    let c = p.weights.map(f64::sqrt).component_mul(&p.preferred);
    stage(p, &a, &c, &held)
}

/// `min 1/2 |a v - c|^2` subject to the held rows, the bounds and `G v <= h`.
fn stage(
    p: &VelocityProblem,
    a: &DMatrix<f64>,
    c: &DVector<f64>,
    held: &[(usize, f64)],
) -> Option<DVector<f64>> {
    let n = p.inputs();
    let hessian = a.transpose() * a;
    let linear = -(a.transpose() * c);
    // Rows: held equalities, finite upper bounds, finite lower bounds, rows G.
    let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
    for &(r, target) in held {
        rows.push(((0..n).map(|j| p.jacobian[(r, j)]).collect(), target));
    }
    let equalities = rows.len();
    for j in 0..n {
        if p.upper[j].is_finite() {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            rows.push((e, p.upper[j]));
        }
        if p.lower[j].is_finite() {
            let mut e = vec![0.0; n];
            e[j] = -1.0;
            rows.push((e, -p.lower[j]));
        }
    }
    for r in 0..p.constraint_bound.len() {
        let g = (0..n).map(|j| p.constraint_matrix[(r, j)]).collect();
        rows.push((g, p.constraint_bound[r]));
    }
    let dense_a = DMatrix::from_fn(rows.len(), n, |i, j| rows[i].0[j]);
    let b: Vec<f64> = rows.iter().map(|(_, b)| *b).collect();
    let upper = |m: &DMatrix<f64>| {
        let mut triangle = m.clone();
        for i in 0..m.nrows() {
            for j in 0..i {
                triangle[(i, j)] = 0.0;
            }
        }
        triangle
    };
    let p_csc = csc(&upper(&hessian));
    let a_csc = csc(&dense_a);
    let cones = [
        SupportedConeT::ZeroConeT(equalities),
        SupportedConeT::NonnegativeConeT(rows.len() - equalities),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(500)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .unwrap();
    let mut solver =
        DefaultSolver::new(&p_csc, linear.as_slice(), &a_csc, &b, &cones, settings).ok()?;
    solver.solve();
    if std::env::var_os("NULLSPACE_REFERENCE_TRACE").is_some() {
        eprintln!("reference stage: {:?}", solver.solution.status);
    }
    // AlmostSolved meets Clarabel's reduced tolerances (about 1e-6 here): enough for the
    // comparisons, which allow 1e-6 of each level's scale.
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Some(DVector::from_column_slice(&solver.solution.x))
        }
        _ => None,
    }
}

fn csc(m: &DMatrix<f64>) -> CscMatrix<f64> {
    let (rows, cols) = m.shape();
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..cols {
        for i in 0..rows {
            if m[(i, j)] != 0.0 {
                rowval.push(i);
                nzval.push(m[(i, j)]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows, cols, colptr, rowval, nzval)
}

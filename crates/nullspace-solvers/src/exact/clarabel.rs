//! The exact levels by Clarabel's interior point: the same stages as the active set's
//! ([`super`]), each one Clarabel QP in `v` alone.
//!
//! ```text
//! level k:  minimise 1/2 |W_k^(1/2) (J_k v - b_k)|^2   (P = J_k^T W_k J_k, dense)
//! last:     minimise 1/2 (v - v0)^T M (v - v0)        (P = M)
//! both:     subject to J_i v = t_i for the levels held, lo <= v <= hi, G v <= h
//! ```
//!
//! A stage counts only when Clarabel reports it `Solved`; anything short of that (`AlmostSolved`
//! included) gives up, and [`ClarabelQp`](crate::ClarabelQp) answers with the active set's
//! exact levels, which certify their answer, instead.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DVector;

use crate::clarabel_glue::{clarabel_settings, push_input_columns, restart_clock};
use crate::{Damping, QpFailure, QpSettings, SolveReport, SolverError, VelocityProblem};

/// The shape a stage's solver was built for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct StageShape {
    inputs: usize,
    rows: usize,
    /// Task rows held as equalities.
    held: usize,
    /// Whether the objective is the preferred velocity's (diagonal `P`).
    last: bool,
}

/// How one stage ended.
enum Stage {
    Solved,
    /// Short of `Solved` (`AlmostSolved`, the iteration limit, a numerical failure, infeasible
    /// within Clarabel's tolerance): the active set's exact levels answer instead.
    Unsolved,
    /// Stopped by the time limit, the budget of the whole solve.
    Stopped(QpFailure),
}

/// Clarabel's solver of each stage, and the values reached.
#[derive(Default)]
pub(crate) struct ExactClarabel {
    solvers: Vec<Option<(StageShape, DefaultSolver<f64>)>>,
    p_values: Vec<f64>,
    q: Vec<f64>,
    a_values: Vec<f64>,
    b: Vec<f64>,
    targets: Vec<f64>,
    x: Vec<f64>,
    /// Clarabel's iterations over the stages of the last solve.
    pub(crate) iterations: u32,
    free: super::FreeDamping,
    /// The damping `lambda_k^2` each level's stage carried in the last solve.
    dampings: [f64; crate::MAX_LEVELS],
}

impl ExactClarabel {
    /// Solves every stage of `problem` into `v`; `Ok(false)` when a stage was not solved to
    /// Clarabel's tolerance (then `v` holds nothing of use). The time limit is the caller's
    /// budget for the whole solve: a stage stopped by it is [`QpFailure::MaxTime`].
    pub(crate) fn solve(
        &mut self,
        settings: &QpSettings,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
        closed: Option<&SolveReport>,
        damping_rule: Damping,
    ) -> Result<bool, SolverError> {
        // `v` holds the closed form's answer (when `closed` is there), as for the active set.
        self.free
            .prepare(problem, damping_rule, closed, v.as_slice());
        let count = problem.level_count();
        if self.solvers.len() < count + 1 {
            self.solvers.resize_with(count + 1, || None);
        }
        self.targets.resize(problem.task_rows(), 0.0);
        self.iterations = 0;
        for k in 0..=count {
            let (held, last) = if k < count {
                (problem.level_rows(k).start, false)
            } else {
                (problem.task_rows(), true)
            };
            let shape = StageShape {
                inputs: problem.inputs(),
                rows: problem.constraint_bound.len(),
                held,
                last,
            };
            let damping = if last {
                0.0
            } else {
                let damping = self.free.level_damping(closed, k);
                self.dampings[k] = damping;
                damping
            };
            self.write_data(settings, problem, k, shape, damping);
            match self.solve_stage(settings, k, shape) {
                Stage::Solved => v.copy_from_slice(&self.x),
                Stage::Unsolved => return Ok(false),
                Stage::Stopped(status) => {
                    return Err(SolverError::QpFailed {
                        status,
                        iterations: self.iterations,
                    });
                }
            }
            if k < count {
                for r in problem.level_rows(k) {
                    self.targets[r] = (0..problem.inputs())
                        .map(|j| problem.jacobian[(r, j)] * v[j])
                        .sum();
                }
            }
        }
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = vi.clamp(problem.lower[i], problem.upper[i]);
        }
        Ok(true)
    }

    /// The damping of each of the first `count` levels' stages in the last solve.
    pub(crate) fn dampings(&self, count: usize) -> &[f64] {
        &self.dampings[..count.min(crate::MAX_LEVELS)]
    }

    /// Clarabel on the data written for stage `k`; its answer in `self.x` when `Solved`.
    fn solve_stage(&mut self, settings: &QpSettings, k: usize, shape: StageShape) -> Stage {
        let reusable = matches!(&self.solvers[k], Some((built, _)) if *built == shape);
        if !reusable {
            let Some(solver) = self.build(settings, shape) else {
                return Stage::Unsolved;
            };
            self.solvers[k] = Some((shape, solver));
        }
        let Some((_, solver)) = self.solvers[k].as_mut() else {
            return Stage::Unsolved;
        };
        if reusable {
            let updated = solver.update_P(&self.p_values).is_ok()
                && solver.update_q(&self.q).is_ok()
                && solver.update_A(&self.a_values).is_ok()
                && solver.update_b(&self.b).is_ok();
            if !updated {
                return Stage::Unsolved;
            }
        }
        restart_clock(solver);
        solver.solve();
        self.iterations = self.iterations.saturating_add(solver.solution.iterations);
        let solution = &solver.solution;
        match solution.status {
            SolverStatus::Solved if solution.x.iter().all(|x| x.is_finite()) => {
                self.x.clear();
                self.x.extend_from_slice(&solution.x);
                Stage::Solved
            }
            SolverStatus::MaxTime => Stage::Stopped(QpFailure::MaxTime),
            _ => Stage::Unsolved,
        }
    }

    /// P (upper triangle, column by column), q, A (column by column) and b of stage `k`.
    fn write_data(
        &mut self,
        settings: &QpSettings,
        problem: &VelocityProblem,
        k: usize,
        shape: StageShape,
        damping: f64,
    ) {
        let n = shape.inputs;
        self.p_values.clear();
        self.q.clear();
        if shape.last {
            for j in 0..n {
                self.p_values.push(problem.weights[j]);
                self.q.push(-problem.weights[j] * problem.preferred[j]);
            }
        } else {
            let rows = problem.level_rows(k);
            let weighted = |r: usize, j: usize| problem.task_weights[r] * problem.jacobian[(r, j)];
            // Near a singularity, + lambda^2 |v - v0|_M^2 as the closed form damps
            // (`super::level_damping`).
            let damped = |j: usize| damping * problem.weights[j];
            for j in 0..n {
                for i in 0..=j {
                    let diagonal = if i == j { damped(j) } else { 0.0 };
                    self.p_values.push(
                        rows.clone()
                            .map(|r| weighted(r, i) * problem.jacobian[(r, j)])
                            .sum::<f64>()
                            + diagonal,
                    );
                }
            }
            for j in 0..n {
                self.q.push(
                    -rows
                        .clone()
                        .map(|r| weighted(r, j) * problem.task_velocity[r])
                        .sum::<f64>()
                        - damped(j) * problem.preferred[j],
                );
            }
        }
        self.a_values.clear();
        for j in 0..n {
            self.a_values
                .extend(problem.jacobian.column(j).iter().take(shape.held));
            self.a_values.push(1.0);
            self.a_values.push(-1.0);
            self.a_values
                .extend(problem.constraint_matrix.column(j).iter());
        }
        let unbounded = settings.unbounded;
        self.b.clear();
        self.b.extend(&self.targets[..shape.held]);
        self.b
            .extend(problem.upper.iter().map(|&hi| hi.min(unbounded)));
        self.b
            .extend(problem.lower.iter().map(|&lo| -(lo.max(-unbounded))));
        self.b.extend(problem.constraint_bound.iter());
    }

    fn build(&self, settings: &QpSettings, shape: StageShape) -> Option<DefaultSolver<f64>> {
        let n = shape.inputs;
        let p_matrix = if shape.last {
            crate::clarabel_glue::diagonal(&self.p_values)
        } else {
            let mut colptr = vec![0];
            let mut rowval = Vec::with_capacity(self.p_values.len());
            for j in 0..n {
                rowval.extend(0..=j);
                colptr.push(rowval.len());
            }
            CscMatrix::new(n, n, colptr, rowval, self.p_values.clone())
        };
        let mut colptr = vec![0];
        let mut rowval = Vec::with_capacity(self.a_values.len());
        push_input_columns(shape.held, n, shape.rows, &mut colptr, &mut rowval);
        let constraints = shape.held + 2 * n + shape.rows;
        let a_matrix = CscMatrix::new(constraints, n, colptr, rowval, self.a_values.clone());
        let cones = [
            SupportedConeT::ZeroConeT(shape.held),
            SupportedConeT::NonnegativeConeT(2 * n + shape.rows),
        ];
        DefaultSolver::new(
            &p_matrix,
            &self.q,
            &a_matrix,
            &self.b,
            &cones,
            clarabel_settings(settings),
        )
        .ok()
    }
}

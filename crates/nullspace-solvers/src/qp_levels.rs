//! The hierarchical (lexicographic) QP: one Clarabel problem per priority level (Kanoun et al.
//! 2011; Escande et al. 2014). `ActiveSetQp` solves the same sequence, each level by the dense
//! dual active set (`active_set_levels`, with this module's level solve as its fallback); what
//! both share is in `lexicographic`.
//!
//! Level `k` (rows `R_k`, the rows above it `R_<k`) has the variables `v` and one slack per
//! soft task row of levels `1..k`:
//!
//! ```text
//! minimise   1/2 (v - v0)^T M (v - v0) + rho/2 sum_{r in R_<k or R_k} w_r (s_r - s*_r)^2
//! subject to J_r v + s_r = b_r                    (every row r of levels 1..k)
//!            |s_r - s*_r| <= delta_r              (rows of the levels above)
//!            lo <= v <= hi,  G v <= h
//! ```
//!
//! with `s*_r` the slack level `i < k` reached (and `s*_r = 0` for the rows of level `k`).
//!
//! Holding the levels above: their slacks stay variables, confined to a band of half-width
//! `delta_r = BAND (1 + |b_r|)` around the optimum found, instead of fixed equalities
//! `J_i v = b_i - s*_i`. That optimum is only accurate to Clarabel's tolerances (about 1e-8),
//! and when a level above was limited by the bounds its achieved `J_i v` lies on the edge of
//! what the bounds allow, so an exact equality can be infeasible by that tolerance and make
//! the interior-point method fail or crawl. The band always contains the previous answer
//! (BAND is ten times the tolerance), and it is what strictness costs: a lower level can move
//! a higher level's task velocity by at most `delta_r` per row. A hard level 1 (`hard`) has no
//! slack at any level: its equality is exactly the one level 1 was solved with.
//!
//! The active set's answers are exact to rounding, and it would not need the band; it keeps
//! it so that both methods solve the same problems (and agree to 1e-6 rather than to the
//! band's effect on the lower levels).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DVector;

use crate::clarabel_glue::{clarabel_settings, diagonal, push_input_columns, restart_clock};
use crate::lexicographic::{BAND, Progress, Sequence};
use crate::polish::Polisher;
use crate::{QpFailure, QpSettings, SolveReport, SolveStatus, SolverError, VelocityProblem};

/// The shape one level's Clarabel solver was built for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct LevelShape {
    inputs: usize,
    rows: usize,
    /// Task rows of the levels above.
    above: usize,
    /// Task rows of this level.
    level: usize,
    /// Leading task rows without slack (level 1 when hard).
    hard_rows: usize,
}

impl LevelShape {
    fn equalities(&self) -> usize {
        self.above + self.level
    }
    fn slacks(&self) -> usize {
        self.equalities() - self.hard_rows
    }
    fn band(&self) -> usize {
        self.above.saturating_sub(self.hard_rows)
    }
    fn variables(&self) -> usize {
        self.inputs + self.slacks()
    }
    fn inequalities(&self) -> usize {
        2 * self.inputs + self.rows + 2 * self.band()
    }
}

/// Buffers and per-level solvers of the hierarchical QP.
#[derive(Default)]
pub(crate) struct LevelQp {
    solvers: Vec<Option<(LevelShape, DefaultSolver<f64>)>>,
    p_values: Vec<f64>,
    q: Vec<f64>,
    a_values: Vec<f64>,
    b: Vec<f64>,
    sequence: Sequence,
}

impl LevelQp {
    /// Solves the levels of `problem` in turn (the problem is valid; `closed` is the closed-form
    /// hierarchy's report when it was computable, for its projected singular values).
    pub(crate) fn solve(
        &mut self,
        settings: &QpSettings,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
        closed: Option<SolveReport>,
        polisher: &mut Polisher,
    ) -> Result<SolveReport, SolverError> {
        self.sequence.start(problem);
        let hard_rows = hard_rows(settings, problem);
        let mut progress = Progress {
            status: SolveStatus::Solved,
            iterations: 0,
            solved_levels: 0,
        };
        for k in 0..problem.level_count() {
            let (outcome, iterations) = self.solve_level(settings, problem, k, hard_rows, None)?;
            progress.iterations += iterations;
            let level_status = match outcome {
                Ok(status) => status,
                Err(status) if k == 0 => {
                    return Err(SolverError::QpFailed {
                        status,
                        iterations: progress.iterations,
                    });
                }
                // A lower level failed: the answer of the levels above stands.
                Err(_) => {
                    progress.status = SolveStatus::AlmostSolved;
                    break;
                }
            };
            // Strictness guard: a lower level whose answer left the band of the levels above
            // (reduced accuracy) is dropped, and the answer of the levels above stands.
            let x = match self.solvers.get(k) {
                Some(Some((_, solver))) => &solver.solution.x[..],
                _ => &[],
            };
            if !self.sequence.accept(problem, k, hard_rows, x) {
                progress.status = SolveStatus::AlmostSolved;
                break;
            }
            if level_status == SolveStatus::AlmostSolved {
                progress.status = SolveStatus::AlmostSolved;
            }
            progress.solved_levels = k + 1;
        }
        Ok(self.sequence.finish(problem, v, closed, progress, polisher))
    }

    /// Solves level `k` with Clarabel, the levels above held at `slacks` (the slack each task
    /// row reached at its own level; `None`: the ones this hierarchy reached). Returns the
    /// level's status (or why Clarabel stopped) and its iterations; the answer `x = (v, s)` is
    /// then [`solution`](Self::solution)`(k)`.
    pub(crate) fn solve_level(
        &mut self,
        settings: &QpSettings,
        problem: &VelocityProblem,
        k: usize,
        hard_rows: usize,
        slacks: Option<&[f64]>,
    ) -> Result<(Result<SolveStatus, QpFailure>, u32), SolverError> {
        if let Some(slacks) = slacks {
            self.sequence.slacks.clear();
            self.sequence.slacks.extend_from_slice(slacks);
        }
        if self.solvers.len() <= k {
            self.solvers.resize_with(k + 1, || None);
        }
        let rows = problem.level_rows(k);
        let shape = LevelShape {
            inputs: problem.inputs(),
            rows: problem.constraint_bound.len(),
            above: rows.start,
            level: rows.len(),
            hard_rows,
        };
        self.write_data(settings, problem, shape);
        let reusable = matches!(&self.solvers[k], Some((built, _)) if *built == shape);
        if !reusable {
            let solver = self.build(settings, shape)?;
            self.solvers[k] = Some((shape, solver));
        }
        let Some((_, solver)) = self.solvers[k].as_mut() else {
            return Err(SolverError::QpSetup("level solver missing".into()));
        };
        if reusable {
            update(solver, &self.p_values, &self.q, &self.a_values, &self.b)?;
        }
        restart_clock(solver);
        solver.solve();
        let solution = &solver.solution;
        let finite = solution.x.iter().all(|x| x.is_finite());
        let status = match solution.status {
            SolverStatus::Solved if finite => Ok(SolveStatus::Solved),
            SolverStatus::AlmostSolved if finite => Ok(SolveStatus::AlmostSolved),
            _ if !finite => Err(QpFailure::NumericalError),
            other => Err(QpFailure::from(other)),
        };
        Ok((status, solution.iterations))
    }

    /// The answer `x = (v, s)` of the last solve of level `k` (empty before one).
    pub(crate) fn solution(&self, k: usize) -> &[f64] {
        match self.solvers.get(k) {
            Some(Some((_, solver))) => &solver.solution.x,
            _ => &[],
        }
    }

    /// Writes P, q, A, b of the level of `shape` (fixed sparsity per shape; module docs).
    fn write_data(&mut self, settings: &QpSettings, problem: &VelocityProblem, shape: LevelShape) {
        let (n, equalities, hard) = (shape.inputs, shape.equalities(), shape.hard_rows);
        let unbounded = settings.unbounded;
        let rho = settings.rho;
        let slack_rows = hard..equalities;
        self.p_values.clear();
        self.p_values.extend(problem.weights.iter());
        self.p_values
            .extend(slack_rows.clone().map(|r| rho * problem.task_weights[r]));
        self.q.clear();
        self.q.extend(
            problem
                .weights
                .iter()
                .zip(problem.preferred.iter())
                .map(|(w, v0)| -w * v0),
        );
        self.q.extend(slack_rows.clone().map(|r| {
            -rho * problem.task_weights[r]
                * self.sequence.slacks[r]
                * f64::from(u8::from(r < shape.above))
        }));
        self.a_values.clear();
        for j in 0..n {
            self.a_values
                .extend(problem.jacobian.column(j).iter().take(equalities));
            self.a_values.push(1.0);
            self.a_values.push(-1.0);
            self.a_values
                .extend(problem.constraint_matrix.column(j).iter());
        }
        for r in slack_rows.clone() {
            self.a_values.push(1.0);
            if r < shape.above {
                self.a_values.push(1.0);
                self.a_values.push(-1.0);
            }
        }
        self.b.clear();
        self.b.extend(problem.task_velocity.iter().take(equalities));
        self.b
            .extend(problem.upper.iter().map(|&hi| hi.min(unbounded)));
        self.b
            .extend(problem.lower.iter().map(|&lo| -(lo.max(-unbounded))));
        self.b.extend(problem.constraint_bound.iter());
        let band = |r: usize| BAND * (1.0 + problem.task_velocity[r].abs());
        let above = hard..shape.above.max(hard);
        self.b
            .extend(above.clone().map(|r| self.sequence.slacks[r] + band(r)));
        self.b
            .extend(above.map(|r| -(self.sequence.slacks[r] - band(r))));
    }

    /// Builds the Clarabel solver of the level of `shape` from the value buffers.
    fn build(
        &self,
        settings: &QpSettings,
        shape: LevelShape,
    ) -> Result<DefaultSolver<f64>, SolverError> {
        let (n, p, equalities) = (shape.inputs, shape.rows, shape.equalities());
        let variables = shape.variables();
        let p_matrix = diagonal(&self.p_values);
        let mut colptr = Vec::with_capacity(variables + 1);
        let mut rowval = Vec::with_capacity(self.a_values.len());
        colptr.push(0);
        push_input_columns(equalities, n, p, &mut colptr, &mut rowval);
        let band_start = equalities + 2 * n + p;
        for (t, r) in (shape.hard_rows..equalities).enumerate() {
            rowval.push(r);
            if r < shape.above {
                rowval.push(band_start + t);
                rowval.push(band_start + shape.band() + t);
            }
            colptr.push(rowval.len());
        }
        let a_matrix = CscMatrix::new(
            equalities + shape.inequalities(),
            variables,
            colptr,
            rowval,
            self.a_values.clone(),
        );
        let cones = [
            SupportedConeT::ZeroConeT(equalities),
            SupportedConeT::NonnegativeConeT(shape.inequalities()),
        ];
        DefaultSolver::new(
            &p_matrix,
            &self.q,
            &a_matrix,
            &self.b,
            &cones,
            clarabel_settings(settings),
        )
        .map_err(|e| SolverError::QpSetup(e.to_string()))
    }
}

/// Updates a built solver's data in place (same sparsity). Clarabel takes its value updates
/// as sized types, hence `&Vec`.
#[allow(clippy::ptr_arg)]
fn update(
    solver: &mut DefaultSolver<f64>,
    p: &Vec<f64>,
    q: &Vec<f64>,
    a: &Vec<f64>,
    b: &Vec<f64>,
) -> Result<(), SolverError> {
    let setup = |e: clarabel::solver::DataUpdateError| SolverError::QpSetup(e.to_string());
    solver.update_P(p).map_err(setup)?;
    solver.update_q(q).map_err(setup)?;
    solver.update_A(a).map_err(setup)?;
    solver.update_b(b).map_err(setup)?;
    Ok(())
}

/// The leading task rows without slack: level 1's when `settings.hard`, else none.
pub(crate) fn hard_rows(settings: &QpSettings, problem: &VelocityProblem) -> usize {
    if settings.hard {
        problem.level_rows(0).len()
    } else {
        0
    }
}

//! The constrained solver: a Clarabel QP with input bounds and inequality rows, certified
//! against the closed form and skipped when the closed form already satisfies every limit.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DVector;

use crate::clarabel_glue::{clarabel_settings, diagonal, push_input_columns, restart_clock};
use crate::polish::Polisher;
use crate::pseudo_inverse::{bound_violations, row_violations};
use crate::qp_levels::LevelQp;
use crate::report::{LevelReport, LevelReports};
use crate::{
    Damping, PseudoInverse, QpFailure, RedundancySolver, SolveReport, SolveStatus, SolverError,
    VelocityProblem,
};

/// Settings of [`ClarabelQp`]; set them with the `with_*` methods (the struct grows), e.g.
///
/// ```
/// use nullspace_solvers::QpSettings;
/// let settings = QpSettings::default().with_fast_path(false).with_max_iter(100);
/// assert_eq!((settings.fast_path, settings.max_iter, settings.rho), (false, 100, 1e6));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct QpSettings {
    /// Weight `rho` of the task slack: large, so that the task dominates and the slack is used
    /// only when the bounds make the task impossible.
    pub rho: f64,
    /// No slack: `J v = b` is a hard constraint and an impossible task is a reported failure.
    /// With priority levels only level 1 is hard; the lower levels keep their slack.
    pub hard: bool,
    /// Answer with the closed form when it already satisfies every bound and row.
    pub fast_path: bool,
    /// Interior-point iteration limit per solve: what bounds a solve by default, so that
    /// results never depend on how busy the machine is.
    pub max_iter: u32,
    /// Wall-time limit per solve in seconds; `inf` (the default) for none.
    ///
    /// Opt-in for deployment, where a late command is worse than a fallback one. A finite
    /// limit makes results depend on timing: a busy machine or a debug build reaches it
    /// sooner, the solve ends as [`QpFailure::MaxTime`] and the controller sends its
    /// fallback. Each solve gets the whole limit (Clarabel's own clock is reset before every
    /// solve; it otherwise keeps counting its post-processing across solves).
    pub time_limit: f64,
    /// Magnitude that stands for an infinite bound (Clarabel needs finite data); not read
    /// from scenario files.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub unbounded: f64,
    /// Which QP method answers when the closed form breaks a limit (scenario files:
    /// `method = "clarabel"` or `"active-set"`). Read by whoever builds the solver, e.g.
    /// [`QpMethod::solver`]; [`ClarabelQp`] and [`ActiveSetQp`](crate::ActiveSetQp) themselves
    /// are each one method. The active set reads `max_iter` as a floor of its own add/drop
    /// limit and ignores `time_limit` (its worst case is fixed by the shape).
    pub method: QpMethod,
    /// What the levels minimise when a limit is active (scenario files: `formulation =
    /// "exact"` or `"penalised"`): each level at its exact optimum (the default), or the
    /// slack-penalised problem whose levels trade `1/rho` of their residual for the preferred
    /// velocity. The active set reads it; Clarabel solves the penalised problem.
    pub formulation: QpFormulation,
}

/// What a QP's levels minimise when the closed form breaks a limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
#[non_exhaustive]
pub enum QpFormulation {
    /// Level by level, each at its exact optimum with the levels above held at what they
    /// reached, then the preferred velocity among all their optima (the active set's exact
    /// lexicographic least squares).
    #[default]
    Exact,
    /// `min 1/2 (v - v0)^T M (v - v0) + rho/2 |s|^2` per level, the slacks above held in a
    /// band: each level is off its optimum by about `1/rho` of the preferred velocity's pull.
    Penalised,
}

/// The method of a QP solve: Clarabel's interior point or the dense dual active set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
#[non_exhaustive]
pub enum QpMethod {
    /// [`ClarabelQp`], interior point: the reference.
    Clarabel,
    /// [`ActiveSetQp`](crate::ActiveSetQp), a certified dense dual active-set method (the
    /// default): the same optimum as Clarabel on 100,000 random problems, 20-35x faster; with
    /// priority levels, the same lexicographic hierarchy with one active-set solve per level.
    #[default]
    ActiveSet,
}

impl QpMethod {
    /// Its name in scenario files (`clarabel`, `active-set`).
    pub fn name(self) -> &'static str {
        match self {
            QpMethod::Clarabel => "clarabel",
            QpMethod::ActiveSet => "active-set",
        }
    }

    /// The solver of this method with `settings` and closed-form `damping`.
    pub fn solver(self, settings: QpSettings, damping: Damping) -> Box<dyn RedundancySolver> {
        match self {
            QpMethod::Clarabel => Box::new(ClarabelQp::with_damping(settings, damping)),
            QpMethod::ActiveSet => Box::new(crate::ActiveSetQp::with_damping(settings, damping)),
        }
    }
}

impl Default for QpSettings {
    fn default() -> Self {
        QpSettings {
            rho: 1e6,
            hard: false,
            fast_path: true,
            max_iter: 50,
            time_limit: f64::INFINITY,
            unbounded: 1e4,
            method: QpMethod::ActiveSet,
            formulation: QpFormulation::Exact,
        }
    }
}

impl QpSettings {
    /// With slack weight `rho`.
    pub fn with_rho(mut self, rho: f64) -> Self {
        self.rho = rho;
        self
    }

    /// With the task as a hard constraint (`true`) or slack (`false`).
    pub fn with_hard(mut self, hard: bool) -> Self {
        self.hard = hard;
        self
    }

    /// With the closed-form fast path on or off.
    pub fn with_fast_path(mut self, fast_path: bool) -> Self {
        self.fast_path = fast_path;
        self
    }

    /// With at most `max_iter` interior-point iterations per solve.
    pub fn with_max_iter(mut self, max_iter: u32) -> Self {
        self.max_iter = max_iter;
        self
    }

    /// With a wall-time limit per solve in seconds (`inf` for none).
    pub fn with_time_limit(mut self, time_limit: f64) -> Self {
        self.time_limit = time_limit;
        self
    }

    /// With `method` answering when the closed form breaks a limit.
    pub fn with_method(mut self, method: QpMethod) -> Self {
        self.method = method;
        self
    }

    /// With the levels' `formulation`.
    pub fn with_formulation(mut self, formulation: QpFormulation) -> Self {
        self.formulation = formulation;
        self
    }

    /// With `unbounded` standing for an infinite bound.
    pub fn with_unbounded(mut self, unbounded: f64) -> Self {
        self.unbounded = unbounded;
        self
    }
}

/// What the closed-form fast path of a QP found.
pub(crate) enum FastPath {
    /// The closed form breaks no bound or row and is undamped: it is the QP's optimum.
    Answer(SolveReport),
    /// The QP must solve; the closed form's report, when it was computable.
    Candidate(Option<SolveReport>),
}

/// The fast path both QPs share: the closed form validates the problem and is the candidate;
/// when it satisfies every bound and row (and `settings.fast_path`), it is the answer. An
/// overflowing closed form is no candidate, and the QP (which scales the problem) still tries.
pub(crate) fn fast_path(
    closed_form: &mut PseudoInverse,
    settings: &QpSettings,
    problem: &VelocityProblem,
    v: &mut DVector<f64>,
) -> Result<FastPath, SolverError> {
    let closed = match closed_form.solve(problem, v) {
        Ok(closed) => closed,
        Err(SolverError::Overflow { .. }) => return Ok(FastPath::Candidate(None)),
        Err(invalid) => return Err(invalid),
    };
    let satisfied = closed.bound_violations == 0 && closed.row_violations == 0;
    // The exact levels damp a level as the closed form does, so a damped closed form that
    // breaks nothing is their optimum too; the penalised levels do not damp.
    let optimal = match closed.status {
        SolveStatus::Solved => true,
        SolveStatus::Damped => settings.formulation == QpFormulation::Exact,
        SolveStatus::AlmostSolved => false,
    };
    if settings.fast_path && satisfied && optimal {
        Ok(FastPath::Answer(closed))
    } else {
        Ok(FastPath::Candidate(Some(closed)))
    }
}

/// The shape the current Clarabel solver was built for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Shape {
    tasks: usize,
    inputs: usize,
    rows: usize,
    hard: bool,
}

impl Shape {
    fn variables(&self) -> usize {
        if self.hard {
            self.inputs
        } else {
            self.inputs + self.tasks
        }
    }

    fn constraints(&self) -> usize {
        self.tasks + 2 * self.inputs + self.rows
    }
}

/// `min 1/2 (v - v0)^T M (v - v0) + rho/2 |s|^2  s.t.  J v + s = b,  lo <= v <= hi,  G v <= h`
/// (docs/design.md section 4), solved by Clarabel's interior-point method.
///
/// With nothing active the optimum is the closed form (up to `O(1/rho)` from the slack), so the
/// fast path computes the closed form first and returns it whenever it satisfies every bound
/// and row. Otherwise one Clarabel solver, built for the problem's shape, is updated in place
/// (`update_P`, `update_q`, `update_A`, `update_b`; presolve off) and re-solved. Solutions are
/// projected onto the box `lo <= v <= hi` to remove interior-point tolerance (at most the
/// solver's feasibility tolerance), then polished: with the active bounds read from Clarabel's
/// answer fixed, the closed form of the rest gives the exact optimum whenever the task is
/// feasible and the KKT signs hold (no `O(1/rho)` bias from the slack). `Solved` and `AlmostSolved` give a command; any other
/// Clarabel status is a [`SolverError::QpFailed`] carrying it.
///
/// With priority levels ([`VelocityProblem::set_levels`]) it solves one QP per level, the
/// lexicographic hierarchy of Kanoun et al. and Escande et al.: level `k` minimises
/// `1/2 (v - v0)^T M (v - v0) + rho/2 |s_k|_W^2` subject to `J_k v + s_k = b_k`, the levels
/// above held at the slacks they reached, and every bound and row. Each level keeps its own
/// Clarabel solver, reused while the shape stays. The closed-form hierarchy is the fast path
/// (when it is undamped and breaks no limit). The answer of the last level is polished like a
/// single level's, by the closed-form hierarchy with the active bounds fixed, accepted when it
/// keeps every limit and meets every level at least as well. Strictness holds to the band (a
/// lower level moves a feasible higher level's `J_i v` by at most about 1e-7) between
/// unpolished answers; when polishing succeeds for one problem and not for a neighbouring one,
/// the two differ by the `O(1/rho)` slack bias polishing removes (up to 1.7e-5 with `rho =
/// 1e6` on random problems). With `hard`, level 1 is a hard equality and the
/// lower levels are soft. See the `qp_levels` module documentation for how the levels above
/// are held.
///
/// ```
/// use nalgebra::DVector;
/// use nullspace_solvers::{ClarabelQp, RedundancySolver, VelocityProblem};
/// let mut problem = VelocityProblem::new(1, 2);
/// problem.jacobian.copy_from_slice(&[1.0, 1.0]);
/// problem.task_velocity[0] = 2.0;
/// problem.upper[0] = 0.5; // the closed form would give v = (1, 1)
/// let mut v = DVector::zeros(2);
/// let report = ClarabelQp::default().solve(&problem, &mut v).unwrap();
/// assert!(!report.closed_form);
/// assert!((v[0] - 0.5).abs() < 1e-6 && (v[1] - 1.5).abs() < 1e-6);
/// ```
pub struct ClarabelQp {
    settings: QpSettings,
    closed_form: PseudoInverse,
    solver: Option<(Shape, DefaultSolver<f64>)>,
    p_values: Vec<f64>,
    q: Vec<f64>,
    a_values: Vec<f64>,
    b: Vec<f64>,
    violated: Vec<usize>,
    row_values: DVector<f64>,
    residual: DVector<f64>,
    polisher: Polisher,
    levels: LevelQp,
    /// The certified active set on the same (penalised) problem, for answers Clarabel does not
    /// certify: built on the first.
    certified: Option<Box<crate::ActiveSetQp>>,
    /// The exact levels by Clarabel, and by the active set when a stage is not solved.
    exact_clarabel: crate::exact::ExactClarabel,
    exact: crate::exact::ExactLevels,
    /// The closed form's answer of the solve under way (the exact levels' damping reads it).
    closed_command: DVector<f64>,
}

impl Default for ClarabelQp {
    fn default() -> Self {
        ClarabelQp::new(QpSettings::default())
    }
}

impl std::fmt::Debug for ClarabelQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClarabelQp")
            .field("settings", &self.settings)
            .finish_non_exhaustive()
    }
}

impl ClarabelQp {
    /// A QP solver with `settings`.
    pub fn new(settings: QpSettings) -> Self {
        ClarabelQp::with_damping(settings, Damping::default())
    }

    /// A QP solver whose closed-form fast path uses `damping` near singularities.
    pub fn with_damping(settings: QpSettings, damping: Damping) -> Self {
        ClarabelQp {
            settings,
            closed_form: PseudoInverse::with_damping(damping),
            solver: None,
            p_values: Vec::new(),
            q: Vec::new(),
            a_values: Vec::new(),
            b: Vec::new(),
            violated: Vec::new(),
            row_values: DVector::zeros(0),
            residual: DVector::zeros(0),
            polisher: Polisher::default(),
            levels: LevelQp::default(),
            certified: None,
            exact_clarabel: crate::exact::ExactClarabel::default(),
            exact: crate::exact::ExactLevels::default(),
            closed_command: DVector::zeros(0),
        }
    }

    /// The answer of the certified active set on the same penalised problem, when Clarabel's
    /// own stopped short (`AlmostSolved`) or left a level unsolved; `clarabel` is Clarabel's
    /// report, kept when the active set does no better.
    fn certified_instead(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
        clarabel: SolveReport,
    ) -> Result<SolveReport, SolverError> {
        let settings = self
            .settings
            .with_formulation(QpFormulation::Penalised)
            .with_fast_path(false);
        let certified = self
            .certified
            .get_or_insert_with(|| Box::new(crate::ActiveSetQp::new(settings)));
        let mut answer = DVector::zeros(problem.inputs());
        match certified.solve(problem, &mut answer) {
            Ok(report) if report.status == SolveStatus::Solved => {
                v.copy_from(&answer);
                Ok(report)
            }
            // Neither certifies the answer: Clarabel's stands, and says so.
            _ => Ok(clarabel),
        }
    }

    /// The settings in use.
    pub fn settings(&self) -> QpSettings {
        self.settings
    }

    /// Checks the settings, naming the field at fault.
    pub fn validate_settings(settings: &QpSettings) -> Result<(), SolverError> {
        let finite_positive = "it must be positive and finite";
        let checks = [
            (
                "rho",
                settings.rho,
                settings.rho > 0.0 && settings.rho.is_finite(),
                finite_positive,
            ),
            (
                "time_limit",
                settings.time_limit,
                settings.time_limit > 0.0,
                "it must be positive seconds (inf for none)",
            ),
            (
                "unbounded",
                settings.unbounded,
                settings.unbounded > 0.0 && settings.unbounded.is_finite(),
                finite_positive,
            ),
            (
                "max_iter",
                settings.max_iter as f64,
                settings.max_iter > 0,
                "it must be at least 1",
            ),
        ];
        match checks.iter().find(|(_, _, ok, _)| !ok) {
            Some(&(field, value, _, expected)) => Err(SolverError::InvalidSetting {
                field,
                value,
                expected,
            }),
            None => Ok(()),
        }
    }

    fn clarabel_settings(&self) -> DefaultSettings<f64> {
        clarabel_settings(&self.settings)
    }

    /// Writes P, q, A, b for `problem` into the value buffers (fixed sparsity per shape).
    fn write_data(&mut self, problem: &VelocityProblem, shape: Shape) {
        let (m, n) = (shape.tasks, shape.inputs);
        let unbounded = self.settings.unbounded;
        self.p_values.clear();
        self.p_values.extend(problem.weights.iter());
        self.q.clear();
        self.q.extend(
            problem
                .weights
                .iter()
                .zip(problem.preferred.iter())
                .map(|(w, v0)| -w * v0),
        );
        if !shape.hard {
            self.p_values
                .extend(std::iter::repeat_n(self.settings.rho, m));
            self.q.extend(std::iter::repeat_n(0.0, m));
        }
        // A, column by column: v_j has its J column, +1 (upper bound), -1 (lower bound), its G
        // column; slack s_i has +1 in task row i.
        self.a_values.clear();
        for j in 0..n {
            self.a_values.extend(problem.jacobian.column(j).iter());
            self.a_values.push(1.0);
            self.a_values.push(-1.0);
            self.a_values
                .extend(problem.constraint_matrix.column(j).iter());
        }
        if !shape.hard {
            self.a_values.extend(std::iter::repeat_n(1.0, m));
        }
        self.b.clear();
        self.b.extend(problem.task_velocity.iter());
        self.b
            .extend(problem.upper.iter().map(|&hi| hi.min(unbounded)));
        self.b
            .extend(problem.lower.iter().map(|&lo| -(lo.max(-unbounded))));
        self.b.extend(problem.constraint_bound.iter());
    }

    /// Builds a Clarabel solver for `shape` from the current value buffers.
    fn build(&self, shape: Shape) -> Result<DefaultSolver<f64>, SolverError> {
        let (m, n, p) = (shape.tasks, shape.inputs, shape.rows);
        let variables = shape.variables();
        let p_matrix = diagonal(&self.p_values);
        let mut colptr = Vec::with_capacity(variables + 1);
        let mut rowval = Vec::with_capacity(self.a_values.len());
        colptr.push(0);
        push_input_columns(m, n, p, &mut colptr, &mut rowval);
        if !shape.hard {
            for i in 0..m {
                rowval.push(i);
                colptr.push(rowval.len());
            }
        }
        let a_matrix = CscMatrix::new(
            shape.constraints(),
            variables,
            colptr,
            rowval,
            self.a_values.clone(),
        );
        let cones = [
            SupportedConeT::ZeroConeT(m),
            SupportedConeT::NonnegativeConeT(2 * n + p),
        ];
        DefaultSolver::new(
            &p_matrix,
            &self.q,
            &a_matrix,
            &self.b,
            &cones,
            self.clarabel_settings(),
        )
        .map_err(|e| SolverError::QpSetup(e.to_string()))
    }

    fn update(&mut self) -> Result<(), SolverError> {
        let (_, solver) = self.solver.as_mut().expect("built before update");
        let setup = |e: clarabel::solver::DataUpdateError| SolverError::QpSetup(e.to_string());
        solver.update_P(&self.p_values).map_err(setup)?;
        solver.update_q(&self.q).map_err(setup)?;
        solver.update_A(&self.a_values).map_err(setup)?;
        solver.update_b(&self.b).map_err(setup)?;
        Ok(())
    }
}

impl RedundancySolver for ClarabelQp {
    fn name(&self) -> &'static str {
        "qp"
    }

    fn solve(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<SolveReport, SolverError> {
        ClarabelQp::validate_settings(&self.settings)?;
        let closed = match fast_path(&mut self.closed_form, &self.settings, problem, v)? {
            FastPath::Answer(report) => return Ok(report),
            FastPath::Candidate(closed) => closed,
        };
        if self.settings.formulation == QpFormulation::Exact {
            let damping = self.closed_form.damping();
            // The closed form's answer, which the active set's stages read if Clarabel fails.
            if self.closed_command.len() != v.len() {
                self.closed_command = DVector::zeros(v.len());
            }
            self.closed_command.copy_from(v);
            let solved =
                self.exact_clarabel
                    .solve(&self.settings, problem, v, closed.as_ref(), damping)?;
            // A hard level 1 is decided at the stage tolerance, finer than Clarabel's.
            let hard_met = !self.settings.hard || crate::exact::level_met(problem, v.as_slice(), 0);
            if solved && hard_met {
                let iterations = self.exact_clarabel.iterations;
                let dampings = self.exact_clarabel.dampings(problem.level_count());
                return Ok(self
                    .exact
                    .report_of(problem, v, closed, iterations, dampings));
            }
            // A stage short of Clarabel's tolerance: the active set's exact levels, certified.
            v.copy_from(&self.closed_command);
            return self
                .exact
                .solve(&self.settings, problem, v, closed, damping);
        }
        if !problem.is_single_level() {
            let report =
                self.levels
                    .solve(&self.settings, problem, v, closed, &mut self.polisher)?;
            if report.status == SolveStatus::AlmostSolved {
                return self.certified_instead(problem, v, report);
            }
            return Ok(report);
        }
        let (m, n) = problem.jacobian.shape();
        let shape = Shape {
            tasks: m,
            inputs: n,
            rows: problem.constraint_bound.len(),
            hard: self.settings.hard,
        };
        self.write_data(problem, shape);
        match &self.solver {
            Some((built, _)) if *built == shape => self.update()?,
            _ => {
                let solver = self.build(shape)?;
                self.solver = Some((shape, solver));
            }
        }
        let (_, solver) = self.solver.as_mut().expect("built above");
        restart_clock(solver);
        solver.solve();
        let solution = &solver.solution;
        let status = match solution.status {
            SolverStatus::Solved => SolveStatus::Solved,
            SolverStatus::AlmostSolved => SolveStatus::AlmostSolved,
            other => {
                return Err(SolverError::QpFailed {
                    status: QpFailure::from(other),
                    iterations: solution.iterations,
                });
            }
        };
        if solution.x.iter().any(|x| !x.is_finite()) {
            return Err(SolverError::QpFailed {
                status: QpFailure::NumericalError,
                iterations: solution.iterations,
            });
        }
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = solution.x[i].clamp(problem.lower[i], problem.upper[i]);
        }
        let polished = match self.polisher.polish(problem, v) {
            Some(exact) => {
                v.copy_from(exact);
                true
            }
            None => false,
        };
        let slack_norm = if shape.hard || polished {
            0.0
        } else {
            solution.x[n..].iter().map(|s| s * s).sum::<f64>().sqrt()
        };
        if self.residual.len() != m {
            self.residual = DVector::zeros(m);
        }
        self.residual.copy_from(&problem.task_velocity);
        self.residual.gemv(1.0, &problem.jacobian, v, -1.0);
        let residual_norm = self.residual.norm();
        let iterations = solution.iterations;
        let (bound_count, worst_bound) = bound_violations(problem, v, &mut self.violated);
        if self.row_values.len() != shape.rows {
            self.row_values = DVector::zeros(shape.rows);
        }
        let (row_count, worst_row) = row_violations(problem, v, &mut self.row_values);
        let mut levels = LevelReports::default();
        let mut level = LevelReport::new(m, residual_norm, problem.task_velocity.norm());
        level.projected_min_singular_value = closed
            .and_then(|c| c.levels.first().map(|l| l.projected_min_singular_value))
            .unwrap_or(f64::NAN);
        level.slack_norm = slack_norm;
        levels.push(level);
        let report = SolveReport {
            status,
            iterations,
            closed_form: false,
            damping: 0.0,
            min_eigenvalue: closed.map_or(f64::NAN, |c| c.min_eigenvalue),
            residual_norm,
            slack_norm,
            bound_violations: bound_count,
            worst_bound_violation: worst_bound,
            row_violations: row_count,
            worst_row_violation: worst_row,
            levels,
        };
        if status == SolveStatus::AlmostSolved {
            // Not solved to tolerance: never used unless the active set certifies no better.
            return self.certified_instead(problem, v, report);
        }
        Ok(report)
    }
}

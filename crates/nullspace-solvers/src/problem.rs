//! The velocity problem every redundancy solver answers.

use nalgebra::{DMatrix, DVector};

use crate::error::MIN_WEIGHT;
use crate::{MAX_LEVELS, SolverError};

/// One step's redundancy-resolution problem (docs/design.md section 4):
///
/// ```text
/// minimise  1/2 (v - v0)^T M (v - v0)   subject to   J v = b,   lo <= v <= hi,   G v <= h
/// ```
///
/// `J` is the m x n task Jacobian, `b` the task velocity, `v0` the preferred velocity from the
/// secondary objectives, `M = diag(weights)`. Bounds default to infinite and `G` to zero rows.
/// The buffers are owned and reused: fill them in place every step.
///
/// Strict priorities: [`set_levels`](Self::set_levels) splits the task rows into consecutive
/// levels 1..N (level 1 highest, the first rows). Each level is met as well as it can be in
/// the null space of the levels above, and the objectives (`v0`) act in the null space of
/// all levels. Within a level, [`task_weights`](Self::task_weights) weight the rows' least
/// squares. By default there is one level holding every row, with unit weights: exactly the
/// problem above.
///
/// ```
/// use nullspace_solvers::VelocityProblem;
/// let mut problem = VelocityProblem::new(1, 2);
/// problem.jacobian[(0, 0)] = 1.0;
/// problem.jacobian[(0, 1)] = 1.0;
/// problem.task_velocity[0] = 2.0;
/// assert!(problem.validate().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityProblem {
    /// Task Jacobian `J` (m x n).
    pub jacobian: DMatrix<f64>,
    /// Task velocity `b` (m).
    pub task_velocity: DVector<f64>,
    /// Preferred velocity `v0` (n).
    pub preferred: DVector<f64>,
    /// Diagonal of the input weight matrix `M` (n, positive; default ones).
    pub weights: DVector<f64>,
    /// Lower bounds `lo` (n; `-inf` when unbounded).
    pub lower: DVector<f64>,
    /// Upper bounds `hi` (n; `+inf` when unbounded).
    pub upper: DVector<f64>,
    /// Inequality rows `G` (p x n; p may be zero).
    pub constraint_matrix: DMatrix<f64>,
    /// Right-hand sides `h` (p).
    pub constraint_bound: DVector<f64>,
    /// Weights of the task rows within their level (m, positive and finite; default ones):
    /// a level that cannot be met exactly is solved in the least squares of
    /// `|W_k^(1/2) (J_k v - b_k)|`.
    pub task_weights: DVector<f64>,
    /// Rows per priority level; empty for one level holding every row.
    levels: Vec<usize>,
}

impl VelocityProblem {
    /// A problem with `m` task rows and `n` inputs: zero `J`, `b`, `v0`, unit weights, no bounds.
    pub fn new(m: usize, n: usize) -> Self {
        VelocityProblem {
            jacobian: DMatrix::zeros(m, n),
            task_velocity: DVector::zeros(m),
            preferred: DVector::zeros(n),
            weights: DVector::from_element(n, 1.0),
            lower: DVector::from_element(n, f64::NEG_INFINITY),
            upper: DVector::from_element(n, f64::INFINITY),
            constraint_matrix: DMatrix::zeros(0, n),
            constraint_bound: DVector::zeros(0),
            task_weights: DVector::from_element(m, 1.0),
            levels: Vec::new(),
        }
    }

    /// Splits the task rows into consecutive priority levels of `rows[0], rows[1], ...` rows
    /// (level 1, the highest, is the first `rows[0]` rows of `J` and `b`).
    ///
    /// Every level needs at least one row, the counts must add up to the task rows `m`, and
    /// there may be at most [`MAX_LEVELS`] levels; otherwise the levels are left unchanged
    /// and the error says which rule failed. `&[]` and `&[m]` both mean one level. Allocates
    /// only when the number of levels grows past any earlier one.
    ///
    /// ```
    /// use nullspace_solvers::{PseudoInverse, RedundancySolver, VelocityProblem};
    /// use nalgebra::DVector;
    /// // Level 1: v0 + v1 = 2. Level 2 (conflicting in part): v0 = 3, v1 = 0.
    /// let mut problem = VelocityProblem::new(3, 2);
    /// problem.jacobian.copy_from_slice(&[1.0, 1.0, 0.0, 1.0, 0.0, 1.0]); // column-major
    /// problem.task_velocity.copy_from_slice(&[2.0, 3.0, 0.0]);
    /// problem.set_levels(&[1, 2]).unwrap();
    /// assert!(problem.set_levels(&[1, 1]).is_err()); // 2 rows, not 3
    /// let mut v = DVector::zeros(2);
    /// let report = PseudoInverse::default().solve(&problem, &mut v).unwrap();
    /// assert!((v[0] + v[1] - 2.0).abs() < 1e-12); // level 1 holds exactly
    /// assert!(report.levels[0].met && !report.levels[1].met);
    /// ```
    pub fn set_levels(&mut self, rows: &[usize]) -> Result<(), SolverError> {
        check_levels(rows, self.task_rows())?;
        self.levels.clear();
        self.levels.extend_from_slice(rows);
        Ok(())
    }

    /// Back to one level holding every task row.
    pub fn clear_levels(&mut self) {
        self.levels.clear();
    }

    /// The rows per level as set by [`set_levels`](Self::set_levels); empty for one level.
    pub fn levels(&self) -> &[usize] {
        &self.levels
    }

    /// Number of priority levels (at least 1).
    pub fn level_count(&self) -> usize {
        self.levels.len().max(1)
    }

    /// The task rows of level `k` (0-based: `k = 0` is level 1); empty past the last level.
    pub fn level_rows(&self, k: usize) -> std::ops::Range<usize> {
        if self.levels.is_empty() {
            return if k == 0 { 0..self.task_rows() } else { 0..0 };
        }
        match self.levels.get(k) {
            Some(&rows) => {
                let start: usize = self.levels[..k].iter().sum();
                start..start + rows
            }
            None => 0..0,
        }
    }

    /// One level and unit task weights: the problem of paper eq. 7, solved by the original path.
    pub(crate) fn is_single_level(&self) -> bool {
        self.level_count() == 1 && self.task_weights.iter().all(|&w| w == 1.0)
    }

    /// Number of task rows `m`.
    pub fn task_rows(&self) -> usize {
        self.jacobian.nrows()
    }

    /// Number of inputs `n`.
    pub fn inputs(&self) -> usize {
        self.jacobian.ncols()
    }

    /// Resizes the inequality rows to `p`, zeroed (allocates only when `p` grows past capacity).
    pub fn set_constraint_rows(&mut self, p: usize) {
        let n = self.inputs();
        if self.constraint_matrix.nrows() != p {
            self.constraint_matrix = DMatrix::zeros(p, n);
            self.constraint_bound = DVector::zeros(p);
        } else {
            self.constraint_matrix.fill(0.0);
            self.constraint_bound.fill(0.0);
        }
    }

    /// Checks sizes, finiteness, weights and bounds, naming the part at fault.
    pub fn validate(&self) -> Result<(), SolverError> {
        self.validate_shape()?;
        finite("Jacobian J (column-major)", self.jacobian.as_slice())?;
        finite("task velocity b", self.task_velocity.as_slice())?;
        finite("preferred velocity v0", self.preferred.as_slice())?;
        finite(
            "constraint matrix G (column-major)",
            self.constraint_matrix.as_slice(),
        )?;
        finite("constraint bound h", self.constraint_bound.as_slice())?;
        self.validate_bounds()
    }

    /// Checks what changes only with the problem's shape and settings, not from step to step:
    /// sizes, levels, input weights and task weights. A caller that checked these once and since
    /// changed only `J`, `b`, `v0`, the bounds, `G` and `h` may use
    /// [`RedundancySolver::solve_shape_validated`](crate::RedundancySolver::solve_shape_validated).
    pub fn validate_shape(&self) -> Result<(), SolverError> {
        let (m, n) = self.jacobian.shape();
        let vector_len = |what, v: &DVector<f64>, expected: usize| {
            if v.len() == expected {
                Ok(())
            } else {
                Err(SolverError::DimensionMismatch {
                    what,
                    expected: expected.to_string(),
                    found: v.len().to_string(),
                })
            }
        };
        vector_len("task velocity b", &self.task_velocity, m)?;
        vector_len("preferred velocity v0", &self.preferred, n)?;
        vector_len("weights", &self.weights, n)?;
        vector_len("lower bounds", &self.lower, n)?;
        vector_len("upper bounds", &self.upper, n)?;
        vector_len("task weights", &self.task_weights, m)?;
        if !self.levels.is_empty() {
            check_levels(&self.levels, m)?;
        }
        let p = self.constraint_bound.len();
        if self.constraint_matrix.shape() != (p, n) {
            return Err(SolverError::DimensionMismatch {
                what: "constraint matrix G",
                expected: format!("{p} x {n}"),
                found: format!(
                    "{} x {}",
                    self.constraint_matrix.nrows(),
                    self.constraint_matrix.ncols()
                ),
            });
        }
        let valid_weight = |w: f64| w.is_finite() && w >= MIN_WEIGHT;
        let weights_ok = self
            .weights
            .as_slice()
            .iter()
            .fold(true, |ok, &w| ok & valid_weight(w));
        if let Some(index) = (!weights_ok)
            .then(|| {
                self.weights
                    .as_slice()
                    .iter()
                    .position(|&w| !valid_weight(w))
            })
            .flatten()
        {
            return Err(SolverError::InvalidWeight {
                index,
                value: self.weights[index],
            });
        }
        if let Some(index) = self.task_weights.iter().position(|&w| !valid_weight(w)) {
            return Err(SolverError::InvalidTaskWeight {
                index,
                value: self.task_weights[index],
            });
        }
        Ok(())
    }

    /// Checks that no lower bound is above its upper bound (nor NaN).
    fn validate_bounds(&self) -> Result<(), SolverError> {
        let bounds_ok = self
            .lower
            .as_slice()
            .iter()
            .zip(self.upper.as_slice().iter())
            .fold(true, |ok, (&lo, &hi)| ok & (lo <= hi));
        if bounds_ok {
            return Ok(());
        }
        for (index, (&lower, &upper)) in self
            .lower
            .as_slice()
            .iter()
            .zip(self.upper.as_slice().iter())
            .enumerate()
        {
            if lower.is_nan() || upper.is_nan() || lower > upper {
                return Err(SolverError::CrossedBounds {
                    index,
                    lower,
                    upper,
                });
            }
        }
        Ok(())
    }
}

/// The rules of [`VelocityProblem::set_levels`] for `m` task rows.
fn check_levels(rows: &[usize], m: usize) -> Result<(), SolverError> {
    let invalid = |problem: String| SolverError::InvalidLevels {
        levels: format!("{rows:?}"),
        problem,
    };
    if rows.len() > MAX_LEVELS {
        return Err(invalid(format!(
            "has {} levels, at most {MAX_LEVELS} are supported",
            rows.len()
        )));
    }
    if let Some(k) = rows.iter().position(|&r| r == 0) {
        return Err(invalid(format!("level {} has no rows", k + 1)));
    }
    let total: usize = rows.iter().sum();
    if total != m {
        return Err(invalid(format!(
            "hold {total} rows in all, the task has {m}"
        )));
    }
    Ok(())
}

fn finite(what: &'static str, values: &[f64]) -> Result<(), SolverError> {
    // Branch-free scan for the common, valid case; the position is looked up only on failure.
    if values.iter().fold(true, |ok, x| ok & x.is_finite()) {
        return Ok(());
    }
    match values.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(SolverError::NonFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

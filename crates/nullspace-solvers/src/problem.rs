//! The velocity problem every redundancy solver answers.

use nalgebra::{DMatrix, DVector};

use crate::SolverError;
use crate::error::MIN_WEIGHT;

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
        }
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
        finite("Jacobian J (column-major)", self.jacobian.as_slice())?;
        finite("task velocity b", self.task_velocity.as_slice())?;
        finite("preferred velocity v0", self.preferred.as_slice())?;
        finite(
            "constraint matrix G (column-major)",
            self.constraint_matrix.as_slice(),
        )?;
        finite("constraint bound h", self.constraint_bound.as_slice())?;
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

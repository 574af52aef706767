//! The damping of a level over the inputs the limits take away.
//!
//! The closed form damps level `k` by its smallest projected singular value over every input.
//! With limits active some inputs are not the levels' to use, and over the inputs left a level
//! can be singular while the closed form sees nothing: experiment 3's heading level, once `q1`
//! meets its position limit, has only the weak `q3` left, and its undamped optimum asked `q3`
//! for its full speed for one step, then let it go. So the inputs the closed form's answer
//! pushes past a bound are frozen, and the closed form's damping rule is applied to every
//! level's projected singular values over the rest (`Hierarchy::solve_scaled`, once per solve);
//! from the second level on, a stage carries the larger of that and the closed form's own
//! damping. The frozen set is the closed form's, not a stage's: it does not depend on which of
//! a level's optima a method reached, so the active set and Clarabel damp alike. The first
//! level keeps the closed form's damping (it is the task the limits are there to serve).
//!
//! Freezing is continuous, so that the command stays a continuous function of the state: an
//! input's column keeps the share `1 - excess / ramp` of itself, `excess` how far past its
//! bound the closed form puts it and `ramp = FREEZE_RAMP (1 + |v_i|)`, down to `FROZEN_SCALE`
//! (a direction only frozen inputs serve then keeps a millionth of its singular value, and reads
//! as a singularity, damped, rather than as a direction the level never had, which the closed
//! form drops as it drops structurally dependent rows).

use nalgebra::DVector;

use crate::hierarchy::Hierarchy;
use crate::{Damping, MAX_LEVELS, SolveReport, VelocityProblem};

/// The excess over a bound (per unit of `1 + |v_i|`) at which an input is frozen whole.
const FREEZE_RAMP: f64 = 1e-2;
/// What a frozen input's column keeps of itself.
const FROZEN_SCALE: f64 = 1e-6;

/// Buffers for the damping of levels over their free inputs, and the last solve's dampings.
#[derive(Debug, Clone, Default)]
pub(crate) struct FreeDamping {
    hierarchy: Hierarchy,
    scales: Vec<f64>,
    scratch: DVector<f64>,
    /// `rule`'s `lambda_k^2` over the free inputs, per level (0 without frozen inputs).
    free: [f64; MAX_LEVELS],
}

impl FreeDamping {
    /// Freezes the inputs `closed_command` (the closed form's answer to `problem`) puts past a
    /// bound, as far as it does, and computes every level's damping by `rule` over the rest; without a closed
    /// form (`closed` is `None`) nothing is frozen.
    pub(crate) fn prepare(
        &mut self,
        problem: &VelocityProblem,
        rule: Damping,
        closed: Option<&SolveReport>,
        closed_command: &[f64],
    ) {
        self.free = [0.0; MAX_LEVELS];
        let n = problem.inputs();
        if closed.is_none() || closed_command.len() != n || problem.is_single_level() {
            return;
        }
        self.scales.resize(n, 1.0);
        let mut any = false;
        for (i, scale) in self.scales.iter_mut().enumerate() {
            let v = closed_command[i];
            let excess = (problem.lower[i] - v).max(v - problem.upper[i]);
            *scale = if excess > 0.0 {
                (1.0 - excess / (FREEZE_RAMP * (1.0 + v.abs()))).max(FROZEN_SCALE)
            } else {
                1.0
            };
            any |= excess > 0.0;
        }
        if !any {
            return;
        }
        if self.scratch.len() != n {
            self.scratch = DVector::zeros(n);
        }
        if let Ok(facts) =
            self.hierarchy
                .solve_scaled(problem, rule, &self.scales, &mut self.scratch)
        {
            for (k, level) in facts.levels.iter().enumerate().take(MAX_LEVELS) {
                self.free[k] = level.damping;
            }
        }
    }

    /// The damping `lambda_k^2` of level `k`'s stage: the closed form's (`closed`), or from the
    /// second level on the damping over the free inputs ([`FreeDamping::prepare`]) where it is
    /// larger.
    pub(crate) fn level_damping(&self, closed: Option<&SolveReport>, k: usize) -> f64 {
        let own = super::level_damping(closed, k);
        if k == 0 {
            return own;
        }
        own.max(self.free.get(k).copied().unwrap_or(0.0))
    }
}

//! The hierarchy of `ActiveSetQp`: the lexicographic sequence of `qp_levels` (one QP per
//! priority level, the slacks of the levels above held in their band), each level solved by
//! the dense dual active set and certified by its KKT conditions.
//!
//! Level `k` is the engine's [`Level`] with the task rows of levels `1..=k` as equalities, the
//! soft rows above held in `|s_r - s*_r| <= BAND (1 + |b_r|)` and pulled to `s*_r` by the
//! objective, exactly the problem Clarabel's level `k` is (its module documentation). Each level
//! keeps its own engine, so that it is warm-started from the same level's active set of the
//! previous solve (in a control loop usually the same bounds and band limits).
//!
//! A level that the active set cannot certify falls back to Clarabel for that level (the same
//! problem, the same `s*`), and the sequence goes on with the active set below it: the levels
//! above it are certified, a lower level is always feasible in exact arithmetic (the answer
//! above, with the new rows' slacks, is a point of it), so a failure there is numerical
//! (degeneracy, the iteration limit), where the interior point is the robust method; dropping
//! the level instead would lose one the reference solves. Only a certified infeasibility of
//! level 1 (a Farkas certificate: crossed rows, or a hard level 1 the limits forbid) is
//! returned as it is, [`QpFailure::PrimalInfeasible`], as for one level. When Clarabel fails
//! too, the outcome is Clarabel's hierarchy's: a typed failure at level 1, and below it the
//! answer of the levels above stands (`AlmostSolved`).

use nalgebra::DVector;

use crate::dual_active_set::{DualActiveSet, Level};
use crate::lexicographic::{Progress, Sequence};
use crate::polish::Polisher;
use crate::qp_levels::{LevelQp, hard_rows};
use crate::{QpFailure, QpSettings, SolveReport, SolveStatus, SolverError, VelocityProblem};

/// Per-level engines, the sequence's state and the Clarabel fallback of the active-set hierarchy.
#[derive(Default)]
pub(crate) struct ActiveSetLevels {
    engines: Vec<DualActiveSet>,
    sequence: Sequence,
    /// Clarabel's level QPs, built for a level on its first fallback.
    fallback: LevelQp,
    /// Levels answered by Clarabel in the last solve.
    fallbacks: usize,
    /// Tests: treat every level as uncertified, so that Clarabel answers each.
    #[cfg(test)]
    force_fallback: bool,
}

impl ActiveSetLevels {
    /// Levels of the last solve that Clarabel answered (the active set could not certify them).
    pub(crate) fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// Solves the levels of `problem` in turn (the problem and settings are valid; `closed` is
    /// the closed-form hierarchy's report when it was computable).
    pub(crate) fn solve(
        &mut self,
        settings: &QpSettings,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
        closed: Option<SolveReport>,
        polisher: &mut Polisher,
    ) -> Result<SolveReport, SolverError> {
        let count = problem.level_count();
        if self.engines.len() < count {
            self.engines.resize_with(count, DualActiveSet::default);
        }
        self.sequence.start(problem);
        self.fallbacks = 0;
        let hard_rows = hard_rows(settings, problem);
        let mut progress = Progress {
            status: SolveStatus::Solved,
            iterations: 0,
            solved_levels: 0,
        };
        for k in 0..count {
            let rows = problem.level_rows(k);
            let level = Level {
                rows: rows.end,
                hard: hard_rows,
                above: rows.start.max(hard_rows),
                targets: &self.sequence.slacks,
            };
            let engine = &mut self.engines[k];
            let outcome = engine.solve(problem, level, settings.rho, settings.max_iter);
            progress.iterations = progress.iterations.saturating_add(engine.iterations);
            let certified = outcome.is_ok() && engine.certify(problem);
            #[cfg(test)]
            let certified = certified && !self.force_fallback;
            let accepted = if certified {
                self.sequence.accept(problem, k, hard_rows, &engine.x)
            } else if k == 0 && outcome == Err(QpFailure::PrimalInfeasible) {
                return Err(SolverError::QpFailed {
                    status: QpFailure::PrimalInfeasible,
                    iterations: progress.iterations,
                });
            } else {
                self.fallbacks += 1;
                let slacks = Some(&self.sequence.slacks[..]);
                let (status, iterations) = self
                    .fallback
                    .solve_level(settings, problem, k, hard_rows, slacks)?;
                progress.iterations = progress.iterations.saturating_add(iterations);
                match status {
                    Err(status) if k == 0 => {
                        return Err(SolverError::QpFailed {
                            status,
                            iterations: progress.iterations,
                        });
                    }
                    Err(_) => false,
                    Ok(status) => {
                        if status == SolveStatus::AlmostSolved {
                            progress.status = SolveStatus::AlmostSolved;
                        }
                        let x = self.fallback.solution(k);
                        self.sequence.accept(problem, k, hard_rows, x)
                    }
                }
            };
            if !accepted {
                // A lower level that failed or left the band: the levels above stand.
                progress.status = SolveStatus::AlmostSolved;
                break;
            }
            progress.solved_levels = k + 1;
        }
        Ok(self.sequence.finish(problem, v, closed, progress, polisher))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ClarabelQp, RedundancySolver};

    /// Level 1: two rows; level 2: three rows conflicting with the bounds.
    fn problem() -> VelocityProblem {
        let mut p = VelocityProblem::new(5, 6);
        for (i, x) in p.jacobian.iter_mut().enumerate() {
            *x = ((i as f64) * 1.7).sin();
        }
        for (i, b) in p.task_velocity.iter_mut().enumerate() {
            *b = 0.3 * ((i as f64) * 0.9).cos();
        }
        p.lower.fill(-0.15);
        p.upper.fill(0.15);
        p.set_levels(&[2, 3]).unwrap();
        p
    }

    fn solve(
        levels: &mut ActiveSetLevels,
        settings: &QpSettings,
        p: &VelocityProblem,
    ) -> DVector<f64> {
        let mut v = DVector::zeros(p.inputs());
        let mut polisher = Polisher::default();
        levels
            .solve(settings, p, &mut v, None, &mut polisher)
            .unwrap();
        v
    }

    /// The fallback poses Clarabel the same level problem (the same slacks above): forced on
    /// every level, the answer is Clarabel's hierarchy's, and the active set's agrees with both.
    #[test]
    fn clarabel_fallback_solves_the_same_levels() {
        for hard in [false, true] {
            let settings = QpSettings::default().with_fast_path(false).with_hard(hard);
            let p = problem();
            let mut ours = ActiveSetLevels::default();
            let v = solve(&mut ours, &settings, &p);
            assert_eq!(ours.fallbacks(), 0);
            let mut forced = ActiveSetLevels {
                force_fallback: true,
                ..ActiveSetLevels::default()
            };
            let w = solve(&mut forced, &settings, &p);
            assert_eq!(forced.fallbacks(), 2);
            let mut reference = DVector::zeros(6);
            let penalised = settings.with_formulation(crate::QpFormulation::Penalised);
            ClarabelQp::new(penalised)
                .solve(&p, &mut reference)
                .unwrap();
            assert!((&w - &reference).amax() < 1e-9, "{w} {reference}");
            assert!((&v - &reference).amax() < 1e-6, "{v} {reference}");
        }
    }
}

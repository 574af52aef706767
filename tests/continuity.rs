//! The command is a continuous function of the state, near singularities too (docs/motion.md):
//! over random states of the shipped robots with an arm joint drawn near a singular value,
//! single tasks and stacks, with limits active (the QP) and not (the closed form, which is
//! also the QP's answer wherever it breaks no limit), a perturbation of `q` by 1e-7
//! changes `v` by at most a documented constant times it (relative to the task velocity's
//! size). Undamped strict levels broke this: their command flipped between faces of the limits
//! near a singularity.

mod robot_stacks;
mod support;

use nullspace_control::TrackingController;
use robot_stacks::{Rng, initial_q, scenario_per_step, stacks, targets};

/// The documented bounds on `|v(q + d) - v(q)|_inf / (|d|_inf (1 + |b|_inf))`, `b` the task
/// velocity the command answers (docs/motion.md): the QP's command is held by the limits
/// (measured worst 13.2 over 1,200 states), the closed form's is not, and below the damping
/// threshold `epsilon` its sensitivity grows as `1 / sigma^2` (measured worst 6.3e3).
const QP_CONTINUITY: f64 = 1e3;
const CLOSED_FORM_CONTINUITY: f64 = 1e5;
/// The perturbation.
const STEP: f64 = 1e-7;

/// The singular values of the arm joints drawn near one: AKASHA's elbow `q3` straight (0),
/// the Pandas' elbows `joint4` at their upper limit (-0.07, nearly straight) and wrists
/// `joint6` near 0 (axis 5 and 7 aligned).
fn near_singular(robot: &str, name: &str) -> Option<f64> {
    match (robot, name) {
        ("akasha", "q3") => Some(0.0),
        (_, n) if n.ends_with("joint4") => Some(-0.08),
        (_, n) if n.ends_with("joint6") => Some(0.02),
        _ => None,
    }
}

struct Tally {
    states: usize,
    damped: usize,
    limited: usize,
    worst: f64,
    failures: Vec<String>,
}

fn command(
    controller: &mut TrackingController,
    q: &[f64],
    targets: &[nullspace_objectives::tasks::TaskTarget],
) -> Option<(Vec<f64>, bool, bool, f64)> {
    // The same history for both states: the rate limits' bands are centred on it.
    let rest = vec![0.0; controller.model().nv()];
    controller.set_command_history(&rest).ok()?;
    let step = controller.step_tasks(q, None, targets).ok()?;
    if step.fallback.is_some() {
        return None;
    }
    let damped = step.report.damping > 0.0;
    let limited = !step.report.closed_form;
    let command = step.command.as_slice().to_vec();
    let scale = 1.0 + controller.problem().task_velocity.amax();
    Some((command, damped, limited, scale))
}

fn run(solver: &str, single: bool, tally: &mut Tally) {
    let mut rng = Rng(0xc0_471_7e5);
    for (robot, text) in stacks(&mut rng) {
        // A single task: the stack's first (level 1) alone.
        let text = if single {
            let first = text.find("[[tasks]]").unwrap_or(0);
            let second = text[first + 1..]
                .find("[[tasks]]")
                .map_or(text.len(), |i| i + first + 1);
            let inputs = text.find("[input_weights]").map_or("", |i| &text[i..]);
            format!("{}\n{inputs}", &text[..second])
        } else {
            text
        };
        let header = format!("duration = 1\nperiod = 0.05\nsolver = \"{solver}\"\n");
        let q0 = initial_q(robot);
        let full = format!("{header}{text}\n[initial]\nq = {q0}\n");
        let (_dir, scenario) = scenario_per_step(robot, &full);
        let mut controller = scenario.assemble().unwrap().controller;
        let model = controller.model().clone();
        let limits = model.limits().clone();
        let names = model.coordinate_names().to_vec();
        for _ in 0..50 {
            let q: Vec<f64> = (0..model.nq())
                .map(|i| match near_singular(robot, &names[i]) {
                    Some(s) => s + rng.uniform(-0.02, 0.02),
                    None => {
                        let (lo, hi) = (limits.position_lower[i], limits.position_upper[i]);
                        rng.uniform(lo.max(-3.0), hi.min(3.0))
                    }
                })
                .map(|x| x.clamp(-3.0, 3.0))
                .enumerate()
                .map(|(i, x)| x.clamp(limits.position_lower[i], limits.position_upper[i]))
                .collect();
            let targets = targets(&mut rng, &controller);
            let Some((v, damped, limited, scale)) = command(&mut controller, &q, &targets) else {
                continue;
            };
            let moved: Vec<f64> = q
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    let d = if rng.uniform(0.0, 1.0) < 0.5 {
                        STEP
                    } else {
                        -STEP
                    };
                    (x + d).clamp(limits.position_lower[i], limits.position_upper[i])
                })
                .collect();
            let Some((w, _, _, _)) = command(&mut controller, &moved, &targets) else {
                continue;
            };
            tally.states += 1;
            tally.damped += usize::from(damped);
            tally.limited += usize::from(limited);
            let change = v
                .iter()
                .zip(&w)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            // Relative to the size of the task velocity the command answers: a far target
            // asks for a large `b`, and `v`'s sensitivity to `J` grows with it.
            let ratio = change / STEP / scale;
            tally.worst = tally.worst.max(ratio);
            let bound = if solver == "qp" {
                QP_CONTINUITY
            } else {
                CLOSED_FORM_CONTINUITY
            };
            if ratio > bound {
                tally.failures.push(format!(
                    "{solver} {robot} (single {single}, damped {damped}, limit active {limited}): \
                     |dv| = {change:.3e} at q = {q:?}"
                ));
            }
        }
    }
}

#[test]
fn commands_are_continuous_near_singularities() {
    for solver in ["qp", "pseudo-inverse"] {
        let mut tally = Tally {
            states: 0,
            damped: 0,
            limited: 0,
            worst: 0.0,
            failures: Vec::new(),
        };
        for single in [true, false] {
            run(solver, single, &mut tally);
        }
        println!(
            "{solver}: {} states ({} damped, {} with a limit active), worst |dv| / |dq| {:.3e}",
            tally.states, tally.damped, tally.limited, tally.worst
        );
        assert!(
            tally.failures.is_empty(),
            "{}:\n{}",
            tally.failures.len(),
            tally.failures.join("\n")
        );
        assert!(tally.states >= 1000, "{} states", tally.states);
        assert!(tally.damped * 10 >= tally.states, "{} damped", tally.damped);
        if solver == "qp" {
            assert!(
                tally.limited * 5 >= tally.states,
                "{} limited",
                tally.limited
            );
        }
    }
}

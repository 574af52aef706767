//! Position, velocity and acceleration limits together stay feasible in discrete time
//! (docs/motion.md): with an acceleration limit on every input of the shipped robots, the QP
//! driven by random far targets from random states inside the limits never fails, never breaks
//! a velocity, position or acceleration limit, because each arm joint's speed is bounded by the
//! speed from which it can still brake before its position limits.

mod robot_stacks;
mod support;

use nullspace_kinematics::KinematicModel;
use nullspace_objectives::braking_speed;
use robot_stacks::{Rng, initial_q, scenario_per_step, stacks, targets};

/// Runs per stack and steps per run (`NULLSPACE_BRAKING_RUNS` raises the runs).
const STEPS: usize = 40;

/// `count` rate limits drawn in `lo..hi`, with three decimals so that a scenario's table
/// reads them back exactly.
fn draw_rates(rng: &mut Rng, count: usize, lo: f64, hi: f64) -> Vec<f64> {
    (0..count)
        .map(|_| (rng.uniform(lo, hi) * 1e3).round() / 1e3)
        .collect()
}

/// A `[limits.*]` table of `values` by input name.
fn rate_table(names: &[String], values: &[f64]) -> String {
    names
        .iter()
        .zip(values)
        .map(|(n, x)| format!("{n} = {x:.3}\n"))
        .collect()
}

#[test]
fn limits_stay_feasible_with_acceleration_limits() {
    let runs: usize = std::env::var("NULLSPACE_BRAKING_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let mut rng = Rng(0xb4a_4e5);
    let (mut total, mut steps, mut braked) = (0, 0, 0);
    let mut failures = Vec::new();
    for (robot, text) in stacks(&mut rng) {
        let q0 = initial_q(robot);
        // Build once to read the input names, then with a limit on every input.
        let header = "duration = 1\nperiod = 0.05\nsolver = \"qp\"\n";
        let plain = format!("{header}{text}\n[initial]\nq = {q0}\n");
        let (_dir, scenario) = scenario_per_step(robot, &plain);
        let names = scenario.robot.input_names().to_vec();
        let accelerations = draw_rates(&mut rng, names.len(), 1.0, 20.0);
        let full = format!(
            "{plain}\n[limits.acceleration]\n{}",
            rate_table(&names, &accelerations)
        );
        let (_dir, scenario) = scenario_per_step(robot, &full);
        for _ in 0..runs {
            let mut controller = scenario.assemble().unwrap().controller;
            let model = controller.model().clone();
            let limits = model.limits().clone();
            let kind = model.base_kind();
            let (nqb, nvb) = (kind.coordinate_count(), kind.input_count());
            let period = 0.05;
            let mut q: Vec<f64> = (0..model.nq())
                .map(|c| {
                    let (lo, hi) = (limits.position_lower[c], limits.position_upper[c]);
                    rng.uniform(lo.max(-3.0), hi.min(3.0))
                })
                .collect();
            let mut previous = vec![0.0; model.nv()];
            total += 1;
            for k in 0..STEPS {
                let targets = targets(&mut rng, &controller);
                let step = match controller.step_tasks(&q, None, &targets) {
                    Ok(step) => step,
                    Err(e) => {
                        failures.push(format!("{robot}, step {k}: {e}"));
                        break;
                    }
                };
                if step.fallback.is_some() {
                    failures.push(format!("{robot}, step {k}: fallback at q = {q:?}"));
                    break;
                }
                steps += 1;
                let v = step.command.as_slice().to_vec();
                for i in 0..v.len() {
                    let a = (v[i] - previous[i]).abs() / period;
                    if a > accelerations[i] * (1.0 + 1e-9) + 1e-9 {
                        failures.push(format!(
                            "{robot}, step {k}: {} accelerates at {a} over {}",
                            names[i], accelerations[i]
                        ));
                    }
                    if v[i].abs() > limits.velocity[i] * (1.0 + 1e-9) {
                        failures.push(format!("{robot}, step {k}: {} at {}", names[i], v[i]));
                    }
                }
                // The arm's coordinates as the Euler plant moves them (the base's do not
                // matter here: it has no position limits).
                for i in nvb..v.len() {
                    let c = nqb + i - nvb;
                    // Whether the braking bound, not the velocity or one-period position
                    // bound, held this command.
                    let (up, down) = (
                        limits.position_upper[c] - q[c],
                        q[c] - limits.position_lower[c],
                    );
                    let a = accelerations[i];
                    let (brake_up, brake_down) =
                        (braking_speed(up, a, period), braking_speed(down, a, period));
                    let held = (v[i] >= 0.99 * brake_up
                        && brake_up < 0.99 * (up / period).min(limits.velocity[i]))
                        || (-v[i] >= 0.99 * brake_down
                            && brake_down < 0.99 * (down / period).min(limits.velocity[i]));
                    braked += usize::from(held);
                    q[c] += period * v[i];
                    let excess =
                        (q[c] - limits.position_upper[c]).max(limits.position_lower[c] - q[c]);
                    if excess > 1e-9 {
                        failures.push(format!(
                            "{robot}, step {k}: {} leaves its range by {excess}",
                            names[i]
                        ));
                    }
                }
                previous = v;
            }
        }
    }
    println!("{total} runs, {steps} steps, {braked} commands held by the braking bound");
    assert!(
        failures.is_empty(),
        "{}:\n{}",
        failures.len(),
        failures[..failures.len().min(20)].join("\n")
    );
    assert!(
        steps >= total * STEPS * 9 / 10,
        "{steps} steps of {total} runs"
    );
    assert!(
        braked * 100 >= steps,
        "the braking bound held only {braked} commands"
    );
}

/// Jerk limits on top (docs/motion.md): with acceleration limits in 1-20 and jerk limits in
/// 20-400 per input, from rest at random positions under random targets, the QP never fails
/// and never breaks a jerk, acceleration, velocity or position limit: the jerk band brakes
/// before position limits by the deceleration it can build in time (`jerk_braking_speed`), so
/// the lower-order limits never need a change it cannot make.
#[test]
fn jerk_limits_hold_with_position_velocity_and_acceleration_limits() {
    let runs: usize = std::env::var("NULLSPACE_BRAKING_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let mut rng = Rng(0x7e_4c);
    let period = 0.05;
    let (mut steps, mut jerk_held) = (0, 0);
    let mut failures = Vec::new();
    for (robot, text) in stacks(&mut rng) {
        let q0 = initial_q(robot);
        let header = format!("duration = 1\nperiod = {period}\nsolver = \"qp\"\n");
        let plain = format!("{header}{text}\n[initial]\nq = {q0}\n");
        let (_dir, scenario) = scenario_per_step(robot, &plain);
        let names = scenario.robot.input_names().to_vec();
        let accelerations = draw_rates(&mut rng, names.len(), 1.0, 20.0);
        let jerks = draw_rates(&mut rng, names.len(), 20.0, 400.0);
        let full = format!(
            "{plain}\n[limits.acceleration]\n{}\n[limits.jerk]\n{}",
            rate_table(&names, &accelerations),
            rate_table(&names, &jerks)
        );
        let (_dir, scenario) = scenario_per_step(robot, &full);
        for _ in 0..runs {
            let mut controller = scenario.assemble().unwrap().controller;
            let model = controller.model().clone();
            let limits = model.limits().clone();
            let kind = model.base_kind();
            let (nqb, nvb) = (kind.coordinate_count(), kind.input_count());
            let mut q: Vec<f64> = (0..model.nq())
                .map(|c| {
                    let (lo, hi) = (limits.position_lower[c], limits.position_upper[c]);
                    rng.uniform(lo.max(-3.0), hi.min(3.0))
                })
                .collect();
            let (mut v1, mut v2) = (vec![0.0; model.nv()], vec![0.0; model.nv()]);
            for k in 0..STEPS {
                let targets = targets(&mut rng, &controller);
                let step = match controller.step_tasks(&q, None, &targets) {
                    Ok(step) if step.fallback.is_none() => step,
                    Ok(_) => {
                        failures.push(format!("{robot}, step {k}: fallback at q = {q:?}"));
                        break;
                    }
                    Err(e) => {
                        failures.push(format!("{robot}, step {k}: {e}"));
                        break;
                    }
                };
                steps += 1;
                let v = step.command.as_slice().to_vec();
                for i in 0..v.len() {
                    let a = (v[i] - v1[i]).abs() / period;
                    if a > accelerations[i] * (1.0 + 1e-9) + 1e-9 {
                        failures.push(format!("{robot}, step {k}: {} at {a} m/s^2", names[i]));
                    }
                    if v[i].abs() > limits.velocity[i] * (1.0 + 1e-9) {
                        failures.push(format!("{robot}, step {k}: {} at {}", names[i], v[i]));
                    }
                    let jerk = (v[i] - 2.0 * v1[i] + v2[i]).abs() / (period * period);
                    if jerk <= jerks[i] * (1.0 + 1e-9) + 1e-9 {
                        jerk_held += 1;
                    } else {
                        failures.push(format!(
                            "{robot}, step {k}: {} jerks at {jerk} over {} (v {} after {} and {})",
                            names[i], jerks[i], v[i], v1[i], v2[i]
                        ));
                    }
                }
                for i in nvb..v.len() {
                    let c = nqb + i - nvb;
                    q[c] += period * v[i];
                    let excess =
                        (q[c] - limits.position_upper[c]).max(limits.position_lower[c] - q[c]);
                    if excess > 1e-9 {
                        failures.push(format!("{robot}, step {k}: {} by {excess}", names[i]));
                    }
                }
                v2 = std::mem::replace(&mut v1, v);
            }
        }
    }
    println!("{steps} steps: {jerk_held} commands within their jerk limits");
    assert!(
        failures.is_empty(),
        "{}:\n{}",
        failures.len(),
        failures[..failures.len().min(20)].join("\n")
    );
    assert!(steps >= 100, "{steps} steps");
}

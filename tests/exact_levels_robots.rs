//! Strict priorities on the shipped robots, as a downstream app gets them: every level at its
//! exact optimum (against the exact lexicographic reference of the solver tests), no level
//! dropped, and the same command whatever the controller's history.

mod robot_stacks;
mod support;

#[path = "../crates/nullspace-solvers/tests/levels_support/reference.rs"]
mod reference;

use std::path::{Path, PathBuf};

use nalgebra::DVector;
use nullspace_cli::scenario::Scenario;
use nullspace_kinematics::KinematicModel;
use nullspace_solvers::{LevelStatus, SolveReport, VelocityProblem};
use robot_stacks::{Rng, initial_q, scenario_per_step, stacks, targets};
use support::ROOT;

/// Loads a scenario written in `text` (its `robot` relative to `robots/<robot>/`).
fn scenario(robot: &str, text: &str, sets: &[String]) -> (tempfile::TempDir, Scenario) {
    let dir = tempfile::tempdir().unwrap();
    let manifest: PathBuf = Path::new(ROOT)
        .join("robots")
        .join(robot)
        .join("robot.toml");
    let file = dir.path().join("stack.toml");
    let text = format!("robot = {:?}\n{text}", manifest.display().to_string());
    std::fs::write(&file, text).unwrap();
    let scenario = Scenario::load(&file, sets).unwrap();
    (dir, scenario)
}

/// The problem and report of the first step of `scenario` with the QP.
fn first_step(scenario: &Scenario) -> (VelocityProblem, SolveReport, DVector<f64>) {
    let mut problem = None;
    let simulation = scenario.simulation().unwrap();
    simulation
        .run_inspecting(|k, controller| {
            if k == 0 {
                problem = Some((
                    controller.problem().clone(),
                    *controller.last_report(),
                    controller.command().clone(),
                ));
            }
        })
        .unwrap();
    problem.unwrap()
}

/// `|J_k v - b_k|` of every level.
fn residuals(p: &VelocityProblem, v: &DVector<f64>) -> Vec<f64> {
    (0..p.level_count())
        .map(|k| {
            let rows = p.level_rows(k);
            let r = p.jacobian.rows(rows.start, rows.len()) * v
                - p.task_velocity.rows(rows.start, rows.len());
            r.norm()
        })
        .collect()
}

/// The dropped level of the issue that asked for exact levels: Clarabel and the penalised
/// active set both answered with level 2's residual at 45.3244 (the command of level 1
/// alone); the exact optimum is 44.0975, joint 1 at 2.175 rad/s.
#[test]
fn the_dropped_level_is_at_its_exact_optimum() {
    let text = r#"
duration = 0.05
period = 0.05
solver = "qp"

[[tasks]]
name = "flange"
kind = "position"
priority = 1
gains = [0.44]
trajectory = { x = -0.534, y = -0.349, z = 0.669 }

[[tasks]]
name = "posture"
kind = "posture"
priority = 2
gains = [0.44]
targets = { panda_joint1 = -2.04, panda_joint2 = -0.84, panda_joint4 = -2.02, panda_joint6 = 0.32, panda_joint7 = -0.03 }

# The robot had no acceleration or jerk limits when the issue was filed.
[limits.acceleration]
enabled = false

[limits.jerk]
enabled = false

[initial]
q = [-0.456, -0.278, 0.248, -2.888, -1.762, -2.885, -3.071, 2.89, 3.746, -1.402]
"#;
    let (_dir, scenario) = scenario("omni-panda", text, &[]);
    let (problem, report, command) = first_step(&scenario);
    assert!(!report.closed_form);
    assert!(
        report
            .levels
            .iter()
            .all(|l| l.status == LevelStatus::Optimal)
    );
    let r = residuals(&problem, &command);
    assert!((r[0] - 0.382272).abs() < 1e-5, "{r:?}");
    assert!((r[1] - 44.0975).abs() < 1e-3, "{r:?}");
    let reference = reference::exact_reference(&problem).expect("the reference solves it");
    let theirs = residuals(&problem, &reference);
    assert!(
        (r[1] - theirs[1]).abs() < 1e-6 * (1.0 + theirs[1]),
        "{r:?} {theirs:?}"
    );
    let robot: &dyn KinematicModel = scenario.robot.as_ref();
    let joint1 = robot
        .input_names()
        .iter()
        .position(|n| n == "panda_joint1")
        .unwrap();
    assert!(
        (command[joint1] - 2.175).abs() < 1e-3,
        "{}",
        command[joint1]
    );
}

/// States of the three robots (480 here, 2,400 with `NULLSPACE_ROBOT_STATES=200`), each a step
/// of a stack with random targets: the command of the default QP against the exact
/// lexicographic reference on the step's own problem.
#[test]
fn every_level_of_robot_stacks_is_at_its_exact_optimum() {
    // 12 stacks of 40 states here; `NULLSPACE_ROBOT_STATES=200` (2,400 states) for the figures.
    let states: usize = std::env::var("NULLSPACE_ROBOT_STATES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let mut rng = Rng(0x5eed_1e5e);
    let (mut active, mut compared, mut equal, mut no_reference) = (0, 0, 0, 0);
    let mut worst: f64 = 0.0;
    let mut failures = Vec::new();
    for (robot, text) in stacks(&mut rng) {
        let header = "duration = 1\nperiod = 0.05\nsolver = \"qp\"\n";
        let q0 = initial_q(robot);
        let full = format!("{header}{text}\n[initial]\nq = {q0}\n");
        let (_dir, scenario) = scenario_per_step(robot, &full);
        let mut controller = scenario.assemble().unwrap().controller;
        let model = controller.model().clone();
        let limits = model.limits().clone();
        for _ in 0..states {
            let q: Vec<f64> = (0..model.nq())
                .map(|i| {
                    let (lo, hi) = (limits.position_lower[i], limits.position_upper[i]);
                    let (lo, hi) = (lo.max(-3.0), hi.min(3.0));
                    rng.uniform(lo, hi)
                })
                .collect();
            let targets = targets(&mut rng, &controller);
            let Ok(step) = controller.step_tasks(&q, None, &targets) else {
                continue;
            };
            if step.fallback.is_some() || step.report.closed_form {
                continue;
            }
            active += 1;
            let (report, command) = (*step.report, step.command.clone());
            let problem = controller.problem().clone();
            if report
                .levels
                .iter()
                .any(|l| l.status != LevelStatus::Optimal)
            {
                failures.push(format!("{robot}: a level unsolved at q = {q:?}"));
                continue;
            }
            let damping: Vec<f64> = report.levels.iter().map(|l| l.damping).collect();
            let Some(reference) = reference::damped_reference(&problem, &damping) else {
                no_reference += 1;
                continue;
            };
            compared += 1;
            let (ours, theirs) = (
                residuals(&problem, &command),
                residuals(&problem, &reference),
            );
            for k in 0..ours.len() {
                let b = problem
                    .task_velocity
                    .rows(problem.level_rows(k).start, problem.level_rows(k).len())
                    .norm();
                let tolerance = 1e-6 * (1.0 + b);
                if ours[k] > theirs[k] + tolerance {
                    failures.push(format!(
                        "{robot}: level {} residual {} above the reference's {} at q = {q:?}",
                        k + 1,
                        ours[k],
                        theirs[k]
                    ));
                    break;
                }
                if ours[k] < theirs[k] - 1e-9 * (1.0 + b) {
                    // Better than the reference at a level (which may trade a little of it for
                    // a lower one): the rest is not comparable.
                    break;
                }
            }
            let difference = (&command - &reference).amax();
            worst = worst.max(difference);
            if difference <= 1e-5 * (1.0 + reference.amax()) {
                equal += 1;
            }
        }
    }
    println!(
        "{active} states with a limit active, {compared} compared with the reference ({no_reference} \
         without one), {equal} equal commands, worst difference {worst:.2e}"
    );
    assert!(
        failures.is_empty(),
        "{}:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(
        active * 2 >= states * 12,
        "only {active} states with a limit active"
    );
    assert!(
        compared * 10 >= active * 9,
        "{compared} of {active} compared"
    );
    assert!(equal * 100 >= compared * 99, "{equal} of {compared} equal");
}

/// Every step of the shipped stacks, replayed on a fresh solver: the same problem gives the
/// same command whatever the solver solved before (warm starts change the speed, never the
/// answer).
#[test]
fn answers_do_not_depend_on_history() {
    for file in [
        "robots/akasha/experiment3.toml",
        "robots/dual-panda/carry.toml",
        "robots/dual-panda/reach.toml",
    ] {
        let path = Path::new(ROOT).join(file);
        let scenario = Scenario::load(&path, &["solver=\"qp\"".into()]).unwrap();
        let settings = scenario.spec.qp;
        let damping = scenario.spec.pseudo_inverse;
        let mut worst: f64 = 0.0;
        let mut steps = 0;
        scenario
            .simulation()
            .unwrap()
            .run_inspecting(|_, controller| {
                if controller.last_report().closed_form {
                    return;
                }
                let mut fresh = settings.method.solver(settings, damping);
                let mut v = DVector::zeros(controller.problem().inputs());
                if fresh.solve(controller.problem(), &mut v).is_ok() {
                    worst = worst.max((&v - controller.command()).amax());
                    steps += 1;
                }
            })
            .unwrap();
        println!("{file}: {steps} steps with a limit active, worst difference {worst:.2e}");
        assert!(
            worst <= 1e-9,
            "{file}: a fresh solver answers {worst:.2e} apart"
        );
    }
}

/// The downstream case of the issue that asked for exact levels: Clarabel on the weaving target
/// of `robots/mobile-ur5/limits.toml` at level 1 and a posture at level 2, 1,000 steps. It
/// answered `AlmostSolved` on 459 steps and those answers were used (469 commands off the active
/// set's by up to 2.99, the posture error ending at 1.70 rad against 0.50). Now every step of
/// both solvers has every level at its optimum and the same command to Clarabel's accuracy
/// (3.2e-6 of the command's size measured on Clarabel's run; on the active set's, 7.3e-4 at
/// one step where `u` sits at the vertex of two wheel-speed rows; 1e-3 allowed), and the runs
/// stay together for 15 s (1e-6 apart). Later they part: the stack at its wheel-speed limits
/// oscillates (about 200 oscillations of `w` and the shoulder, docs/motion.md), and the closed
/// loop carries the solvers' differences further.
#[test]
fn clarabel_and_the_active_set_agree_on_a_stack_at_its_limits() {
    let text = r#"
duration = 50
period = 0.05
plant = "exact"
solver = "qp"

[[tasks]]
name = "target"
kind = "position"
priority = 1
gains = [0.85]
trajectory = { x = "0.6369 + 0.8*t", y = "0.1092 + 0.5*sin(0.8*t)", z = "0.8319 - 0.35*sin(0.5*t)" }

[[tasks]]
name = "posture"
kind = "posture"
priority = 2
gains = [0.5]
targets = { shoulder_lift_joint = "-pi/2", elbow_joint = "pi/2", wrist_1_joint = "-pi/2", wrist_2_joint = "-pi/2" }

[initial]
q = [0, 0, 0, "pi", "-pi/2", "pi/2", "-pi/2", "-pi/2", 0]
"#;
    let mut finals = Vec::new();
    for method in ["active-set", "clarabel"] {
        let sets = [format!("qp.method=\"{method}\"")];
        let (_dir, scenario) = scenario("mobile-ur5", text, &sets);
        let (settings, damping) = (scenario.spec.qp, scenario.spec.pseudo_inverse);
        let other = if method == "clarabel" {
            nullspace_solvers::QpMethod::ActiveSet
        } else {
            nullspace_solvers::QpMethod::Clarabel
        };
        let mut other_solver = other.solver(settings, damping);
        let (mut limited, mut unsolved, mut worst) = (0, 0, 0.0_f64);
        let log = scenario
            .simulation()
            .unwrap()
            .run_inspecting(|_, controller| {
                let report = controller.last_report();
                if report.closed_form {
                    return;
                }
                limited += 1;
                if report
                    .levels
                    .iter()
                    .any(|l| l.status != LevelStatus::Optimal)
                {
                    unsolved += 1;
                }
                let mut v = DVector::zeros(controller.problem().inputs());
                other_solver.solve(controller.problem(), &mut v).unwrap();
                let scale = 1.0 + controller.command().amax();
                worst = worst.max((&v - controller.command()).amax() / scale);
            })
            .unwrap();
        println!(
            "{method}: {limited} steps with a limit active, {unsolved} with a level unsolved, worst relative difference to the other solver {worst:.2e}"
        );
        assert!(limited >= 100, "{method}: only {limited} steps at a limit");
        assert_eq!(unsolved, 0, "{method}");
        assert!(worst <= 1e-3, "{method}: {worst:.2e}");
        let nq = log.coordinate_names.len();
        // The state after 15 s (300 steps).
        finals.push(log.q[300 * nq..301 * nq].to_vec());
    }
    let apart = finals[0]
        .iter()
        .zip(&finals[1])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("states after 15 s {apart:.2e} apart");
    assert!(apart <= 1e-5, "the runs are {apart:.2e} apart after 15 s");
}

//! Every shipped scenario, both solvers, against docs/motion.md's smoothness measures: the QP's
//! commands never reverse or oscillate and keep every acceleration and jerk limit the robot
//! declares; the closed form's (which holds no limit) do not reverse or oscillate either.

mod support;

use std::fs;
use std::path::Path;

use serde_json::Value;

use support::run_scenario;

fn shipped_scenarios() -> Vec<String> {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let mut found = Vec::new();
    for robot in fs::read_dir(&robots).unwrap() {
        let robot = robot.unwrap().path();
        if !robot.is_dir() {
            continue;
        }
        for file in fs::read_dir(&robot).unwrap() {
            let file = file.unwrap().path();
            let name = file.file_name().unwrap().to_str().unwrap().to_string();
            if name.ends_with(".toml") && name != "robot.toml" {
                found.push(file.to_str().unwrap().to_string());
            }
        }
    }
    found.sort();
    found
}

fn summary(scenario: &str, solver: &str) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    run_scenario(scenario, solver, &[], &out);
    serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn no_shipped_scenario_chatters_or_breaks_an_acceleration_limit() {
    let scenarios = shipped_scenarios();
    assert!(scenarios.len() >= 11, "{scenarios:?}");
    let mut failures = Vec::new();
    for scenario in &scenarios {
        let name = {
            let path = Path::new(scenario);
            let robot = path
                .parent()
                .unwrap()
                .file_name()
                .unwrap()
                .to_str()
                .unwrap();
            format!("{robot}/{}", path.file_stem().unwrap().to_str().unwrap())
        };
        for solver in ["qp", "pseudo-inverse"] {
            let summary = summary(scenario, solver);
            let worst = &summary["smoothness"]["worst"];
            let counts = (
                worst["reversals"].as_u64().unwrap(),
                worst["oscillations"].as_u64().unwrap(),
            );
            if counts != (0, 0) {
                failures.push(format!(
                    "{name} {solver}: {} reversals, {} oscillations",
                    counts.0, counts.1
                ));
            }
            if solver == "qp" {
                for share in ["max_acceleration_share", "max_jerk_share"] {
                    if let Some(s) = worst[share].as_f64().filter(|s| *s > 1.0 + 1e-9) {
                        failures.push(format!("{name} {solver}: {share} {s}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

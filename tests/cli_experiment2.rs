//! Experiment 2 (docs/objectives.md): the platform avoids both obstacles with either solver and
//! the tool keeps tracking; without avoidance the platform collides; the manipulability
//! gradient raises the mean manipulability.

mod support;

use std::fs;

use serde_json::Value;

use support::nullspace;

fn summary(args: &[&str]) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut all = vec![
        "run",
        "robots/akasha/experiment2.toml",
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    nullspace(&all);
    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .contains(",manipulability,clearance,solve_us,"),
        "clearance column"
    );
    serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

fn clearance(s: &Value) -> f64 {
    s["clearance"]["min"].as_f64().unwrap()
}

#[test]
fn both_solvers_avoid_the_obstacles_and_keep_tracking() {
    for solver in ["pseudo-inverse", "qp"] {
        let s = summary(&["--solver", solver]);
        assert!(clearance(&s) > 0.0, "{solver}: clearance {}", clearance(&s));
        let settled = s["tracking_error"]["max_after_settling"].as_f64().unwrap();
        assert!(settled < 0.01, "{solver}: error after settling {settled} m");
    }
}

#[test]
fn without_avoidance_the_platform_collides() {
    let s = summary(&[
        "--solver",
        "pseudo-inverse",
        "--set",
        "objectives.1.weight=0",
    ]);
    assert!(clearance(&s) < 0.0, "clearance {}", clearance(&s));
}

#[test]
fn the_manipulability_gradient_raises_mean_manipulability() {
    let without = summary(&[]);
    let with = summary(&["--set", "objectives.2.weight=1"]);
    let mean = |s: &Value| s["manipulability"]["mean"].as_f64().unwrap();
    assert!(
        mean(&with) > mean(&without),
        "with {} without {}",
        mean(&with),
        mean(&without)
    );
    assert!(clearance(&with) > 0.0);
}

//! `nullspace run`, `inspect` and `check` end to end: files and formats of docs/design.md section 6.

mod support;

use std::fs;

use nullspace_kinematics::{AkashaModel, KinematicModel};
use serde_json::Value;

use support::{ROOT, nullspace};

#[test]
fn run_writes_summary_and_trajectory_in_the_documented_format() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("exp1");
    let printed = nullspace(&["run", "--out", out.to_str().unwrap()]);
    assert!(
        printed.contains("akasha-experiment1") && printed.contains("tracking error"),
        "{printed}"
    );

    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "scenario",
        "robot",
        "solver",
        "plant",
        "T0",
        "steps",
        "tracking_error",
        "limits",
        "manipulability",
        "clearance",
        "solve_time_us",
        "closed_form_share",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    for key in ["max", "rms", "final"] {
        assert!(summary["tracking_error"][key].is_f64());
    }
    for key in [
        "position_violations",
        "max_position_violation",
        "velocity_violations",
        "max_velocity_violation",
    ] {
        assert!(summary["limits"][key].is_number(), "limits.{key}");
    }
    assert!(summary["clearance"]["min"].is_null());
    for key in ["median", "p99", "max"] {
        assert!(summary["solve_time_us"][key].as_f64().unwrap() > 0.0);
    }
    assert_eq!(summary["steps"], 300);
    assert_eq!(summary["T0"], 0.1);
    assert_eq!(summary["plant"], "exact");
    assert_eq!(summary["solver"], "pseudo-inverse");
    assert_eq!(summary["closed_form_share"], 1.0);
    // The paper's point: the error vanishes; docs/design.md's: the closed form breaks the q2 limit.
    assert!(summary["tracking_error"]["final"].as_f64().unwrap() < 0.01);
    assert!(
        summary["limits"]["position_violations_by_coordinate"]["q2"]
            .as_u64()
            .unwrap()
            > 0
    );

    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let expected = "t,q.x,q.y,q.psi,q.q1,q.q2,q.q3,v.u,v.w,v.q1,v.q2,v.q3,h.x,h.y,h.z,hd.x,hd.y,hd.z,e.x,e.y,e.z,manipulability,solve_us,slack,closed_form,fallback";
    assert_eq!(header.join(","), expected);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 301);
    let first = &rows[0];
    assert!(
        (first[4] + 29.0 * std::f64::consts::PI / 36.0).abs() < 1e-12,
        "initial q1"
    );
    for row in &rows {
        assert_eq!(row.len(), header.len());
        for axis in 0..3 {
            assert!(
                (row[18 + axis] - (row[15 + axis] - row[12 + axis])).abs() < 1e-12,
                "e = hd - h"
            );
        }
    }
    // Row k is the state at k: the desired path at t = 10 s.
    let at_10 = &rows[100];
    assert!((at_10[0] - 10.0).abs() < 1e-12 && (at_10[15] - 2.5).abs() < 1e-12);
}

#[test]
fn set_overrides_change_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fast");
    nullspace(&[
        "run",
        "robots/akasha/experiment1.toml",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "task.gains=[0.5,0.5,0.5]",
        "--set",
        "duration=5",
        "--plant",
        "design",
    ]);
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], 50);
    assert_eq!(summary["plant"], "design");
    assert!(
        summary["tracking_error"]["max_after_settling"]
            .as_f64()
            .unwrap()
            < 1e-3
    );
}

#[test]
fn inspect_json_matches_the_analytic_model() {
    let q = [0.3, -0.2, 0.4, 0.5, 0.7, -1.1];
    let q_text = q.map(|x| x.to_string()).join(",");
    let printed = nullspace(&[
        "inspect",
        "robots/akasha/robot.toml",
        "--q",
        &q_text,
        "--json",
    ]);
    let value: Value = serde_json::from_str(&printed).unwrap();
    let model = AkashaModel::default();
    let mut data = model.new_data();
    model.compute(&q, &mut data).unwrap();
    assert_eq!(value["robot"], "akasha");
    assert_eq!(
        value["coordinates"],
        serde_json::json!(["x", "y", "psi", "q1", "q2", "q3"])
    );
    assert_eq!(
        value["inputs"],
        serde_json::json!(["u", "w", "q1", "q2", "q3"])
    );
    for i in 0..3 {
        assert!(
            (value["position"][i].as_f64().unwrap() - data.tool().translation.vector[i]).abs()
                < 1e-12
        );
    }
    let rotation = data.tool().rotation.to_rotation_matrix();
    for i in 0..3 {
        for j in 0..3 {
            assert!((value["rotation"][i][j].as_f64().unwrap() - rotation[(i, j)]).abs() < 1e-12);
        }
    }
    for i in 0..6 {
        for j in 0..5 {
            assert!(
                (value["jacobian"][i][j].as_f64().unwrap() - data.jacobian()[(i, j)]).abs() < 1e-12
            );
        }
    }
    let j = data.jacobian().rows(0, 3).clone_owned();
    let w = (&j * j.transpose()).determinant().sqrt();
    assert!((value["manipulability"].as_f64().unwrap() - w).abs() < 1e-12);
}

#[test]
fn inspect_bare_urdf_uses_a_fixed_base_and_expressions() {
    let printed = nullspace(&[
        "inspect",
        "robots/akasha/akasha.urdf",
        "--base",
        "base_link",
        "--tip",
        "tool",
        "--q",
        "0,pi/2,-pi/2",
        "--json",
    ]);
    let value: Value = serde_json::from_str(&printed).unwrap();
    assert_eq!(value["coordinates"], serde_json::json!(["q1", "q2", "q3"]));
    let p: Vec<f64> = (0..3)
        .map(|i| value["position"][i].as_f64().unwrap())
        .collect();
    // Upper arm straight up, forearm horizontal: tool at (a + l3, 0, h + l1 + l2).
    assert!(
        (p[0] - 0.4).abs() < 1e-12 && p[1].abs() < 1e-12 && (p[2] - 0.5).abs() < 1e-12,
        "{p:?}"
    );
}

#[test]
fn check_prints_chain_coordinates_inputs_and_limits() {
    let printed = nullspace(&["check", "robots/akasha/robot.toml"]);
    for needle in [
        "robot akasha: OK",
        "unicycle",
        "base_link",
        "tool",
        "3 moving joints",
        "q2",
        "[-0.3500, 2.8000]",
        "u ",
        "|v| <= 0.6000",
    ] {
        assert!(
            printed.contains(needle),
            "expected {needle:?} in\n{printed}"
        );
    }
}

#[test]
fn waypoints_partial_solver_settings_and_link_overrides() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("square.toml");
    let robot = format!("{ROOT}/robots/akasha/robot.toml");
    fs::write(
        &scenario,
        format!(
            r#"robot = "{robot}"
duration = 8.0
period = 0.05
plant = "exact"
[task]
kind = "position"
gains = [0.8]
[[task.trajectory.waypoints]]
t = 0
position = [0.6, 0.0, 0.45]
[[task.trajectory.waypoints]]
t = 4
position = [1.2, 0.3, "0.4 + 0.05"]
[initial]
q = [0, 0, 0, 0, 0.5, -0.5]
"#
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    nullspace(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "pseudo_inverse.epsilon=0.02",
    ]);
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], 160);
    assert_eq!(summary["scenario"], "square");
    assert!(
        summary["tracking_error"]["final"].as_f64().unwrap() < 1e-3,
        "{summary}"
    );

    // Another chain of the same manifest: stop at the forearm link (q3's child frame).
    let printed = nullspace(&[
        "inspect",
        "robots/akasha/robot.toml",
        "--tip",
        "forearm",
        "--json",
    ]);
    let value: Value = serde_json::from_str(&printed).unwrap();
    assert_eq!(
        value["inputs"],
        serde_json::json!(["u", "w", "q1", "q2", "q3"])
    );
    assert!(
        (value["position"][0].as_f64().unwrap() - 0.4).abs() < 1e-12,
        "forearm origin at a + l2"
    );
}

#[test]
fn compare_writes_both_solvers_and_the_side_by_side_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    let printed = nullspace(&[
        "compare",
        "robots/akasha/experiment1.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    for row in [
        "tracking error max",
        "position limit violations",
        "velocity limit violations",
        "manipulability min",
        "clearance min",
        "step time median",
        "step time p99",
        "closed-form share",
    ] {
        assert!(printed.contains(row), "table lacks {row}:\n{printed}");
    }
    for solver in ["pseudo-inverse", "qp"] {
        assert!(out.join(solver).join("summary.json").is_file());
        assert!(out.join(solver).join("trajectory.csv").is_file());
    }
    let markdown = fs::read_to_string(out.join("comparison.md")).unwrap();
    assert!(markdown.contains("| metric | unit | pseudo-inverse | qp |"));
    let comparison: Value =
        serde_json::from_str(&fs::read_to_string(out.join("comparison.json")).unwrap()).unwrap();
    let qp = &comparison["summaries"]["qp"];
    let closed = &comparison["summaries"]["pseudo-inverse"];
    assert_eq!(qp["solver"], "qp");
    assert_eq!(qp["limits"]["position_violations"], 0);
    assert_eq!(qp["limits"]["velocity_violations"], 0);
    assert!(closed["limits"]["position_violations"].as_u64().unwrap() > 0);
    assert!(qp["tracking_error"]["max_after_settling"].as_f64().unwrap() < 0.01);
    let rows = comparison["table"].as_array().unwrap();
    assert!(
        rows.iter()
            .any(|r| r["metric"] == "closed-form share" && r["values"]["pseudo-inverse"] == 1.0)
    );
}

#[test]
fn qp_settings_from_the_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("hard");
    nullspace(&[
        "run",
        "robots/akasha/experiment1.toml",
        "--solver",
        "qp",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "qp.fast_path=false",
        "--set",
        "duration=3",
        "--set",
        "limits.acceleration={u = 3.0, w = 5.0}",
    ]);
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["solver"], "qp");
    assert_eq!(
        summary["closed_form_share"], 0.0,
        "fast path off: Clarabel answers every step"
    );
    assert_eq!(summary["limits"]["velocity_violations"], 0);
}

#[test]
fn every_shipped_scenario_runs_with_both_solvers() {
    let dir = tempfile::tempdir().unwrap();
    let mut count = 0;
    for robot in fs::read_dir(format!("{ROOT}/robots")).unwrap() {
        let robot = robot.unwrap().path();
        for file in fs::read_dir(&robot).unwrap() {
            let file = file.unwrap().path();
            if file.extension().is_some_and(|e| e == "toml")
                && file.file_name().unwrap() != "robot.toml"
            {
                let out = dir.path().join(format!("{count}"));
                let printed = nullspace(&[
                    "compare",
                    file.to_str().unwrap(),
                    "--out",
                    out.to_str().unwrap(),
                    "--set",
                    "duration=3",
                ]);
                assert!(
                    printed.contains("| tracking error max |"),
                    "{}",
                    file.display()
                );
                let comparison: Value =
                    serde_json::from_str(&fs::read_to_string(out.join("comparison.json")).unwrap())
                        .unwrap();
                for solver in ["pseudo-inverse", "qp"] {
                    let s = &comparison["summaries"][solver];
                    assert!(
                        s["tracking_error"]["final"].as_f64().unwrap().is_finite(),
                        "{} {solver}",
                        file.display()
                    );
                    if solver == "qp" {
                        assert_eq!(
                            s["limits"]["velocity_violations"],
                            0,
                            "{} qp",
                            file.display()
                        );
                    }
                }
                count += 1;
            }
        }
    }
    assert!(count >= 10, "found {count} scenarios");
}

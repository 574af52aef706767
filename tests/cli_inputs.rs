//! Numbers as people write them, bounded resources and honest summaries through the binary:
//! step counts checked before allocating, weights whose inverse overflows, scientific notation
//! and empty slots in `--q`, a robot that cannot move, fallback steps.

mod case;

use case::{Case, assert_mentions};
use std::fs;
#[test]
fn step_counts_are_checked_before_anything_is_allocated() {
    let case = Case::new();
    for set in ["duration=1e9", "period=1e-5"] {
        assert_mentions(
            &case.fails(&["run", "experiment1.toml", "--set", set]),
            &["field `duration`", "control steps", "max_steps"],
        );
    }
    // Periods outside a control rate of 1 MHz to one step an hour are refused as periods.
    for set in ["period=1e-9", "period=1e-300", "period=1e5", "period=3601"] {
        assert_mentions(
            &case.fails(&["run", "experiment1.toml", "--set", set]),
            &["field `period`", "from 0.000001 s to 3600 s"],
        );
    }
    // The limit is the scenario's to set, lower as well as higher.
    assert_mentions(
        &case.fails(&["run", "experiment1.toml", "--set", "max_steps=10"]),
        &["300 control steps", "maximum of 10"],
    );
}

#[test]
fn weights_whose_inverse_overflows_name_their_field() {
    let case = Case::new();
    assert_mentions(
        &case.fails(&["run", "experiment1.toml", "--set", "input_weights.u=1e-320"]),
        &["field `input_weights.u`", "1/w"],
    );
}

#[test]
fn configurations_in_scientific_notation_and_empty_slots() {
    let case = Case::new();
    let stdout = case.succeeds(&[
        "inspect",
        "robot.toml",
        "--json",
        "--q",
        "0,0,1.2246467991473532e-16,-7.68e-05,2.5E-1,1e-5",
    ]);
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(json["q"][3], -7.68e-5);
    assert_eq!(json["q"][4], 0.25);
    for (q, needles) in [
        ("0,0,,0,0,0", &["--q", "coordinate `psi`", "empty"][..]),
        ("0,0,0,0,0,e-5", &["--q", "coordinate `q3`", "1e-5"][..]),
        (
            "0,0,0,0,foo(1),0",
            &["coordinate `q2`", "unknown function `foo`"][..],
        ),
        (
            "0,0,0,0,0,x1",
            &["coordinate `q3`", "unknown name `x1`"][..],
        ),
    ] {
        let stderr = case.fails(&["inspect", "robot.toml", "--q", q]);
        assert_mentions(&stderr, needles);
        assert!(!stderr.contains("trajectory"), "{stderr}");
    }
}

#[test]
fn a_tool_1e160_m_away_ends_in_bounded_time_and_the_summary_says_it_never_moved() {
    // J J^T overflows: the solver used to loop forever; now every step falls back to a stop.
    let case = Case::new();
    case.edit(
        "akasha.urdf",
        "<child link=\"tool\"/>\n    <origin xyz=\"0.2 0 0\"",
        "<child link=\"tool\"/>\n    <origin xyz=\"1e160 0 0\"",
    );
    for solver in ["pseudo-inverse", "qp"] {
        let out = case.succeeds(&[
            "run",
            "experiment1.toml",
            "--no-plots",
            "--out",
            "o",
            "--solver",
            solver,
        ]);
        assert_mentions(
            &out,
            &["FALLBACK", "301 of 301 steps", "MOTION", "never moved"],
        );
        let summary: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(case.path("o/summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["robot_moved"], false);
        // The error is 1e160 m: its norm is representable, so it is not `inf`.
        let max = summary["tracking_error"]["max"].as_f64().unwrap();
        assert!((max / 1e160 - 1.0).abs() < 1e-9, "{max}");
        assert!(out.contains("max 1e160 m"), "{out}");
    }
}

#[test]
fn fallback_steps_are_printed() {
    // The one CLI test that relies on a wall-clock limit: one that has always run out. Only
    // Clarabel reads it (the active set's worst case is fixed by the shape).
    let case = Case::new();
    let out = case.succeeds(&[
        "run",
        "experiment1.toml",
        "--no-plots",
        "--out",
        "o",
        "--solver",
        "qp",
        "--set",
        "qp.method=clarabel",
        "--set",
        "qp.fast_path=false",
        "--set",
        "qp.time_limit=1e-300",
        "--set",
        "duration=2",
    ]);
    assert_mentions(&out, &["FALLBACK", "the solver failed on 21 of 21 steps"]);
    let out = case.succeeds(&[
        "run",
        "experiment1.toml",
        "--no-plots",
        "--out",
        "o",
        "--set",
        "duration=2",
    ]);
    assert!(
        !out.contains("FALLBACK") && !out.contains("MOTION"),
        "{out}"
    );
}

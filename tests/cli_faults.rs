//! `[faults]` end to end: the summary's faults section, the extra trajectory columns, seeded
//! reproducibility through the binary, and errors that name the `faults.*` field.

mod support;

use std::process::Command;

use support::{ROOT, nullspace};

const EXPERIMENT1: &str = "robots/akasha/experiment1.toml";

fn run(out: &std::path::Path, sets: &[&str]) -> (serde_json::Value, String) {
    let out_arg = out.to_str().unwrap();
    let mut args = vec![
        "run",
        EXPERIMENT1,
        "--out",
        out_arg,
        "--no-plots",
        "--set",
        "duration=5",
    ];
    for set in sets {
        args.extend(["--set", set]);
    }
    nullspace(&args);
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    (serde_json::from_str(&summary).unwrap(), csv)
}

/// The CSV without its wall-clock column.
fn without_timing(csv: &str) -> Vec<Vec<String>> {
    let rows: Vec<Vec<String>> = csv
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    let i = rows[0].iter().position(|c| c == "solve_us").unwrap();
    rows.into_iter()
        .map(|mut r| {
            r.remove(i);
            r
        })
        .collect()
}

const EVERY_FAULT: &[&str] = &[
    "faults.seed=3",
    "faults.q_noise={ x = 0.002, y = 0.002, psi = 0.001 }",
    "faults.h_noise=0.002",
    "faults.delay=1",
    "faults.drop_rate=0.2",
    "faults.period_jitter=0.005",
    "faults.slip={ u = 0.1 }",
];

#[test]
fn faults_add_a_summary_section_and_columns_and_reproduce_by_seed() {
    let dir = tempfile::tempdir().unwrap();
    let (clean, clean_csv) = run(&dir.path().join("clean"), &[]);
    assert!(clean.get("faults").is_none());
    assert!(!clean_csv.lines().next().unwrap().contains("applied."));

    let (summary, csv) = run(&dir.path().join("a"), EVERY_FAULT);
    let faults = &summary["faults"];
    assert_eq!(faults["settings"]["seed"], 3);
    assert_eq!(faults["settings"]["drop_rate"], 0.2);
    assert_eq!(faults["settings"]["slip"], serde_json::json!([0.1, 0.0]));
    assert_eq!(faults["settings"]["q_noise"][2], 0.001);
    let dropped = faults["dropped_cycles"].as_u64().unwrap();
    assert!(
        dropped > 0 && dropped < 25,
        "{dropped} of 50 cycles dropped"
    );
    assert!(faults["max_measurement_error"].as_f64().unwrap() > 0.0);
    assert!(faults["plant_duration"].as_f64().unwrap() != 5.0);
    let header = csv.lines().next().unwrap();
    let standard = clean_csv.lines().next().unwrap();
    assert!(
        header.starts_with(standard),
        "standard columns first, in place"
    );
    assert!(header.ends_with(
        ",applied.u,applied.w,applied.q1,applied.q2,applied.q3,dropped,\
         qm.x,qm.y,qm.psi,qm.q1,qm.q2,qm.q3,hm.x,hm.y,hm.z,t_plant"
    ));
    let dropped_rows = csv
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(31) == Some("1"));
    assert_eq!(dropped_rows.count() as u64, dropped);

    let (_, again) = run(&dir.path().join("b"), EVERY_FAULT);
    assert_eq!(without_timing(&csv), without_timing(&again));
    let mut other_seed = EVERY_FAULT.to_vec();
    other_seed[0] = "faults.seed=4";
    let (_, other) = run(&dir.path().join("c"), &other_seed);
    assert_ne!(without_timing(&csv), without_timing(&other));

    // An empty table: the same motion as without one, and a faults section with zero counts.
    let (empty, empty_csv) = run(&dir.path().join("d"), &["faults={}"]);
    assert_eq!(without_timing(&empty_csv), without_timing(&clean_csv));
    assert_eq!(empty["faults"]["dropped_cycles"], 0);
    assert_eq!(empty["tracking_error"], clean["tracking_error"]);
}

fn fails(scenario: &str, sets: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["run", scenario, "--no-plots", "--out"];
    let out = dir.path().join("out");
    args.push(out.to_str().unwrap());
    for set in sets {
        args.extend(["--set", set]);
    }
    let output = Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .args(&args)
        .current_dir(ROOT)
        .output()
        .unwrap();
    assert!(!output.status.success(), "{sets:?} should fail");
    assert!(!out.exists(), "nothing is written");
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

#[test]
fn bad_fault_settings_name_their_field() {
    let cases: &[(&str, &[&str], &str)] = &[
        (
            EXPERIMENT1,
            &["faults.drop_rate=1.5"],
            "field `faults.drop_rate`: is 1.5; it must lie in [0, 1)",
        ),
        (
            EXPERIMENT1,
            &["faults.h_noise=[0.0, -0.1, 0.0]"],
            "field `faults.h_noise.y`: is -0.1 m",
        ),
        (
            EXPERIMENT1,
            &["faults.q_noise={ q9 = 0.1 }"],
            "field `faults.q_noise.q9`: robot `akasha` has no coordinate `q9`",
        ),
        (
            EXPERIMENT1,
            &["faults.period_jitter=0.2"],
            "field `faults.period_jitter`: is 0.2 s",
        ),
        (
            EXPERIMENT1,
            &["faults.drop_pattern=\"x-\""],
            "field `faults.drop_pattern`",
        ),
        (
            EXPERIMENT1,
            &["faults.slip=1.5"],
            "field `faults.slip.u`: is 1.5",
        ),
        (EXPERIMENT1, &["faults.delay=-1"], "field `faults.delay`"),
        (
            EXPERIMENT1,
            &["faults.noise=0.1"],
            "field `faults.noise`: unknown field `noise`",
        ),
        (
            "robots/omni-panda/pose.toml",
            &["faults.slip=0.1"],
            "field `faults.slip`: wheel slip is modelled on unicycle bases only; the base of robot",
        ),
    ];
    for (scenario, sets, expected) in cases {
        let stderr = fails(scenario, sets);
        assert!(stderr.contains(expected), "{sets:?}: {stderr}");
    }
}

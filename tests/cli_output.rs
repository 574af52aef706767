//! Output folders are all or nothing, also when runs write into one folder at once: each
//! finished folder holds one run's complete output, a failing run deletes nothing of another's,
//! and a folder that is not ours is never replaced.

mod support;

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;
use support::ROOT;

fn spawn(out: &Path, sets: &[String]) -> std::process::Child {
    let mut command = Command::new(env!("CARGO_BIN_EXE_nullspace"));
    command
        .args(["run", "--no-plots", "--out"])
        .arg(out)
        .current_dir(ROOT)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    for set in sets {
        command.args(["--set", set]);
    }
    command.spawn().unwrap()
}

fn assert_one_complete_run(out: &Path) {
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let columns = lines.next().unwrap().split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert!(csv.ends_with('\n'), "torn CSV");
    assert!(
        rows.iter().all(|r| r.split(',').count() == columns),
        "torn row"
    );
    // Row k is step k, 0..=steps: the summary and the trajectory come from the same run.
    assert_eq!(rows.len() as u64, summary["steps"].as_u64().unwrap() + 1);
}

#[test]
fn concurrent_runs_into_one_folder_each_leave_one_complete_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    for pair in 0..20 {
        // Different durations, so that a summary and a trajectory of different runs differ.
        let a = spawn(&out, &[format!("duration={}", 2.0 + 0.1 * pair as f64)]);
        let b = spawn(&out, &["duration=4.5".to_string()]);
        for child in [a, b] {
            let Output {
                status,
                stdout,
                stderr,
            } = child.wait_with_output().unwrap();
            let stdout = String::from_utf8_lossy(&stdout);
            assert!(
                status.success(),
                "pair {pair}: {}",
                String::from_utf8_lossy(&stderr)
            );
            assert!(stdout.contains("wrote"), "{stdout}");
        }
        // Both are done (reading earlier would race the other run's replacement): the folder
        // holds one of them, whole.
        assert_one_complete_run(&out);
    }
    let leftovers: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers, ["sweep"], "staging folders left behind");
}

#[test]
fn an_earlier_output_with_clashing_entries_is_replaced_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("exp1");
    fs::create_dir_all(out.join("trajectory.csv")).unwrap();
    fs::write(out.join("summary.json"), "{}").unwrap();
    fs::write(out.join("stale.png"), "old").unwrap();
    let status = spawn(&out, &["duration=1".into()])
        .wait_with_output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert_one_complete_run(&out);
    assert!(!out.join("stale.png").exists());
}

#[test]
fn compare_replaces_an_earlier_comparison_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    fs::create_dir_all(out.join("comparison.md")).unwrap();
    fs::write(out.join("comparison.json"), "{}").unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .args(["compare", "--no-plots", "--set", "duration=1", "--out"])
        .arg(&out)
        .current_dir(ROOT)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(out.join("comparison.md").is_file());
    assert_one_complete_run(&out.join("qp"));
}

#[test]
fn a_folder_that_is_not_an_output_is_refused_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("thesis.tex"), "mine").unwrap();
    let output = spawn(dir.path(), &["duration=1".into()])
        .wait_with_output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(stderr.contains("not an output folder"), "{stderr}");
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["thesis.tex"]);
}

#[test]
fn scenario_names_that_are_not_one_folder_are_refused() {
    for name in ["../escape", "a/b", "..", ".hidden", "", "back\\\\slash"] {
        let output = Command::new(env!("CARGO_BIN_EXE_nullspace"))
            .args(["run", "--no-plots", "--set", &format!("name=\"{name}\"")])
            .current_dir(ROOT)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "name {name:?} was accepted");
        assert!(stderr.contains("field `name`"), "{name:?}: {stderr}");
    }
    assert!(!Path::new(ROOT).join("escape").exists());
}

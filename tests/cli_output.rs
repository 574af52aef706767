//! Output folders hold one run's complete output once it is done, also when runs write into one
//! folder at once; a failing run deletes nothing of another's, a folder without our marker is
//! never written, and a file our marker does not list is kept.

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
fn a_rerun_replaces_its_own_files_and_keeps_the_users() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("exp1");
    for duration in ["1", "2"] {
        let status = spawn(&out, &[format!("duration={duration}")])
            .wait_with_output()
            .unwrap();
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        assert_one_complete_run(&out);
        if duration == "1" {
            fs::write(out.join("notes.txt"), "n").unwrap();
        }
    }
    assert_eq!(fs::read_to_string(out.join("notes.txt")).unwrap(), "n");
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], 20);
}

#[test]
fn compare_replaces_an_earlier_comparison_and_keeps_the_users_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    for round in 0..2 {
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
        if round == 0 {
            fs::write(out.join("qp/remark.txt"), "mine").unwrap();
        }
    }
    assert_eq!(
        fs::read_to_string(out.join("qp/remark.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn a_folder_with_a_summary_but_no_marker_is_not_ours() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("summary.json"), "{}").unwrap();
    fs::write(dir.path().join("thesis.tex"), "x").unwrap();
    let output = spawn(dir.path(), &["duration=1".into()])
        .wait_with_output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(stderr.contains("no .nullspace-output marker"), "{stderr}");
    assert_eq!(
        fs::read_to_string(dir.path().join("summary.json")).unwrap(),
        "{}"
    );
    assert_eq!(
        fs::read_to_string(dir.path().join("thesis.tex")).unwrap(),
        "x"
    );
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
    assert!(stderr.contains("nullspace did not write"), "{stderr}");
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

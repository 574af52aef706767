//! What the end-to-end tests share: the repository root and running the `nullspace` binary.

#![allow(dead_code)] // each test binary uses part of it

use std::process::Command;

/// The repository root (the tests run the binary from there, as the README does).
pub const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// Runs `nullspace ARGS` from the repository root, expects success, returns standard output.
pub fn nullspace(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "nullspace {args:?} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

/// `nullspace run SCENARIO --solver SOLVER --no-plots --out OUT` with each of `sets` as a
/// `--set`: the printed summary (`OUT` then holds `summary.json` and `trajectory.csv`).
pub fn run_scenario(scenario: &str, solver: &str, sets: &[&str], out: &std::path::Path) -> String {
    let out = out.to_str().unwrap();
    let mut args = vec![
        "run",
        scenario,
        "--solver",
        solver,
        "--no-plots",
        "--out",
        out,
    ];
    for set in sets {
        args.extend(["--set", set]);
    }
    nullspace(&args)
}

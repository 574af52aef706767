//! What the CLI error tests share: a private copy of AKASHA to break, and runs of the binary
//! that expect failure (clear message, no panic, no output) or success.

#![allow(dead_code)] // each test binary uses part of it

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The shipped AKASHA files.
pub const AKASHA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/akasha");

/// A private copy of AKASHA and its experiment 1 in a temporary folder.
pub struct Case {
    /// The folder.
    pub dir: tempfile::TempDir,
}

impl Case {
    /// A private copy of AKASHA and experiment 1, to be broken by each test.
    pub fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        for file in ["akasha.urdf", "robot.toml", "experiment1.toml"] {
            fs::copy(Path::new(AKASHA).join(file), dir.path().join(file)).unwrap();
        }
        Case { dir }
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    pub fn edit(&self, name: &str, from: &str, to: &str) {
        let text = fs::read_to_string(self.path(name)).unwrap();
        assert!(text.contains(from), "{name} does not contain {from:?}");
        fs::write(self.path(name), text.replacen(from, to, 1)).unwrap();
    }

    pub fn write(&self, name: &str, text: &str) {
        fs::write(self.path(name), text).unwrap();
    }

    /// Runs `nullspace ARGS`, expects failure, returns stderr; checks nothing was written.
    pub fn fails(&self, args: &[&str]) -> String {
        let out = self.path("out");
        let mut command = Command::new(env!("CARGO_BIN_EXE_nullspace"));
        command.args(args).current_dir(self.dir.path());
        if args[0] == "run" {
            command.arg("--out").arg(&out);
        }
        let output = command.output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(
            !output.status.success(),
            "nullspace {args:?} succeeded:\n{}",
            String::from_utf8_lossy(&output.stdout)
        );
        assert!(
            !stderr.contains("panicked"),
            "nullspace {args:?} panicked:\n{stderr}"
        );
        assert!(stderr.starts_with("error: "), "unexpected stderr: {stderr}");
        assert!(!out.exists(), "nullspace {args:?} left output behind");
        stderr
    }

    pub fn run_fails(&self) -> String {
        self.fails(&["run", "experiment1.toml"])
    }

    /// Runs `nullspace ARGS` in the case's folder, expects success, returns stdout.
    pub fn succeeds(&self, args: &[&str]) -> String {
        let output = Command::new(env!("CARGO_BIN_EXE_nullspace"))
            .args(args)
            .current_dir(self.dir.path())
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "nullspace {args:?} failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        String::from_utf8_lossy(&output.stdout).into_owned()
    }
}

/// Asserts that `stderr` contains every needle.
pub fn assert_mentions(stderr: &str, needles: &[&str]) {
    for needle in needles {
        assert!(stderr.contains(needle), "expected {needle:?} in:\n{stderr}");
    }
}

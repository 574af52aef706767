//! Every kind of bad input gives a clear message naming the file and the field, link or joint,
//! a non-zero exit, no panic, and no partial output.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

const AKASHA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/akasha");

struct Case {
    dir: tempfile::TempDir,
}

impl Case {
    /// A private copy of AKASHA and experiment 1, to be broken by each test.
    fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        for file in ["akasha.urdf", "robot.toml", "experiment1.toml"] {
            fs::copy(Path::new(AKASHA).join(file), dir.path().join(file)).unwrap();
        }
        Case { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn edit(&self, name: &str, from: &str, to: &str) {
        let text = fs::read_to_string(self.path(name)).unwrap();
        assert!(text.contains(from), "{name} does not contain {from:?}");
        fs::write(self.path(name), text.replacen(from, to, 1)).unwrap();
    }

    fn write(&self, name: &str, text: &str) {
        fs::write(self.path(name), text).unwrap();
    }

    /// Runs `nullspace ARGS`, expects failure, returns stderr; checks nothing was written.
    fn fails(&self, args: &[&str]) -> String {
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

    fn run_fails(&self) -> String {
        self.fails(&["run", "experiment1.toml"])
    }
}

fn assert_mentions(stderr: &str, needles: &[&str]) {
    for needle in needles {
        assert!(stderr.contains(needle), "expected {needle:?} in:\n{stderr}");
    }
}

#[test]
fn missing_scenario_file() {
    let case = Case::new();
    assert_mentions(
        &case.fails(&["run", "nope.toml"]),
        &["nope.toml", "No such file"],
    );
}

#[test]
fn missing_robot_files() {
    let case = Case::new();
    fs::remove_file(case.path("akasha.urdf")).unwrap();
    assert_mentions(&case.run_fails(), &["akasha.urdf", "No such file"]);
    assert_mentions(
        &case.fails(&["check", "missing.toml"]),
        &["missing.toml", "No such file"],
    );
}

#[test]
fn malformed_toml() {
    let case = Case::new();
    case.edit("experiment1.toml", "duration = 30.0", "duration = = 30");
    assert_mentions(
        &case.run_fails(),
        &["experiment1.toml", "invalid TOML", "line"],
    );
    case.write("robot.toml", "name = \"akasha\"\nurdf = [");
    assert_mentions(
        &case.fails(&["check", "robot.toml"]),
        &["robot.toml", "invalid robot manifest"],
    );
}

#[test]
fn malformed_xml() {
    let case = Case::new();
    case.edit("akasha.urdf", "</robot>", "</robt>");
    assert_mentions(&case.run_fails(), &["akasha.urdf", "cannot parse URDF"]);
    assert_mentions(
        &case.fails(&["check", "robot.toml"]),
        &["akasha.urdf", "cannot parse URDF"],
    );
}

#[test]
fn unknown_link() {
    let case = Case::new();
    case.edit(
        "robot.toml",
        "tip_link = \"tool\"",
        "tip_link = \"gripper\"",
    );
    assert_mentions(
        &case.run_fails(),
        &[
            "akasha.urdf",
            "link `gripper`",
            "tip link",
            "does not exist",
        ],
    );
    let case = Case::new();
    case.edit("robot.toml", "link = \"base_link\"", "link = \"chassis\"");
    assert_mentions(
        &case.fails(&["check", "robot.toml"]),
        &["link `chassis`", "base link"],
    );
}

#[test]
fn tip_not_below_base() {
    let case = Case::new();
    case.edit("robot.toml", "link = \"base_link\"", "link = \"forearm\"");
    case.edit(
        "robot.toml",
        "tip_link = \"tool\"",
        "tip_link = \"upper_arm\"",
    );
    assert_mentions(
        &case.fails(&["check", "robot.toml"]),
        &[
            "akasha.urdf",
            "`upper_arm` is not below base link `forearm`",
        ],
    );
    assert_mentions(
        &case.fails(&[
            "inspect",
            "akasha.urdf",
            "--base",
            "tool",
            "--tip",
            "base_link",
            "--json",
        ]),
        &["`base_link` is not below base link `tool`"],
    );
}

#[test]
fn unsupported_joint_kinds() {
    for kind in ["planar", "floating"] {
        let case = Case::new();
        case.edit(
            "akasha.urdf",
            "<joint name=\"q2\" type=\"revolute\">",
            &format!("<joint name=\"q2\" type=\"{kind}\">"),
        );
        assert_mentions(
            &case.run_fails(),
            &["akasha.urdf", "joint `q2`", kind, "not supported"],
        );
    }
}

#[test]
fn coordinate_count_mismatch() {
    let case = Case::new();
    case.edit(
        "experiment1.toml",
        "q = [0.0, 0.0, 0.0, ",
        "q = [0.0, 0.0, ",
    );
    assert_mentions(
        &case.run_fails(),
        &[
            "experiment1.toml",
            "initial.q",
            "has 5 values",
            "6 coordinates",
        ],
    );
    assert_mentions(
        &case.fails(&["inspect", "robot.toml", "--q", "0,0,0"]),
        &["--q", "has 3 values"],
    );
}

#[test]
fn nan_and_infinite_values() {
    let cases = [
        ("duration = 30.0", "duration = inf", "duration"),
        ("period = 0.1", "period = nan", "period"),
        (
            "gains = [0.9, 0.9, 0.9]",
            "gains = [0.9, nan, 0.9]",
            "task.gains",
        ),
        (
            "q = [0.0, 0.0, 0.0,",
            "q = [nan, 0.0, 0.0,",
            "initial.q (x)",
        ),
        ("weight = 1.0", "weight = inf", "objectives[0].weight"),
        ("q2 = 1.22", "q2 = \"1/0\"", "objectives[0].targets.q2"),
        ("x = \"0.5 + 0.2*t\"", "x = \"sqrt(-1)\"", "trajectory x"),
    ];
    for (from, to, field) in cases {
        let case = Case::new();
        case.edit("experiment1.toml", from, to);
        let stderr = case.run_fails();
        assert_mentions(&stderr, &[field]);
        assert!(
            stderr.contains("experiment1.toml") || field.starts_with("trajectory"),
            "{stderr}"
        );
    }
    let case = Case::new();
    case.edit(
        "akasha.urdf",
        "<origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>",
        "<origin xyz=\"0 0 nan\" rpy=\"0 0 0\"/>",
    );
    assert_mentions(
        &case.fails(&["check", "robot.toml"]),
        &["akasha.urdf", "joint `q2`", "origin xyz", "NaN"],
    );
}

#[test]
fn non_positive_period() {
    for period in ["0.0", "-0.1"] {
        let case = Case::new();
        case.edit(
            "experiment1.toml",
            "period = 0.1",
            &format!("period = {period}"),
        );
        assert_mentions(
            &case.run_fails(),
            &["experiment1.toml", "field `period`", "positive"],
        );
    }
    let case = Case::new();
    assert_mentions(
        &case.fails(&["run", "experiment1.toml", "--set", "period=0"]),
        &["field `period`"],
    );
}

#[test]
fn gains_outside_the_unit_interval() {
    for gains in [
        "[1.0, 0.9, 0.9]",
        "[0.9, 0.0, 0.9]",
        "[0.9, 0.9, 1.5]",
        "[0.9, 0.9]",
    ] {
        let case = Case::new();
        case.edit(
            "experiment1.toml",
            "gains = [0.9, 0.9, 0.9]",
            &format!("gains = {gains}"),
        );
        assert_mentions(
            &case.run_fails(),
            &["experiment1.toml", "field `task.gains`"],
        );
    }
}

#[test]
fn unknown_fields_names_and_overrides() {
    let case = Case::new();
    case.edit(
        "experiment1.toml",
        "period = 0.1",
        "period = 0.1\nperiode = 0.1",
    );
    assert_mentions(
        &case.run_fails(),
        &["experiment1.toml", "unknown field `periode`"],
    );
    let case = Case::new();
    assert_mentions(
        &case.fails(&["run", "experiment1.toml", "--plant", "rk9"]),
        &["--plant", "unknown plant `rk9`"],
    );
    assert_mentions(
        &case.fails(&["run", "experiment1.toml", "--solver", "magic"]),
        &["field `solver`", "unknown solver `magic`"],
    );
    assert_mentions(
        &case.fails(&["run", "experiment1.toml", "--set", "period.x=1"]),
        &["--set period.x=1", "not a table"],
    );
    assert_mentions(
        &case.fails(&["run", "experiment1.toml", "--set", "task.gainz=[0.5]"]),
        &["unknown field `gainz`"],
    );
    assert_mentions(
        &case.fails(&[
            "run",
            "experiment1.toml",
            "--set",
            "objectives.0.targets.q7=1",
        ]),
        &["objectives[0]", "no coordinate `q7`"],
    );
    case.edit(
        "experiment1.toml",
        "kind = \"position\"",
        "kind = \"orientation\"",
    );
    assert_mentions(
        &case.run_fails(),
        &["field `task.kind`", "unknown task kind `orientation`"],
    );
}

#[test]
fn failure_leaves_existing_output_untouched() {
    let case = Case::new();
    let out = case.path("previous");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("summary.json"), "old").unwrap();
    case.edit("experiment1.toml", "period = 0.1", "period = -1");
    let status = Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .args(["run", "experiment1.toml", "--out", "previous"])
        .current_dir(case.dir.path())
        .output()
        .unwrap();
    assert!(!status.status.success());
    assert_eq!(fs::read_to_string(out.join("summary.json")).unwrap(), "old");
    assert_eq!(fs::read_dir(&out).unwrap().count(), 1);
}

#[test]
fn tasks_the_robot_cannot_do_are_refused() {
    let case = Case::new();
    assert_mentions(
        &case.fails(&[
            "run",
            "experiment1.toml",
            "--set",
            "task.kind=pose",
            "--set",
            "task.gains=[0.9]",
        ]),
        &["field `task.kind`", "6 rows", "only 5 inputs"],
    );
    case.edit(
        "experiment1.toml",
        "[task.trajectory]\nx = \"0.5 + 0.2*t\"\ny = \"0.3*sin(0.4*t)\"\nz = \"0.5 + 0.1*sin(0.4*t)\"",
        "[[task.trajectory.waypoints]]\nt = 0\nposition = [0.5, 0, 0.5]\nrpy = [0, 0, 0]",
    );
    assert_mentions(
        &case.run_fails(),
        &["field `task.trajectory`", "only used by pose tasks"],
    );
}

#[test]
fn bad_solver_settings_and_compare_failures_leave_nothing() {
    let case = Case::new();
    assert_mentions(
        &case.fails(&[
            "run",
            "experiment1.toml",
            "--solver",
            "qp",
            "--set",
            "qp.rho=-1",
        ]),
        &["field `qp.rho`"],
    );
    assert_mentions(
        &case.fails(&["run", "experiment1.toml", "--set", "qp.rhoo=1"]),
        &["unknown field `rhoo`"],
    );
    assert_mentions(
        &case.fails(&[
            "run",
            "experiment1.toml",
            "--set",
            "limits.acceleration.q9=1",
        ]),
        &["limits.acceleration.q9", "no input `q9`"],
    );
    let out = case.path("cmp");
    let output = Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .args([
            "compare",
            "experiment1.toml",
            "--solvers",
            "pseudo-inverse,simplex",
            "--out",
            "cmp",
        ])
        .current_dir(case.dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success() && stderr.contains("unknown solver `simplex`"),
        "{stderr}"
    );
    assert!(
        !out.exists(),
        "compare left output behind after a failed run"
    );
}

#[test]
fn step_counts_are_checked_before_anything_is_allocated() {
    let case = Case::new();
    for set in ["duration=1e9", "period=1e-9", "period=1e-300"] {
        assert_mentions(
            &case.fails(&["run", "experiment1.toml", "--set", set]),
            &["field `duration`", "control steps", "max_steps"],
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

impl Case {
    /// Runs `nullspace ARGS` in the case's folder, expects success, returns stdout.
    fn succeeds(&self, args: &[&str]) -> String {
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
        // Infinite metrics read as printed (`inf`), not as JSON null.
        assert_eq!(summary["tracking_error"]["max"], "inf");
        assert!(out.contains("max inf m"), "{out}");
    }
}

#[test]
fn fallback_steps_are_printed() {
    // The one CLI test that relies on a wall-clock limit: one that has always run out.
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

#[test]
fn over_deep_and_malformed_xml_give_line_and_column() {
    // 30,000 nested unknown elements used to overflow the stack inside the XML library.
    let case = Case::new();
    let deep = format!("{}{}", "<u>".repeat(30_000), "</u>".repeat(30_000));
    case.edit(
        "akasha.urdf",
        "<link name=\"arm_base\"/>",
        &format!("<link name=\"arm_base\">{deep}</link>"),
    );
    assert_mentions(
        &case.fails(&["check", "robot.toml"]),
        &["akasha.urdf", "line 25, column 319", "more than 100 levels"],
    );
    let case = Case::new();
    case.edit(
        "akasha.urdf",
        "</robot>",
        "</robot>\n<robot name=\"second\"/>",
    );
    assert_mentions(
        &case.run_fails(),
        &["akasha.urdf", "line 92, column 1", "second root element"],
    );
    let case = Case::new();
    case.edit("akasha.urdf", "</robot>", "</robt>");
    assert_mentions(
        &case.fails(&["inspect", "robot.toml", "--json"]),
        &[
            "line 91, column 1",
            "`</robt>` closes `<robot>`",
            "line 5, column 1",
        ],
    );
}

#[test]
fn urdf_trees_that_are_wrong_are_refused() {
    let refused = [
        // duplicate link names
        (
            "<link name=\"tool\"/>",
            "<link name=\"tool\"/><link name=\"tool\"/>",
            vec!["two links are named `tool`"],
        ),
        // duplicate joint names on the chain: q2, q2
        (
            "<joint name=\"q3\"",
            "<joint name=\"q2\"",
            vec!["two joints are named `q2`"],
        ),
        // a joint named like a coordinate of the unicycle base
        (
            "<joint name=\"q2\"",
            "<joint name=\"x\"",
            vec!["joint `x`", "unicycle base coordinate"],
        ),
        // a misspelt parent link
        (
            "<parent link=\"upper_arm\"/>",
            "<parent link=\"uper_arm\"/>",
            vec![
                "joint `q3`",
                "parent link `uper_arm`",
                "did you mean `upper_arm`",
            ],
        ),
        // an undeclared link used on the chain
        (
            "<link name=\"forearm\">",
            "<link name=\"elbow\">",
            vec!["joint `q3`", "child link `forearm`", "not declared"],
        ),
        // a loop closed through the base link named in the manifest
        (
            "</robot>",
            "<joint name=\"loop\" type=\"fixed\"><parent link=\"tool\"/><child link=\"base_link\"/></joint></robot>",
            vec!["`loop`", "`base_link`", "loop"],
        ),
        // lower = upper = inf
        (
            "<limit lower=\"-0.35\" upper=\"2.8\"",
            "<limit lower=\"inf\" upper=\"inf\"",
            vec!["joint `q2`", "limit lower", "continuous joint"],
        ),
    ];
    for (from, to, needles) in refused {
        let case = Case::new();
        case.edit("akasha.urdf", from, to);
        let mut expected = vec!["akasha.urdf"];
        expected.extend(needles);
        assert_mentions(&case.fails(&["check", "robot.toml"]), &expected);
        assert_mentions(&case.run_fails(), &expected);
    }
    // Bare URDFs through inspect: a fixed base has no base names, but the tree is still checked.
    let case = Case::new();
    case.edit("akasha.urdf", "<joint name=\"q3\"", "<joint name=\"q2\"");
    assert_mentions(
        &case.fails(&["inspect", "akasha.urdf", "--tip", "tool", "--json"]),
        &["akasha.urdf", "two joints are named `q2`"],
    );
}

#[test]
fn a_non_finite_preferred_velocity_names_the_objective() {
    let case = Case::new();
    case.edit("experiment1.toml", "weight = 1.0", "weight = 10.0");
    case.edit("experiment1.toml", "q2 = 1.22", "q2 = 1e308");
    assert_mentions(
        &case.run_fails(),
        &[
            "experiment1.toml",
            "objective `posture`",
            "v0 of input `q2`",
            "inf",
        ],
    );
}

//! Every kind of bad scenario or manifest gives a clear message naming the file and the field,
//! link or joint, a non-zero exit, no panic, and no partial output.

mod case;

use case::{Case, assert_mentions};
use std::fs;
use std::process::Command;

#[test]
fn missing_scenario_file() {
    let case = Case::new();
    assert_mentions(
        &case.fails(&["run", "nope.toml"]),
        &["nope.toml", "no such file"],
    );
}

#[test]
fn missing_robot_files() {
    let case = Case::new();
    fs::remove_file(case.path("akasha.urdf")).unwrap();
    assert_mentions(&case.run_fails(), &["akasha.urdf", "no such file"]);
    assert_mentions(
        &case.fails(&["check", "missing.toml"]),
        &["missing.toml", "no such file"],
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
            &["experiment1.toml", "field `period`", "must lie from"],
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
        &["--solver", "`magic` is not a solver"],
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
        &[
            "field `task.trajectory.waypoints[0].rpy`",
            "not read by a `position` task",
        ],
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
        !output.status.success() && stderr.contains("--solvers: `simplex` is not a solver"),
        "{stderr}"
    );
    assert!(
        !out.exists(),
        "compare left output behind after a failed run"
    );
}

#[test]
fn limit_entries_name_their_field() {
    let case = Case::new();
    let run_with = |set: &str| case.fails(&["run", "experiment1.toml", "--set", set]);
    assert_mentions(
        &run_with("limits.position.gain=2"),
        &["field `limits.position.gain`", "is 2", "(0, 1]"],
    );
    assert_mentions(
        &run_with("limits.acceleration.u=-1"),
        &["field `limits.acceleration.u`", "positive"],
    );
    assert_mentions(
        &run_with("limits.collision-damper.gain=0.3"),
        &["field `limits.collision-damper`", "needs [[obstacles]]"],
    );
    assert_mentions(
        &run_with("limits.snap.u=1"),
        &[
            "unknown field `snap`",
            "position",
            "acceleration",
            "jerk",
            "collision-damper",
        ],
    );
    assert_mentions(
        &run_with("limits.jerk.q2=0"),
        &["field `limits.jerk.q2`", "positive"],
    );
    assert_mentions(
        &run_with("limits.jerk={enabled=false, q2=100.0}"),
        &["limits.jerk", "q2", "enabled = false"],
    );
    assert_mentions(
        &run_with("collision.enabled=true"),
        &["field `collision`", "[limits.collision-damper]"],
    );
}

#[test]
fn task_stack_entries_name_their_field() {
    let case = Case::new();
    let stack = |tasks: &str| {
        let text = fs::read_to_string(case.path("experiment1.toml")).unwrap();
        let start = text.find("[task]").unwrap();
        let end = text.find("[initial]").unwrap();
        format!("{}{tasks}\n{}", &text[..start], &text[end..])
    };
    let tool = "[[tasks]]\nname = \"tool\"\nkind = \"position\"\ngains = [0.9]\n[tasks.trajectory]\nx = \"0.5 + 0.2*t\"\ny = 0\nz = 0.5\n";
    let cases: [(&str, &[&str]); 8] = [
        (
            "[[tasks]]\nname = \"a\"\nkind = \"gaze\"\ngains = [0.9]\n",
            &["tasks[0]", "unknown name `gaze`", "relative_pose"],
        ),
        (
            "[[tasks]]\nname = \"a\"\nkind = \"position\"\nframe = \"hand\"\ngains = [0.9]\n[tasks.trajectory]\nx = 0\ny = 0\nz = 0\n",
            &["field `tasks[0].frame`", "no link `hand`", "forearm"],
        ),
        (
            "[[tasks]]\nname = \"a\"\nkind = \"position\"\ngains = [0.9]\n",
            &["field `tasks[0].trajectory`", "missing", "x, y, z"],
        ),
        (
            "[[tasks]]\nname = \"a\"\nkind = \"position\"\ngains = [0.9]\n[tasks.trajectory]\nx = 0\ny = 0\nz = 0\nyaw = 1\n",
            &[
                "field `tasks[0].trajectory.yaw`",
                "not read by a `position` task",
            ],
        ),
        (
            "[[tasks]]\nname = \"a\"\nkind = \"posture\"\ngains = [0.5]\ntargets = { q2 = 1.0 }\n[tasks.trajectory]\nx = 0\ny = 0\nz = 0\n",
            &["field `tasks[0].trajectory`", "takes no trajectory"],
        ),
        (
            &format!(
                "{tool}[[tasks]]\nname = \"tool\"\nkind = \"base_heading\"\ngains = [0.5]\ntoward = \"tool\"\n"
            ),
            &["field `tasks[1]`", "names must be unique"],
        ),
        (
            &tool.replace("gains = [0.9]", "gains = [0.9]\npriority = 0"),
            &["field `tasks[0]`", "priority is 0"],
        ),
        (
            &format!(
                "{tool}[[tasks]]\nname = \"heading\"\nkind = \"base_heading\"\ngains = [1.5]\ntoward = \"tool\"\n"
            ),
            &["field `tasks[1].gains[0]`", "(0, 1)"],
        ),
    ];
    for (tasks, expected) in cases {
        case.write("stack.toml", &stack(tasks));
        assert_mentions(&case.fails(&["run", "stack.toml"]), expected);
    }
    // Both forms at once, or neither.
    let text = fs::read_to_string(case.path("experiment1.toml")).unwrap();
    case.write("both.toml", &format!("{text}\n{tool}"));
    assert_mentions(
        &case.fails(&["run", "both.toml"]),
        &["field `tasks`", "not both"],
    );
    case.write("neither.toml", &stack(""));
    assert_mentions(
        &case.fails(&["run", "neither.toml"]),
        &["field `task`", "[[tasks]]"],
    );
}

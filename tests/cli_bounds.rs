//! Bounded resources, representable results and messages a user can act on, through the
//! binary: every input below used to abort, hang, print hundreds of digits, or be accepted
//! in part. Each test names the class it holds.

mod case;
mod support;

use std::fs;
use std::process::Command;

use case::{Case, assert_mentions};
use support::ROOT;

/// Runs `nullspace ARGS` from the repository root and returns (success, stdout, stderr).
fn run(args: &[&str]) -> (bool, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr,
    )
}

fn fails(args: &[&str]) -> String {
    let (ok, stdout, stderr) = run(args);
    assert!(!ok, "{args:?} succeeded:\n{stdout}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    stderr
}

#[cfg(unix)]
#[test]
fn a_device_a_folder_or_a_link_loop_is_not_read_as_a_file() {
    let case = Case::new();
    fs::remove_file(case.path("akasha.urdf")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", case.path("akasha.urdf")).unwrap();
    assert_mentions(&case.run_fails(), &["akasha.urdf", "is a device"]);
    fs::remove_file(case.path("akasha.urdf")).unwrap();
    std::os::unix::fs::symlink(case.path("akasha.urdf"), case.path("akasha.urdf")).unwrap();
    assert_mentions(
        &case.run_fails(),
        &["akasha.urdf", "loop of symbolic links"],
    );
    fs::create_dir(case.path("folder.toml")).unwrap();
    assert_mentions(
        &case.fails(&["run", "folder.toml"]),
        &["folder.toml", "is a folder"],
    );
}

#[test]
fn a_run_whose_log_cannot_fit_in_memory_is_refused_before_it_allocates() {
    let stderr = fails(&[
        "run",
        "--no-plots",
        "--set",
        "duration=1e9",
        "--set",
        "max_steps=10000000000",
    ]);
    assert_mentions(
        &stderr,
        &["10000000000 control steps", "GiB", "MAX_LOG_BYTES"],
    );
}

#[test]
fn bench_times_for_at_most_an_hour() {
    for seconds in ["1e20", "1e9", "3601", "nan"] {
        let stderr = fails(&["bench", "robots/akasha/robot.toml", "--seconds", seconds]);
        assert_mentions(&stderr, &["--seconds", "at most 3600"]);
    }
}

#[test]
fn a_sweep_says_its_size_and_asks_before_a_large_one() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let values: Vec<String> = (0..40).map(|i| format!("0.{}", 50 + i)).collect();
    let axis = |key: &str| format!("{key}={}", values.join(";"));
    let grid = [axis("task.gains"), axis("period")];
    let stderr = fails(&[
        "sweep",
        "robots/akasha/experiment1.toml",
        "--grid",
        &grid[0],
        "--grid",
        &grid[1],
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_mentions(&stderr, &["40 x 40 = 1600 points", "--max-points 1000"]);
    assert!(!out.exists());
    // More threads than cores only share them: capped, said, and the sweep runs.
    let (ok, stdout, stderr) = run(&[
        "sweep",
        "robots/akasha/experiment1.toml",
        "--grid",
        "period=0.1;0.2",
        "--set",
        "duration=1",
        "--jobs",
        "100000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert_mentions(&stderr, &["--jobs 100000 is more than the"]);
    assert!(!stdout.contains("100000 jobs"), "{stdout}");
}

#[test]
fn huge_values_give_finite_metrics_and_short_numbers() {
    let dir = tempfile::tempdir().unwrap();
    for (set, key) in [
        ("task.trajectory.x=\"1e200\"", "tracking_error"),
        ("faults.h_noise=1e11", "faults"),
    ] {
        let out = dir.path().join(key);
        let (ok, stdout, stderr) = run(&[
            "run",
            "--no-plots",
            "--set",
            set,
            "--set",
            "duration=2",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(ok, "{set}: {stderr}");
        assert!(stdout.lines().all(|l| l.len() < 300), "{set}:\n{stdout}");
        let summary = fs::read_to_string(out.join("summary.json")).unwrap();
        assert!(
            !summary.contains("\"inf\"") && !summary.contains("NaN"),
            "{set}: {summary}"
        );
        let summary: serde_json::Value = serde_json::from_str(&summary).unwrap();
        let max = match key {
            "faults" => &summary["faults"]["max_measurement_error"],
            _ => &summary["tracking_error"]["max"],
        };
        assert!(
            max.as_f64().is_some_and(|m| m.is_finite() && m > 1e10),
            "{set}: {max}"
        );
    }
}

#[test]
fn tables_of_two_forms_refuse_unknown_keys() {
    let stderr = fails(&[
        "run",
        "--no-plots",
        "--set",
        "faults.slip={ u = 0.5, W = 0.2 }",
    ]);
    assert_mentions(
        &stderr,
        &["faults.slip.W", "unknown field `W`, expected `u` or `w`"],
    );
    let stderr = fails(&["run", "--no-plots", "--set", "faults.q_noise=\"x\""]);
    assert_mentions(
        &stderr,
        &["a number, or a table of numbers by coordinate name"],
    );
}

#[test]
fn names_are_quoted_in_csv_and_task_names_are_checked() {
    let case = Case::new();
    // A joint name with a comma: the CSV quotes it, and every row has the header's fields.
    let urdf = fs::read_to_string(case.path("akasha.urdf")).unwrap();
    fs::write(
        case.path("akasha.urdf"),
        urdf.replace("\"q1\"", "\"q1,yaw\""),
    )
    .unwrap();
    case.edit("experiment1.toml", "{ q1 = ", "{ \"q1,yaw\" = ");
    case.succeeds(&[
        "run",
        "experiment1.toml",
        "--no-plots",
        "--set",
        "duration=1",
    ]);
    let csv = fs::read_to_string(case.path("out/akasha-experiment1/trajectory.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header = reader.headers().unwrap().clone();
    assert!(header.iter().any(|h| h == "q.q1,yaw"), "{header:?}");
    assert!(csv.starts_with("t,q.x,q.y,q.psi,\"q.q1,yaw\""), "{csv:.80}");
    assert!(reader.records().all(|r| r.unwrap().len() == header.len()));
    for (name, expected) in [
        ("a,b", "1 to 64 ASCII letters, digits, `_` and `-`"),
        ("", "has an empty name"),
    ] {
        let stderr = fails(&[
            "run",
            "--no-plots",
            "robots/akasha/experiment3.toml",
            "--set",
            &format!("tasks.0.name=\"{name}\""),
        ]);
        assert_mentions(&stderr, &["tasks[0]", expected]);
    }
    let stderr = fails(&[
        "run",
        "--no-plots",
        "robots/akasha/experiment3.toml",
        "--set",
        "tasks.1.toward=\"base_link\"",
    ]);
    assert_mentions(&stderr, &["tasks[1].toward", "moves with the base"]);
}

#[test]
fn messages_say_what_was_expected_and_blame_what_is_at_fault() {
    for (set, needles) in [
        (
            "task.frame_of_reference=1",
            &["task.frame_of_reference", "expected a name in quotes"][..],
        ),
        (
            "faults.seed=1e19",
            &["faults.seed", "9223372036854775807"][..],
        ),
        (
            "period=\"fast\"",
            &["field `period`", "expected a number"][..],
        ),
        (
            "limits.wheel-speed=1",
            &["limits.wheel-speed", "expected a table"][..],
        ),
        (
            "limits.position_gain=0.5",
            &["limits.position_gain", "moved to `[limits.position] gain"][..],
        ),
        (
            "limits.wheel-speed.max=5",
            &["field `limits.wheel-speed`: robot `akasha` declares no wheels"][..],
        ),
        (
            "task.trajectory.x=true",
            &["a number, or an expression in quotes"][..],
        ),
    ] {
        let stderr = fails(&["run", "--no-plots", "--set", set]);
        assert_mentions(&stderr, needles);
        for word in ["f64", "u64", "struct ", "untagged", "unit variant"] {
            assert!(!stderr.contains(word), "{set}: {stderr}");
        }
    }
    let stderr = fails(&[
        "run",
        "--no-plots",
        "robots/akasha/experiment3.toml",
        "--set",
        "tasks.0.weight=1e-320",
    ]);
    assert_mentions(&stderr, &["tasks[0]", "weight is 1e-320"]);
    assert!(stderr.len() < 400, "{stderr}");
    assert_mentions(
        &fails(&["compare", "--solvers", "qp,"]),
        &["--solvers", "`` is not a solver"],
    );
    assert_mentions(
        &fails(&["run", "--solver", "simplex"]),
        &["--solver: `simplex` is not a solver"],
    );
}

#[test]
fn a_long_line_is_quoted_in_part() {
    let case = Case::new();
    let text = fs::read_to_string(case.path("experiment1.toml")).unwrap();
    let long = format!("{text}\nnote = [{}oops]\n", "1, ".repeat(1_000_000));
    case.write("experiment1.toml", &long);
    let stderr = case.run_fails();
    assert_mentions(&stderr, &["experiment1.toml", "invalid TOML", "line"]);
    assert!(stderr.len() < 1000, "{} bytes of stderr", stderr.len());
}

#[test]
fn a_mesh_scale_out_of_range_names_the_field_and_the_file() {
    let stderr = fails(&[
        "run",
        "--no-plots",
        "robots/tiago-like/self_collision.toml",
        "--set",
        "obstacles.1.scale=[1e7,1e7,1e7]",
    ]);
    assert_mentions(&stderr, &["obstacles[1].scale", "crate.stl", "10000000"]);
}

#[test]
fn collision_geometry_beyond_reach_is_refused_before_a_query_panics() {
    for set in ["obstacles.0.radius=2e6", "obstacles.0.position=[5e11, 0]"] {
        let stderr = fails(&[
            "run",
            "--no-plots",
            "robots/akasha/experiment2.toml",
            "--set",
            set,
        ]);
        assert_mentions(
            &stderr,
            &[
                "obstacle `first` reaches",
                "1000000 m collision geometry may reach",
            ],
        );
    }
}

#[test]
fn numbers_dates_and_tables_are_checked_before_the_fields_read_them() {
    for (set, needles) in [
        (
            "objectives.0.weight=1e308",
            &["objectives[0].weight", "is 1e308", "within +-1000000000000"][..],
        ),
        ("faults.q_noise=1e300", &["faults.q_noise", "is 1e300"][..]),
        (
            "initial.q=[1979-05-27,0,0,0,0,0]",
            &["initial.q[0]", "is the date 1979-05-27"][..],
        ),
        (
            "task=[\"position\",[0.9]]",
            &["field `task`", "is an array; expected a table"][..],
        ),
        (
            "faults.slip=[0.1,0.2]",
            &["faults.slip", "a number, or a table { u = .., w = .. }"][..],
        ),
        (
            "objectives.0.kind=\"postur\"",
            &["unknown name `postur`", "did you mean `posture`?"][..],
        ),
    ] {
        assert_mentions(&fails(&["run", "--no-plots", "--set", set]), needles);
    }
    let stderr = fails(&[
        "run",
        "--no-plots",
        "robots/akasha/experiment3.toml",
        "--set",
        "tasks.1.priorty=2",
    ]);
    assert_mentions(
        &stderr,
        &["`priority`", "`toward`", "did you mean `priority`?"],
    );
    // Counts and seeds may be large.
    let (ok, _, stderr) = run(&[
        "run",
        "--no-plots",
        "--set",
        "duration=1",
        "--set",
        "faults.seed=9000000000000000000",
        "--out",
        tempfile::tempdir()
            .unwrap()
            .path()
            .join("o")
            .to_str()
            .unwrap(),
    ]);
    assert!(ok, "{stderr}");
}

#[test]
fn deep_keys_and_control_characters_are_refused_or_escaped() {
    let key = format!("zz{}=1", ".b".repeat(10_000));
    assert_mentions(
        &fails(&["run", "--no-plots", "--set", &key]),
        &["a scenario field is at most 16 deep"],
    );
    let stderr = fails(&["run", "--no-plots", "--set", "plant=\"a\u{1b}[2Jb\""]);
    assert!(!stderr.contains('\u{1b}'), "{stderr:?}");
    assert_mentions(&stderr, &["a\\u{1b}[2Jb"]);
}

//! The commands a base's hardware takes, end to end: wheel speeds beside `(u, w)` for a
//! differential drive with their limit, and the base's acceleration limits from its manifest;
//! the closed form reports them, the QP holds them.

mod case;
mod support;

use std::fs;
use std::path::Path;

use serde_json::Value;

use case::{Case, assert_mentions};
use support::{ROOT, nullspace};

fn summary(out: &Path) -> Value {
    serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_base_with_wheels_reports_wheel_speeds_and_the_qp_holds_their_limit() {
    // The mobile UR5's wheels: radius 0.1 m, track 0.5 m, at most 10 rad/s (its manifest).
    let dir = tempfile::tempdir().unwrap();
    let scenario = format!("{ROOT}/robots/mobile-ur5/limits.toml");
    let mut violations = Vec::new();
    for solver in ["pseudo-inverse", "qp"] {
        let out = dir.path().join(solver);
        nullspace(&[
            "run",
            &scenario,
            "--solver",
            solver,
            "--out",
            out.to_str().unwrap(),
        ]);
        let summary = summary(&out);
        let wheels = &summary["wheel_speed"];
        assert_eq!(wheels["limit"], 10.0, "{solver}: {wheels}");
        let (max, broken) = (
            wheels["max"].as_f64().unwrap(),
            wheels["violations"].as_u64().unwrap(),
        );
        violations.push((max, broken));

        let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
        let (u, w, left, right) = (
            column("v.u"),
            column("v.w"),
            column("wheel.left"),
            column("wheel.right"),
        );
        let mut largest: f64 = 0.0;
        for line in lines {
            let x: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
            assert!(
                (x[left] - (x[u] - 0.25 * x[w]) / 0.1).abs() < 1e-9,
                "{solver}: {line}"
            );
            assert!(
                (x[right] - (x[u] + 0.25 * x[w]) / 0.1).abs() < 1e-9,
                "{solver}: {line}"
            );
            largest = largest.max(x[left].abs()).max(x[right].abs());
        }
        assert!(
            (largest - max).abs() < 1e-9,
            "{solver}: csv {largest} summary {max}"
        );
    }
    // The closed form only reports the wheels' rows; the QP holds them.
    assert!(
        violations[0].1 > 0 && violations[0].0 > 10.1,
        "{violations:?}"
    );
    assert!(
        violations[1].1 == 0 && violations[1].0 <= 10.0 + 1e-9,
        "{violations:?}"
    );
}

#[test]
fn base_acceleration_limits_from_the_manifest_are_reported_and_held_by_the_qp() {
    // The TIAGo-like base: at most 1 m/s^2 forward and 2 rad/s^2 turning (its manifest). The
    // shelf drive starts from rest toward a target ahead, which the closed form meets with a
    // jump in u.
    let dir = tempfile::tempdir().unwrap();
    let scenario = format!("{ROOT}/robots/tiago-like/shelf.toml");
    let mut worst = Vec::new();
    for solver in ["pseudo-inverse", "qp"] {
        let out = dir.path().join(solver);
        let printed = nullspace(&[
            "run",
            &scenario,
            "--solver",
            solver,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(printed.contains("  acceleration     max u "), "{printed}");
        let accelerations = &summary(&out)["acceleration"];
        let names: Vec<&String> = accelerations.as_object().unwrap().keys().collect();
        // The base's limits and the torso's and arm's (robot.toml), every input limited.
        assert_eq!(names.len(), 10, "{solver}: {names:?}");
        assert_eq!(accelerations["u"]["limit"], 1.0);
        assert_eq!(accelerations["w"]["limit"], 2.0);
        assert_eq!(accelerations["torso_lift_joint"]["limit"], 0.1);

        // The summary's maximum is the largest change of the logged command per period.
        let csv = fs::read_to_string(out.join("trajectory.csv")).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let u = header.iter().position(|h| *h == "v.u").unwrap();
        let commands: Vec<f64> = lines
            .map(|l| l.split(',').nth(u).unwrap().parse().unwrap())
            .collect();
        let largest = std::iter::once(0.0)
            .chain(commands.iter().copied())
            .collect::<Vec<f64>>()
            .windows(2)
            .map(|pair| (pair[1] - pair[0]).abs() / 0.05)
            .fold(0.0, f64::max);
        let max = accelerations["u"]["max"].as_f64().unwrap();
        assert!(
            (largest - max).abs() < 1e-9,
            "{solver}: csv {largest}, summary {max}"
        );
        worst.push((max, accelerations["u"]["violations"].as_u64().unwrap()));
    }
    assert!(worst[0].0 > 1.1 && worst[0].1 > 0, "closed form: {worst:?}");
    assert!(worst[1].0 <= 1.0 + 1e-9 && worst[1].1 == 0, "QP: {worst:?}");
}

#[test]
fn base_acceleration_limits_must_be_positive() {
    for value in ["0.0", "-1.0", "nan"] {
        let case = Case::new();
        case.edit(
            "robot.toml",
            "[base]",
            &format!("[base]\nmax_angular_acceleration = {value}"),
        );
        assert_mentions(
            &case.run_fails(),
            &["robot.toml", "base.max_angular_acceleration", "positive"],
        );
    }
}

//! A task's `frame_of_reference`: targets written in the world, the odometry frame (the base
//! where it started) or the base frame of each step, placed in the world before the control
//! law sees them; `hd.*` in trajectory.csv is the placed target.

mod case;
mod support;

use std::fs;
use std::path::Path;

use case::{Case, assert_mentions};
use support::nullspace;

const EXPERIMENT1: &str = "robots/akasha/experiment1.toml";
const EXPERIMENT3: &str = "robots/akasha/experiment3.toml";

/// trajectory.csv as its header and its rows of numbers.
fn read_csv(out: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn run(args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut all = vec!["run", args[0], "--out", out.to_str().unwrap()];
    all.extend_from_slice(&args[1..]);
    nullspace(&all);
    read_csv(&out)
}

#[test]
fn odometry_is_the_world_when_the_base_starts_at_the_origin() {
    let (header, world) = run(&[EXPERIMENT1]);
    let (_, odometry) = run(&[EXPERIMENT1, "--set", "task.frame_of_reference=odometry"]);
    let solve_us = column(&header, "solve_us");
    assert_eq!(world.len(), odometry.len());
    for (a, b) in world.iter().zip(&odometry) {
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            if i != solve_us {
                assert_eq!(x, y, "column {}", header[i]);
            }
        }
    }
}

#[test]
fn odometry_targets_are_placed_by_the_starting_base_pose() {
    // The base starts at (1, 2) facing +y: a target (x, y) in odometry is (1 - y, 2 + x) in
    // the world, for the whole run, wherever the base goes. The run is experiment 1 moved
    // rigidly, so the tracking errors are experiment 1's.
    let (header, world) = run(&[EXPERIMENT1]);
    let (_, rows) = run(&[
        EXPERIMENT1,
        "--set",
        "task.frame_of_reference=odom",
        "--set",
        "initial.q=[1.0, 2.0, \"pi/2\", \"-29*pi/36\", \"2*pi/3\", \"4*pi/9\"]",
    ]);
    let [t, hx, hy, hz, ex, ey, ez] =
        ["t", "hd.x", "hd.y", "hd.z", "e.x", "e.y", "e.z"].map(|c| column(&header, c));
    let norm = |r: &[f64]| (r[ex].powi(2) + r[ey].powi(2) + r[ez].powi(2)).sqrt();
    for (row, unmoved) in rows.iter().zip(&world) {
        let (x, y, z) = (unmoved[hx], unmoved[hy], unmoved[hz]);
        assert!((row[hx] - (1.0 - y)).abs() < 1e-9, "t = {}", row[t]);
        assert!((row[hy] - (2.0 + x)).abs() < 1e-9, "t = {}", row[t]);
        assert!((row[hz] - z).abs() < 1e-9, "t = {}", row[t]);
        assert!(
            (norm(row) - norm(unmoved)).abs() < 1e-9,
            "t = {}: error {} m, unmoved {} m",
            row[t],
            norm(row),
            norm(unmoved)
        );
    }
}

/// experiment 3 with its tool task's target fixed to the base: a point 0.45 m ahead, swaying
/// sideways, 0.45 m up; the base starts away from the origin, turned.
const BASE_TARGET: [&str; 6] = [
    "--set",
    "tasks.0.frame_of_reference=base",
    "--set",
    "tasks.0.trajectory={ x = \"0.45\", y = \"0.1*sin(0.5*t)\", z = \"0.45\" }",
    "--set",
    "initial.q=[0.3, -0.2, 0.4, \"-29*pi/36\", \"2*pi/3\", \"4*pi/9\"]",
];

#[test]
fn base_frame_targets_move_with_the_base_and_the_arm_holds_them() {
    // The heading task and the posture objective turn and drive the platform; every step's
    // logged target is the base-frame point placed by the base of that step, and the tool
    // reaches it and stays on it (its error decays as w^k, the base's motion aside).
    let mut args = vec![EXPERIMENT3];
    args.extend(BASE_TARGET);
    let (header, rows) = run(&args);
    let [t, qx, qy, psi, hx, hy, hz, x_, y_, z_] = [
        "t", "q.x", "q.y", "q.psi", "hd.x", "hd.y", "hd.z", "h.x", "h.y", "h.z",
    ]
    .map(|c| column(&header, c));
    let [ex, ey, ez] = ["e.tool.x", "e.tool.y", "e.tool.z"].map(|c| column(&header, c));
    for row in &rows {
        let (x, y) = (0.45, 0.1 * (0.5 * row[t]).sin());
        let (c, s) = (row[psi].cos(), row[psi].sin());
        assert!(
            (row[hx] - (row[qx] + c * x - s * y)).abs() < 1e-9,
            "t = {}",
            row[t]
        );
        assert!(
            (row[hy] - (row[qy] + s * x + c * y)).abs() < 1e-9,
            "t = {}",
            row[t]
        );
        assert!((row[hz] - 0.45).abs() < 1e-9, "t = {}", row[t]);
        // e is the task's error in the base's axes: as long as hd - h in the world.
        let world = (row[hx] - row[x_])
            .hypot(row[hy] - row[y_])
            .hypot(row[hz] - row[z_]);
        let task = row[ex].hypot(row[ey]).hypot(row[ez]);
        assert!(
            (world - task).abs() < 1e-9,
            "t = {}: {world} vs {task}",
            row[t]
        );
    }
    let first = &rows[0];
    let turned = rows
        .iter()
        .map(|r| (r[psi] - first[psi]).abs())
        .fold(0.0, f64::max);
    assert!(
        turned > 0.05,
        "the base barely turned ({turned} rad): the test shows nothing"
    );
    let worst = rows[rows.len() / 3..]
        .iter()
        .map(|r| r[ex].hypot(r[ey]).hypot(r[ez]))
        .fold(0.0, f64::max);
    assert!(worst < 1e-3, "tool {worst} m from a base-relative target");
}

#[test]
fn frames_that_mean_nothing_are_refused_by_name() {
    let case = Case::new();
    fs::copy(
        Path::new(case::AKASHA).join("experiment3.toml"),
        case.path("experiment3.toml"),
    )
    .unwrap();
    assert_mentions(
        &case.fails(&[
            "run",
            "experiment3.toml",
            "--set",
            "tasks.1.frame_of_reference=base",
        ]),
        &[
            "experiment3.toml",
            "tasks[1].frame_of_reference",
            "base_heading",
        ],
    );
    assert_mentions(
        &case.fails(&[
            "run",
            "experiment1.toml",
            "--set",
            "task.frame_of_reference=base",
        ]),
        &["experiment1.toml", "task.frame_of_reference", "[[tasks]]"],
    );
    assert_mentions(
        &case.fails(&[
            "run",
            "experiment1.toml",
            "--set",
            "task.frame_of_reference=map",
        ]),
        &["experiment1.toml", "map", "world", "odometry", "base"],
    );
}

//! A TIAGo-like robot (omnidirectional base, a prismatic torso, seven revolute joints) through
//! the whole report: the joint figures are grids in the joints' own units with the torso's
//! violated 0.07 m/s limit on its own plot, no figure labels a tick `-0`, obstacles keep their
//! shape, and the figures are the same on every rendering; the 3D replay of `report.html` holds
//! every run's frames, joints where the kinematics place them, and the obstacle as it is.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use nullspace_control::TaskKind;
use nullspace_kinematics::{BaseKind, Chain, ChainLink, Joint, JointKind, KinematicModel, Robot};
use nullspace_objectives::{Obstacle, ObstacleShape};
use nullspace_report::{ArmLayout, ReportInput, RunView, render};
use nullspace_sim::SimulationLog;

fn tiago_like() -> Robot {
    let torso = Joint {
        name: "torso_lift_joint".into(),
        kind: JointKind::Prismatic,
        origin: Isometry3::translation(0.0, 0.0, 0.6),
        axis: Vector3::z_axis(),
        lower: 0.0,
        upper: 0.35,
        max_velocity: 0.07,
    };
    let mut joints = vec![torso];
    for i in 1..=7 {
        joints.push(Joint {
            name: format!("arm_{i}_joint"),
            kind: JointKind::Revolute,
            origin: Isometry3::translation(if i == 1 { 0.15 } else { 0.12 }, 0.0, 0.0),
            axis: if i % 2 == 0 {
                Vector3::y_axis()
            } else {
                Vector3::z_axis()
            },
            lower: -2.0,
            upper: 2.0,
            max_velocity: 2.5,
        });
    }
    let links = (0..=8usize)
        .map(|i| ChainLink {
            name: format!("link_{i}"),
            joint: i.checked_sub(1),
            offset: Isometry3::identity(),
        })
        .collect();
    let chain = Chain {
        joints,
        links,
        tip: Isometry3::translation(0.1, 0.0, 0.0),
        base_link: "link_0".into(),
        tip_link: "link_8".into(),
        parents: Vec::new(),
    };
    Robot::new("tiago-like", BaseKind::Omnidirectional, chain)
}

/// 41 rows over 4 s: the base drives along x, the torso lifts at 0.1 m/s (beyond its 0.07),
/// the arm joints swing by a tenth of a radian; errors of about 1e-5 m.
fn log_of(robot: &Robot, phase: f64) -> SimulationLog {
    let mut log = SimulationLog::new(robot, TaskKind::Position, 0.1, 41);
    let mut data = robot.new_data();
    for k in 0..41 {
        let t = 0.1 * k as f64;
        let mut q = vec![0.2 * t, 0.0, 0.0, 0.05 + 0.1 * t];
        let mut v = vec![0.2, 0.0, 0.0, 0.1];
        for j in 0..7 {
            q.push(0.1 * (t + j as f64 + phase).sin());
            v.push(0.1 * (t + j as f64 + phase).cos());
        }
        robot.compute(&q, &mut data).unwrap();
        let p = data.tool().translation.vector;
        log.time.push(t);
        log.q.extend_from_slice(&q);
        log.v.extend_from_slice(&v);
        log.h.push([p.x, p.y, p.z]);
        log.hd.push([p.x + 1e-5, p.y - 1e-5, p.z]);
        log.error
            .push([1e-5 * (t - 2.0), -1e-5, 0.0, 0.0, 0.0, 0.0]);
        log.manipulability.push(0.1);
        log.solve_us.push(1.0);
    }
    log
}

fn shelf() -> Obstacle {
    Obstacle {
        name: "shelf".into(),
        shape: ObstacleShape::Box {
            size: Vector3::new(0.6, 0.2, 0.05),
        },
        pose: Isometry3::from_parts(
            Translation3::new(0.5, 0.4, 1.2),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4),
        ),
    }
}

fn input<'a>(
    robot: &'a Robot,
    logs: &'a [SimulationLog],
    obstacles: &'a [Obstacle],
) -> ReportInput<'a> {
    let labels = ["pseudo-inverse", "qp"];
    ReportInput {
        title: "tiago".into(),
        model: robot,
        arm: ArmLayout::of(robot),
        footprint_radius: Some(0.3),
        obstacles,
        runs: logs
            .iter()
            .zip(labels)
            .map(|(log, label)| RunView { label, log })
            .collect(),
        table: (Vec::new(), Vec::new()),
        scenario: String::new(),
        self_safety_distance: Some(0.02),
        safety_distance: Some(0.03),
    }
}

fn figures(robot: &Robot, logs: &[SimulationLog]) -> Vec<nullspace_report::Figure> {
    let obstacles = [shelf()];
    render(&input(robot, logs, &obstacles)).unwrap()
}

fn png_height(png: &[u8]) -> u32 {
    u32::from_be_bytes([png[20], png[21], png[22], png[23]])
}

/// The text of every `<text>` element of an SVG.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

#[test]
fn joint_figures_are_grids_in_the_joints_units() {
    let robot = tiago_like();
    let logs = [log_of(&robot, 0.0), log_of(&robot, 0.3)];
    let figures = figures(&robot, &logs);
    let names: Vec<&str> = figures.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "strobe_top",
            "strobe_3d",
            "tracking_errors",
            "platform_commands",
            "joint_rates",
            "joint_positions",
            "accelerations",
            "manipulability_clearance",
            "solve_time"
        ]
    );
    let find = |name: &str| figures.iter().find(|f| f.name == name).unwrap();
    let rates = texts(&find("joint_rates").svg);
    assert!(
        rates.contains(&"torso_lift_joint [m/s]".to_string()),
        "{rates:?}"
    );
    assert!(rates.contains(&"arm_1_joint [rad/s]".to_string()));
    // The violated torso limit is drawn on the torso's own plot and its samples counted (both
    // runs, all 41 rows at 0.1 m/s).
    assert!(
        rates
            .iter()
            // (The rate is a constant 0.1: the lower limit lies off the plot's scale.)
            .any(|t| t == "limits -0.07 off scale / 0.07, 82 samples beyond"),
        "{rates:?}"
    );
    assert!(rates.contains(&"beyond its limit".to_string()));
    // One legend entry per solver, not two per joint.
    assert_eq!(rates.iter().filter(|t| *t == "qp").count(), 1);
    let positions = texts(&find("joint_positions").svg);
    assert!(positions.contains(&"torso_lift_joint [m]".to_string()));
    assert!(positions.contains(&"arm_7_joint [rad]".to_string()));
    // Eight joints: two rows of four, taller than one 420-pixel plot.
    assert!(png_height(&find("joint_positions").png) > 420);
    let commands = texts(&find("platform_commands").svg);
    for title in ["vx [m/s]", "vy [m/s]", "w [rad/s]"] {
        assert!(commands.contains(&title.to_string()), "{commands:?}");
    }
}

#[test]
fn the_acceleration_figure_marks_reversals_on_every_input() {
    let robot = tiago_like();
    let mut log = log_of(&robot, 0.0);
    // arm_1_joint (input 4) flips between 90% of its opposite limits on rows 10-19.
    let limit = robot.limits().velocity[4];
    let nv = robot.nv();
    for k in 10..20 {
        log.v[k * nv + 4] = if k % 2 == 0 {
            0.9 * limit
        } else {
            -0.9 * limit
        };
    }
    let figures = figures(&robot, std::slice::from_ref(&log));
    let accelerations = figures.iter().find(|f| f.name == "accelerations").unwrap();
    let text = texts(&accelerations.svg);
    // Every input has its plot in its own unit, the base first.
    for title in [
        "vx [m/s^2]",
        "w [rad/s^2]",
        "torso_lift_joint [m/s^2]",
        "arm_7_joint [rad/s^2]",
    ] {
        assert!(text.contains(&title.to_string()), "{title}: {text:?}");
    }
    // Rows 10-19 reverse nine times among themselves.
    assert!(
        text.iter().any(|t| t == "no limit, 9 reversals"),
        "{text:?}"
    );
    assert!(text.contains(&"reversal".to_string()));
}

#[test]
fn the_clearance_panel_draws_the_self_clearance_when_a_run_has_it() {
    let robot = tiago_like();
    let mut logs = [log_of(&robot, 0.0), log_of(&robot, 0.3)];
    for log in &mut logs {
        log.clearance = (0..41).map(|k| 0.2 - 0.003 * k as f64).collect();
    }
    let panel = |logs: &[SimulationLog]| {
        let figures = figures(&robot, logs);
        let find = figures
            .iter()
            .find(|f| f.name == "manipulability_clearance");
        texts(&find.unwrap().svg)
    };
    // Obstacles only: one line per run, no self clearance.
    let plain = panel(&logs);
    assert!(
        plain.contains(&"Clearance to obstacles".to_string()),
        "{plain:?}"
    );
    assert!(!plain.iter().any(|t| t.contains("self")), "{plain:?}");
    // The collision damper's safety distance is drawn where there are obstacles.
    assert!(
        plain.contains(&"safety distance 0.03 m".to_string()),
        "{plain:?}"
    );
    for log in &mut logs {
        log.self_clearance = (0..41)
            .map(|k| (0.05 - 0.001 * k as f64, Some(0)))
            .collect();
        log.self_pairs = vec![["arm_3_link".into(), "arm_5_link".into()]];
    }
    let both = panel(&logs);
    for label in [
        "clearance (qp)",
        "self clearance (pseudo-inverse)",
        "self clearance (qp)",
        "self safety distance 0.02 m",
        "Clearance to obstacles and self clearance",
    ] {
        assert!(both.contains(&label.to_string()), "{label}: {both:?}");
    }
}

#[test]
fn no_tick_reads_negative_zero_and_tiny_errors_are_scientific() {
    let robot = tiago_like();
    let logs = [log_of(&robot, 0.0)];
    for figure in figures(&robot, &logs) {
        for text in texts(&figure.svg) {
            let zero = text
                .trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.');
            assert!(
                !(text.starts_with('-') && zero),
                "{}: label {text}",
                figure.name
            );
        }
    }
    let errors = figures(&robot, &logs)
        .into_iter()
        .find(|f| f.name == "tracking_errors")
        .unwrap();
    let labels = texts(&errors.svg);
    assert!(labels.iter().any(|t| t.ends_with("e-5")), "{labels:?}");
}

#[test]
fn stroboscopic_views_are_labelled_and_deterministic() {
    let robot = tiago_like();
    let logs = [log_of(&robot, 0.0), log_of(&robot, 0.3)];
    let first = figures(&robot, &logs);
    let again = figures(&robot, &logs);
    for (a, b) in first.iter().zip(&again) {
        assert_eq!(a.svg, b.svg, "{}", a.name);
        assert_eq!(a.png, b.png, "{}", a.name);
    }
    let space = texts(&first[1].svg);
    for axis in ["x [m]", "y [m]", "z [m]"] {
        assert!(space.contains(&axis.to_string()), "{space:?}");
    }
    // Two runs in 3D: one panel each, not two robots overlaid.
    for title in ["3D view: pseudo-inverse", "3D view: qp"] {
        assert!(space.contains(&title.to_string()), "{space:?}");
    }
    let single = texts(&figures(&robot, &logs[..1])[1].svg);
    assert!(
        !single.contains(&"3D view: pseudo-inverse".to_string()),
        "{single:?}"
    );
    let top = texts(&first[0].svg);
    for entry in [
        "tool path (pseudo-inverse)",
        "tool path (qp)",
        "desired tool path",
        "obstacle",
    ] {
        assert!(top.contains(&entry.to_string()), "{top:?}");
    }
}

#[test]
fn the_replay_holds_every_run_as_the_kinematics_place_it() {
    let robot = tiago_like();
    let logs = [log_of(&robot, 0.0), log_of(&robot, 0.3)];
    let obstacles = [shelf()];
    let input = input(&robot, &logs, &obstacles);
    let page = nullspace_report::html(&input, &render(&input).unwrap());
    assert!(page.contains("<div id=\"replay\""), "no replay section");
    assert!(
        page.contains("Copyright 2010-2023 Three.js Authors"),
        "three.js not inlined"
    );
    let start = "<script type=\"application/json\" id=\"replay-data\">";
    let json = &page[page.find(start).unwrap() + start.len()..];
    let json = &json[..json.find("</script>").unwrap()];
    let data: serde_json::Value = serde_json::from_str(json).unwrap();
    let num = |v: &serde_json::Value| v.as_f64().unwrap();

    let runs = data["runs"].as_array().unwrap();
    let labels: Vec<&str> = runs.iter().map(|r| r["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["pseudo-inverse", "qp"]);
    // The static figures' colours: tab10 blue, then orange.
    assert_eq!(
        (runs[0]["color"].as_str(), runs[1]["color"].as_str()),
        (Some("#1f77b4"), Some("#ff7f0e"))
    );
    for (run, log) in runs.iter().zip(&logs) {
        let t = run["t"].as_array().unwrap();
        assert_eq!(t.len(), 41);
        assert_eq!(num(&t[40]), 4.0);
        // No collision shapes on this robot: the footprint radius gives a disc under the base.
        let shapes = run["shapes"].as_array().unwrap();
        assert_eq!(shapes.len(), 1);
        assert_eq!(shapes[0]["footprint"], true);
        assert_eq!(num(&shapes[0]["radius"]), 0.3);
        for k in [0, 17, 40] {
            let lines = run["lines"][k].as_array().unwrap();
            assert_eq!(lines.len(), 1, "a serial chain is one polyline");
            let line = lines[0].as_array().unwrap();
            let n = line.len();
            // The robot's own kinematics at that row: every joint where the replay has it, and
            // the line ending at the tip link (here the last joint's frame).
            let mut fk = robot.new_data();
            robot.compute(log.q_row(k), &mut fk).unwrap();
            let joints = run["joints"][k].as_array().unwrap();
            assert_eq!(joints.len(), 3 * 8);
            for (j, frame) in fk.joint_frames().iter().enumerate() {
                for axis in 0..3 {
                    let at = num(&joints[3 * j + axis]);
                    assert!(
                        (at - frame.translation.vector[axis]).abs() <= 5e-5,
                        "frame {k} joint {j}"
                    );
                    // Every number is rounded to 1e-4.
                    assert!((at * 1e4 - (at * 1e4).round()).abs() < 1e-6, "{at}");
                }
            }
            for axis in 0..3 {
                assert_eq!(line[n - 3 + axis], joints[3 * 7 + axis]);
                let tool = num(&run["tool"][3 * k + axis]);
                assert!((tool - log.h[k][axis]).abs() <= 5e-5);
            }
            // The links start on the floor under the base, which drives along x at 0.2 m/s.
            let base = 0.2 * 0.1 * k as f64;
            assert!((num(&line[0]) - base).abs() <= 5e-5 && num(&line[2]) == 0.0);
            let disc = run["poses"][k].as_array().unwrap();
            assert!((num(&disc[0]) - base).abs() <= 5e-5 && num(&disc[2]) == 0.01);
        }
        assert_eq!(run["base"].as_array().unwrap().len(), 3 * 41);
    }
    assert_eq!(data["desired"].as_array().unwrap().len(), 3 * 41);
    let shelf = &data["obstacles"][0];
    assert_eq!(
        (shelf["kind"].as_str(), shelf["name"].as_str()),
        (Some("box"), Some("shelf"))
    );
    let size: Vec<f64> = shelf["size"].as_array().unwrap().iter().map(num).collect();
    assert_eq!(size, [0.6, 0.2, 0.05]);
    // [x, y, z, qx, qy, qz, qw] of a 0.4 rad yaw.
    let pose: Vec<f64> = shelf["pose"].as_array().unwrap().iter().map(num).collect();
    let expected = [0.5, 0.4, 1.2, 0.0, 0.0, 0.2f64.sin(), 0.2f64.cos()];
    for (a, b) in pose.iter().zip(expected) {
        assert!((a - b).abs() <= 5e-5, "{pose:?}");
    }
}

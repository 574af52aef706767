//! A TIAGo-like robot (omnidirectional base, a prismatic torso, seven revolute joints) through
//! the whole report: the joint figures are grids in the joints' own units with the torso's
//! violated 0.07 m/s limit on its own plot, no figure labels a tick `-0`, obstacles keep their
//! shape, and the figures are the same on every rendering.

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

fn figures(robot: &Robot, logs: &[SimulationLog]) -> Vec<nullspace_report::Figure> {
    let obstacles = [shelf()];
    let labels = ["pseudo-inverse", "qp"];
    let input = ReportInput {
        title: "tiago".into(),
        model: robot,
        arm: ArmLayout::of(robot),
        footprint_radius: Some(0.3),
        obstacles: &obstacles,
        runs: logs
            .iter()
            .zip(labels)
            .map(|(log, label)| RunView { label, log })
            .collect(),
        table: (Vec::new(), Vec::new()),
        scenario: String::new(),
    };
    render(&input).unwrap()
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

//! Strict priorities through the controller: on random robots (a two-arm tree on every base,
//! random serial chains) and random stacks, lower levels never change what higher feasible
//! levels achieve; under the design plant a level-1 task obeys `e(k+1) = W e(k)` while lower
//! levels are present.

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use nullspace_control::{StackEntry, TrackingController};
use nullspace_kinematics::{
    BaseKind, Chain, ChainLink, Joint, JointKind, KinematicModel, Robot, UrdfDocument,
};
use nullspace_objectives::tasks::{Frame, FrameTask, RelativePoseTask, Task, TaskTarget};
use nullspace_sim::{Actuator, ExpressionTrajectory, PlantKind, Simulation, Trajectory};
use nullspace_solvers::{ClarabelQp, PseudoInverse, QpSettings, RedundancySolver};
use proptest::prelude::*;

const DUAL_PANDA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../robots/dual-panda/dual_panda.urdf"
);

fn dual_panda(base: BaseKind) -> Arc<Robot> {
    let doc = UrdfDocument::read(DUAL_PANDA).unwrap();
    Arc::new(Robot::from_urdf_tips(&doc, "base_link", &["left_tcp", "right_tcp"], base).unwrap())
}

/// A random serial chain of `n` joints with every link named `l<i>` (tool `l<n>`).
fn chain(kinds: &[bool], lengths: &[f64], axes: &[u8]) -> Chain {
    let n = kinds.len();
    let axis = |a: u8| match a % 3 {
        0 => Vector3::x_axis(),
        1 => Vector3::y_axis(),
        _ => Vector3::z_axis(),
    };
    let joints: Vec<Joint> = (0..n)
        .map(|i| Joint {
            name: format!("j{i}"),
            kind: if kinds[i] {
                JointKind::Revolute
            } else {
                JointKind::Prismatic
            },
            origin: Isometry3::translation(0.0, 0.0, lengths[i]),
            axis: axis(axes[i]),
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            max_velocity: f64::INFINITY,
        })
        .collect();
    let mut links = vec![ChainLink {
        name: "base".into(),
        joint: None,
        offset: Isometry3::identity(),
    }];
    links.extend((0..n).map(|i| ChainLink {
        name: format!("l{}", i + 1),
        joint: Some(i),
        offset: Isometry3::translation(0.05, 0.0, 0.0),
    }));
    Chain {
        joints,
        parents: Vec::new(),
        tip: Isometry3::translation(0.05, 0.0, 0.0),
        links,
        base_link: "base".into(),
        tip_link: format!("l{n}"),
    }
}

fn position(model: &dyn KinematicModel, name: &str, link: &str, w: f64) -> Box<dyn Task> {
    let frame = Frame::Link(model.link_index(link).unwrap());
    Box::new(FrameTask::new(
        name,
        "position",
        frame,
        &[0, 1, 2],
        &[w; 3],
        model.nv(),
    ))
}

fn orientation(model: &dyn KinematicModel, name: &str, link: &str, w: f64) -> Box<dyn Task> {
    let frame = Frame::Link(model.link_index(link).unwrap());
    Box::new(FrameTask::new(
        name,
        "orientation",
        frame,
        &[3, 4, 5],
        &[w; 3],
        model.nv(),
    ))
}

fn relative(model: &dyn KinematicModel, a: &str, b: &str) -> Box<dyn Task> {
    let (a, b) = (model.link_index(a).unwrap(), model.link_index(b).unwrap());
    let rows = [0, 1, 2, 3, 4, 5];
    Box::new(RelativePoseTask::new(
        "grip",
        Frame::Link(a),
        Frame::Link(b),
        &rows,
        &[0.7; 6],
        model.nv(),
    ))
}

fn target(x: f64, y: f64, z: f64) -> TaskTarget {
    TaskTarget {
        now: Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 0.1),
        ),
        next: Isometry3::from_parts(
            Translation3::new(x + 0.01, y - 0.01, z + 0.005),
            UnitQuaternion::from_euler_angles(0.31, -0.2, 0.12),
        ),
    }
}

/// `J_i v` of every row of the tasks `top` after one step of a controller over `entries`, and
/// whether those tasks were met.
fn achieved(
    model: Arc<dyn KinematicModel>,
    entries: Vec<StackEntry>,
    targets: &[TaskTarget],
    q: &[f64],
    solver: Box<dyn RedundancySolver>,
    top: &[usize],
) -> Option<(Vec<f64>, bool)> {
    let mut controller = TrackingController::with_tasks(model, entries, 0.1, solver).unwrap();
    let output = controller.step_tasks(q, None, targets).ok()?;
    let v = output.command.clone();
    let met = top.iter().all(|&i| output.tasks[i].met);
    let problem = controller.problem();
    let mut rows = Vec::new();
    for &i in top {
        let status = &controller.task_statuses()[i];
        assert!(status.residual_norm.is_finite());
        let first: usize = controller
            .tasks_by_priority()
            .iter()
            .take_while(|&&t| t != i)
            .map(|&t| controller.stacked_task(t).unwrap().0.rows())
            .sum();
        let count = controller.stacked_task(i).unwrap().0.rows();
        for r in first..first + count {
            rows.push(problem.jacobian.row(r).dot(&v.transpose()));
        }
    }
    Some((rows, met))
}

fn assert_close(a: &[f64], b: &[f64], tolerance: f64) -> Result<(), TestCaseError> {
    for (x, y) in a.iter().zip(b) {
        prop_assert!((x - y).abs() <= tolerance * (1.0 + x.abs()), "{x} vs {y}");
    }
    Ok(())
}

fn qp() -> Box<dyn RedundancySolver> {
    Box::new(ClarabelQp::new(QpSettings::default().with_fast_path(false)))
}

fn base_kind() -> impl Strategy<Value = BaseKind> {
    prop_oneof![
        Just(BaseKind::Fixed),
        Just(BaseKind::Unicycle),
        Just(BaseKind::Omnidirectional)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Two arms: level 1 the grip (relative pose), level 2 a position of one hand; adding a
    /// level-3 orientation task, removing level 2 or moving level 2's target leaves level 1's
    /// achieved task velocity alone.
    #[test]
    fn lower_levels_do_not_move_higher_ones_on_a_two_arm_tree(
        base in base_kind(),
        seed in prop::collection::vec(-1.2..1.2f64, 17),
        shift in -0.3..0.3f64,
        use_qp in any::<bool>(),
    ) {
        let robot = dual_panda(base);
        let model: Arc<dyn KinematicModel> = robot.clone();
        let q = &seed[..robot.nq()];
        let solver = || if use_qp { qp() } else { Box::new(PseudoInverse::default()) as Box<dyn RedundancySolver> };
        let grip_target = target(0.0, 0.05, 0.3);
        let stack = |level2: Option<f64>, level3: bool| {
            let mut entries = vec![StackEntry::new(relative(model.as_ref(), "left_tcp", "right_tcp"), 1)];
            let mut targets = vec![grip_target];
            if let Some(dx) = level2 {
                entries.push(StackEntry::new(position(model.as_ref(), "box", "left_tcp", 0.8), 2));
                targets.push(target(0.6 + dx, 0.1, 1.0));
            }
            if level3 {
                entries.push(StackEntry::new(orientation(model.as_ref(), "look", "right_link7", 0.6), 3));
                targets.push(target(0.0, 0.0, 0.0));
            }
            (entries, targets)
        };
        let tolerance = if use_qp { 1e-8 } else { 1e-9 };
        // The levels above alone: where they are feasible, every stack below must leave them so.
        let (entries, targets) = stack(None, false);
        let Some((reference, true)) = achieved(model.clone(), entries, &targets, q, solver(), &[0]) else {
            return Ok(()); // level 1 infeasible here (a singular grip): nothing to hold
        };
        for (level2, level3) in [(Some(0.0), false), (Some(0.0), true), (Some(shift), false), (Some(shift), true)] {
            let (entries, targets) = stack(level2, level3);
            let Some((other, _)) = achieved(model.clone(), entries, &targets, q, solver(), &[0]) else {
                continue; // a QP failure is a typed error, tested elsewhere
            };
            assert_close(&reference, &other, tolerance)?;
        }
    }

    /// Random serial chains of 5 to 9 joints: level 1 the tool position, level 2 the position
    /// of a middle link, level 3 the tool orientation, on every base.
    #[test]
    fn lower_levels_do_not_move_higher_ones_on_random_chains(
        base in base_kind(),
        kinds in prop::collection::vec(any::<bool>(), 5..10),
        lengths in prop::collection::vec(0.05..0.4f64, 10),
        axes in prop::collection::vec(any::<u8>(), 10),
        seed in prop::collection::vec(-1.5..1.5f64, 12),
        shift in -0.2..0.2f64,
    ) {
        let n = kinds.len();
        let robot = Arc::new(Robot::new("random", base, chain(&kinds, &lengths[..n], &axes[..n])));
        let model: Arc<dyn KinematicModel> = robot.clone();
        let q = &seed[..robot.nq()];
        let tool = format!("l{n}");
        let middle = format!("l{}", n / 2);
        let stack = |dz: Option<f64>| {
            let mut entries = vec![StackEntry::new(position(model.as_ref(), "tool", &tool, 0.9), 1)];
            let mut targets = vec![target(0.2, 0.1, 0.5)];
            if let Some(dz) = dz {
                entries.push(StackEntry::new(position(model.as_ref(), "elbow", &middle, 0.8), 2));
                targets.push(target(0.1, -0.1, 0.3 + dz));
                entries.push(StackEntry::new(orientation(model.as_ref(), "wrist", &tool, 0.8), 3));
                targets.push(target(0.0, 0.0, 0.0));
            }
            (entries, targets)
        };
        let (entries, targets) = stack(None);
        let Some((reference, true)) = achieved(model.clone(), entries, &targets, q, Box::new(PseudoInverse::default()), &[0]) else {
            return Ok(());
        };
        for dz in [Some(0.0), Some(shift)] {
            let (entries, targets) = stack(dz);
            let (other, _) = achieved(model.clone(), entries, &targets, q, Box::new(PseudoInverse::default()), &[0]).unwrap();
            assert_close(&reference, &other, 1e-9)?;
        }
    }
}

/// AKASHA under the design plant: the tool position at level 1 and the platform heading
/// toward the tool at level 2; the tool's error obeys `e(k+1) = W e(k)` at every step.
#[test]
fn a_feasible_level_one_task_decays_by_w_with_lower_levels_present() {
    let robot = Arc::new(
        Robot::from_manifest(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../robots/akasha/robot.toml"
        ))
        .unwrap(),
    );
    let model: Arc<dyn KinematicModel> = robot.clone();
    let w = 0.9;
    let tool = Box::new(FrameTask::new(
        "tool",
        "position",
        Frame::Tool,
        &[0, 1, 2],
        &[w; 3],
        model.nv(),
    ));
    let heading = nullspace_objectives::tasks::BaseHeadingConfig {
        gains: vec![0.7],
        toward: Some("tool".into()),
    };
    let evaluate = |t: &str| Err(t.to_string());
    let build = nullspace_objectives::BuildContext {
        robot: model.as_ref(),
        collision: None,
        constant: &evaluate,
    };
    let heading =
        nullspace_objectives::tasks::TaskConfig::build(&heading, "heading", &build).unwrap();
    let controller = TrackingController::with_tasks(
        model.clone(),
        vec![StackEntry::new(tool, 1), StackEntry::new(heading, 2)],
        0.1,
        Box::new(PseudoInverse::default()),
    )
    .unwrap();
    let path: Box<dyn Trajectory> = Box::new(
        ExpressionTrajectory::position(["0.5 + 0.2*t", "0.3*sin(0.4*t)", "0.5 + 0.1*sin(0.4*t)"])
            .unwrap(),
    );
    let q0 = [
        0.0,
        0.0,
        0.0,
        -29.0 * std::f64::consts::PI / 36.0,
        2.0 * std::f64::consts::PI / 3.0,
        4.0 * std::f64::consts::PI / 9.0,
    ];
    let simulation = Simulation::with_tasks(
        controller,
        vec![Some(path), None],
        PlantKind::Design,
        Actuator::default(),
        &q0,
        20.0,
        1_000,
    )
    .unwrap();
    let log = simulation.run(|_, _| {}).unwrap();
    assert_eq!(log.tasks.len(), 2);
    let mut heading_moved = false;
    for k in 0..log.rows() - 1 {
        let (now, next) = (log.task_error(k, 0), log.task_error(k + 1, 0));
        for i in 0..3 {
            assert!(
                (next[i] - w * now[i]).abs() <= 1e-9,
                "step {k} row {i}: e(k+1) = {} but W e(k) = {}",
                next[i],
                w * now[i]
            );
        }
        assert!(log.task_met(k, 0), "level 1 not met at step {k}");
        heading_moved |= (log.task_error(k + 1, 1)[0] - log.task_error(k, 1)[0]).abs() > 1e-6;
    }
    assert!(heading_moved, "the level-2 heading never acted");
}

/// Two tasks of one level asking the same hand for two places: the level is met in the
/// weighted least squares of its rows, so each row of `J v` is the weighted mean of the two
/// asks, with the row weights multiplying the task weights.
#[test]
fn weights_share_a_level_between_conflicting_tasks() {
    let robot = dual_panda(BaseKind::Omnidirectional);
    let model: Arc<dyn KinematicModel> = robot.clone();
    let q = [
        0.0, 0.0, 0.0, 0.282, 0.838, -0.319, -1.973, -0.993, 2.469, 0.165, -0.282, 0.838, 0.319,
        -1.973, 0.993, 2.469, -0.165,
    ];
    let here = TaskTarget::fixed(Isometry3::translation(0.6, 0.2, 1.1));
    let there = TaskTarget::fixed(Isometry3::translation(0.4, 0.1, 0.9));
    let entries = vec![
        StackEntry::new(position(model.as_ref(), "a", "left_tcp", 0.5), 1).weighted(2.0),
        StackEntry::new(position(model.as_ref(), "b", "left_tcp", 0.5), 1)
            .with_row_weights(vec![1.0, 6.0, 0.5]),
    ];
    let mut controller =
        TrackingController::with_tasks(model, entries, 0.1, Box::new(PseudoInverse::default()))
            .unwrap();
    let output = controller.step_tasks(&q, None, &[here, there]).unwrap();
    let (v, met) = (
        output.command.clone(),
        [output.tasks[0].met, output.tasks[1].met],
    );
    let problem = controller.problem();
    for (r, (wa, wb)) in [(2.0, 1.0), (2.0, 6.0), (2.0, 0.5)].into_iter().enumerate() {
        let jv = problem.jacobian.row(r).dot(&v.transpose());
        let (ba, bb) = (problem.task_velocity[r], problem.task_velocity[3 + r]);
        let mean = (wa * ba + wb * bb) / (wa + wb);
        assert!(
            (jv - mean).abs() < 1e-9 * (1.0 + mean.abs()),
            "row {r}: {jv} vs {mean}"
        );
    }
    assert_eq!(
        met,
        [false, false],
        "two asks for two places cannot both be met"
    );
}

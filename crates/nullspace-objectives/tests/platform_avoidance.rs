//! Platform avoidance: backs off and turns away from the obstacle's side of the tool.

mod support;

use nullspace_kinematics::Robot;
use nullspace_objectives::{
    CollisionModel, DEFAULT_SIDE_HYSTERESIS, Distances, Obstacle, PlatformAvoidance,
};
use support::{AKASHA_URDF, akasha, collision_model, evaluate};

#[test]
fn backs_off_and_turns_away_from_the_tool_side() {
    let distances = Distances {
        influence: 1.0,
        safety: 0.05,
    };
    let q = [0.0, 0.0, 0.0, 0.0, 0.3, -0.3];
    let robot = akasha();
    let v0_with = |obstacle: Obstacle| {
        let collision = collision_model(vec![obstacle]);
        let mut objective =
            PlatformAvoidance::new(robot.as_ref(), &collision, distances, 0.5, 2.0).unwrap();
        evaluate(&mut objective, robot.as_ref(), &q, 3, Some(&collision))
    };
    // Far away: nothing.
    let far = v0_with(Obstacle::vertical_cylinder("far", 5.0, 0.0, 0.1, 0.15));
    assert_eq!(far.amax(), 0.0);
    // Ahead and slightly left of the tool (the tool is on the x axis): back off, turn right.
    let v0 = v0_with(Obstacle::vertical_cylinder("ahead", 0.8, 0.05, 0.1, 0.15));
    assert!(v0[0] < 0.0 && v0[1] < 0.0, "{v0}");
    assert!(v0.rows(2, 3).amax() == 0.0, "arm inputs untouched");
    // Mirror image: turn left.
    let right = v0_with(Obstacle::vertical_cylinder("right", 0.8, -0.05, 0.1, 0.15));
    assert!(right[1] > 0.0);
}

/// An obstacle near the tool's line keeps the side it is passed on: with the platform wobbling
/// 1 cm either side of the line the turn keeps its direction (it flipped at every step when the
/// side was re-decided each step), and it changes once the obstacle lies beyond the band on the
/// other side, once each way.
#[test]
fn an_obstacle_keeps_its_side_near_the_tools_line() {
    let distances = Distances {
        influence: 1.0,
        safety: 0.05,
    };
    let robot = akasha();
    let collision = collision_model(vec![Obstacle::vertical_cylinder("o", 0.8, 0.0, 0.1, 0.15)]);
    let build_with = |hysteresis: f64, switch_time: f64| {
        PlatformAvoidance::new(robot.as_ref(), &collision, distances, 0.5, 2.0)
            .unwrap()
            .with_side_hysteresis(hysteresis)
            .unwrap()
            .with_side_switch_time(switch_time)
            .unwrap()
    };
    // The side switched at once, as the hysteresis alone.
    let build = |hysteresis: f64| build_with(hysteresis, 0.0);
    // The tool is ahead of the base on its x axis: the base's y sets the obstacle's offset.
    let turns = |objective: &mut PlatformAvoidance, ys: &[f64]| -> Vec<f64> {
        ys.iter()
            .map(|&y| {
                let q = [0.0, y, 0.0, 0.0, 0.3, -0.3];
                evaluate(objective, robot.as_ref(), &q, 3, Some(&collision))[1]
            })
            .collect()
    };
    let flips = |w: &[f64]| w.windows(2).filter(|p| p[0] * p[1] < 0.0).count();
    let wobble: Vec<f64> = (0..20)
        .map(|k| if k % 2 == 0 { 0.01 } else { -0.01 })
        .collect();
    assert_eq!(
        flips(&turns(&mut build(DEFAULT_SIDE_HYSTERESIS), &wobble)),
        0
    );
    assert_eq!(flips(&turns(&mut build(0.0), &wobble)), 19);
    // The default switch time alone (no band) smooths the flips but does not remove them.
    assert!(flips(&turns(&mut build_with(0.0, 0.5), &wobble)) < 19);
    // Across and back: one flip each way, at 5 cm beyond the line.
    let sweep: Vec<f64> = (-10..=10)
        .chain((-10..10).rev())
        .map(|i| -0.01 * i as f64)
        .collect();
    let mut objective = build(DEFAULT_SIDE_HYSTERESIS);
    let w = turns(&mut objective, &sweep);
    assert_eq!(flips(&w), 2, "{w:?}");
    assert!(w.iter().all(|x| *x != 0.0));
    // With the default switch time (0.5 s, five of these 0.1 s steps) the turn ramps to the
    // other side instead of stepping: the same two flips, the largest step a fraction.
    let ramped = turns(&mut build_with(DEFAULT_SIDE_HYSTERESIS, 0.5), &sweep);
    assert_eq!(flips(&ramped), 2, "{ramped:?}");
    let largest = |w: &[f64]| {
        w.windows(2)
            .map(|p| (p[1] - p[0]).abs())
            .fold(0.0, f64::max)
    };
    assert!(
        largest(&ramped) < 0.3 * largest(&w),
        "{} against {}",
        largest(&ramped),
        largest(&w)
    );
    let bad = PlatformAvoidance::new(robot.as_ref(), &collision, distances, 0.5, 2.0)
        .unwrap()
        .with_side_hysteresis(f64::NAN);
    assert!(bad.is_err());
}

#[test]
fn needs_a_mobile_base_and_a_footprint() {
    let distances = Distances {
        influence: 1.0,
        safety: 0.05,
    };
    let fixed = Robot::from_urdf_file(AKASHA_URDF, None, "tool").unwrap();
    let collision = CollisionModel::new(&fixed, vec![]).unwrap();
    let err = PlatformAvoidance::new(&fixed, &collision, distances, 0.5, 2.0)
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("fixed base"), "{err}");
}

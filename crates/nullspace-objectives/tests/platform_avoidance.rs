//! Platform avoidance: backs off and turns away from the obstacle's side of the tool.

mod support;

use nullspace_kinematics::Robot;
use nullspace_objectives::{CollisionModel, Distances, Obstacle, PlatformAvoidance};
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

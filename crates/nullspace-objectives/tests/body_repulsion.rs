//! Body repulsion: moving along it increases the clearance; beyond its influence it is zero.

mod support;

use nalgebra::Isometry3;
use nullspace_kinematics::KinematicModel;
use nullspace_objectives::{BodyRepulsion, Distances, Obstacle, ObstacleShape};
use proptest::prelude::*;
use support::{akasha, clearance, collision_model, evaluate};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn pushes_away(x in 0.3..0.9f64, y in -0.4..0.4f64, arm in prop::array::uniform3(-1.0..1.0f64)) {
        let obstacle = Obstacle { name: "ball".into(), shape: ObstacleShape::Sphere { radius: 0.05 }, pose: Isometry3::translation(x, y, 0.35) };
        let collision = collision_model(vec![obstacle]);
        let q = [0.0, 0.0, 0.0, arm[0], 1.0 + arm[1], arm[2]];
        let d = clearance(&collision, &q);
        prop_assume!(d > 0.01);
        let distances = Distances { influence: d + 0.2, safety: 0.0 };
        let robot = akasha();
        let mut repulsion = BodyRepulsion::new(&collision, distances, 1.0).unwrap();
        let v0 = evaluate(&mut repulsion, robot.as_ref(), &q, 3, Some(&collision));
        prop_assert!(v0.amax() > 0.0);
        let mut moved = vec![0.0; 6];
        robot.integrate(&q, v0.as_slice(), 1e-4, &mut moved).unwrap();
        prop_assert!(clearance(&collision, &moved) > d, "clearance {d} did not grow");
        let mut distant = BodyRepulsion::new(&collision, Distances { influence: d * 0.9, safety: 0.0 }, 1.0).unwrap();
        prop_assert_eq!(evaluate(&mut distant, robot.as_ref(), &q, 3, Some(&collision)).amax(), 0.0);
    }
}

//! Body repulsion: moving along it increases the clearance; beyond its influence it is zero;
//! its push slides, not jumps, as faces turn parallel.

mod support;

use nalgebra::Isometry3;
use nullspace_kinematics::KinematicModel;
use nullspace_objectives::{
    BodyRepulsion, DEFAULT_WITNESS_SPREAD, Distances, Obstacle, ObstacleShape,
};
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

/// The largest change of the repulsion's push between neighbouring configurations of a sweep
/// of the forearm joint `q3` over `sweep` in `steps` steps, per radian, with the witness spread
/// `spread`, under a ceiling tilted by `tilt` in the arm's plane (a box) at height `ceiling`.
fn largest_push_rate(spread: f64, ceiling: f64, tilt: f64, sweep: (f64, f64), steps: usize) -> f64 {
    let obstacle = Obstacle {
        name: "ceiling".into(),
        shape: ObstacleShape::Box {
            size: nalgebra::Vector3::new(2.0, 2.0, 0.05),
        },
        pose: Isometry3::new(
            nalgebra::Vector3::new(0.3, 0.0, ceiling),
            nalgebra::Vector3::new(0.0, tilt, 0.0),
        ),
    };
    let collision = collision_model(vec![obstacle]);
    let robot = akasha();
    let distances = Distances {
        influence: 0.3,
        safety: 0.0,
    };
    let mut repulsion = BodyRepulsion::new(&collision, distances, 1.0)
        .unwrap()
        .with_witness_spread(spread)
        .unwrap();
    let mut previous: Option<nalgebra::DVector<f64>> = None;
    let mut largest = 0.0_f64;
    let dq = (sweep.1 - sweep.0) / steps as f64;
    for k in 0..=steps {
        let q = [0.0, 0.0, 0.0, 0.0, 0.8, sweep.0 + dq * k as f64];
        let v0 = evaluate(&mut repulsion, robot.as_ref(), &q, 3, Some(&collision));
        if let Some(p) = &previous {
            largest = largest.max((&v0 - p).amax() / dq);
        }
        previous = Some(v0);
    }
    largest
}

/// As the forearm (a cylinder) turns parallel to a ceiling, its closest point jumps from one
/// end to the other: pushed there, the repulsion's command jumps (its largest change per radian
/// grows fourfold with each fourfold refinement of the sweep). Spread over the contact manifold
/// it slides: the largest change per radian is the same at every refinement (Lipschitz).
#[test]
fn the_push_slides_where_the_closest_point_jumps() {
    for (ceiling, tilt) in [(0.7, 0.0), (0.72, 0.05), (0.75, -0.05)] {
        let rates = |spread| {
            [200, 800, 3200].map(|n| largest_push_rate(spread, ceiling, tilt, (-0.8, 0.8), n))
        };
        let closest = rates(0.0);
        assert!(
            closest[2] > 8.0 * closest[0],
            "no jump to smooth under {ceiling} {tilt}: {closest:?}"
        );
        let spread = rates(DEFAULT_WITNESS_SPREAD);
        assert!(
            spread[2] < 1.1 * spread[0].max(spread[1]) && spread[2] < closest[2] / 20.0,
            "the spread push jumps under {ceiling} {tilt}: {spread:?} (closest points {closest:?})"
        );
    }
}

//! Each objective: the manipulability gradient against finite differences, zero where its goal
//! is met, and the sign of its push; the collision damper's rows.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use nullspace_kinematics::{
    BaseKind, Chain, Joint, JointKind, KinematicModel, KinematicsData, Robot,
};
use nullspace_objectives::{
    BodyRepulsion, CollisionDamper, CollisionScene, Constraint, Distances, JointLimitAvoidance,
    ManipulabilityGradient, Objective, ObjectiveContext, Obstacle, PlatformAvoidance,
};
use proptest::prelude::*;

const AKASHA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../robots/akasha/robot.toml"
);

fn akasha() -> Arc<Robot> {
    Arc::new(Robot::from_manifest(AKASHA).unwrap())
}

fn evaluate(
    objective: &mut dyn Objective,
    model: &dyn KinematicModel,
    q: &[f64],
    rows: usize,
) -> DVector<f64> {
    let mut data = model.new_data();
    model.compute(q, &mut data).unwrap();
    let ctx = ObjectiveContext {
        model,
        q,
        kinematics: &data,
        period: 0.1,
        task_rows: rows,
    };
    let mut out = DVector::zeros(model.nv());
    objective.preferred_velocity(&ctx, &mut out).unwrap();
    out
}

fn measure(
    objective: &mut ManipulabilityGradient,
    model: &dyn KinematicModel,
    q: &[f64],
    rows: usize,
    data: &mut KinematicsData,
) -> f64 {
    model.compute(q, data).unwrap();
    let ctx = ObjectiveContext {
        model,
        q,
        kinematics: data,
        period: 0.1,
        task_rows: rows,
    };
    objective.evaluate(&ctx)
}

fn assert_gradient_matches_fd(
    model: &dyn KinematicModel,
    q: &[f64],
    rows: usize,
) -> Result<(), TestCaseError> {
    let mut objective = ManipulabilityGradient::new(1.0).unwrap();
    let mut data = model.new_data();
    let w = measure(&mut objective, model, q, rows, &mut data);
    let gradient = objective.gradient().to_vec();
    let first = model.base_kind().coordinate_count();
    for (k, analytic) in gradient.iter().enumerate() {
        let step = 1e-6;
        let mut plus = q.to_vec();
        plus[first + k] += step;
        let mut minus = q.to_vec();
        minus[first + k] -= step;
        let fd = (measure(&mut objective, model, &plus, rows, &mut data)
            - measure(&mut objective, model, &minus, rows, &mut data))
            / (2.0 * step);
        prop_assert!(
            (analytic - fd).abs() < 1e-6 * (1.0 + fd.abs()),
            "{}: joint {k}: analytic {analytic} vs fd {fd} (w = {w})",
            model.name()
        );
    }
    Ok(())
}

fn random_chain() -> impl Strategy<Value = Chain> {
    let joint = (
        prop::array::uniform3(-0.4..0.4f64),
        prop::array::uniform3(-3.0..3.0f64),
        prop::array::uniform3(-1.0..1.0f64),
        prop::bool::weighted(0.8),
    )
        .prop_filter_map("axis", |(t, r, axis, revolute)| {
            Some(Joint {
                name: String::new(),
                kind: if revolute {
                    JointKind::Revolute
                } else {
                    JointKind::Prismatic
                },
                origin: Isometry3::from_parts(
                    Translation3::new(t[0], t[1], t[2]),
                    UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
                ),
                axis: Unit::try_new(Vector3::from(axis), 1e-2)?,
                lower: -2.0,
                upper: 2.0,
                max_velocity: 1.0,
            })
        });
    prop::collection::vec(joint, 3..=8).prop_map(|mut joints| {
        for (i, j) in joints.iter_mut().enumerate() {
            j.name = format!("j{i}");
        }
        Chain {
            joints,
            links: Vec::new(),
            tip: Isometry3::translation(0.1, 0.0, 0.2),
            base_link: "b".into(),
            tip_link: "t".into(),
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn manipulability_gradient_matches_finite_differences_on_akasha(q in prop::collection::vec(-2.5..2.5f64, 6)) {
        assert_gradient_matches_fd(akasha().as_ref(), &q, 3)?;
        assert_gradient_matches_fd(&nullspace_kinematics::AkashaModel::default(), &q, 3)?;
    }

    #[test]
    fn manipulability_gradient_matches_finite_differences_on_random_chains(
        chain in random_chain(),
        base in prop_oneof![Just(BaseKind::Fixed), Just(BaseKind::Unicycle), Just(BaseKind::Omnidirectional)],
        seed in prop::collection::vec(-2.0..2.0f64, 12),
        pose in any::<bool>(),
    ) {
        let robot = Robot::new("random", base, chain);
        let q: Vec<f64> = seed.iter().copied().cycle().take(robot.nq()).collect();
        assert_gradient_matches_fd(&robot, &q, if pose { 6 } else { 3 })?;
    }

    #[test]
    fn joint_limit_push_is_zero_mid_range_and_points_inwards(s in -1.5..1.5f64, threshold in 0.0..0.9f64) {
        let robot = akasha();
        let limits = robot.limits().clone();
        let mut objective = JointLimitAvoidance::new(1.0, threshold).unwrap();
        // q2 at normalised position s in its range; q1, q3 in the middle.
        let (lo, hi) = (limits.position_lower[4], limits.position_upper[4]);
        let q2 = 0.5 * (lo + hi) + s * 0.5 * (hi - lo);
        let v0 = evaluate(&mut objective, robot.as_ref(), &[0.0, 0.0, 0.0, 0.0, q2, 0.0], 3);
        prop_assert_eq!(v0[0], 0.0);
        prop_assert_eq!(v0[1], 0.0);
        prop_assert!(v0[2].abs() < 1e-12 && v0[4].abs() < 1e-12, "mid-range joints are left alone");
        if s.abs() <= threshold {
            prop_assert_eq!(v0[3], 0.0);
        } else {
            prop_assert!(v0[3] * s < 0.0, "push towards the middle");
        }
        if (s.abs() - 1.0).abs() < 1e-12 {
            prop_assert!((v0[3].abs() - 1.0).abs() < 1e-9, "gain at the limit");
        }
    }
}

fn scene(obstacles: Vec<Obstacle>) -> Arc<CollisionScene> {
    Arc::new(CollisionScene::new(akasha(), obstacles).unwrap())
}

fn clearance(scene: &CollisionScene, q: &[f64]) -> f64 {
    let mut data = scene.robot().new_data();
    scene.robot().compute(q, &mut data).unwrap();
    scene.clearance(&data, q, 100.0, &mut Vec::new()).unwrap()
}

#[test]
fn platform_avoidance_backs_off_and_turns_away_from_the_tool_side() {
    let distances = Distances {
        influence: 1.0,
        safety: 0.05,
    };
    let q = [0.0, 0.0, 0.0, 0.0, 0.3, -0.3];
    // Far away: nothing.
    let mut far = PlatformAvoidance::new(
        scene(vec![Obstacle::vertical_cylinder(
            "far", 5.0, 0.0, 0.1, 0.15,
        )]),
        distances,
        0.5,
        2.0,
    )
    .unwrap();
    assert_eq!(evaluate(&mut far, akasha().as_ref(), &q, 3).amax(), 0.0);
    // Ahead and slightly left of the tool (the tool is on the x axis): back off, turn right.
    let mut ahead = PlatformAvoidance::new(
        scene(vec![Obstacle::vertical_cylinder(
            "ahead", 0.8, 0.05, 0.1, 0.15,
        )]),
        distances,
        0.5,
        2.0,
    )
    .unwrap();
    let v0 = evaluate(&mut ahead, akasha().as_ref(), &q, 3);
    assert!(v0[0] < 0.0 && v0[1] < 0.0, "{v0}");
    assert!(v0.rows(2, 3).amax() == 0.0, "arm inputs untouched");
    // Mirror image: turn left.
    let mut right = PlatformAvoidance::new(
        scene(vec![Obstacle::vertical_cylinder(
            "right", 0.8, -0.05, 0.1, 0.15,
        )]),
        distances,
        0.5,
        2.0,
    )
    .unwrap();
    assert!(evaluate(&mut right, akasha().as_ref(), &q, 3)[1] > 0.0);
    // A fixed-base robot cannot use it.
    let fixed = Arc::new(
        Robot::from_urdf_file(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../robots/akasha/akasha.urdf"
            ),
            None,
            "tool",
        )
        .unwrap(),
    );
    let fixed_scene = Arc::new(CollisionScene::new(fixed, vec![]).unwrap());
    assert!(PlatformAvoidance::new(fixed_scene, distances, 0.5, 2.0).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Moving along the repulsion increases the clearance; beyond the influence distance it is zero.
    #[test]
    fn body_repulsion_pushes_away(x in 0.3..0.9f64, y in -0.4..0.4f64, arm in prop::array::uniform3(-1.0..1.0f64)) {
        let obstacle = Obstacle { name: "ball".into(), shape: nullspace_objectives::ObstacleShape::Sphere { radius: 0.05 }, pose: Isometry3::translation(x, y, 0.35) };
        let scene = scene(vec![obstacle]);
        let q = [0.0, 0.0, 0.0, arm[0], 1.0 + arm[1], arm[2]];
        let d = clearance(&scene, &q);
        prop_assume!(d > 0.01);
        let distances = Distances { influence: d + 0.2, safety: 0.0 };
        let robot = scene.robot().clone();
        let mut repulsion = BodyRepulsion::new(scene.clone(), distances, 1.0).unwrap();
        let v0 = evaluate(&mut repulsion, robot.as_ref(), &q, 3);
        prop_assert!(v0.amax() > 0.0);
        let mut moved = vec![0.0; 6];
        robot.integrate(&q, v0.as_slice(), 1e-4, &mut moved).unwrap();
        prop_assert!(clearance(&scene, &moved) > d, "clearance {d} did not grow");
        let mut distant = BodyRepulsion::new(scene.clone(), Distances { influence: d * 0.9, safety: 0.0 }, 1.0).unwrap();
        prop_assert_eq!(evaluate(&mut distant, robot.as_ref(), &q, 3).amax(), 0.0);
    }
}

#[test]
fn collision_damper_rows_bound_the_approach_speed() {
    let scene = scene(vec![Obstacle::vertical_cylinder(
        "post", 0.6, 0.0, 0.1, 0.15,
    )]);
    let robot = scene.robot().clone();
    let q = [0.0, 0.0, 0.0, 0.0, 1.2, -1.0];
    let d = clearance(&scene, &q);
    let mut damper = CollisionDamper::new(
        scene.clone(),
        Distances {
            influence: d + 0.1,
            safety: 0.02,
        },
        0.5,
    )
    .unwrap();
    let rows = damper.max_rows();
    assert_eq!(rows, scene.bodies().len());
    let (mut g, mut h) = (DMatrix::zeros(rows, 5), DVector::zeros(rows));
    let mut data = robot.new_data();
    robot.compute(&q, &mut data).unwrap();
    let ctx = ObjectiveContext {
        model: robot.as_ref(),
        q: &q,
        kinematics: &data,
        period: 0.1,
        task_rows: 3,
    };
    damper.write_rows(&ctx, &mut g, &mut h).unwrap();
    // The footprint is the body nearest the post: driving straight at it (u > 0) is limited to
    // xi (d - d_s) / (d_i - d_s); backing away is free.
    let footprint = scene.bodies().iter().position(|b| b.on_platform).unwrap();
    assert!(g[(footprint, 0)] > 0.9, "row of u: {}", g[(footprint, 0)]);
    // Footprint (radius 0.2 at the origin) to post (radius 0.1 at x = 0.6): 0.3 m.
    let expected = 0.5 * (0.3 - 0.02) / (d + 0.1 - 0.02);
    assert!(
        (h[footprint] - expected).abs() < 1e-9,
        "h {} expected {expected} (d = {d}) rows {g} h {h}",
        h[footprint]
    );
    let toward = DVector::from_vec(vec![1.0, 0.0, 0.0, 0.0, 0.0]);
    assert!((&g * &toward)[footprint] > h[footprint]);
    assert!((&g * -&toward)[footprint] <= h[footprint]);
    // Bodies out of range get inactive rows 0 <= 1.
    for r in 0..rows {
        if g.row(r).amax() == 0.0 {
            assert_eq!(h[r], 1.0);
        }
    }
}

#[test]
fn manipulability_gradient_vanishes_at_a_maximum() {
    // The AKASHA arm on a fixed base: climb the gradient, then check a local maximum was reached.
    let arm = Robot::from_urdf_file(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../robots/akasha/akasha.urdf"
        ),
        None,
        "tool",
    )
    .unwrap();
    let mut objective = ManipulabilityGradient::new(1.0).unwrap();
    let mut data = arm.new_data();
    let mut q = vec![0.3, 0.4, 0.9];
    for _ in 0..20_000 {
        measure(&mut objective, &arm, &q, 3, &mut data);
        let step: Vec<f64> = objective.gradient().iter().map(|g| 2.0 * g).collect();
        q.iter_mut().zip(&step).for_each(|(qi, s)| *qi += s);
    }
    let w = measure(&mut objective, &arm, &q, 3, &mut data);
    let norm = objective
        .gradient()
        .iter()
        .map(|g| g * g)
        .sum::<f64>()
        .sqrt();
    assert!(
        norm < 1e-6 * w.max(1e-12) + 1e-9,
        "gradient {norm:e} at w = {w}"
    );
    assert!(evaluate(&mut objective, &arm, &q, 3).amax() < 1e-6);
    for j in 0..3 {
        for delta in [-1e-2, 1e-2] {
            let mut other = q.clone();
            other[j] += delta;
            assert!(
                measure(&mut objective, &arm, &other, 3, &mut data) <= w + 1e-12,
                "not a maximum along joint {j}"
            );
        }
    }
}

#[test]
fn shared_distance_queries_answer_like_fresh_ones() {
    // One scene serves several callers per step; whatever the order of their distances and
    // configurations, each gets what a scene of its own would give.
    let obstacles = || {
        vec![
            Obstacle::vertical_cylinder("a", 0.8, 0.2, 0.1, 0.15),
            Obstacle::vertical_cylinder("b", 1.6, -0.4, 0.1, 0.15),
        ]
    };
    let shared = scene(obstacles());
    let robot = shared.robot().clone();
    let mut data = robot.new_data();
    let configurations = [
        [0.0, 0.0, 0.0, 0.0, 1.0, -1.0],
        [0.3, -0.1, 0.4, 0.5, 0.8, -0.6],
    ];
    for q in configurations {
        robot.compute(&q, &mut data).unwrap();
        for within in [0.3, 2.0, 0.5, 100.0, 0.1] {
            let (mut cached, mut fresh) = (Vec::new(), Vec::new());
            shared.proximities(&data, &q, within, &mut cached);
            scene(obstacles()).proximities(&data, &q, within, &mut fresh);
            assert_eq!(cached, fresh, "within {within} at {q:?}");
            assert!(cached.iter().all(|p| p.distance < within));
        }
    }
}

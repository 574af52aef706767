//! The wheel speed limit: its rows hold exactly when both wheel speeds of the command are within
//! `max_speed`; it is built from the manifest's wheels or `[limits.wheel-speed]`, and refused
//! with a message on robots without wheels.

mod support;

use nalgebra::DVector;
use nullspace_kinematics::{DifferentialDrive, KinematicModel, Robot};
use nullspace_objectives::WheelSpeedLimit;
use proptest::prelude::*;
use support::{akasha, limit_from_toml, rows};

const MOBILE_UR5: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../robots/mobile-ur5/robot.toml"
);

fn mobile_ur5() -> Robot {
    Robot::from_manifest(MOBILE_UR5).unwrap()
}

const Q: [f64; 9] = [0.0, 0.0, 0.3, 3.1, -1.5, 1.5, -1.5, -1.5, 0.0];

proptest! {
    #[test]
    fn rows_hold_exactly_when_both_wheels_are_within_the_limit(
        u in -2.0..2.0f64,
        w in -4.0..4.0f64,
        rest in prop::collection::vec(-1.0..1.0f64, 6),
    ) {
        let robot = mobile_ur5();
        let drive = *robot.differential_drive().unwrap();
        let mut limit = WheelSpeedLimit::of_model(&robot).unwrap();
        let (g, h) = rows(&mut limit, &robot, &Q, None);
        let mut v = DVector::zeros(robot.nv());
        v[0] = u;
        v[1] = w;
        v.rows_mut(2, 6).copy_from_slice(&rest);
        let (left, right) = drive.wheel_speeds(u, w);
        let max = drive.max_speed().unwrap();
        // Each row is one wheel in one direction; the arm inputs play no part.
        let slack = &h - &g * &v;
        let expected = [max - left, max + left, max - right, max + right];
        for (k, e) in expected.iter().enumerate() {
            prop_assert!((slack[k] - e).abs() <= 1e-12 * (1.0 + e.abs()), "row {k}: {} vs {e}", slack[k]);
        }
        prop_assert!(g.columns(2, robot.nv() - 2).iter().all(|&x| x == 0.0));
    }

    #[test]
    fn wheel_speeds_and_body_velocity_are_inverse(
        radius in 0.02..0.5f64, track in 0.1..1.5f64, u in -3.0..3.0f64, w in -5.0..5.0f64,
    ) {
        let drive = DifferentialDrive::new(radius, track, None).unwrap();
        let (left, right) = drive.wheel_speeds(u, w);
        let (u2, w2) = drive.body_velocity(left, right);
        prop_assert!((u - u2).abs() <= 1e-12 * (1.0 + u.abs()));
        prop_assert!((w - w2).abs() <= 1e-12 * (1.0 + w.abs()));
        // A wheel on the outside of a turn runs faster: w > 0 turns left, so the right wheel.
        if w > 0.0 { prop_assert!(right > left); }
    }
}

#[test]
fn the_table_overrides_the_manifest_maximum_and_names_what_is_missing() {
    let robot = mobile_ur5();
    let limit = limit_from_toml("wheel-speed", "max = 6.5", &robot, None).unwrap();
    assert_eq!(limit.name(), "wheel-speed");
    assert_eq!(limit.rows(), 4);
    let default = limit_from_toml("wheel-speed", "", &robot, None).unwrap();
    assert_eq!(default.rows(), 4);

    let akasha = akasha();
    let error = limit_from_toml("wheel-speed", "max = 5.0", akasha.as_ref(), None)
        .err()
        .unwrap()
        .to_string();
    assert!(
        error.contains("declares no wheels") && error.contains("[base.wheels]"),
        "{error}"
    );

    let error = limit_from_toml("wheel-speed", "max = -1.0", &robot, None)
        .err()
        .unwrap()
        .to_string();
    assert!(error.contains("positive"), "{error}");
}

#[test]
fn wheels_are_refused_on_a_base_that_has_none_and_bad_sizes_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/omni-panda/omni_panda.urdf"
    );
    let write = |base: &str, wheels: &str| {
        let path = dir.path().join("robot.toml");
        std::fs::write(
            &path,
            format!(
                "urdf = \"{urdf}\"\ntip_link = \"panda_flange\"\n[base]\nkind = \"{base}\"\n\
                 link = \"base_link\"\nwheels = {{ {wheels} }}\n"
            ),
        )
        .unwrap();
        Robot::from_manifest(&path).err().map(|e| e.to_string())
    };
    let error = write("omnidirectional", "radius = 0.1, track_width = 0.5").unwrap();
    assert!(
        error.contains("unicycle") && error.contains("base.wheels"),
        "{error}"
    );
    let error = write("unicycle", "radius = 0.0, track_width = 0.5").unwrap();
    assert!(error.contains("base.wheels.radius"), "{error}");
    let error = write(
        "unicycle",
        "radius = 0.1, track_width = 0.5, max_speed = inf",
    )
    .unwrap();
    assert!(error.contains("base.wheels.max_speed"), "{error}");
}

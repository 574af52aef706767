//! A base's acceleration limits land on its own inputs: `u, w` of a unicycle, `vx, vy, w` of
//! an omnidirectional base, nothing on a fixed one; the arm stays unlimited.

use nullspace_kinematics::{BaseKind, KinematicModel, Robot, UrdfDocument};

const AKASHA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../robots/akasha/akasha.urdf"
);

fn robot(base: BaseKind) -> Robot {
    let doc = UrdfDocument::read(AKASHA).unwrap();
    Robot::from_urdf(&doc, "base_link", "tool", base).unwrap()
}

#[test]
fn each_base_kind_limits_its_own_inputs() {
    let inf = f64::INFINITY;
    for (base, expected) in [
        (BaseKind::Unicycle, vec![1.5, 4.0, inf, inf, inf]),
        (
            BaseKind::Omnidirectional,
            vec![1.5, 1.5, 4.0, inf, inf, inf],
        ),
    ] {
        let mut robot = robot(base);
        assert!(
            robot.acceleration_limits().is_none(),
            "{base:?}: none by default"
        );
        robot.set_base_acceleration_limits(1.5, 4.0);
        assert_eq!(robot.acceleration_limits().unwrap(), expected, "{base:?}");
        assert_eq!(robot.acceleration_limits().unwrap().len(), robot.nv());
        // Only the turn rate limited.
        robot.set_base_acceleration_limits(inf, 4.0);
        let limits = robot.acceleration_limits().unwrap();
        assert_eq!(limits.iter().filter(|a| a.is_finite()).count(), 1);
        // Both infinite: nothing declared.
        robot.set_base_acceleration_limits(inf, inf);
        assert!(robot.acceleration_limits().is_none(), "{base:?}");
    }
    let mut fixed = robot(BaseKind::Fixed);
    fixed.set_base_acceleration_limits(1.5, 4.0);
    assert!(fixed.acceleration_limits().is_none());
}

//! Joint-limit avoidance: zero mid-range, pointing inwards, its gain at a limit.

mod support;

use nullspace_kinematics::KinematicModel;
use nullspace_objectives::JointLimitAvoidance;
use proptest::prelude::*;
use support::{akasha, evaluate};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn push_is_zero_mid_range_and_points_inwards(s in -1.5..1.5f64, threshold in 0.0..0.9f64) {
        let robot = akasha();
        let limits = robot.limits().clone();
        let mut objective = JointLimitAvoidance::new(1.0, threshold).unwrap();
        // q2 at normalised position s in its range; q1, q3 in the middle.
        let (lo, hi) = (limits.position_lower[4], limits.position_upper[4]);
        let q2 = 0.5 * (lo + hi) + s * 0.5 * (hi - lo);
        let v0 = evaluate(&mut objective, robot.as_ref(), &[0.0, 0.0, 0.0, 0.0, q2, 0.0], 3, None);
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

#[test]
fn bad_settings_are_named() {
    assert!(JointLimitAvoidance::new(f64::NAN, 0.5).is_err());
    let err = JointLimitAvoidance::new(1.0, 1.0).unwrap_err().to_string();
    assert!(err.contains("threshold"), "{err}");
}

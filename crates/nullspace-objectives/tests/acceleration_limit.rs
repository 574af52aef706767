//! The acceleration limit: a band around the previous command, which yields to the box the
//! velocity and position limits made when the two miss each other.

mod support;

use nalgebra::DVector;
use nullspace_kinematics::KinematicModel;
use nullspace_objectives::{AccelerationLimit, ObjectiveError, braking_speed};
use proptest::prelude::*;
use support::{akasha, limit_from_toml, tighten};

proptest! {
    #[test]
    fn intersects_the_band_or_takes_the_bound_nearest_it(
        previous in prop::collection::vec(-3.0..3.0f64, 5),
        amax in 0.1..10.0f64,
        half_width in 0.05..2.0f64,
        centre in -1.0..1.0f64,
    ) {
        let robot = akasha();
        let q = [0.0; 6];
        let previous = DVector::from_vec(previous);
        let mut limit = AccelerationLimit::new(&[amax; 5]).unwrap();
        let box_ = (centre - half_width, centre + half_width);
        let (lo, hi) = tighten(&mut limit, robot.as_ref(), &q, &previous, box_);
        let limits = robot.limits();
        for i in 0..5 {
            // Arm joints first get the speed from which they brake before their limits.
            let start = if i >= 2 {
                let c = i + 1;
                let up = braking_speed(limits.position_upper[c] - q[c], amax, 0.1);
                let down = braking_speed(q[c] - limits.position_lower[c], amax, 0.1);
                let hi = box_.1.min(up).max(box_.0);
                (box_.0.max(-down).min(hi), hi)
            } else {
                box_
            };
            let (band_lo, band_hi) = (previous[i] - amax * 0.1, previous[i] + amax * 0.1);
            prop_assert!(lo[i] <= hi[i]);
            prop_assert!(lo[i] >= start.0 && hi[i] <= start.1, "the box wins");
            if band_lo <= start.1 && band_hi >= start.0 {
                prop_assert_eq!(lo[i], start.0.max(band_lo));
                prop_assert_eq!(hi[i], start.1.min(band_hi));
            } else if band_hi < start.0 {
                prop_assert_eq!((lo[i], hi[i]), (start.0, start.0));
            } else {
                prop_assert_eq!((lo[i], hi[i]), (start.1, start.1));
            }
        }
    }
}

#[test]
fn non_positive_limits_are_refused() {
    assert!(AccelerationLimit::new(&[1.0, 0.0]).is_err());
    assert!(AccelerationLimit::new(&[f64::NAN]).is_err());
    assert!(AccelerationLimit::new(&[f64::INFINITY, 2.0]).is_ok());
}

proptest! {
    #[test]
    fn its_scenario_entry_builds_the_same_limit_by_input_name(
        q in prop::collection::vec(-2.0..2.0f64, 6),
        previous in prop::collection::vec(-1.0..1.0f64, 5),
        amax_u in 0.1..5.0f64,
        amax_q2 in 0.1..5.0f64,
    ) {
        let robot = akasha();
        let previous = DVector::from_vec(previous);
        let toml = format!("u = {amax_u:?}\nq2 = {amax_q2:?}");
        let mut built = limit_from_toml("acceleration", &toml, robot.as_ref(), None).unwrap();
        let inf = f64::INFINITY;
        let mut direct = AccelerationLimit::new(&[amax_u, inf, inf, amax_q2, inf]).unwrap();
        let start = (-3.0, 3.0);
        prop_assert_eq!(
            tighten(built.as_mut(), robot.as_ref(), &q, &previous, start),
            tighten(&mut direct, robot.as_ref(), &q, &previous, start)
        );
    }
}

#[test]
fn scenario_entries_name_the_input_at_fault() {
    let robot = akasha();
    let field_of = |toml: &str| match limit_from_toml("acceleration", toml, robot.as_ref(), None) {
        Err(ObjectiveError::Config { field, message }) => (field, message),
        other => panic!("not a field error: {:?}", other.err()),
    };
    let (field, message) = field_of("q9 = 1.0");
    assert_eq!(field, "q9");
    assert!(message.contains("no input `q9`") && message.contains("u, w, q1, q2, q3"));
    for bad in ["0.0", "-1.0", "inf", "nan"] {
        let (field, message) = field_of(&format!("w = {bad}"));
        assert_eq!(field, "w");
        assert!(message.contains("positive and finite"), "{message}");
    }
}

//! The velocity limit: the box `|v_i| <= vmax_i`, intersected with what came before.

mod support;

use nalgebra::DVector;
use nullspace_kinematics::KinematicModel;
use nullspace_objectives::VelocityLimit;
use proptest::prelude::*;
use support::{akasha, tighten};

proptest! {
    #[test]
    fn bounds_every_input_by_its_limit(q in prop::collection::vec(-2.0..2.0f64, 6), start in 0.1..5.0f64) {
        let robot = akasha();
        let vmax = robot.limits().velocity.clone();
        let previous = DVector::zeros(5);
        let (lo, hi) = tighten(&mut VelocityLimit, robot.as_ref(), &q, &previous, (-start, start));
        for i in 0..5 {
            prop_assert_eq!(lo[i], (-start).max(-vmax[i]));
            prop_assert_eq!(hi[i], start.min(vmax[i]));
        }
        let (lo, hi) = tighten(&mut VelocityLimit, robot.as_ref(), &q, &previous, (f64::NEG_INFINITY, f64::INFINITY));
        let negative = -&vmax;
        prop_assert_eq!(&lo[..], negative.as_slice());
        prop_assert_eq!(&hi[..], vmax.as_slice());
    }
}

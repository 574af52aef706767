//! The acceleration limit: a band around the previous command, which yields to the box the
//! velocity and position limits made when the two miss each other.

mod support;

use nalgebra::DVector;
use nullspace_objectives::AccelerationLimit;
use proptest::prelude::*;
use support::{akasha, tighten};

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
        let start = (centre - half_width, centre + half_width);
        let (lo, hi) = tighten(&mut limit, robot.as_ref(), &q, &previous, start);
        for i in 0..5 {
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

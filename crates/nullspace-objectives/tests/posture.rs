//! The posture objective: the paper's `H (q_d - q)` on the arm, zero at the goal, the heading
//! turned the shorter way.

mod support;

use nullspace_kinematics::AkashaModel;
use nullspace_objectives::Posture;
use proptest::prelude::*;

fn evaluate(posture: &mut Posture, model: &AkashaModel, q: &[f64]) -> nalgebra::DVector<f64> {
    support::evaluate(posture, model, q, 3, None)
}

fn wrap_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(std::f64::consts::TAU);
    if wrapped > std::f64::consts::PI {
        wrapped - std::f64::consts::TAU
    } else {
        wrapped
    }
}

proptest! {
    #[test]
    fn paper_posture_is_h_times_error_on_arm_and_zero_on_base(q in prop::collection::vec(-3.0..3.0f64, 6), h in 0.1..5.0f64) {
        let model = AkashaModel::default();
        let mut posture = Posture::new(&model, &[("q1", 0.0, h), ("q2", 1.22, h), ("q3", -1.05, h)]).unwrap();
        let v0 = evaluate(&mut posture, &model, &q);
        prop_assert_eq!(v0[0], 0.0);
        prop_assert_eq!(v0[1], 0.0);
        prop_assert!((v0[2] - h * (0.0 - q[3])).abs() < 1e-12);
        prop_assert!((v0[3] - h * (1.22 - q[4])).abs() < 1e-12);
        prop_assert!((v0[4] - h * (-1.05 - q[5])).abs() < 1e-12);
    }

    #[test]
    fn zero_at_goal(q in prop::collection::vec(-3.0..3.0f64, 6)) {
        let model = AkashaModel::default();
        let mut posture = Posture::new(&model, &[("x", q[0], 1.0), ("psi", q[2], 2.0), ("q3", q[5], 1.0)]).unwrap();
        prop_assert!(evaluate(&mut posture, &model, &q).amax() < 1e-15);
    }

    #[test]
    fn base_heading_error_turns_the_shorter_way(psi in -3.0..3.0f64, goal in -3.0..3.0f64) {
        let model = AkashaModel::default();
        let mut posture = Posture::new(&model, &[("psi", goal, 1.0)]).unwrap();
        let v0 = evaluate(&mut posture, &model, &[0.0, 0.0, psi, 0.0, 0.0, 0.0]);
        prop_assert!(v0[1].abs() <= std::f64::consts::PI + 1e-12);
        prop_assert!(wrap_angle(psi + v0[1] - goal).abs() < 1e-9, "turning by w lands on the goal heading");
    }
}

#[test]
fn unknown_coordinate_is_named() {
    let err = Posture::new(&AkashaModel::default(), &[("q9", 0.0, 1.0)]).unwrap_err();
    assert!(err.to_string().contains("no coordinate `q9`"), "{err}");
}

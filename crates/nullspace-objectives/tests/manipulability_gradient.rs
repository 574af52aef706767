//! The manipulability gradient: analytic against finite differences, and zero at a maximum.

mod support;

use nullspace_kinematics::{
    AkashaModel, BaseKind, Configuration, KinematicModel, KinematicsData, Robot,
};
use nullspace_objectives::{ManipulabilityGradient, StepContext};
use proptest::prelude::*;
use support::{AKASHA_URDF, akasha, evaluate, random_chain};

fn measure(
    objective: &mut ManipulabilityGradient,
    model: &dyn KinematicModel,
    q: &[f64],
    rows: usize,
    data: &mut KinematicsData,
) -> f64 {
    let previous = nalgebra::DVector::zeros(model.nv());
    let config = Configuration::compute(model, q, data).unwrap();
    objective.evaluate(&StepContext::new(config, 0.1, rows, &previous))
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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn matches_finite_differences_on_akasha(q in prop::collection::vec(-2.5..2.5f64, 6)) {
        assert_gradient_matches_fd(akasha().as_ref(), &q, 3)?;
        assert_gradient_matches_fd(&AkashaModel::default(), &q, 3)?;
    }

    #[test]
    fn matches_finite_differences_on_random_chains(
        chain in random_chain(),
        base in prop_oneof![Just(BaseKind::Fixed), Just(BaseKind::Unicycle), Just(BaseKind::Omnidirectional)],
        seed in prop::collection::vec(-2.0..2.0f64, 12),
        pose in any::<bool>(),
    ) {
        let robot = Robot::new("random", base, chain);
        let q: Vec<f64> = seed.iter().copied().cycle().take(robot.nq()).collect();
        assert_gradient_matches_fd(&robot, &q, if pose { 6 } else { 3 })?;
    }
}

#[test]
fn vanishes_at_a_maximum() {
    // The AKASHA arm on a fixed base: climb the gradient, then check a local maximum was reached.
    let arm = Robot::from_urdf_file(AKASHA_URDF, None, "tool").unwrap();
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
    assert!(evaluate(&mut objective, &arm, &q, 3, None).amax() < 1e-6);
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

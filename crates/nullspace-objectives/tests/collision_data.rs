//! Collision data looks as far as its reach, once per configuration; every reader filters the
//! same query, and what it sees equals a query of its own.

mod support;

use nullspace_kinematics::{Configuration, KinematicModel};
use nullspace_objectives::{CollisionData, Obstacle};
use support::{akasha, collision_model};

#[test]
fn a_wide_query_filtered_answers_like_a_narrow_one() {
    let collision = collision_model(vec![
        Obstacle::vertical_cylinder("a", 0.8, 0.2, 0.1, 0.15),
        Obstacle::vertical_cylinder("b", 1.6, -0.4, 0.1, 0.15),
    ]);
    let robot = akasha();
    let mut data = robot.new_data();
    for q in [
        [0.0, 0.0, 0.0, 0.0, 1.0, -1.0],
        [0.3, -0.1, 0.4, 0.5, 0.8, -0.6],
    ] {
        let config = Configuration::compute(robot.as_ref(), &q, &mut data).unwrap();
        let mut wide = CollisionData::new(&collision, 100.0);
        wide.update(&collision, &config);
        let view = wide.view(&collision);
        for within in [0.3, 2.0, 0.5, 100.0, 0.1] {
            let mut narrow = CollisionData::new(&collision, within);
            narrow.update(&collision, &config);
            let filtered: Vec<_> = view.within(within).copied().collect();
            assert_eq!(filtered, narrow.proximities(), "within {within} at {q:?}");
            assert!(filtered.iter().all(|p| p.distance < within));
        }
        // Every pair is within 100 m here, so the clearance is the smallest distance.
        let smallest = wide
            .proximities()
            .iter()
            .map(|p| p.distance)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(wide.clearance(&collision), Some(smallest));
    }
}

#[test]
fn a_model_without_link_poses_has_no_bodies() {
    let model = nullspace_kinematics::AkashaModel::default();
    let collision = nullspace_objectives::CollisionModel::new(
        &model,
        vec![Obstacle::vertical_cylinder("a", 0.8, 0.2, 0.1, 0.15)],
    )
    .unwrap();
    assert_eq!(collision.pairs(), 0);
    assert_eq!(
        CollisionData::new(&collision, 1.0).clearance(&collision),
        None
    );
}

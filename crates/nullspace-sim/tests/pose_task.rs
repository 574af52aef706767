//! Pose tasks (6 rows) on a 7-joint URDF arm, fixed and on an omnidirectional base: the
//! orientation law of docs/design.md section 4 converges like the position law.

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{BaseKind, KinematicModel, Robot, UrdfDocument};
use nullspace_sim::{Actuator, ExpressionTrajectory, PlantKind, Simulation, Trajectory};
use nullspace_solvers::PseudoInverse;
use proptest::prelude::*;

const IIWA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/data/urdf/kuka_iiwa.urdf"
);

fn iiwa(base: BaseKind) -> Arc<dyn KinematicModel> {
    let doc = UrdfDocument::read(IIWA).unwrap();
    Arc::new(Robot::from_urdf(&doc, "lbr_iiwa_link_0", "lbr_iiwa_link_7", base).unwrap())
}

fn controller(model: &Arc<dyn KinematicModel>, gain: f64) -> TrackingController {
    let task = Task::new(TaskKind::Pose, &[gain]).unwrap();
    TrackingController::new(
        model.clone(),
        task,
        0.05,
        Box::new(PseudoInverse::default()),
    )
    .unwrap()
}

struct Fixed(Isometry3<f64>);

impl Trajectory for Fixed {
    fn sample(&self, _t: f64) -> Result<Isometry3<f64>, nullspace_sim::SimError> {
        Ok(self.0)
    }
    fn has_orientation(&self) -> bool {
        true
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// For a constant target the design plant gives e(k+1) = W e(k) for both halves of the
    /// error: the orientation correction turns about the error axis itself.
    #[test]
    fn constant_pose_target_error_decays_by_w_each_step(
        q in prop::collection::vec(-1.0..1.0f64, 7),
        offset in prop::array::uniform3(-0.1..0.1f64),
        turn in prop::array::uniform3(-0.3..0.3f64),
    ) {
        let model = iiwa(BaseKind::Fixed);
        let mut data = model.new_data();
        model.compute(&q, &mut data).unwrap();
        prop_assume!(nullspace_solvers::Manipulability::default().compute(&data.jacobian().clone().resize(6, 7, 0.0)) > 1e-3);
        let start = *data.tool();
        let target = Isometry3::from_parts(
            Translation3::from(start.translation.vector + nalgebra::Vector3::from(offset)),
            UnitQuaternion::from_euler_angles(turn[0], turn[1], turn[2]) * start.rotation,
        );
        let w = 0.8;
        let log = Simulation::new(controller(&model, w), Box::new(Fixed(target)), PlantKind::Design, Actuator::default(), &q, 0.5)
            .unwrap()
            .run(|_, _| {})
            .unwrap();
        for k in 0..log.rows() - 1 {
            if log.damping[k] > 0.0 {
                continue;
            }
            for i in 0..6 {
                let residual = (log.error[k + 1][i] - w * log.error[k][i]).abs();
                prop_assert!(residual < 1e-9, "step {k} row {i}: {residual:e}");
            }
        }
    }
}

#[test]
fn moving_pose_target_is_tracked_with_the_exact_plant_on_both_bases() {
    for base in [BaseKind::Fixed, BaseKind::Omnidirectional] {
        let model = iiwa(base);
        let arm = [0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1];
        let q0: Vec<f64> = std::iter::repeat_n(0.0, base.coordinate_count())
            .chain(arm)
            .collect();
        let mut data = model.new_data();
        model.compute(&q0, &mut data).unwrap();
        let p = data.tool().translation.vector;
        let (roll, pitch, yaw) = data.tool().rotation.euler_angles();
        let trajectory = ExpressionTrajectory::pose(
            [
                &format!("{} + 0.05*sin(0.5*t)", p.x),
                &format!("{} + 0.05*t", p.y),
                &format!("{}", p.z),
            ],
            [
                &format!("{roll}"),
                &format!("{pitch}"),
                &format!("{yaw} + 0.2*sin(0.3*t)"),
            ],
        )
        .unwrap();
        let log = Simulation::new(
            controller(&model, 0.9),
            Box::new(trajectory),
            PlantKind::Exact,
            Actuator::default(),
            &q0,
            6.0,
        )
        .unwrap()
        .run(|_, _| {})
        .unwrap();
        let last = log.rows() - 1;
        assert!(
            log.position_error(last) < 2e-3,
            "{base}: position error {}",
            log.position_error(last)
        );
        assert!(
            log.orientation_error(last) < 5e-3,
            "{base}: orientation error {}",
            log.orientation_error(last)
        );
    }
}

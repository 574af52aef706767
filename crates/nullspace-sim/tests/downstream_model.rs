//! A robot model written outside the library: `KinematicModel` is implementable downstream,
//! its `KinematicsData` is written through the public setters, and the controller, the
//! simulation and the collision model work with it as with the URDF `Robot`.

use std::sync::Arc;

use nalgebra::{Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3};
use nullspace_control::{Task, TaskKind, TrackingController};
use nullspace_kinematics::{
    BaseKind, CollisionShape, KinematicModel, KinematicsData, KinematicsError, Limits, Primitive,
    ShapeSource,
};
use nullspace_objectives::{BodyRepulsion, CollisionModel, Distances, Obstacle};
use nullspace_sim::{Actuator, ExpressionTrajectory, PlantKind, Simulation};
use nullspace_solvers::PseudoInverse;

const LINK: f64 = 0.4;

/// A SCARA-like arm on a fixed base: a shoulder about z, a lift along z, an elbow about z,
/// links of 0.4 m. Its own forward kinematics and Jacobian, one link per joint, a ball at the
/// tool.
struct PlanarArm {
    names: Vec<String>,
    limits: Limits,
    shapes: Vec<CollisionShape>,
}

impl PlanarArm {
    fn new() -> Self {
        PlanarArm {
            names: ["a", "b", "c"].map(String::from).to_vec(),
            limits: Limits::unlimited(3, 3),
            shapes: vec![CollisionShape {
                link: 2,
                origin: Isometry3::translation(LINK, 0.0, 0.0),
                primitive: Primitive::Sphere { radius: 0.05 },
                source: ShapeSource::Urdf,
            }],
        }
    }

    /// World pose of the frame of link `link` (after joint `link` has moved).
    fn frame(q: &[f64], link: usize) -> Isometry3<f64> {
        let mut pose = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[0]),
        );
        if link >= 1 {
            pose *= Isometry3::translation(LINK, 0.0, q[1]);
        }
        if link >= 2 {
            pose *= Isometry3::translation(LINK, 0.0, 0.0)
                * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[2]);
        }
        pose
    }

    /// Writes the Jacobian columns of joints `0..=last` for a world point into `out`.
    fn columns(q: &[f64], last: usize, point: &Vector3<f64>, out: &mut Matrix6xX<f64>) {
        out.fill(0.0);
        for j in 0..=last.min(2) {
            if j == 1 {
                out[(2, j)] = 1.0; // the lift moves everything after it along z
                continue;
            }
            let origin = Self::frame(q, j).translation.vector;
            let linear = Vector3::z().cross(&(point - origin));
            out.fixed_view_mut::<3, 1>(0, j).copy_from(&linear);
            out[(5, j)] = 1.0;
        }
    }
}

impl KinematicModel for PlanarArm {
    fn name(&self) -> &str {
        "planar-arm"
    }

    fn base_kind(&self) -> BaseKind {
        BaseKind::Fixed
    }

    fn coordinate_names(&self) -> &[String] {
        &self.names
    }

    fn input_names(&self) -> &[String] {
        &self.names
    }

    fn limits(&self) -> &Limits {
        &self.limits
    }

    fn new_data(&self) -> KinematicsData {
        KinematicsData::new(3, 3)
    }

    fn compute(&self, q: &[f64], data: &mut KinematicsData) -> Result<(), KinematicsError> {
        if q.len() != 3 {
            return Err(KinematicsError::DimensionMismatch {
                robot: self.name().into(),
                what: "q",
                expected: 3,
                found: q.len(),
            });
        }
        let tool = Self::frame(q, 2) * Isometry3::translation(LINK, 0.0, 0.0);
        for (j, frame) in data.joint_frames_mut().iter_mut().enumerate() {
            *frame = Self::frame(q, j);
        }
        Self::columns(q, 2, &tool.translation.vector, data.jacobian_mut());
        data.set_base(Isometry3::identity());
        data.set_tool(tool);
        Ok(())
    }

    fn collision_shapes(&self) -> &[CollisionShape] {
        &self.shapes
    }

    fn link_pose(&self, _: &KinematicsData, q: &[f64], link: usize) -> Option<Isometry3<f64>> {
        (link < 3).then(|| Self::frame(q, link))
    }

    fn link_point_jacobian(
        &self,
        _: &KinematicsData,
        q: &[f64],
        link: usize,
        point: &Vector3<f64>,
        out: &mut Matrix6xX<f64>,
    ) -> bool {
        Self::columns(q, link, point, out);
        true
    }
}

#[test]
fn a_downstream_model_is_controlled_like_any_other() {
    let model: Arc<dyn KinematicModel> = Arc::new(PlanarArm::new());
    let task = Task::new(TaskKind::Position, &[0.8]).unwrap();
    let controller =
        TrackingController::new(model, task, 0.05, Box::new(PseudoInverse::default())).unwrap();
    // A circle that rises and falls; the design plant gives e(k+1) = W e(k) exactly.
    let path =
        ExpressionTrajectory::position(["0.6 + 0.2*cos(t)", "0.3 + 0.2*sin(t)", "0.1*sin(t)"])
            .unwrap();
    let log = Simulation::new(
        controller,
        Box::new(path),
        PlantKind::Design,
        Actuator::default(),
        &[0.3, 0.05, 0.9],
        4.0,
    )
    .unwrap()
    .run(|_, _| {})
    .unwrap();
    for k in 0..log.rows() - 1 {
        let (now, next) = (log.position_error(k), log.position_error(k + 1));
        assert!(
            (next - 0.8 * now).abs() < 1e-9 * (1.0 + now),
            "step {k}: {now} -> {next}"
        );
    }
}

#[test]
fn its_links_give_collision_bodies_and_repulsion() {
    let arm = PlanarArm::new();
    let obstacle = Obstacle {
        name: "ball".into(),
        shape: nullspace_objectives::ObstacleShape::Sphere { radius: 0.05 },
        pose: Isometry3::from_parts(Translation3::new(1.0, 0.5, 0.0), UnitQuaternion::identity()),
    };
    let collision = Arc::new(CollisionModel::new(&arm, vec![obstacle]).unwrap());
    assert_eq!(collision.pairs(), 1);
    let model: Arc<dyn KinematicModel> = Arc::new(arm);
    let task = Task::new(TaskKind::Position, &[0.8]).unwrap();
    let mut controller =
        TrackingController::new(model, task, 0.05, Box::new(PseudoInverse::default())).unwrap();
    controller.set_collision_model(collision.clone()).unwrap();
    let distances = Distances {
        influence: 2.0,
        safety: 0.0,
    };
    controller
        .add_objective(
            1.0,
            Box::new(BodyRepulsion::new(&collision, distances, 1.0).unwrap()),
        )
        .unwrap();
    let target = Isometry3::translation(0.9, 0.4, 0.0);
    controller
        .step(&[0.3, 0.8, 0.6], None, &target, &target)
        .unwrap();
    let proximities = controller.collision_data().unwrap().proximities();
    assert_eq!(proximities.len(), 1);
    assert!(proximities[0].distance > 0.0);
    // The repulsion pushed: the preferred velocity is not zero.
    assert!(controller.problem().preferred.amax() > 0.0);
}

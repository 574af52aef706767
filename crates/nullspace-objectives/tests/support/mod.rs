//! What the objective and limit tests share: AKASHA, random chains, and one step's context.

#![allow(dead_code)] // each test binary uses part of it

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use nullspace_kinematics::{Chain, Configuration, Joint, JointKind, KinematicModel, Robot};
use nullspace_objectives::{
    BuildContext, CollisionData, CollisionModel, Limit, LimitSpecs, Objective, ObjectiveError,
    Obstacle, StepContext,
};
use proptest::prelude::*;

pub const AKASHA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../robots/akasha/robot.toml"
);

pub const AKASHA_URDF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../robots/akasha/akasha.urdf"
);

pub fn akasha() -> Arc<Robot> {
    Arc::new(Robot::from_manifest(AKASHA).unwrap())
}

/// AKASHA's collision bodies among `obstacles`.
pub fn collision_model(obstacles: Vec<Obstacle>) -> CollisionModel {
    CollisionModel::new(akasha().as_ref(), obstacles).unwrap()
}

/// Smallest distance between AKASHA's bodies and the obstacles at `q`.
pub fn clearance(collision: &CollisionModel, q: &[f64]) -> f64 {
    let robot = akasha();
    let mut data = robot.new_data();
    let config = Configuration::compute(robot.as_ref(), q, &mut data).unwrap();
    let mut proximities = CollisionData::new(collision, 100.0);
    proximities.update(collision, &config);
    proximities.clearance(collision).unwrap()
}

/// Runs `f` with a step context at `q` (period 0.1 s, previous command `previous`), with the
/// proximities of `collision` when given.
pub fn with_context<R>(
    model: &dyn KinematicModel,
    q: &[f64],
    rows: usize,
    previous: &DVector<f64>,
    collision: Option<&CollisionModel>,
    f: impl FnOnce(&StepContext<'_>) -> R,
) -> R {
    let mut data = model.new_data();
    let config = Configuration::compute(model, q, &mut data).unwrap();
    let mut ctx = StepContext::new(config, 0.1, rows, previous);
    let mut proximities = collision.map(|c| CollisionData::new(c, 100.0));
    if let (Some(c), Some(p)) = (collision, proximities.as_mut()) {
        p.update(c, &config);
        ctx = ctx.with_collision(p.view(c));
    }
    f(&ctx)
}

/// The preferred velocity of `objective` at `q`.
pub fn evaluate(
    objective: &mut dyn Objective,
    model: &dyn KinematicModel,
    q: &[f64],
    rows: usize,
    collision: Option<&CollisionModel>,
) -> DVector<f64> {
    let previous = DVector::zeros(model.nv());
    with_context(model, q, rows, &previous, collision, |ctx| {
        let mut out = DVector::zeros(model.nv());
        objective.preferred_velocity(ctx, &mut out).unwrap();
        out
    })
}

/// The box `limit` makes from `(lower, upper)` at `q` with previous command `previous`.
pub fn tighten(
    limit: &mut dyn Limit,
    model: &dyn KinematicModel,
    q: &[f64],
    previous: &DVector<f64>,
    start: (f64, f64),
) -> (Vec<f64>, Vec<f64>) {
    with_context(model, q, 3, previous, None, |ctx| {
        let (mut lo, mut hi) = (vec![start.0; model.nv()], vec![start.1; model.nv()]);
        limit.tighten(ctx, &mut lo, &mut hi).unwrap();
        (lo, hi)
    })
}

/// The rows `limit` writes at `q`.
pub fn rows(
    limit: &mut dyn Limit,
    model: &dyn KinematicModel,
    q: &[f64],
    collision: Option<&CollisionModel>,
) -> (DMatrix<f64>, DVector<f64>) {
    let previous = DVector::zeros(model.nv());
    with_context(model, q, 3, &previous, collision, |ctx| {
        let count = limit.rows();
        let (mut g, mut h) = (DMatrix::zeros(count, model.nv()), DVector::zeros(count));
        limit.write_rows(ctx, &mut g, &mut h).unwrap();
        (g, h)
    })
}

pub const DUAL_PANDA_URDF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../robots/dual-panda/dual_panda.urdf"
);

/// The dual-arm Panda with both arms in one tree, on a base of `kind`.
pub fn dual_panda(kind: nullspace_kinematics::BaseKind) -> Robot {
    let doc = nullspace_kinematics::UrdfDocument::read(DUAL_PANDA_URDF).unwrap();
    Robot::from_urdf_tips(&doc, "base_link", &["left_tcp", "right_tcp"], kind).unwrap()
}

/// Builds a task from a scenario `[[tasks]]` entry's kind-specific TOML, through the registry.
pub fn task_from_toml(
    toml: &str,
    robot: &dyn KinematicModel,
) -> Result<Box<dyn nullspace_objectives::tasks::Task>, ObjectiveError> {
    let spec: nullspace_objectives::tasks::TaskSpec = toml::from_str(toml).unwrap();
    let evaluate = |text: &str| {
        text.parse::<f64>()
            .map_err(|_| format!("`{text}`: only plain numbers in tests"))
    };
    let ctx = BuildContext {
        robot,
        collision: None,
        constant: &evaluate,
    };
    spec.config().build("task", &ctx)
}

/// The rows `(J, b, e)` that `task` writes at `q` following `target` (period 0.1 s).
pub fn task_rows(
    task: &mut dyn nullspace_objectives::tasks::Task,
    model: &dyn KinematicModel,
    q: &[f64],
    target: &nullspace_objectives::tasks::TaskTarget,
) -> (DMatrix<f64>, DVector<f64>, Vec<f64>) {
    let previous = DVector::zeros(model.nv());
    with_context(model, q, 3, &previous, None, |ctx| {
        let m = task.rows();
        let mut jacobian = DMatrix::zeros(m, model.nv());
        let mut velocity = DVector::zeros(m);
        let mut error = vec![0.0; m];
        task.write(
            ctx,
            target,
            nullspace_objectives::tasks::TaskRows {
                jacobian: jacobian.view_mut((0, 0), (m, model.nv())),
                velocity: velocity.rows_mut(0, m),
                error: &mut error,
            },
        )
        .unwrap();
        (jacobian, velocity, error)
    })
}

/// Checks `-J v` against the central difference of the task error along the input `v`, with
/// the target held at `target` (for orientation rows, the pose at `q`, where the derivative of
/// the rotation-vector error is exactly `-w`).
pub fn assert_jacobian_matches_error_rate(
    task: &mut dyn nullspace_objectives::tasks::Task,
    model: &dyn KinematicModel,
    q: &[f64],
    v: &[f64],
    target: &nullspace_objectives::tasks::TaskTarget,
    tolerance: f64,
) {
    let (jacobian, _, _) = task_rows(task, model, q, target);
    let h = 1e-6;
    let mut plus = vec![0.0; q.len()];
    let mut minus = vec![0.0; q.len()];
    model.integrate(q, v, h, &mut plus).unwrap();
    model.integrate(q, v, -h, &mut minus).unwrap();
    let (_, _, e_plus) = task_rows(task, model, &plus, target);
    let (_, _, e_minus) = task_rows(task, model, &minus, target);
    let predicted = -(&jacobian * DVector::from_column_slice(v));
    for row in 0..task.rows() {
        let rate = (e_plus[row] - e_minus[row]) / (2.0 * h);
        assert!(
            (rate - predicted[row]).abs() <= tolerance * (1.0 + rate.abs()),
            "{} row {row} ({}): finite difference {rate}, Jacobian {}",
            task.name(),
            task.axis(row),
            predicted[row]
        );
    }
}

/// Builds the limit a scenario's `[limits.<kind>]` table `toml` describes, as a scenario does
/// (through the registry), on `robot` among `collision`'s obstacles.
pub fn limit_from_toml(
    kind: &str,
    toml: &str,
    robot: &dyn KinematicModel,
    collision: Option<&CollisionModel>,
) -> Result<Box<dyn Limit>, ObjectiveError> {
    let specs: LimitSpecs = toml::from_str(&format!("[{kind}]\n{toml}")).unwrap();
    let entries = specs.entries();
    assert_eq!(entries.len(), 1, "one entry of kind {kind}");
    assert_eq!(entries[0].0, kind);
    let no_constants = |text: &str| Err(format!("`{text}`: no expressions in tests"));
    let ctx = BuildContext {
        robot,
        collision,
        constant: &no_constants,
    };
    entries[0].1.build(&ctx)
}

/// Random serial chains of 3 to 8 revolute or prismatic joints.
pub fn random_chain() -> impl Strategy<Value = Chain> {
    let joint = (
        prop::array::uniform3(-0.4..0.4f64),
        prop::array::uniform3(-3.0..3.0f64),
        prop::array::uniform3(-1.0..1.0f64),
        prop::bool::weighted(0.8),
    )
        .prop_filter_map("axis", |(t, r, axis, revolute)| {
            Some(Joint {
                name: String::new(),
                kind: if revolute {
                    JointKind::Revolute
                } else {
                    JointKind::Prismatic
                },
                origin: Isometry3::from_parts(
                    Translation3::new(t[0], t[1], t[2]),
                    UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
                ),
                axis: Unit::try_new(Vector3::from(axis), 1e-2)?,
                lower: -2.0,
                upper: 2.0,
                max_velocity: 1.0,
            })
        });
    prop::collection::vec(joint, 3..=8).prop_map(|mut joints| {
        for (i, j) in joints.iter_mut().enumerate() {
            j.name = format!("j{i}");
        }
        Chain {
            joints,
            links: Vec::new(),
            tip: Isometry3::translation(0.1, 0.0, 0.2),
            base_link: "b".into(),
            tip_link: "t".into(),
            parents: Vec::new(),
        }
    })
}

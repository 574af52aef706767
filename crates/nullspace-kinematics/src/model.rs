//! The trait every robot model implements, its per-step buffers and its limits.

use nalgebra::{DVector, Isometry3, Matrix6xX, Vector3};

use crate::{BaseKind, CollisionShape, KinematicsError};

/// Position limits per coordinate and velocity limits per input.
///
/// Unlimited entries hold infinities, so that bounds can be computed without special cases.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Lower position limit of each coordinate (`-inf` when unlimited).
    pub position_lower: DVector<f64>,
    /// Upper position limit of each coordinate (`+inf` when unlimited).
    pub position_upper: DVector<f64>,
    /// Largest absolute velocity of each input (`+inf` when unlimited).
    pub velocity: DVector<f64>,
}

impl Limits {
    /// Limits with nothing limited, for `nq` coordinates and `nv` inputs.
    pub fn unlimited(nq: usize, nv: usize) -> Self {
        Limits {
            position_lower: DVector::from_element(nq, f64::NEG_INFINITY),
            position_upper: DVector::from_element(nq, f64::INFINITY),
            velocity: DVector::from_element(nv, f64::INFINITY),
        }
    }
}

/// Per-step buffers of a kinematics computation (the `Data` of Pinocchio's Model/Data split).
///
/// Created once by [`KinematicModel::new_data`]; every later call to
/// [`KinematicModel::compute`] writes into it and allocates nothing.
#[derive(Debug, Clone)]
pub struct KinematicsData {
    pub(crate) tool: Isometry3<f64>,
    pub(crate) base: Isometry3<f64>,
    pub(crate) joint_frames: Vec<Isometry3<f64>>,
    pub(crate) jacobian: Matrix6xX<f64>,
}

impl KinematicsData {
    /// Buffers for a model with `joints` moving arm joints and `nv` inputs.
    pub fn new(joints: usize, nv: usize) -> Self {
        KinematicsData {
            tool: Isometry3::identity(),
            base: Isometry3::identity(),
            joint_frames: vec![Isometry3::identity(); joints],
            jacobian: Matrix6xX::zeros(nv),
        }
    }

    /// World pose of the tool frame after the last [`KinematicModel::compute`].
    pub fn tool(&self) -> &Isometry3<f64> {
        &self.tool
    }

    /// World pose of the base reference frame.
    pub fn base(&self) -> &Isometry3<f64> {
        &self.base
    }

    /// World pose of each moving joint's frame (before its own motion), in chain order.
    pub fn joint_frames(&self) -> &[Isometry3<f64>] {
        &self.joint_frames
    }

    /// The 6 x nv geometric Jacobian of the tool origin with respect to the inputs `v`:
    /// rows `vx vy vz wx wy wz`, world axes.
    pub fn jacobian(&self) -> &Matrix6xX<f64> {
        &self.jacobian
    }

    /// Sets the tool pose: for models implemented outside this crate.
    pub fn set_tool(&mut self, tool: Isometry3<f64>) {
        self.tool = tool;
    }

    /// Sets the base pose: for models implemented outside this crate.
    pub fn set_base(&mut self, base: Isometry3<f64>) {
        self.base = base;
    }

    /// The joint frames, to be written by a model's [`KinematicModel::compute`].
    pub fn joint_frames_mut(&mut self) -> &mut [Isometry3<f64>] {
        &mut self.joint_frames
    }

    /// The tool Jacobian, to be written by a model's [`KinematicModel::compute`].
    pub fn jacobian_mut(&mut self) -> &mut Matrix6xX<f64> {
        &mut self.jacobian
    }
}

/// A configuration `q` together with its model and the kinematics computed at it: what an
/// objective, a limit or a task reads in one control step (pink's `Configuration`).
///
/// It can only be made by computing the kinematics at `q` ([`Configuration::compute`]), so
/// that `data` and `q` never travel as an unchecked pair.
///
/// ```
/// use nullspace_kinematics::{AkashaModel, Configuration, KinematicModel};
/// let model = AkashaModel::default();
/// let mut data = model.new_data();
/// let q = [0.0; 6];
/// let config = Configuration::compute(&model, &q, &mut data).unwrap();
/// assert!((config.data().tool().translation.x - 0.6).abs() < 1e-12);
/// ```
#[derive(Clone, Copy)]
pub struct Configuration<'a> {
    model: &'a dyn KinematicModel,
    q: &'a [f64],
    data: &'a KinematicsData,
}

impl<'a> Configuration<'a> {
    /// Computes the kinematics of `model` at `q` into `data` and ties the three together.
    pub fn compute(
        model: &'a dyn KinematicModel,
        q: &'a [f64],
        data: &'a mut KinematicsData,
    ) -> Result<Self, KinematicsError> {
        model.compute(q, data)?;
        Ok(Configuration { model, q, data })
    }

    /// The robot model.
    pub fn model(&self) -> &'a dyn KinematicModel {
        self.model
    }

    /// The coordinates `q`.
    pub fn q(&self) -> &'a [f64] {
        self.q
    }

    /// Forward kinematics and the tool Jacobian at `q`.
    pub fn data(&self) -> &'a KinematicsData {
        self.data
    }
}

/// A robot's kinematics: coordinates `q`, inputs `v`, forward kinematics and the Jacobian.
///
/// Implemented by the URDF-loaded [`Robot`](crate::Robot) and by the analytic
/// [`AkashaModel`](crate::AkashaModel), so that the two can be checked against each other and
/// used interchangeably by controllers.
///
/// ```
/// use nullspace_kinematics::{AkashaModel, KinematicModel};
/// let model = AkashaModel::default();
/// let mut data = model.new_data();
/// model.compute(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0], &mut data).unwrap();
/// // Arm stretched forward: a + l2 + l3 ahead of the axle, h + l1 high.
/// assert!((data.tool().translation.x - 0.6).abs() < 1e-12);
/// assert!((data.tool().translation.z - 0.3).abs() < 1e-12);
/// ```
pub trait KinematicModel: Send + Sync {
    /// The robot's name.
    fn name(&self) -> &str;
    /// The platform kind; its coordinates and inputs come first in `q` and `v`.
    fn base_kind(&self) -> BaseKind;
    /// Names of the coordinates `q`: base pose, then arm joints in chain order.
    fn coordinate_names(&self) -> &[String];
    /// Names of the inputs `v`: base inputs, then arm joint rates.
    fn input_names(&self) -> &[String];
    /// Position and velocity limits.
    fn limits(&self) -> &Limits;
    /// Buffers sized for this model.
    fn new_data(&self) -> KinematicsData;
    /// Forward kinematics and the tool Jacobian at `q`, written into `data`.
    ///
    /// Fails only on a wrong length or a non-finite entry of `q` (or buffers of another model).
    fn compute(&self, q: &[f64], data: &mut KinematicsData) -> Result<(), KinematicsError>;

    /// Collision shapes on the model's links ([`CollisionShape::link`] indexes the links of
    /// [`KinematicModel::link_pose`]); none by default.
    fn collision_shapes(&self) -> &[CollisionShape] {
        &[]
    }

    /// World pose of link `link` at `q`, from `data` computed at `q`; `None` for a model that
    /// exposes no links (collision geometry then needs none).
    fn link_pose(&self, data: &KinematicsData, q: &[f64], link: usize) -> Option<Isometry3<f64>> {
        let _ = (data, q, link);
        None
    }

    /// Writes the 6 x nv Jacobian of the world point `point` rigidly attached to link `link`
    /// into `out`; returns `false` for a model that exposes no links.
    fn link_point_jacobian(
        &self,
        data: &KinematicsData,
        q: &[f64],
        link: usize,
        point: &Vector3<f64>,
        out: &mut Matrix6xX<f64>,
    ) -> bool {
        let _ = (data, q, link, point, out);
        false
    }

    /// Whether link `link` moves with the mobile base only (a platform link).
    fn link_on_platform(&self, link: usize) -> bool {
        let _ = link;
        false
    }

    /// Number of coordinates.
    fn nq(&self) -> usize {
        self.coordinate_names().len()
    }

    /// Number of inputs.
    fn nv(&self) -> usize {
        self.input_names().len()
    }

    /// Exact motion under inputs `v` held for `dt` (zero-order hold): SE(2) arcs for the base,
    /// straight lines for the joints. Writes the new coordinates into `out`.
    fn integrate(
        &self,
        q: &[f64],
        v: &[f64],
        dt: f64,
        out: &mut [f64],
    ) -> Result<(), KinematicsError> {
        advance(self, q, v, dt, out, BaseKind::integrate_exact)
    }

    /// One explicit Euler step `q + dt S(q) v` (the paper's discretisation).
    fn integrate_euler(
        &self,
        q: &[f64],
        v: &[f64],
        dt: f64,
        out: &mut [f64],
    ) -> Result<(), KinematicsError> {
        advance(self, q, v, dt, out, BaseKind::integrate_euler)
    }

    /// Writes `S(q)^T dq` for a coordinate-space vector `dq`: maps a coordinate error into inputs.
    fn coordinates_to_inputs(
        &self,
        q: &[f64],
        dq: &[f64],
        out: &mut [f64],
    ) -> Result<(), KinematicsError> {
        check_len(self, "q", q.len(), self.nq())?;
        check_len(self, "dq", dq.len(), self.nq())?;
        check_len(self, "v", out.len(), self.nv())?;
        let kind = self.base_kind();
        let (nqb, nvb) = (kind.coordinate_count(), kind.input_count());
        kind.transpose_map(&q[..nqb], &dq[..nqb], &mut out[..nvb]);
        out[nvb..].copy_from_slice(&dq[nqb..]);
        Ok(())
    }
}

type BaseStep = fn(BaseKind, &[f64], &[f64], f64, &mut [f64]);

fn advance<M: KinematicModel + ?Sized>(
    model: &M,
    q: &[f64],
    v: &[f64],
    dt: f64,
    out: &mut [f64],
    base_step: BaseStep,
) -> Result<(), KinematicsError> {
    check_len(model, "q", q.len(), model.nq())?;
    check_len(model, "v", v.len(), model.nv())?;
    check_len(model, "q_next", out.len(), model.nq())?;
    let kind = model.base_kind();
    let (nqb, nvb) = (kind.coordinate_count(), kind.input_count());
    base_step(kind, &q[..nqb], &v[..nvb], dt, &mut out[..nqb]);
    for ((next, &qi), &vi) in out[nqb..].iter_mut().zip(&q[nqb..]).zip(&v[nvb..]) {
        *next = qi + dt * vi;
    }
    Ok(())
}

/// Checks a vector length against the model, naming the vector in the error.
pub(crate) fn check_len<M: KinematicModel + ?Sized>(
    model: &M,
    what: &'static str,
    found: usize,
    expected: usize,
) -> Result<(), KinematicsError> {
    if found == expected {
        Ok(())
    } else {
        Err(KinematicsError::DimensionMismatch {
            robot: model.name().to_string(),
            what,
            expected,
            found,
        })
    }
}

/// Checks length and finiteness of a configuration and that `data` was made for this model.
pub(crate) fn check_state<M: KinematicModel + ?Sized>(
    model: &M,
    q: &[f64],
    data: &KinematicsData,
) -> Result<(), KinematicsError> {
    check_len(model, "q", q.len(), model.nq())?;
    check_len(
        model,
        "data (Jacobian columns)",
        data.jacobian.ncols(),
        model.nv(),
    )?;
    if let Some(index) = q.iter().position(|x| !x.is_finite()) {
        return Err(KinematicsError::NonFinite {
            what: "q",
            index,
            name: model.coordinate_names()[index].clone(),
            value: q[index],
        });
    }
    Ok(())
}

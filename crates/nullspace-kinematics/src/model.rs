//! The trait every robot model implements (its buffers and limits are in `data.rs`).

use nalgebra::{Isometry3, Matrix6xX, Vector3};

pub use crate::data::{Configuration, KinematicsData, Limits};
use crate::{BaseKind, CollisionShape, DifferentialDrive, KinematicsError, SelfCollision};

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

    /// The wheels of a differential-drive base, when the robot declares them (the manifest's
    /// `[base.wheels]`); `None` by default.
    fn differential_drive(&self) -> Option<&DifferentialDrive> {
        None
    }

    /// The largest rate of change of each input (m/s^2 or rad/s^2, `+inf` for none), when the
    /// robot declares any (the manifest's `[base] max_linear_acceleration` and
    /// `max_angular_acceleration`, a joint's `acceleration`, a `joint_limits.yaml`'s
    /// `max_acceleration`); `None` by default. A controller installs them as an
    /// acceleration limit, `|v_i(k) - v_i(k-1)| <= a_i T0`.
    fn acceleration_limits(&self) -> Option<&[f64]> {
        None
    }

    /// The largest jerk of each input (m/s^3 or rad/s^3, `+inf` for none), when the robot
    /// declares any (the manifest's `[base] max_linear_jerk`, `max_angular_jerk`, a joint's
    /// `jerk`, a `joint_limits.yaml`'s `max_jerk`); `None` by default. A controller installs
    /// them as a jerk limit, `|v_i(k) - 2 v_i(k-1) + v_i(k-2)| <= j_i T0^2`.
    fn jerk_limits(&self) -> Option<&[f64]> {
        None
    }

    /// Which pairs of the model's own links are checked for self-collision; `None` (the
    /// default) when self-collision is off.
    fn self_collision(&self) -> Option<&SelfCollision> {
        None
    }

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

    /// Names of the links the model exposes, indexed like [`KinematicModel::link_pose`];
    /// none by default.
    fn link_names(&self) -> &[String] {
        &[]
    }

    /// Number of links the model exposes (valid link indices are `0..link_count()`); by
    /// default the number of [`KinematicModel::link_names`].
    fn link_count(&self) -> usize {
        self.link_names().len()
    }

    /// Index of the link named `name`, if the model exposes it.
    fn link_index(&self, name: &str) -> Option<usize> {
        self.link_names().iter().position(|n| n == name)
    }

    /// Writes the 6 x nv geometric Jacobian of link `link`'s origin (rows `vx vy vz wx wy wz`,
    /// world axes) into `out`, from `data` computed at `q`; allocates nothing.
    ///
    /// By default the point Jacobian ([`KinematicModel::link_point_jacobian`]) of the link
    /// origin ([`KinematicModel::link_pose`]). Fails on an `out` that is not 6 x nv or a link the
    /// model does not expose.
    ///
    /// ```
    /// use nalgebra::Matrix6xX;
    /// use nullspace_kinematics::{KinematicModel, Robot};
    /// # use nalgebra::{Isometry3, Vector3};
    /// # use nullspace_kinematics::{BaseKind, Chain, ChainLink, Joint, JointKind};
    /// # let joint = Joint {
    /// #     name: "j1".into(),
    /// #     kind: JointKind::Revolute,
    /// #     origin: Isometry3::translation(0.0, 0.0, 0.5),
    /// #     axis: Vector3::z_axis(),
    /// #     lower: -1.0,
    /// #     upper: 1.0,
    /// #     max_velocity: 2.0,
    /// # };
    /// # let link = |name: &str, joint, x| ChainLink {
    /// #     name: name.into(),
    /// #     joint,
    /// #     offset: Isometry3::translation(x, 0.0, 0.0),
    /// # };
    /// // A unicycle with one joint; links `base` and `tool` (0.3 m after the joint).
    /// let chain = Chain {
    ///     joints: vec![joint],
    ///     links: vec![link("base", None, 0.0), link("tool", Some(0), 0.3)],
    ///     tip: Isometry3::translation(0.3, 0.0, 0.0),
    ///     base_link: "base".into(),
    ///     tip_link: "tool".into(),
    ///     parents: Vec::new(),
    /// };
    /// let robot = Robot::new("one", BaseKind::Unicycle, chain);
    /// let q = [0.0, 0.0, 0.0, 0.1];
    /// let mut data = robot.new_data();
    /// robot.compute(&q, &mut data).unwrap();
    /// let tool = robot.link_index("tool").unwrap();
    /// let mut jacobian = Matrix6xX::zeros(robot.nv());
    /// robot.link_jacobian(&data, &q, tool, &mut jacobian).unwrap();
    /// assert!((jacobian - data.jacobian()).amax() < 1e-12);
    /// ```
    fn link_jacobian(
        &self,
        data: &KinematicsData,
        q: &[f64],
        link: usize,
        out: &mut Matrix6xX<f64>,
    ) -> Result<(), KinematicsError> {
        check_len(self, "frame Jacobian (columns)", out.ncols(), self.nv())?;
        let pose = self
            .link_pose(data, q, link)
            .ok_or_else(|| no_such_link(self, link))?;
        if self.link_point_jacobian(data, q, link, &pose.translation.vector, out) {
            Ok(())
        } else {
            Err(no_such_link(self, link))
        }
    }

    /// Buffers sized for this model and for the frames of `links` (link indices, e.g. from
    /// [`KinematicModel::link_index`]), whose world pose and 6 x nv Jacobian
    /// [`KinematicModel::compute_frames`] writes on every computation (and so
    /// [`Configuration::compute`]). Allocates once, here; fails on a link the model does not
    /// expose.
    ///
    /// ```
    /// use nullspace_kinematics::{Configuration, KinematicModel, Robot};
    /// # use nalgebra::{Isometry3, Vector3};
    /// # use nullspace_kinematics::{BaseKind, Chain, ChainLink, Joint, JointKind};
    /// # let joint = Joint {
    /// #     name: "j1".into(),
    /// #     kind: JointKind::Revolute,
    /// #     origin: Isometry3::translation(0.0, 0.0, 0.5),
    /// #     axis: Vector3::z_axis(),
    /// #     lower: -1.0,
    /// #     upper: 1.0,
    /// #     max_velocity: 2.0,
    /// # };
    /// # let link = |name: &str, joint, x| ChainLink {
    /// #     name: name.into(),
    /// #     joint,
    /// #     offset: Isometry3::translation(x, 0.0, 0.0),
    /// # };
    /// // A unicycle with one joint; links `base` and `tool` (0.3 m after the joint).
    /// let chain = Chain {
    ///     joints: vec![joint],
    ///     links: vec![link("base", None, 0.0), link("tool", Some(0), 0.3)],
    ///     tip: Isometry3::translation(0.3, 0.0, 0.0),
    ///     base_link: "base".into(),
    ///     tip_link: "tool".into(),
    ///     parents: Vec::new(),
    /// };
    /// let robot = Robot::new("one", BaseKind::Unicycle, chain);
    /// let frames = [robot.link_index("base").unwrap(), robot.link_index("tool").unwrap()];
    /// let mut data = robot.new_data_with_frames(&frames).unwrap();
    /// let q = [0.5, 0.0, 0.0, 0.1];
    /// let config = Configuration::compute(&robot, &q, &mut data).unwrap();
    /// let data = config.data();
    /// assert!((data.frame_pose(0).unwrap().translation.x - 0.5).abs() < 1e-12);
    /// let tool = data.frame_pose(1).unwrap().translation.vector;
    /// assert!((tool - data.tool().translation.vector).amax() < 1e-12);
    /// assert!((data.frame_jacobian(1).unwrap() - data.jacobian()).amax() < 1e-12);
    /// assert!(robot.new_data_with_frames(&[99]).is_err());
    /// ```
    fn new_data_with_frames(&self, links: &[usize]) -> Result<KinematicsData, KinematicsError> {
        let count = self.link_count();
        if let Some(&link) = links.iter().find(|&&link| link >= count) {
            return Err(no_such_link(self, link));
        }
        let mut data = self.new_data();
        data.request_frames(links);
        Ok(data)
    }

    /// Writes the world pose and 6 x nv Jacobian of every frame requested in `data`
    /// ([`KinematicModel::new_data_with_frames`]) at `q`, after [`KinematicModel::compute`] at
    /// `q`; nothing for data without frames. Allocates nothing.
    ///
    /// By default through [`KinematicModel::link_pose`] and
    /// [`KinematicModel::link_point_jacobian`] at the link origin, so a model that exposes
    /// links gets it for free.
    fn compute_frames(&self, q: &[f64], data: &mut KinematicsData) -> Result<(), KinematicsError> {
        if data.frame_links.is_empty() {
            return Ok(());
        }
        check_state(self, q, data)?;
        // Moved out while the model reads the rest of `data`; `take` leaves empty vectors, which
        // allocate nothing, and they are always put back.
        let mut poses = std::mem::take(&mut data.frame_poses);
        let mut jacobians = std::mem::take(&mut data.frame_jacobians);
        let mut result = Ok(());
        for ((&link, pose), jacobian) in data.frame_links.iter().zip(&mut poses).zip(&mut jacobians)
        {
            let Some(found) = self.link_pose(data, q, link) else {
                result = Err(no_such_link(self, link));
                break;
            };
            *pose = found;
            if !self.link_point_jacobian(data, q, link, &found.translation.vector, jacobian) {
                result = Err(no_such_link(self, link));
                break;
            }
        }
        data.frame_poses = poses;
        data.frame_jacobians = jacobians;
        result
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

/// The error for a link index the model does not expose.
pub(crate) fn no_such_link<M: KinematicModel + ?Sized>(model: &M, link: usize) -> KinematicsError {
    KinematicsError::NoSuchLink {
        robot: model.name().to_string(),
        link,
        count: model.link_count(),
    }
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

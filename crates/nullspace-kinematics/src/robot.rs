//! The general robot model: a mobile base carrying a serial chain loaded from URDF.

#[cfg(feature = "urdf")]
use std::path::Path;

use nalgebra::{DVector, Isometry3, Matrix6xX, Vector3};

#[cfg(feature = "urdf")]
use crate::manifest::{CollisionSpec, RobotManifest};
use crate::model::{KinematicModel, KinematicsData, Limits, check_state};
#[cfg(feature = "urdf")]
use crate::urdf::UrdfDocument;
#[cfg(feature = "urdf")]
use crate::{BaseKind, Chain, CollisionShape, KinematicsError, Primitive, ShapeSource};
#[cfg(not(feature = "urdf"))]
use crate::{BaseKind, Chain, CollisionShape, KinematicsError, ShapeSource};

/// Immutable robot model (`Send + Sync`): base kind, arm chain, names and limits.
///
/// Built from a `Chain` with [`Robot::new`]; with the `urdf` feature (on by default), also from
/// a URDF (`from_urdf`, `from_urdf_file`) or a `robot.toml` manifest (`from_manifest`).
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use nullspace_kinematics::{BaseKind, Chain, Joint, JointKind, KinematicModel, Robot};
/// let joint = Joint {
///     name: "j1".into(),
///     kind: JointKind::Revolute,
///     origin: Isometry3::translation(0.0, 0.0, 0.5),
///     axis: Vector3::z_axis(),
///     lower: -1.0,
///     upper: 1.0,
///     max_velocity: 2.0,
/// };
/// let chain = Chain {
///     joints: vec![joint],
///     links: Vec::new(),
///     tip: Isometry3::translation(0.3, 0.0, 0.0),
///     base_link: "base".into(),
///     tip_link: "tool".into(),
/// };
/// let robot = Robot::new("one", BaseKind::Unicycle, chain);
/// assert_eq!(robot.coordinate_names(), ["x", "y", "psi", "j1"]);
/// assert_eq!(robot.input_names(), ["u", "w", "j1"]);
/// ```
#[derive(Debug, Clone)]
pub struct Robot {
    name: String,
    base: BaseKind,
    chain: Chain,
    coordinates: Vec<String>,
    inputs: Vec<String>,
    limits: Limits,
    collision: Vec<CollisionShape>,
}

impl Robot {
    /// A robot from a chain and a base kind, with the chain's joint limits and unlimited base.
    pub fn new(name: impl Into<String>, base: BaseKind, chain: Chain) -> Self {
        let coordinates: Vec<String> = base
            .coordinate_names()
            .iter()
            .map(|s| s.to_string())
            .chain(chain.joints.iter().map(|j| j.name.clone()))
            .collect();
        let inputs: Vec<String> = base
            .input_names()
            .iter()
            .map(|s| s.to_string())
            .chain(chain.joints.iter().map(|j| j.name.clone()))
            .collect();
        let mut limits = Limits::unlimited(coordinates.len(), inputs.len());
        let (nqb, nvb) = (base.coordinate_count(), base.input_count());
        for (i, joint) in chain.joints.iter().enumerate() {
            limits.position_lower[nqb + i] = joint.lower;
            limits.position_upper[nqb + i] = joint.upper;
            limits.velocity[nvb + i] = joint.max_velocity;
        }
        Robot {
            name: name.into(),
            base,
            chain,
            coordinates,
            inputs,
            limits,
            collision: Vec::new(),
        }
    }

    /// The chain from `base_link` to `tip_link` of a URDF, on a base of the given kind.
    ///
    /// ```
    /// use nullspace_kinematics::{BaseKind, KinematicModel, Robot, UrdfDocument};
    /// let urdf = r#"<robot name="one">
    ///   <link name="base"/><link name="tool"/>
    ///   <joint name="j1" type="revolute"><parent link="base"/><child link="tool"/>
    ///     <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
    ///     <limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
    /// </robot>"#;
    /// let doc = UrdfDocument::parse(urdf, "one.urdf").unwrap();
    /// let robot = Robot::from_urdf(&doc, "base", "tool", BaseKind::Unicycle).unwrap();
    /// assert_eq!(robot.coordinate_names(), ["x", "y", "psi", "j1"]);
    /// assert_eq!(robot.input_names(), ["u", "w", "j1"]);
    /// ```
    #[cfg(feature = "urdf")]
    pub fn from_urdf(
        doc: &UrdfDocument,
        base_link: &str,
        tip_link: &str,
        base: BaseKind,
    ) -> Result<Self, KinematicsError> {
        let chain = doc.chain(base_link, tip_link)?;
        check_joint_names(doc, &chain, base)?;
        let collision = doc.collision_shapes(&chain)?;
        let mut robot = Robot::new(doc.robot.name.clone(), base, chain);
        robot.collision = collision;
        Ok(robot)
    }

    /// Loads a robot from its manifest (`robot.toml`) and the URDF it names.
    #[cfg(feature = "urdf")]
    pub fn from_manifest(path: impl AsRef<Path>) -> Result<Self, KinematicsError> {
        Robot::from_manifest_with(path, None, None)
    }

    /// Loads a robot from its manifest, with the base and tip links optionally replaced (to
    /// control another chain of the same robot, e.g. the other arm).
    #[cfg(feature = "urdf")]
    pub fn from_manifest_with(
        path: impl AsRef<Path>,
        base_link: Option<&str>,
        tip_link: Option<&str>,
    ) -> Result<Self, KinematicsError> {
        let path = path.as_ref();
        let mut manifest = RobotManifest::read(path)?;
        if let Some(tip) = tip_link {
            manifest.tip_link = tip.to_string();
        }
        if let Some(base) = base_link {
            manifest.base.link = Some(base.to_string());
        }
        let doc = UrdfDocument::read(&manifest.urdf)?;
        let base_link = match &manifest.base.link {
            Some(link) => link.clone(),
            None => doc.root_link()?.to_string(),
        };
        let mut robot = Robot::from_urdf(&doc, &base_link, &manifest.tip_link, manifest.base.kind)?;
        if let Some(name) = &manifest.name {
            robot.name = name.clone();
        }
        robot.set_base_limits(
            manifest.base.max_linear_velocity.unwrap_or(f64::INFINITY),
            manifest.base.max_angular_velocity.unwrap_or(f64::INFINITY),
        );
        robot.apply_collision_spec(path, &manifest.collision)?;
        for (joint, limits) in &manifest.joint_limits {
            let context = format!("{}: joint_limits", path.display());
            robot.override_joint_limits(
                &context,
                joint,
                limits.lower,
                limits.upper,
                limits.velocity,
            )?;
        }
        Ok(robot)
    }

    /// A fixed-base robot from a bare URDF: the chain from `base_link` (default: the root link) to `tip_link`.
    #[cfg(feature = "urdf")]
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        base_link: Option<&str>,
        tip_link: &str,
    ) -> Result<Self, KinematicsError> {
        let doc = UrdfDocument::read(path)?;
        let base = match base_link {
            Some(link) => link.to_string(),
            None => doc.root_link()?.to_string(),
        };
        Robot::from_urdf(&doc, &base, tip_link, BaseKind::Fixed)
    }

    /// Sets the platform's velocity limits (linear applies to `u`, or to `vx` and `vy` each).
    pub fn set_base_limits(&mut self, max_linear: f64, max_angular: f64) {
        match self.base {
            BaseKind::Fixed => {}
            BaseKind::Unicycle => {
                self.limits.velocity[0] = max_linear;
                self.limits.velocity[1] = max_angular;
            }
            BaseKind::Omnidirectional => {
                self.limits.velocity[0] = max_linear;
                self.limits.velocity[1] = max_linear;
                self.limits.velocity[2] = max_angular;
            }
        }
    }

    /// Replaces some limits of the moving joint `joint`; `None` keeps the current value.
    pub fn override_joint_limits(
        &mut self,
        context: &str,
        joint: &str,
        lower: Option<f64>,
        upper: Option<f64>,
        velocity: Option<f64>,
    ) -> Result<(), KinematicsError> {
        let index = self
            .chain
            .joints
            .iter()
            .position(|j| j.name == joint)
            .ok_or_else(|| KinematicsError::UnknownJoint {
                context: context.to_string(),
                joint: joint.to_string(),
                known: self
                    .chain
                    .joints
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        let (qi, vi) = (
            self.base.coordinate_count() + index,
            self.base.input_count() + index,
        );
        let lo = lower.unwrap_or(self.limits.position_lower[qi]);
        let hi = upper.unwrap_or(self.limits.position_upper[qi]);
        if lo > hi {
            return Err(KinematicsError::InvalidValue {
                context: format!("{context}.{joint}"),
                field: "lower".into(),
                value: lo,
                expected: "a lower limit not above the upper limit",
            });
        }
        self.limits.position_lower[qi] = lo;
        self.limits.position_upper[qi] = hi;
        if let Some(v) = velocity {
            self.limits.velocity[vi] = v;
        }
        let j = &mut self.chain.joints[index];
        (j.lower, j.upper, j.max_velocity) = (lo, hi, self.limits.velocity[vi]);
        Ok(())
    }

    /// Collision shapes on the chain's links (URDF primitives, footprint, manifest capsules).
    pub fn collision_shapes(&self) -> &[CollisionShape] {
        &self.collision
    }

    /// The platform footprint declared in the manifest, if any.
    pub fn footprint(&self) -> Option<&CollisionShape> {
        self.collision
            .iter()
            .find(|s| s.source == ShapeSource::Footprint)
    }

    #[cfg(feature = "urdf")]
    fn apply_collision_spec(
        &mut self,
        path: &Path,
        spec: &CollisionSpec,
    ) -> Result<(), KinematicsError> {
        if let Some(footprint) = &spec.footprint {
            // The footprint replaces whatever the URDF put on the base link.
            self.collision.retain(|s| s.link != 0);
            self.collision.push(CollisionShape {
                link: 0,
                origin: Isometry3::translation(
                    footprint.offset[0],
                    footprint.offset[1],
                    footprint.height / 2.0,
                ),
                primitive: Primitive::Cylinder {
                    radius: footprint.radius,
                    length: footprint.height,
                },
                source: ShapeSource::Footprint,
            });
        }
        for capsule in &spec.capsules {
            let link = self
                .chain
                .links
                .iter()
                .position(|l| l.name == capsule.link)
                .ok_or_else(|| KinematicsError::UnknownLink {
                    path: path.to_path_buf(),
                    link: capsule.link.clone(),
                    role: "capsule link (collision.capsules)",
                })?;
            self.collision.push(CollisionShape::capsule_between(
                link,
                Vector3::from(capsule.from),
                Vector3::from(capsule.to),
                capsule.radius,
            ));
        }
        Ok(())
    }

    /// The arm chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// World pose of chain link `link` (an index into `chain().links`) at coordinates `q`,
    /// from kinematics `data` already computed at `q`.
    pub fn link_pose(&self, data: &KinematicsData, q: &[f64], link: usize) -> Isometry3<f64> {
        let link = &self.chain.links[link];
        match link.joint {
            None => data.base * link.offset,
            Some(j) => {
                let qj = q[self.base.coordinate_count() + j];
                data.joint_frames[j] * self.chain.joints[j].motion(qj) * link.offset
            }
        }
    }

    /// Writes the 6 x nv Jacobian of a world point `point` rigidly attached after moving joint
    /// `joint` (`None`: attached to the base link) into `out`: base columns, then the columns of
    /// joints up to `joint`; later joints do not move the point.
    pub fn point_jacobian(
        &self,
        data: &KinematicsData,
        q: &[f64],
        joint: Option<usize>,
        point: &Vector3<f64>,
        out: &mut Matrix6xX<f64>,
    ) {
        out.fill(0.0);
        let nqb = self.base.coordinate_count();
        self.base.jacobian_columns(&q[..nqb], point, |i, column| {
            out.column_mut(i).copy_from_slice(&column);
        });
        let moving = joint.map_or(0, |j| j + 1);
        self.chain.jacobian_columns_of(
            &data.joint_frames[..moving],
            point,
            out,
            self.base.input_count(),
        );
    }

    /// A configuration in the middle of every limited range (zero where unlimited).
    pub fn neutral_configuration(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.nq(),
            self.limits
                .position_lower
                .iter()
                .zip(self.limits.position_upper.iter())
                .map(|(&lo, &hi)| {
                    if lo.is_finite() && hi.is_finite() {
                        0.5 * (lo + hi)
                    } else {
                        0.0
                    }
                }),
        )
    }
}

/// Coordinates and inputs are addressed by name (scenario targets, limits, logs), so a moving
/// joint must not take a base name; joint names are already unique within the URDF.
#[cfg(feature = "urdf")]
fn check_joint_names(
    doc: &UrdfDocument,
    chain: &Chain,
    base: BaseKind,
) -> Result<(), KinematicsError> {
    for joint in &chain.joints {
        let what = if base.coordinate_names().contains(&joint.name.as_str()) {
            "coordinate"
        } else if base.input_names().contains(&joint.name.as_str()) {
            "input"
        } else {
            continue;
        };
        return Err(KinematicsError::ReservedJointName {
            path: doc.path.clone(),
            joint: joint.name.clone(),
            base,
            what,
            reserved: base
                .coordinate_names()
                .iter()
                .chain(base.input_names())
                .copied()
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    Ok(())
}

impl KinematicModel for Robot {
    fn name(&self) -> &str {
        &self.name
    }

    fn base_kind(&self) -> BaseKind {
        self.base
    }

    fn coordinate_names(&self) -> &[String] {
        &self.coordinates
    }

    fn input_names(&self) -> &[String] {
        &self.inputs
    }

    fn limits(&self) -> &Limits {
        &self.limits
    }

    fn new_data(&self) -> KinematicsData {
        KinematicsData::new(self.chain.joints.len(), self.inputs.len())
    }

    fn collision_shapes(&self) -> &[CollisionShape] {
        &self.collision
    }

    fn link_pose(&self, data: &KinematicsData, q: &[f64], link: usize) -> Option<Isometry3<f64>> {
        (link < self.chain.links.len()).then(|| Robot::link_pose(self, data, q, link))
    }

    fn link_point_jacobian(
        &self,
        data: &KinematicsData,
        q: &[f64],
        link: usize,
        point: &Vector3<f64>,
        out: &mut Matrix6xX<f64>,
    ) -> bool {
        let Some(chain_link) = self.chain.links.get(link) else {
            return false;
        };
        self.point_jacobian(data, q, chain_link.joint, point, out);
        true
    }

    fn link_on_platform(&self, link: usize) -> bool {
        self.chain
            .links
            .get(link)
            .is_some_and(|l| l.joint.is_none())
    }

    fn compute(&self, q: &[f64], data: &mut KinematicsData) -> Result<(), KinematicsError> {
        check_state(self, q, data)?;
        crate::model::check_len(
            self,
            "data (joint frames)",
            data.joint_frames.len(),
            self.chain.joints.len(),
        )?;
        let nqb = self.base.coordinate_count();
        let nvb = self.base.input_count();
        let (pose, joints) = q.split_at(nqb);
        data.base = self.base.placement(pose);
        data.tool = self
            .chain
            .forward(&data.base, joints, &mut data.joint_frames);
        let tool = data.tool.translation.vector;
        let jacobian = &mut data.jacobian;
        self.base.jacobian_columns(pose, &tool, |i, column| {
            jacobian.column_mut(i).copy_from_slice(&column);
        });
        self.chain
            .jacobian_columns(&data.joint_frames, &tool, jacobian, nvb);
        Ok(())
    }
}

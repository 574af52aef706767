//! The general robot model: a mobile base carrying a chain or tree of joints loaded from URDF.

use nalgebra::{DVector, Isometry3, Matrix6xX, Vector3};

use crate::model::{KinematicModel, KinematicsData, Limits};
use crate::{
    BaseKind, Chain, CollisionShape, DifferentialDrive, KinematicsError, LoadWarning,
    SelfCollision, ShapeSource, UnusedCollision,
};

mod limits;
#[cfg(feature = "urdf")]
mod load;
mod model_impl;

pub use limits::JointLimitUpdate;

/// Immutable robot model (`Send + Sync`): base kind, arm chain or tree, names and limits.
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
///     parents: Vec::new(), // serial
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
    /// What loading did without (skipped meshes).
    warnings: Vec<LoadWarning>,
    /// URDF collision shapes not used, with why (off the chain, replaced by the footprint).
    unused_collisions: Vec<UnusedCollision>,
    /// The wheels of a differential-drive base.
    drive: Option<DifferentialDrive>,
    /// Acceleration limits per input, when any is declared.
    acceleration: Option<Vec<f64>>,
    /// Jerk limits per input, when any is declared.
    jerk: Option<Vec<f64>>,
    /// Which pairs of its own links are checked for self-collision, when it is on.
    self_collision: Option<SelfCollision>,
    /// The names of `chain.links`, for frames by name.
    link_names: Vec<String>,
    /// The tip links, the tool first.
    tips: Vec<String>,
    /// The last moving joint before the tool.
    tip_joint: Option<usize>,
    /// Whether every joint carries the tool (a serial chain ending at the tool).
    tool_after_all: bool,
}

impl Robot {
    /// A robot from a chain (or tree) and a base kind, with the chain's joint limits and
    /// unlimited base.
    ///
    /// An empty [`Chain::parents`] is filled with the serial parents; an entry that does not
    /// name an earlier joint reads as the base link (see [`Chain::parent`]). Use
    /// [`Robot::try_new`] to have a hand-built tree checked instead.
    pub fn new(name: impl Into<String>, base: BaseKind, mut chain: Chain) -> Self {
        chain.parents = (0..chain.joints.len()).map(|i| chain.parent(i)).collect();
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
        let tip_joint = chain.tip_joint();
        let tool_after_all = chain.is_serial() && tip_joint == chain.joints.len().checked_sub(1);
        Robot {
            name: name.into(),
            base,
            link_names: chain.links.iter().map(|l| l.name.clone()).collect(),
            tips: vec![chain.tip_link.clone()],
            tip_joint,
            tool_after_all,
            chain,
            coordinates,
            inputs,
            limits,
            collision: Vec::new(),
            warnings: Vec::new(),
            unused_collisions: Vec::new(),
            drive: None,
            acceleration: None,
            jerk: None,
            self_collision: None,
        }
    }

    /// [`Robot::new`] for a chain built by hand, checked: [`Chain::parents`] empty (serial) or
    /// one entry per joint, each naming an earlier joint; every link after an existing joint;
    /// joint names unique. Fails with [`KinematicsError::InvalidTree`] naming the joint or link.
    pub fn try_new(
        name: impl Into<String>,
        base: BaseKind,
        chain: Chain,
    ) -> Result<Self, KinematicsError> {
        let name = name.into();
        let invalid = |message: String| KinematicsError::InvalidTree {
            robot: name.clone(),
            message,
        };
        let n = chain.joints.len();
        if !chain.parents.is_empty() && chain.parents.len() != n {
            return Err(invalid(format!(
                "`parents` has {} entries for {n} joints (leave it empty for a serial chain)",
                chain.parents.len()
            )));
        }
        for (i, parent) in chain.parents.iter().enumerate() {
            if let Some(p) = *parent
                && p >= i
            {
                return Err(invalid(format!(
                    "joint `{}` (index {i}) has parent {p}; a parent must come before its \
                     children",
                    chain.joints[i].name
                )));
            }
        }
        for link in &chain.links {
            if let Some(j) = link.joint
                && j >= n
            {
                return Err(invalid(format!(
                    "link `{}` is attached after joint {j}, but the chain has {n} joints",
                    link.name
                )));
            }
        }
        for (i, joint) in chain.joints.iter().enumerate() {
            if chain.joints[..i]
                .iter()
                .any(|other| other.name == joint.name)
            {
                return Err(invalid(format!(
                    "two joints are named `{}`; coordinates are addressed by name",
                    joint.name
                )));
            }
        }
        Ok(Robot::new(name, base, chain))
    }

    /// Gives a differential-drive (`Unicycle`) base its wheels; refused on other bases, which
    /// are not driven by two wheels on one axle.
    pub fn set_differential_drive(
        &mut self,
        drive: DifferentialDrive,
    ) -> Result<(), KinematicsError> {
        if self.base != BaseKind::Unicycle {
            return Err(KinematicsError::WheelsOnBase {
                context: format!("robot `{}`", self.name),
                base: self.base,
            });
        }
        self.drive = Some(drive);
        Ok(())
    }

    /// Collision shapes on the chain's links (URDF primitives and meshes, footprint, manifest
    /// capsules).
    pub fn collision_shapes(&self) -> &[CollisionShape] {
        &self.collision
    }

    /// Replaces the collision shapes (for a robot built by hand with [`Robot::new`]; each
    /// shape's `link` indexes [`Chain::links`]).
    pub fn set_collision_shapes(&mut self, shapes: Vec<CollisionShape>) {
        self.collision = shapes;
    }

    /// Turns self-collision on with `rules` (built from [`Robot::chain`]) or off (`None`);
    /// a manifest does it with its `[collision]` `self_collision`, `srdf`, `self_exclude`.
    pub fn set_self_collision(&mut self, rules: Option<SelfCollision>) {
        self.self_collision = rules;
    }

    /// What the robot was loaded without, said once: mesh collision shapes that could not be
    /// used (each names the URDF, the link and the file). Commands print them to standard
    /// error; empty for a robot built by hand.
    pub fn warnings(&self) -> &[LoadWarning] {
        &self.warnings
    }

    /// The URDF links whose `<collision>` shapes the robot does not use, with why: links off
    /// the chain (a gripper's fingers, wheels: their joints are not the model's) and shapes the
    /// manifest's footprint replaces. `nullspace check` lists them.
    pub fn unused_collisions(&self) -> &[UnusedCollision] {
        &self.unused_collisions
    }

    /// The platform footprint declared in the manifest, if any.
    pub fn footprint(&self) -> Option<&CollisionShape> {
        self.collision
            .iter()
            .find(|s| s.source == ShapeSource::Footprint)
    }

    /// The arm chain (or tree); its `parents` are always filled, one per joint.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The tip links of the tree, the tool link first.
    pub fn tip_links(&self) -> &[String] {
        &self.tips
    }

    /// World pose of chain link `link` (an index into `chain().links`) at coordinates `q`,
    /// from kinematics `data` already computed at `q`; the base pose for an index past the
    /// links or a `q` of another model.
    pub fn link_pose(&self, data: &KinematicsData, q: &[f64], link: usize) -> Isometry3<f64> {
        let Some(link) = self.chain.links.get(link) else {
            return data.base;
        };
        match link.joint {
            None => data.base * link.offset,
            Some(j) => {
                let index = self.base.coordinate_count() + j;
                match (
                    data.joint_frames.get(j),
                    self.chain.joints.get(j),
                    q.get(index),
                ) {
                    (Some(frame), Some(joint), Some(&qj)) => frame * joint.motion(qj) * link.offset,
                    _ => data.base * link.offset,
                }
            }
        }
    }

    /// Writes the 6 x nv Jacobian of a world point `point` rigidly attached after moving joint
    /// `joint` (`None`: attached to the base link) into `out`: base columns, then the columns of
    /// `joint` and its ancestors; other joints do not move the point and their columns are
    /// zero. Nothing is written into an `out` that is not 6 x nv or for a `q` of another length.
    pub fn point_jacobian(
        &self,
        data: &KinematicsData,
        q: &[f64],
        joint: Option<usize>,
        point: &Vector3<f64>,
        out: &mut Matrix6xX<f64>,
    ) {
        if out.ncols() != self.inputs.len() || q.len() != self.coordinates.len() {
            return;
        }
        out.fill(0.0);
        let nqb = self.base.coordinate_count();
        self.base.jacobian_columns(&q[..nqb], point, |i, column| {
            out.column_mut(i).copy_from_slice(&column);
        });
        self.chain.ancestor_columns(
            &data.joint_frames,
            joint,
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

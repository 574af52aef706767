//! Serial kinematic chains: moving joints with their fixed origins, and the tool offset.

use nalgebra::{Isometry3, Matrix6xX, Translation3, Unit, UnitQuaternion, Vector3};

/// How a joint moves along its axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (URDF `revolute`, or `continuous` without position limits).
    Revolute,
    /// Translation along the axis (URDF `prismatic`).
    Prismatic,
}

/// One moving joint of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name (the URDF joint name).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Pose of this joint's frame in the previous moving joint's child frame (or in the base
    /// link frame for the first joint); fixed joints in between are folded in.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower position limit (`-inf` when unlimited).
    pub lower: f64,
    /// Upper position limit (`+inf` when unlimited).
    pub upper: f64,
    /// Largest absolute velocity (`+inf` when unlimited).
    pub max_velocity: f64,
}

impl Joint {
    /// The joint's own motion at position `q`.
    #[inline]
    pub fn motion(&self, q: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Revolute => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&self.axis, q),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(self.axis.into_inner() * q),
                UnitQuaternion::identity(),
            ),
        }
    }
}

/// Where a link of the chain sits: rigidly after a moving joint, or on the base link.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainLink {
    /// Link name (URDF).
    pub name: String,
    /// The last moving joint before the link (`None`: the link moves with the base link).
    pub joint: Option<usize>,
    /// Pose of the link frame in that joint's child frame (or in the base link frame).
    pub offset: Isometry3<f64>,
}

/// A serial chain from a base link to a tip link.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Moving joints, from the base outwards.
    pub joints: Vec<Joint>,
    /// Every link on the chain, base link first, with where it is attached (for collision
    /// geometry); may be empty for chains built by hand.
    pub links: Vec<ChainLink>,
    /// Pose of the tip link in the last moving joint's child frame (base link frame if none).
    pub tip: Isometry3<f64>,
    /// Name of the base link.
    pub base_link: String,
    /// Name of the tip link.
    pub tip_link: String,
}

impl Chain {
    /// Forward kinematics from a world placement of the base link.
    ///
    /// Writes each joint's frame into `frames` and returns the tool pose. `q` holds the joint
    /// positions only.
    #[inline]
    pub fn forward(
        &self,
        root: &Isometry3<f64>,
        q: &[f64],
        frames: &mut [Isometry3<f64>],
    ) -> Isometry3<f64> {
        let mut placement = *root;
        for ((joint, &qi), frame) in self.joints.iter().zip(q).zip(frames.iter_mut()) {
            placement *= joint.origin;
            *frame = placement;
            placement *= joint.motion(qi);
        }
        placement * self.tip
    }

    /// Writes the joint columns of the tool Jacobian, starting at column `first`.
    ///
    /// Revolute: `[a x (p_tool - p_joint); a]`; prismatic: `[a; 0]`, with world axes `a`.
    #[inline]
    pub fn jacobian_columns(
        &self,
        frames: &[Isometry3<f64>],
        tool: &Vector3<f64>,
        jacobian: &mut Matrix6xX<f64>,
        first: usize,
    ) {
        self.jacobian_columns_of(frames, tool, jacobian, first);
    }

    /// Writes the columns of the first `frames.len()` joints for a world point `point`, starting
    /// at column `first` (the Jacobian of a point carried by the link after the last of them).
    #[inline]
    pub fn jacobian_columns_of(
        &self,
        frames: &[Isometry3<f64>],
        point: &Vector3<f64>,
        jacobian: &mut Matrix6xX<f64>,
        first: usize,
    ) {
        for (i, (joint, frame)) in self.joints.iter().zip(frames).enumerate() {
            let axis = frame.rotation * joint.axis.into_inner();
            let mut column = jacobian.column_mut(first + i);
            match joint.kind {
                JointKind::Revolute => {
                    let linear = axis.cross(&(point - frame.translation.vector));
                    column.fixed_rows_mut::<3>(0).copy_from(&linear);
                    column.fixed_rows_mut::<3>(3).copy_from(&axis);
                }
                JointKind::Prismatic => {
                    column.fixed_rows_mut::<3>(0).copy_from(&axis);
                    column.fixed_rows_mut::<3>(3).fill(0.0);
                }
            }
        }
    }
}

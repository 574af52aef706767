//! [`Robot`] as a [`KinematicModel`]: one forward pass over the tree, ancestor columns only.

use nalgebra::{Isometry3, Matrix6xX, Vector3};

use super::Robot;
use crate::model::{KinematicModel, KinematicsData, Limits, check_len, check_state};
use crate::{BaseKind, CollisionShape, DifferentialDrive, KinematicsError, SelfCollision};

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

    fn differential_drive(&self) -> Option<&DifferentialDrive> {
        self.drive.as_ref()
    }

    fn acceleration_limits(&self) -> Option<&[f64]> {
        self.acceleration.as_deref()
    }

    fn jerk_limits(&self) -> Option<&[f64]> {
        self.jerk.as_deref()
    }

    fn self_collision(&self) -> Option<&SelfCollision> {
        self.self_collision.as_ref()
    }

    fn link_names(&self) -> &[String] {
        &self.link_names
    }

    fn link_pose(&self, data: &KinematicsData, q: &[f64], link: usize) -> Option<Isometry3<f64>> {
        (link < self.chain.links.len() && q.len() == self.coordinates.len())
            .then(|| Robot::link_pose(self, data, q, link))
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
        if out.ncols() != self.inputs.len() || q.len() != self.coordinates.len() {
            return false;
        }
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
        check_len(
            self,
            "data (joint frames)",
            data.joint_frames.len(),
            self.chain.joints.len(),
        )?;
        let nqb = self.base.coordinate_count();
        let nvb = self.base.input_count();
        let (pose, joints) = q.split_at(nqb);
        data.base = self.base.placement(pose);
        data.tool =
            self.chain
                .forward_to(&data.base, joints, &mut data.joint_frames, self.tip_joint);
        let tool = data.tool.translation.vector;
        let jacobian = &mut data.jacobian;
        self.base.jacobian_columns(pose, &tool, |i, column| {
            jacobian.column_mut(i).copy_from_slice(&column);
        });
        if self.tool_after_all {
            self.chain
                .jacobian_columns(&data.joint_frames, &tool, jacobian, nvb);
        } else {
            jacobian.columns_mut(nvb, self.chain.joints.len()).fill(0.0);
            self.chain
                .ancestor_columns(&data.joint_frames, self.tip_joint, &tool, jacobian, nvb);
        }
        Ok(())
    }
}

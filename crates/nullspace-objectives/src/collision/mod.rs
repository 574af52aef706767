//! Robot bodies and obstacles, and the distance queries between them (parry3d-f64), split as
//! Pinocchio splits kinematics: an immutable, shareable [`CollisionModel`] (what the bodies and
//! obstacles are) and per-controller [`CollisionData`] (the proximities of one step).
//!
//! The robot's collision shapes come from its model ([`KinematicModel::collision_shapes`]:
//! URDF `<collision>` primitives and meshes (as convex hulls), the manifest's footprint and
//! capsules); obstacles come from
//! the scenario. This module is the one place that converts between nalgebra and parry's glam
//! types.
//!
//! [`KinematicModel::collision_shapes`]: nullspace_kinematics::KinematicModel::collision_shapes

mod certified;
mod config;
mod data;
mod hull;
mod model;
mod obb;
mod pairs;
mod self_pairs;
mod srdf;
mod witness;

pub use config::ObstacleConfig;
pub use data::{CollisionData, CollisionView, SelfClearance};
pub use hull::{HullInfo, THICKENING};
pub use model::{Body, CollisionModel};
pub use pairs::PairDistance;
pub use self_pairs::{SelfPair, SelfPairs, SelfProximity};
pub use srdf::{ALWAYS_SHARE, DisableReason, GeneratedPair, GeneratedSrdf, generate_srdf};
pub use witness::WitnessScratch;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use nullspace_kinematics::MeshPoints;
use parry3d_f64::math::{Pose, Vector};

use crate::ObjectiveError;

/// The shape of an obstacle.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A box with full side lengths `size`.
    Box {
        /// Side lengths (m).
        size: Vector3<f64>,
    },
    /// A cylinder along its local z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Height (m).
        height: f64,
    },
    /// The convex hull of a mesh's points (in the obstacle's frame, already scaled), built as a
    /// robot mesh's is ([`HullInfo`]: capped by [`MeshPoints::max_hull_vertices`], flat meshes
    /// thickened).
    Mesh(MeshPoints),
}

/// A static obstacle: a shape at a world pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Name used in logs.
    pub name: String,
    /// Its shape.
    pub shape: ObstacleShape,
    /// World pose of the shape's centre.
    pub pose: Isometry3<f64>,
}

impl Obstacle {
    /// A vertical cylinder standing on the floor at `(x, y)`.
    pub fn vertical_cylinder(
        name: impl Into<String>,
        x: f64,
        y: f64,
        radius: f64,
        height: f64,
    ) -> Self {
        Obstacle {
            name: name.into(),
            shape: ObstacleShape::Cylinder { radius, height },
            pose: Isometry3::translation(x, y, height / 2.0),
        }
    }

    /// Checks the obstacle as [`CollisionModel::new`] does (finite pose, positive sizes) and,
    /// for a mesh, builds its collision hull and returns what it took.
    pub fn check(&self) -> Result<Option<HullInfo>, ObjectiveError> {
        self.validate()?;
        match &self.shape {
            ObstacleShape::Mesh(mesh) => hull::mesh_hull(mesh)
                .map(|(_, info)| Some(info))
                .ok_or_else(|| ObjectiveError::InvalidObstacleMesh {
                    obstacle: self.name.clone(),
                    path: mesh.path().to_path_buf(),
                }),
            _ => Ok(None),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ObjectiveError> {
        let invalid = |field: &str, value: f64| ObjectiveError::InvalidObstacle {
            obstacle: self.name.clone(),
            field: field.to_string(),
            value,
        };
        let pose = self
            .pose
            .translation
            .vector
            .iter()
            .chain(self.pose.rotation.coords.iter());
        if let Some(&value) = pose.clone().find(|x| !x.is_finite()) {
            return Err(invalid("pose", value));
        }
        let sizes: &[(&str, f64)] = match &self.shape {
            ObstacleShape::Sphere { radius } => &[("radius", *radius)],
            ObstacleShape::Box { size } => &[("size", size.x), ("size", size.y), ("size", size.z)],
            ObstacleShape::Cylinder { radius, height } => {
                &[("radius", *radius), ("height", *height)]
            }
            ObstacleShape::Mesh(mesh) => {
                if let Some(p) = mesh
                    .points()
                    .iter()
                    .flat_map(|p| p.iter())
                    .find(|x| !x.is_finite())
                {
                    return Err(invalid("mesh point", *p));
                }
                &[]
            }
        };
        match sizes.iter().find(|(_, v)| !(*v > 0.0 && v.is_finite())) {
            Some(&(field, value)) => Err(invalid(field, value)),
            None => Ok(()),
        }
    }
}

/// The closest approach between one robot body and one obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proximity {
    /// Index of the robot body ([`CollisionModel::bodies`]).
    pub body: usize,
    /// Index of the obstacle.
    pub obstacle: usize,
    /// Signed distance (negative when they overlap), m.
    pub distance: f64,
    /// Closest point on the robot body, world.
    pub robot_point: Vector3<f64>,
    /// Closest point on the obstacle, world.
    pub obstacle_point: Vector3<f64>,
    /// Unit normal from the robot body towards the obstacle, world.
    pub normal: Vector3<f64>,
}

/// Parry's cylinders and capsules run along y; URDF's along z.
fn z_to_y() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2)
}

fn to_pose(isometry: &Isometry3<f64>) -> Pose {
    Pose::from(*isometry)
}

fn to_vector(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

//! Collision primitives of the links of a chain, from the URDF's `<collision>` elements.

use nalgebra::Vector3;

use super::{UrdfDocument, pose};
use crate::{Chain, CollisionShape, KinematicsError, Primitive, ShapeSource};

impl UrdfDocument {
    /// The `<collision>` primitives (box, cylinder, sphere, capsule) of every link of `chain`.
    /// Meshes are skipped: declare capsules in the manifest for links that only have meshes.
    pub fn collision_shapes(&self, chain: &Chain) -> Result<Vec<CollisionShape>, KinematicsError> {
        let mut shapes = Vec::new();
        for (index, chain_link) in chain.links.iter().enumerate() {
            let Some(link) = self.robot.links.iter().find(|l| l.name == chain_link.name) else {
                continue;
            };
            for collision in &link.collision {
                let context = format!("{}: link `{}` <collision>", self.path.display(), link.name);
                let origin = pose(&context, &collision.origin)?;
                let positive = |field: &str, value: f64| {
                    if value > 0.0 && value.is_finite() {
                        Ok(value)
                    } else {
                        Err(KinematicsError::InvalidValue {
                            context: context.clone(),
                            field: field.into(),
                            value,
                            expected: "a positive, finite size",
                        })
                    }
                };
                let primitive = match &collision.geometry {
                    urdf_rs::Geometry::Box { size } => Primitive::Box {
                        size: Vector3::new(
                            positive("box size", size[0])?,
                            positive("box size", size[1])?,
                            positive("box size", size[2])?,
                        ),
                    },
                    urdf_rs::Geometry::Cylinder { radius, length } => Primitive::Cylinder {
                        radius: positive("cylinder radius", *radius)?,
                        length: positive("cylinder length", *length)?,
                    },
                    urdf_rs::Geometry::Capsule { radius, length } => Primitive::Capsule {
                        radius: positive("capsule radius", *radius)?,
                        length: positive("capsule length", *length)?,
                    },
                    urdf_rs::Geometry::Sphere { radius } => Primitive::Sphere {
                        radius: positive("sphere radius", *radius)?,
                    },
                    urdf_rs::Geometry::Mesh { .. } => continue,
                };
                shapes.push(CollisionShape {
                    link: index,
                    origin,
                    primitive,
                    source: ShapeSource::Urdf,
                });
            }
        }
        Ok(shapes)
    }
}

//! Collision shapes of the links of a chain, from the URDF's `<collision>` elements.

use std::path::Path;

use nalgebra::Vector3;

use super::{MeshOptions, UrdfDocument, pose};
use crate::{
    Chain, CollisionShape, KinematicsError, LoadWarning, MeshIssue, MeshPoints, Primitive,
    ShapeSource, UnusedCollision, UnusedReason,
};

/// The collision shapes of a chain's links, and the meshes that could not be used.
#[derive(Debug, Clone, Default)]
pub struct CollisionGeometry {
    /// The shapes, in link order.
    pub shapes: Vec<CollisionShape>,
    /// One per mesh skipped (missing, unreadable, corrupt, empty); empty with
    /// [`MeshOptions::strict`], which makes each an error instead.
    pub warnings: Vec<LoadWarning>,
    /// The links with `<collision>` elements that are not on the chain, with why.
    pub unused: Vec<UnusedCollision>,
}

impl UrdfDocument {
    /// The `<collision>` shapes of every link of `chain`: boxes, cylinders, spheres, capsules
    /// and meshes (their scaled vertices, found and read as `options` say).
    ///
    /// A mesh that cannot be used is a warning of the result, or with `options.strict` an
    /// error ([`KinematicsError::Mesh`]) naming the URDF, the link and the file.
    pub fn collision_shapes(
        &self,
        chain: &Chain,
        options: &MeshOptions,
    ) -> Result<CollisionGeometry, KinematicsError> {
        let mut shapes = Vec::new();
        let mut warnings = Vec::new();
        let urdf_dir = self.path.parent().unwrap_or_else(|| Path::new("."));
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
                    urdf_rs::Geometry::Mesh { filename, scale } => {
                        let scale = scale.as_ref().map_or([1.0; 3], |s| **s);
                        let issue = |field: &'static str, problem| {
                            Box::new(MeshIssue {
                                urdf: self.path.clone(),
                                link: link.name.clone(),
                                field,
                                filename: filename.clone(),
                                problem,
                            })
                        };
                        let points = options
                            .resolve(filename, urdf_dir)
                            .map_err(|problem| issue("filename", problem))
                            .and_then(|path| {
                                MeshPoints::read(&path, scale).map_err(|problem| {
                                    let field = match problem {
                                        crate::MeshProblem::InvalidScale { .. } => "scale",
                                        _ => "filename",
                                    };
                                    issue(field, problem)
                                })
                            });
                        match points {
                            Ok(points) => Primitive::Mesh(
                                points.with_max_hull_vertices(options.max_hull_vertices),
                            ),
                            Err(issue) if options.strict => {
                                return Err(KinematicsError::Mesh(issue));
                            }
                            Err(issue) => {
                                warnings.push(LoadWarning::MeshSkipped(issue));
                                continue;
                            }
                        }
                    }
                };
                shapes.push(CollisionShape {
                    link: index,
                    origin,
                    primitive,
                    source: ShapeSource::Urdf,
                });
            }
        }
        let unused = self
            .robot
            .links
            .iter()
            .filter(|l| !l.collision.is_empty() && !chain.links.iter().any(|c| c.name == l.name))
            .map(|l| UnusedCollision {
                link: l.name.clone(),
                shapes: l.collision.len(),
                reason: UnusedReason::OffChain {
                    joint: self
                        .robot
                        .joints
                        .iter()
                        .find(|j| j.child.link == l.name)
                        .map(|j| j.name.clone()),
                },
            })
            .collect();
        Ok(CollisionGeometry {
            shapes,
            warnings,
            unused,
        })
    }
}

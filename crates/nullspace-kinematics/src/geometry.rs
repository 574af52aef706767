//! Collision geometry carried by a robot model: primitives attached to chain links.
//!
//! Kinematics only describes the shapes; distance queries live in `nullspace-objectives`.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// A collision primitive in URDF's conventions: cylinders and capsules along the local z axis,
/// centred on the origin; boxes given by full side lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// Box with side lengths `size`.
    Box {
        /// Side lengths (m).
        size: Vector3<f64>,
    },
    /// Cylinder along z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z (m).
        length: f64,
    },
    /// Sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// Capsule along z: a segment of `length` swept by a ball of `radius`.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the core segment (m).
        length: f64,
    },
}

/// Where a collision shape comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShapeSource {
    /// A `<collision>` element of the URDF.
    Urdf,
    /// The manifest's platform footprint.
    Footprint,
    /// A capsule declared in the manifest.
    ManifestCapsule,
}

/// One collision shape attached to a chain link.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionShape {
    /// Index into [`Chain::links`](crate::Chain::links).
    pub link: usize,
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The primitive.
    pub primitive: Primitive,
    /// Where it was declared.
    pub source: ShapeSource,
}

impl CollisionShape {
    /// A capsule between two points of a link frame.
    pub fn capsule_between(link: usize, from: Vector3<f64>, to: Vector3<f64>, radius: f64) -> Self {
        let axis = to - from;
        let rotation =
            UnitQuaternion::rotation_between(&Vector3::z(), &axis).unwrap_or_else(|| {
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
            });
        CollisionShape {
            link,
            origin: Isometry3::from_parts(Translation3::from((from + to) * 0.5), rotation),
            primitive: Primitive::Capsule {
                radius,
                length: axis.norm(),
            },
            source: ShapeSource::ManifestCapsule,
        }
    }
}

//! Collision geometry carried by a robot model: primitives attached to chain links.
//!
//! Kinematics only describes the shapes; distance queries live in `nullspace-objectives`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The farthest any collision geometry may reach (m): a scaled mesh vertex from its frame, a
/// primitive, obstacle or footprint from the world or link origin (its offset plus its size).
/// Beyond it a value is a mistake (or overflowed), and the distance queries, which square
/// coordinates, lose their precision or panic (parry's EPA past about 1e154).
pub const MAX_GEOMETRY_EXTENT: f64 = 1e6;

/// A collision primitive in URDF's conventions: cylinders and capsules along the local z axis,
/// centred on the origin; boxes given by full side lengths; meshes as the scaled vertices of
/// their file, which the collision layer (`nullspace-objectives`) turns into a convex hull.
#[derive(Debug, Clone, PartialEq)]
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
    /// A mesh file's vertices, scaled, in the shape's frame: the collision layer uses their
    /// convex hull.
    Mesh(MeshPoints),
}

/// The vertices of a collision mesh (scaled, duplicates removed, in the frame of the
/// `<collision>` origin), the file they came from and how far its hull may be simplified.
///
/// Cheap to clone (the points are shared).
///
/// ```
/// use nalgebra::Point3;
/// use nullspace_kinematics::MeshPoints;
/// let corners: Vec<Point3<f64>> = (0..8)
///     .map(|i| Point3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
///     .collect();
/// let mesh = MeshPoints::new(corners, "cube.stl");
/// assert_eq!(mesh.points().len(), 8);
/// assert_eq!(mesh.extents(), nalgebra::Vector3::new(1.0, 1.0, 1.0));
/// ```
#[derive(Clone, PartialEq)]
pub struct MeshPoints {
    points: Arc<[Point3<f64>]>,
    path: PathBuf,
    max_hull_vertices: Option<usize>,
}

impl MeshPoints {
    /// Points read from the file at `path` (any order, duplicates allowed).
    pub fn new(points: Vec<Point3<f64>>, path: impl Into<PathBuf>) -> Self {
        MeshPoints {
            points: points.into(),
            path: path.into(),
            max_hull_vertices: None,
        }
    }

    /// Caps the vertices of the convex hull built from these points (`None`: the exact hull);
    /// see [`MeshPoints::max_hull_vertices`].
    pub fn with_max_hull_vertices(mut self, max: Option<usize>) -> Self {
        self.max_hull_vertices = max;
        self
    }

    /// The points (m, in the shape's frame).
    pub fn points(&self) -> &[Point3<f64>] {
        &self.points
    }

    /// The mesh file they were read from, as resolved on disk.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The most vertices the collision hull may keep (the manifest's
    /// `collision.max_hull_vertices`); a hull with more is simplified to a hull of that many of
    /// its vertices, dilated by the largest distance of a dropped vertex so that it still
    /// contains the mesh. `None`: the exact hull.
    pub fn max_hull_vertices(&self) -> Option<usize> {
        self.max_hull_vertices
    }

    /// The side lengths of the axis-aligned box around the points (zero without points).
    pub fn extents(&self) -> Vector3<f64> {
        let Some(first) = self.points.first() else {
            return Vector3::zeros();
        };
        let (lo, hi) = self
            .points
            .iter()
            .fold((first.coords, first.coords), |(lo, hi), p| {
                (lo.inf(&p.coords), hi.sup(&p.coords))
            });
        hi - lo
    }
}

impl std::fmt::Debug for MeshPoints {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshPoints")
            .field("points", &self.points.len())
            .field("path", &self.path)
            .field("max_hull_vertices", &self.max_hull_vertices)
            .finish()
    }
}

/// A URDF link's `<collision>` shapes the robot does not use, and why
/// ([`Robot::unused_collisions`](crate::Robot::unused_collisions), listed by `nullspace check`).
#[derive(Debug, Clone, PartialEq)]
pub struct UnusedCollision {
    /// The link, as the URDF names it.
    pub link: String,
    /// How many `<collision>` elements it has.
    pub shapes: usize,
    /// Why they are not used.
    pub reason: UnusedReason,
}

/// Why a link's collision shapes are not used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum UnusedReason {
    /// The link is not on the robot's chain: the joint named moves it (a gripper finger, a
    /// wheel) and is not a joint of the model, so where the link is cannot be known.
    OffChain {
        /// The URDF joint whose child the link is (`None` for a link no joint reaches).
        joint: Option<String>,
    },
    /// The manifest's `[collision] footprint` covers the shape's centre on the platform, and
    /// replaces it.
    ReplacedByFootprint,
}

impl std::fmt::Display for UnusedReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UnusedReason::OffChain { joint: Some(joint) } => write!(
                f,
                "off the chain: joint `{joint}` is not a joint of the model, so the link's pose is unknown"
            ),
            UnusedReason::OffChain { joint: None } => {
                write!(f, "off the chain: no joint of the URDF reaches it")
            }
            UnusedReason::ReplacedByFootprint => {
                write!(f, "replaced by the manifest's footprint, which covers it")
            }
        }
    }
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

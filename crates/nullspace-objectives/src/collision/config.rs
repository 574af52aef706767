//! Obstacles as data: what a scenario's `[[obstacles]]` entry says.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use nullspace_kinematics::MeshPoints;
use serde::Deserialize;

use crate::config::one;
use crate::{Obstacle, ObstacleShape};

/// One `[[obstacles]]` entry of a scenario: a static obstacle as written (a `kind` and its
/// sizes), which [`ObstacleConfig::obstacle`] turns into an [`Obstacle`]. A `mesh` entry names
/// a file, which the caller reads (this crate reads no files): the scenario crate resolves it
/// against the scenario's folder.
///
/// ```
/// use nullspace_objectives::ObstacleConfig;
/// let config: ObstacleConfig =
///     toml::from_str("kind = \"cylinder\"\nposition = [1.0, 0.5]\nradius = 0.2").unwrap();
/// let no_mesh = |_: &std::path::Path, _: [f64; 3]| -> Result<_, ()> { unreachable!() };
/// let obstacle = config.obstacle(0, no_mesh).unwrap();
/// assert_eq!(obstacle.name, "obstacle 0");
/// assert_eq!(obstacle.pose.translation.z, 0.5); // a 1 m cylinder standing on the floor
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ObstacleConfig {
    /// A vertical cylinder standing on the floor.
    Cylinder {
        /// Name (default `obstacle N`).
        name: Option<String>,
        /// Axis position `(x, y)` on the floor (m).
        position: [f64; 2],
        /// Radius (m).
        radius: f64,
        /// Height (m).
        #[serde(default = "one")]
        height: f64,
    },
    /// A sphere.
    Sphere {
        /// Name.
        name: Option<String>,
        /// Centre (m).
        center: [f64; 3],
        /// Radius (m).
        radius: f64,
    },
    /// A box.
    Box {
        /// Name.
        name: Option<String>,
        /// Centre (m).
        center: [f64; 3],
        /// Side lengths (m).
        size: [f64; 3],
        /// Orientation roll, pitch, yaw (rad).
        #[serde(default)]
        rpy: [f64; 3],
    },
    /// The convex hull of a mesh file's vertices (STL, OBJ or DAE).
    Mesh {
        /// Name.
        name: Option<String>,
        /// The mesh file, relative to the scenario's folder.
        file: PathBuf,
        /// Scale of the mesh along its x, y, z axes (`[1, 1, 1]`).
        #[serde(default = "unit_scale")]
        scale: [f64; 3],
        /// Where the mesh's origin goes (m).
        center: [f64; 3],
        /// Orientation roll, pitch, yaw (rad).
        #[serde(default)]
        rpy: [f64; 3],
    },
}

fn unit_scale() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}

fn pose(center: &[f64; 3], rpy: &[f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(center[0], center[1], center[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

impl ObstacleConfig {
    /// The mesh file (as written) and scale of a `mesh` entry; `None` for the other kinds.
    pub fn mesh_file(&self) -> Option<(&Path, [f64; 3])> {
        match self {
            ObstacleConfig::Mesh { file, scale, .. } => Some((file.as_path(), *scale)),
            _ => None,
        }
    }

    /// The obstacle; `index` names it (`obstacle N`) when the entry has no name. For a `mesh`
    /// entry, `read_mesh` reads the file with its scale (called with the path as written, so
    /// the caller resolves it) and its error is returned; the other kinds never call it.
    pub fn obstacle<E>(
        &self,
        index: usize,
        read_mesh: impl FnOnce(&Path, [f64; 3]) -> Result<MeshPoints, E>,
    ) -> Result<Obstacle, E> {
        let default_name = || format!("obstacle {index}");
        Ok(match self {
            ObstacleConfig::Cylinder {
                name,
                position,
                radius,
                height,
            } => Obstacle::vertical_cylinder(
                name.clone().unwrap_or_else(default_name),
                position[0],
                position[1],
                *radius,
                *height,
            ),
            ObstacleConfig::Sphere {
                name,
                center,
                radius,
            } => Obstacle {
                name: name.clone().unwrap_or_else(default_name),
                shape: ObstacleShape::Sphere { radius: *radius },
                pose: Isometry3::translation(center[0], center[1], center[2]),
            },
            ObstacleConfig::Box {
                name,
                center,
                size,
                rpy,
            } => Obstacle {
                name: name.clone().unwrap_or_else(default_name),
                shape: ObstacleShape::Box {
                    size: Vector3::from(*size),
                },
                pose: pose(center, rpy),
            },
            ObstacleConfig::Mesh {
                name,
                file,
                scale,
                center,
                rpy,
            } => Obstacle {
                name: name.clone().unwrap_or_else(default_name),
                shape: ObstacleShape::Mesh(read_mesh(file, *scale)?),
                pose: pose(center, rpy),
            },
        })
    }
}

//! Mesh collision shapes: finding a URDF's mesh files and reading their vertices (mesh-loader:
//! STL binary and ASCII, Wavefront OBJ, COLLADA).
//!
//! Kinematics only carries the scaled vertices ([`MeshPoints`]); the collision layer builds
//! their convex hull.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use nalgebra::Point3;

use super::xml_depth::first_too_deep;
use crate::{MAX_GEOMETRY_EXTENT, MAX_XML_DEPTH, MeshPoints, MeshProblem};

/// The text of an XML file as UTF-8 for the depth guard: UTF-16 (which mesh-loader reads, by
/// its byte-order mark) decoded, anything else as it is.
fn utf8_of(bytes: &[u8]) -> std::borrow::Cow<'_, [u8]> {
    let units = |big: bool| {
        bytes[2..].chunks_exact(2).map(move |c| {
            if big {
                u16::from_be_bytes([c[0], c[1]])
            } else {
                u16::from_le_bytes([c[0], c[1]])
            }
        })
    };
    let decoded = match bytes.get(..2) {
        Some([0xFE, 0xFF]) => char::decode_utf16(units(true)),
        Some([0xFF, 0xFE]) => char::decode_utf16(units(false)),
        _ => return bytes.into(),
    };
    let text: String = decoded
        .map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER))
        .collect();
    text.into_bytes().into()
}

/// The first `count`, `stride` or `offset` attribute of a COLLADA text larger than the text
/// itself: every element it counts takes at least a byte, and mesh-loader allocates for the
/// count it reads (a `count="2800000000"` asked for 33.6 GB).
fn oversized_count(text: &[u8]) -> Option<(&'static str, u64)> {
    for name in ["count", "stride", "offset"] {
        let pattern = format!("{name}=\"");
        let mut at = 0;
        while let Some(found) = find(&text[at..], pattern.as_bytes()) {
            let start = at + found + pattern.len();
            // Only whole attribute names: `vcount=` and `count=` differ.
            let whole = at + found == 0 || !text[at + found - 1].is_ascii_alphanumeric();
            let digits = text[start..]
                .iter()
                .take_while(|c| c.is_ascii_digit())
                .count();
            let value = std::str::from_utf8(&text[start..start + digits])
                .ok()
                .and_then(|d| d.parse::<u64>().ok())
                .unwrap_or(u64::MAX);
            if whole && digits > 0 && value > text.len() as u64 {
                return Some((name, value));
            }
            at = start;
        }
    }
    None
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// The bytes of an STL file as mesh-loader must see them, told binary from ASCII as coal,
/// assimp and MuJoCo tell them: binary when the size is the one its triangle count gives
/// (84 + 50 per triangle), even if the free-text header starts with `solid`; ASCII when the
/// text starts with `solid`; otherwise a binary file whose count disagrees with its size.
fn stl_for_the_loader(bytes: &[u8]) -> Result<std::borrow::Cow<'_, [u8]>, String> {
    let count = bytes
        .get(80..84)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as u64);
    let binary = count.is_some_and(|n| 84 + 50 * n == bytes.len() as u64);
    let starts_solid = bytes.trim_ascii_start().starts_with(b"solid");
    if binary && starts_solid {
        // mesh-loader reads any file starting `solid` as ASCII: blank the header it ignores.
        let mut copy = bytes.to_vec();
        copy[..80].fill(b' ');
        return Ok(copy.into());
    }
    // A `solid` header on a file whose size disagrees with its count is ASCII only if it is text.
    if binary || (starts_solid && bytes.is_ascii()) {
        return Ok(bytes.into());
    }
    match count {
        Some(n) => Err(format!(
            "a binary STL whose header counts {n} triangles, which take 84 + 50 x {n} = {} \
             bytes, but the file has {} bytes (truncated, or not an STL)",
            84 + 50 * n,
            bytes.len()
        )),
        None => Err(format!(
            "{} bytes: too short for a binary STL (at least 84) and not ASCII (`solid ...`)",
            bytes.len()
        )),
    }
}

/// Where mesh files are looked for, and what to do when one cannot be used.
///
/// ```
/// use nullspace_kinematics::MeshOptions;
/// let options = MeshOptions {
///     search_paths: vec!["/opt/ros/share".into()],
///     ..MeshOptions::default()
/// };
/// let tried = options.resolve("package://tiago_description/meshes/arm.stl", "/robots".as_ref());
/// assert!(tried.is_err()); // no such file here
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MeshOptions {
    /// Folders searched, in order: for `package://PKG/FILE` each folder's `PKG/FILE` (or
    /// `FILE` in a folder itself named `PKG`); for a relative name, after the URDF's folder,
    /// each folder's `FILE`.
    pub search_paths: Vec<PathBuf>,
    /// A mesh that cannot be used is an error ([`KinematicsError::Mesh`](crate::KinematicsError::Mesh)),
    /// not a [`LoadWarning`](crate::LoadWarning).
    pub strict: bool,
    /// Caps the vertices of each mesh's collision hull ([`MeshPoints::max_hull_vertices`]);
    /// [`DEFAULT_MAX_HULL_VERTICES`] by default, `None` for exact hulls.
    pub max_hull_vertices: Option<usize>,
}

/// The cap on a mesh's collision hull unless a robot says otherwise: a hull of more vertices
/// is simplified to this many and dilated so that it still contains the mesh (`nullspace
/// check` prints by how much). Real robots' hulls of 300-1,200 vertices cost most of a
/// self-collision step; at 64 a hull keeps within millimetres of its mesh (docs/robot-manifest.md).
pub const DEFAULT_MAX_HULL_VERTICES: usize = 64;

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            search_paths: Vec::new(),
            strict: false,
            max_hull_vertices: Some(DEFAULT_MAX_HULL_VERTICES),
        }
    }
}

impl MeshOptions {
    /// The folders of the `ROS_PACKAGE_PATH` environment variable (colon-separated, empty
    /// entries dropped), the ROS convention for where packages live. This is the one place
    /// the library reads the environment.
    pub fn ros_package_path() -> Vec<PathBuf> {
        std::env::var_os("ROS_PACKAGE_PATH")
            .map(|value| {
                std::env::split_paths(&value)
                    .filter(|p| !p.as_os_str().is_empty())
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Not strict, no cap, searching `ROS_PACKAGE_PATH`: what a bare URDF gets.
    pub fn from_environment() -> Self {
        MeshOptions {
            search_paths: Self::ros_package_path(),
            ..MeshOptions::default()
        }
    }

    /// The file a URDF's `filename` names, for a URDF in folder `urdf_dir`: `package://PKG/F`
    /// and `model://PKG/F` through the search paths; `file:///abs/F` and absolute paths as
    /// they are; relative paths in `urdf_dir`, then in each search path. The first existing
    /// file wins; otherwise the error lists every path tried.
    pub fn resolve(&self, filename: &str, urdf_dir: &Path) -> Result<PathBuf, MeshProblem> {
        let mut tried = Vec::new();
        if let Some((scheme, rest)) = filename.split_once("://") {
            match scheme {
                "package" | "model" => {
                    let (package, file) = rest.split_once('/').unwrap_or((rest, ""));
                    let leaves = |part: &str| {
                        Path::new(part)
                            .components()
                            .any(|c| !matches!(c, std::path::Component::Normal(_)))
                    };
                    if package.is_empty() || leaves(package) || leaves(file) {
                        return Err(MeshProblem::OutsidePackage {
                            scheme: scheme.to_string(),
                        });
                    }
                    if self.search_paths.is_empty() {
                        return Err(MeshProblem::NoSearchPath {
                            package: package.to_string(),
                        });
                    }
                    for dir in &self.search_paths {
                        tried.push(dir.join(package).join(file));
                        if dir.file_name().is_some_and(|name| name == package) {
                            tried.push(dir.join(file));
                        }
                    }
                }
                "file" => tried.extend(self.plain(rest, urdf_dir)),
                other => {
                    return Err(MeshProblem::UnsupportedUri {
                        scheme: other.to_string(),
                    });
                }
            }
        } else {
            tried.extend(self.plain(filename, urdf_dir));
        }
        if let Some(found) = tried.iter().find(|p| p.is_file()) {
            return Ok(found.clone());
        }
        // Something that is there but is no regular file (a folder, a device, a link loop)
        // says what it is rather than "no such file".
        let unusable = tried
            .iter()
            .find_map(|p| match crate::check_regular_file(p) {
                Err(crate::FileError::NotFound { .. }) | Ok(()) => None,
                Err(e) => Some(e),
            });
        match unusable {
            Some(err) => Err(MeshProblem::unreadable(&err)),
            None => Err(MeshProblem::NotFound { tried }),
        }
    }

    fn plain(&self, name: &str, urdf_dir: &Path) -> Vec<PathBuf> {
        let path = Path::new(name);
        if path.is_absolute() {
            return vec![path.to_path_buf()];
        }
        std::iter::once(urdf_dir.join(path))
            .chain(self.search_paths.iter().map(|dir| dir.join(path)))
            .collect()
    }
}

impl MeshPoints {
    /// Reads the vertices of the mesh file at `path` (STL, OBJ or COLLADA, by extension) and
    /// multiplies them by `scale` per axis (a negative factor mirrors the mesh).
    ///
    /// The file must be a regular file of at most [`MAX_MESH_BYTES`](crate::MAX_MESH_BYTES).
    pub fn read(path: &Path, scale: [f64; 3]) -> Result<Self, MeshProblem> {
        let bytes = crate::read_bytes(path, crate::MAX_MESH_BYTES, "a mesh")
            .map_err(|err| MeshProblem::unreadable(&err))?;
        MeshPoints::parse(&bytes, path, scale)
    }

    /// [`MeshPoints::read`] on a file's contents; `path` gives the format (its extension)
    /// and names the file in errors. Any bytes give points or an error, never a panic.
    ///
    /// ```
    /// use nullspace_kinematics::{MeshPoints, MeshProblem};
    /// let stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
    ///            vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    /// let mesh = MeshPoints::parse(stl.as_bytes(), "t.stl".as_ref(), [2.0, 2.0, 2.0]).unwrap();
    /// assert_eq!(mesh.points().len(), 3);
    /// assert_eq!(mesh.extents().x, 2.0);
    /// let garbage = MeshPoints::parse(b"\x00\x01 not a mesh", "t.dae".as_ref(), [1.0; 3]);
    /// assert!(matches!(garbage, Err(MeshProblem::Corrupt { .. })));
    /// ```
    pub fn parse(bytes: &[u8], path: &Path, scale: [f64; 3]) -> Result<Self, MeshProblem> {
        // A negative factor mirrors the mesh (a left arm made from a right arm's file); the
        // hull of mirrored points is the mirrored hull.
        if !scale.iter().all(|s| *s != 0.0 && s.is_finite()) {
            return Err(MeshProblem::InvalidScale { scale });
        }
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        let format = match extension.as_str() {
            "stl" => "STL",
            "obj" => "OBJ",
            "dae" => "COLLADA",
            _ => {
                return Err(MeshProblem::UnsupportedFormat {
                    path: path.to_path_buf(),
                    extension,
                });
            }
        };
        let corrupt = |message: String| MeshProblem::Corrupt {
            path: path.to_path_buf(),
            format,
            message,
        };
        let stl;
        let bytes = match format {
            "STL" => {
                stl = stl_for_the_loader(bytes).map_err(corrupt)?;
                stl.as_ref()
            }
            "COLLADA" => {
                let text = utf8_of(bytes);
                if let Some((name, value)) = oversized_count(&text) {
                    return Err(corrupt(format!(
                        "`{name}=\"{value}\"` counts more elements than the file's {} bytes can \
                         hold (the reader would allocate for all of them)",
                        text.len()
                    )));
                }
                if let Some((line, column)) = first_too_deep(&text, MAX_XML_DEPTH) {
                    return Err(corrupt(format!(
                        "line {line}, column {column}: elements nest more than {MAX_XML_DEPTH} \
                         levels deep (the COLLADA reader recurses once per level)"
                    )));
                }
                bytes
            }
            _ => bytes,
        };
        // mesh-loader returns errors for malformed files; the guard keeps a bug of its on some
        // input from becoming a panic of ours.
        let parsed = std::panic::catch_unwind(|| {
            let loader = mesh_loader::Loader::default();
            match format {
                "STL" => loader.load_stl_from_slice(bytes, path),
                // Materials play no part in collision: .mtl files are never read.
                "OBJ" => loader.load_obj_from_slice_with_reader(bytes, path, |_| {
                    Err(std::io::Error::other("materials are not read"))
                }),
                _ => loader.load_collada_from_slice(bytes, path),
            }
        });
        let scene = match parsed {
            Ok(Ok(scene)) => scene,
            Ok(Err(err)) => return Err(corrupt(err.to_string())),
            Err(_) => return Err(corrupt("the parser failed on this file".into())),
        };
        let mut seen = HashSet::new();
        let mut points = Vec::new();
        for vertex in scene.meshes.iter().flat_map(|m| &m.vertices) {
            let p = Point3::new(
                f64::from(vertex[0]) * scale[0],
                f64::from(vertex[1]) * scale[1],
                f64::from(vertex[2]) * scale[2],
            );
            if !vertex.iter().all(|x| x.is_finite()) {
                return Err(MeshProblem::NoGeometry {
                    path: path.to_path_buf(),
                    what: "a vertex that is not a finite 32-bit number (mesh files hold 32-bit \
                           floats, at most about 3.4e38)",
                });
            }
            if let Some(far) = p.iter().find(|x| x.abs() > MAX_GEOMETRY_EXTENT) {
                return Err(MeshProblem::OutOfRange {
                    path: path.to_path_buf(),
                    scale,
                    coordinate: *far,
                });
            }
            // +0.0 for -0.0, so that equal points have equal bits.
            let key = p.coords.map(|x| (x + 0.0).to_bits());
            if seen.insert((key.x, key.y, key.z)) {
                points.push(p);
            }
        }
        if points.is_empty() {
            return Err(MeshProblem::NoGeometry {
                path: path.to_path_buf(),
                what: "no vertices",
            });
        }
        Ok(MeshPoints::new(points, path))
    }
}

//! `nullspace.Joint` and the files a `Robot` came from: what programs that rebuild the robot
//! elsewhere (a physics engine's URDF importer) need beside the model.

use std::path::PathBuf;

use nullspace_kinematics::{Chain, JointKind};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert::pose_array;

/// One moving joint of the arm chain, as loaded from the URDF with the manifest's limit
/// overrides: `origin` is its frame in the
/// frame of its parent joint (`parent`, an index into `Robot.joints`; the base link for a root
/// joint), fixed joints of the URDF folded in.
#[pyclass(name = "Joint", module = "nullspace", frozen, get_all)]
pub struct PyJoint {
    /// The joint's name in the URDF.
    name: String,
    /// `revolute` or `prismatic`.
    kind: &'static str,
    /// Index in `Robot.joints` of the joint before it (None: it hangs from the base link).
    parent: Option<usize>,
    /// The first link it moves.
    child_link: String,
    /// 4 x 4 pose of its frame in its parent joint's frame (the base link's for a root).
    origin: Py<PyArray2<f64>>,
    /// Unit axis in its own frame.
    axis: Py<PyArray1<f64>>,
    /// Lower position limit (rad or m).
    lower: f64,
    /// Upper position limit (rad or m).
    upper: f64,
    /// Largest absolute velocity (rad/s or m/s).
    max_velocity: f64,
}

#[pymethods]
impl PyJoint {
    fn __repr__(&self) -> String {
        let parent = self
            .parent
            .map_or_else(|| "None".to_string(), |p| p.to_string());
        format!(
            "Joint(name={:?}, kind={:?}, parent={parent}, child_link={:?})",
            self.name, self.kind, self.child_link
        )
    }
}

/// The moving joints of `chain`, in the order of their coordinates.
pub fn joints_of(py: Python<'_>, chain: &Chain) -> Vec<PyJoint> {
    chain
        .joints
        .iter()
        .enumerate()
        .map(|(i, joint)| {
            // The first link the joint moves (fixed joints of the URDF are merged away).
            let child = chain.links.iter().find(|l| l.joint == Some(i));
            let origin = pose_array(py, &joint.origin).unbind();
            let axis = PyArray1::from_slice(py, joint.axis.as_slice()).unbind();
            PyJoint {
                name: joint.name.clone(),
                kind: match joint.kind {
                    JointKind::Revolute => "revolute",
                    JointKind::Prismatic => "prismatic",
                },
                parent: chain.parent(i),
                child_link: child.map_or_else(String::new, |l| l.name.clone()),
                origin,
                axis,
                lower: joint.lower,
                upper: joint.upper,
                max_velocity: joint.max_velocity,
            }
        })
        .collect()
}

/// The files a robot was loaded from, for programs that read them again (a physics engine's
/// own URDF importer).
#[derive(Default)]
pub struct Sources {
    pub path: Option<PathBuf>,
    pub urdf: Option<PathBuf>,
    pub srdf: Option<PathBuf>,
    pub mesh_paths: Vec<PathBuf>,
}

impl Sources {
    /// The files behind `path`, a manifest or a bare URDF that has been loaded already, as
    /// absolute paths (they stay right when the program changes its working directory).
    pub fn of(path: &std::path::Path) -> Self {
        let is_urdf = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("urdf") || e.eq_ignore_ascii_case("xml"));
        let source = absolute(path);
        if is_urdf {
            return Sources {
                urdf: Some(source.clone()),
                path: Some(source),
                ..Sources::default()
            };
        }
        match nullspace_kinematics::RobotManifest::read(path) {
            // The manifest reader has resolved its paths against the manifest's folder.
            Ok(manifest) => Sources {
                path: Some(source),
                urdf: Some(absolute(&manifest.urdf)),
                srdf: manifest.collision.srdf.as_deref().map(absolute),
                mesh_paths: manifest.mesh_paths.iter().map(|p| absolute(p)).collect(),
            },
            Err(_) => Sources {
                path: Some(source),
                ..Sources::default()
            },
        }
    }
}

/// `path` made absolute against the working directory, without resolving links (as given when
/// that fails).
fn absolute(path: &std::path::Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

//! `nullspace.Robot`: the immutable model, its names and limits, and its kinematics as numpy.

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::{DMatrix, Matrix6xX};
use nullspace_kinematics::{BaseKind, KinematicModel, Robot};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{jacobian_array, pose_array, read_vector};
use crate::errors::{RobotError, robot_error};
use crate::joint::{PyJoint, Sources, joints_of};

/// Checks that `q` has one value per coordinate of `robot`.
pub fn check_length(
    robot: &Robot,
    what: &str,
    len: usize,
    expected: usize,
    names: &[String],
) -> PyResult<()> {
    if len == expected {
        return Ok(());
    }
    Err(PyValueError::new_err(format!(
        "{what} has {len} values but robot `{}` has {expected} ({})",
        robot.name(),
        names.join(", ")
    )))
}

/// An immutable robot model: a mobile base and an arm chain from URDF.
#[pyclass(name = "Robot", module = "nullspace", frozen)]
pub struct PyRobot {
    pub robot: Arc<Robot>,
    sources: Sources,
}

impl PyRobot {
    /// A robot loaded from `path` (a manifest or a bare URDF).
    pub fn loaded(robot: Arc<Robot>, path: &std::path::Path) -> Self {
        PyRobot {
            robot,
            sources: Sources::of(path),
        }
    }

    /// The link index of `frame` (the tool when `None`).
    fn link(&self, frame: Option<&str>) -> PyResult<Option<usize>> {
        let Some(name) = frame else { return Ok(None) };
        match self.robot.link_index(name) {
            Some(i) => Ok(Some(i)),
            None => Err(RobotError::new_err(format!(
                "robot `{}` has no link `{name}` (links: {})",
                self.robot.name(),
                self.robot.link_names().join(", ")
            ))),
        }
    }

    fn coordinates(&self, value: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let mut q = Vec::new();
        read_vector(value, &mut q, "q")?;
        check_length(
            &self.robot,
            "q",
            q.len(),
            self.robot.nq(),
            self.robot.coordinate_names(),
        )?;
        Ok(q)
    }

    /// Forward kinematics at `q`, with the pose and Jacobian of `frame` (the tool when None).
    fn frame(
        &self,
        q: &[f64],
        frame: Option<&str>,
    ) -> PyResult<(nalgebra::Isometry3<f64>, Matrix6xX<f64>)> {
        let robot = self.robot.as_ref();
        let link = self.link(frame)?;
        let mut data = robot.new_data();
        robot.compute(q, &mut data).map_err(robot_error)?;
        match link {
            None => Ok((*data.tool(), data.jacobian().clone())),
            Some(link) => {
                let pose = KinematicModel::link_pose(robot, &data, q, link)
                    .ok_or_else(|| RobotError::new_err(format!("no pose for link {link}")))?;
                let mut jacobian = Matrix6xX::zeros(robot.nv());
                robot
                    .link_jacobian(&data, q, link, &mut jacobian)
                    .map_err(robot_error)?;
                Ok((pose, jacobian))
            }
        }
    }
}

#[pymethods]
impl PyRobot {
    /// Loads a `robot.toml` manifest, or a bare `.urdf` (fixed base; `tip_link` needed).
    #[staticmethod]
    #[pyo3(signature = (path, base_link=None, tip_link=None))]
    fn load(
        py: Python<'_>,
        path: PathBuf,
        base_link: Option<String>,
        tip_link: Option<String>,
    ) -> PyResult<Self> {
        let robot = py
            .detach(|| {
                nullspace_kinematics::load_robot(&path, base_link.as_deref(), tip_link.as_deref())
            })
            .map_err(robot_error)?;
        Ok(PyRobot::loaded(Arc::new(robot), &path))
    }

    /// The robot's name (from its manifest or URDF).
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// `fixed`, `unicycle` or `omnidirectional`.
    #[getter]
    fn base_kind(&self) -> &'static str {
        match self.robot.base_kind() {
            BaseKind::Fixed => "fixed",
            BaseKind::Unicycle => "unicycle",
            BaseKind::Omnidirectional => "omnidirectional",
        }
    }

    /// Number of coordinates `q` (base pose, then joints).
    #[getter]
    fn nq(&self) -> usize {
        self.robot.nq()
    }

    /// Number of inputs `v` (base inputs, then joint rates).
    #[getter]
    fn nv(&self) -> usize {
        self.robot.nv()
    }

    /// The name of each coordinate, in the order of `q`.
    #[getter]
    fn coordinate_names(&self) -> Vec<String> {
        self.robot.coordinate_names().to_vec()
    }

    /// The name of each input, in the order of `v` and of the Jacobian's columns.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.robot.input_names().to_vec()
    }

    /// Every link that can be a frame of `pose`, `jacobian` or a task.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.robot.link_names().to_vec()
    }

    /// The link the arm chain starts from (placed by the base pose).
    #[getter]
    fn base_link(&self) -> String {
        self.robot.chain().base_link.clone()
    }

    /// The tool link, the frame of `pose` and `jacobian` without a frame.
    #[getter]
    fn tip_link(&self) -> String {
        self.robot.chain().tip_link.clone()
    }

    /// The moving joints of the arm, in the order of their coordinates.
    #[getter]
    fn joints(&self, py: Python<'_>) -> Vec<PyJoint> {
        joints_of(py, self.robot.chain())
    }

    /// Lower and upper limit of each coordinate (`-inf`/`inf` when unlimited).
    #[getter]
    fn position_limits<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let limits = self.robot.limits();
        (
            PyArray1::from_slice(py, limits.position_lower.as_slice()),
            PyArray1::from_slice(py, limits.position_upper.as_slice()),
        )
    }

    /// Largest absolute velocity of each input (`inf` when unlimited).
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.robot.limits().velocity.as_slice())
    }

    /// Largest acceleration of each input (`inf` when unlimited; all `inf` when the robot
    /// declares none).
    #[getter]
    fn acceleration_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let none = vec![f64::INFINITY; self.robot.nv()];
        PyArray1::from_slice(py, self.robot.acceleration_limits().unwrap_or(&none))
    }

    /// Largest jerk of each input (`inf` when unlimited; all `inf` when the robot declares
    /// none).
    #[getter]
    fn jerk_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let none = vec![f64::INFINITY; self.robot.nv()];
        PyArray1::from_slice(py, self.robot.jerk_limits().unwrap_or(&none))
    }

    /// The file it was loaded from: its `robot.toml` manifest or its bare URDF.
    #[getter]
    fn source_path(&self) -> Option<PathBuf> {
        self.sources.path.clone()
    }

    /// Its URDF.
    #[getter]
    fn urdf_path(&self) -> Option<PathBuf> {
        self.sources.urdf.clone()
    }

    /// The SRDF its manifest names in `[collision] srdf`, if any.
    #[getter]
    fn srdf_path(&self) -> Option<PathBuf> {
        self.sources.srdf.clone()
    }

    /// The folders its manifest's `mesh_paths` add to mesh lookup (before `ROS_PACKAGE_PATH`).
    #[getter]
    fn mesh_paths(&self) -> Vec<PathBuf> {
        self.sources.mesh_paths.clone()
    }

    /// What the loader left out (a mesh it could not read, ...), one message each.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.robot
            .warnings()
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// The 4 x 4 world pose of `frame` (a link name; the tool when None).
    #[pyo3(signature = (q, frame=None))]
    fn pose<'py>(
        &self,
        py: Python<'py>,
        q: Bound<'py, PyAny>,
        frame: Option<&str>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.coordinates(&q)?;
        let (pose, _) = self.frame(&q, frame)?;
        Ok(pose_array(py, &pose))
    }

    /// The 6 x nv Jacobian of `frame`'s origin (rows vx vy vz wx wy wz on world axes).
    #[pyo3(signature = (q, frame=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Bound<'py, PyAny>,
        frame: Option<&str>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.coordinates(&q)?;
        let (_, jacobian) = self.frame(&q, frame)?;
        Ok(jacobian_array(py, &jacobian))
    }

    /// Yoshikawa's manipulability of the tool's position rows, sqrt(det(J J^T)).
    fn manipulability(&self, q: Bound<'_, PyAny>) -> PyResult<f64> {
        let q = self.coordinates(&q)?;
        let (_, jacobian) = self.frame(&q, None)?;
        let rows = DMatrix::from_fn(3, self.robot.nv(), |i, j| jacobian[(i, j)]);
        Ok(nullspace_solvers::Manipulability::default().compute(&rows))
    }

    /// The object `nullspace inspect ROBOT --q ... --json` prints.
    fn inspect<'py>(&self, py: Python<'py>, q: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let q = self.coordinates(&q)?;
        let (pose, jacobian) = self.frame(&q, None)?;
        let robot = self.robot.as_ref();
        let r = pose.rotation.to_rotation_matrix();
        let rows = DMatrix::from_fn(3, robot.nv(), |i, j| jacobian[(i, j)]);
        let value = serde_json::json!({
            "robot": robot.name(),
            "coordinates": robot.coordinate_names(),
            "inputs": robot.input_names(),
            "q": q,
            "position": [pose.translation.x, pose.translation.y, pose.translation.z],
            "rotation": (0..3).map(|i| (0..3).map(|j| r[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
            "jacobian": (0..6).map(|i| (0..robot.nv()).map(|j| jacobian[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
            "manipulability": nullspace_solvers::Manipulability::default().compute(&rows),
        });
        py.import("json")?
            .call_method1("loads", (value.to_string(),))
    }

    /// The distance of every kept self-collision pair at `q` (however far apart), in pair
    /// order: dicts with `links` (the two link names), `bodies`, `distance` (m, a certified
    /// lower bound, negative in overlap), `points` (the two closest points, world) and
    /// `normal` (from the first body towards the second). A robot with self-collision off is a
    /// `ValueError`.
    fn distances<'py>(&self, py: Python<'py>, q: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let q = self.coordinates(&q)?;
        let robot = self.robot.as_ref();
        if robot.self_collision().is_none() {
            return Err(PyValueError::new_err(format!(
                "robot `{}` has self-collision off: give its manifest an SRDF ([collision] srdf), \
                 self_exclude or self_collision = true",
                robot.name()
            )));
        }
        let collision = nullspace_objectives::CollisionModel::new(robot, Vec::new())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let pairs = collision
            .pair_distances(robot, &q)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let point = |p: &nalgebra::Vector3<f64>| [p.x, p.y, p.z];
        let value: Vec<serde_json::Value> = pairs
            .iter()
            .map(|p| {
                serde_json::json!({
                    "links": p.links,
                    "bodies": p.bodies,
                    "distance": p.distance,
                    "points": [point(&p.points[0]), point(&p.points[1])],
                    "normal": point(&p.normal),
                })
            })
            .collect();
        py.import("json")?
            .call_method1("loads", (serde_json::Value::from(value).to_string(),))
    }

    /// The coordinates after inputs `v` held for `dt` (the `exact` or `euler` plant).
    #[pyo3(signature = (q, v, dt, method="exact"))]
    fn integrate<'py>(
        &self,
        py: Python<'py>,
        q: Bound<'py, PyAny>,
        v: Bound<'py, PyAny>,
        dt: f64,
        method: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.coordinates(&q)?;
        let mut inputs = Vec::new();
        read_vector(&v, &mut inputs, "v")?;
        let v = inputs.as_slice();
        check_length(
            &self.robot,
            "v",
            v.len(),
            self.robot.nv(),
            self.robot.input_names(),
        )?;
        let mut out = vec![0.0; q.len()];
        let robot = self.robot.as_ref();
        match method {
            "exact" => robot.integrate(&q, v, dt, &mut out),
            "euler" => robot.integrate_euler(&q, v, dt, &mut out),
            other => {
                return Err(PyValueError::new_err(format!(
                    "unknown method `{other}` (known: exact, euler)"
                )));
            }
        }
        .map_err(robot_error)?;
        Ok(out.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(name={:?}, base_kind={:?}, nq={}, nv={})",
            self.robot.name(),
            self.base_kind(),
            self.robot.nq(),
            self.robot.nv()
        )
    }
}

//! numpy in and out: coordinates and inputs as 1-D arrays (copied element by element, any
//! strides, without registering a numpy borrow), poses as 4 x 4 homogeneous matrices, Jacobians as 6 x nv arrays.

use nalgebra::{Isometry3, Matrix3, Matrix6xX, Rotation3, Translation3, UnitQuaternion};
use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The 4 x 4 homogeneous matrix of `pose`.
pub fn matrix_of(pose: &Isometry3<f64>) -> [[f64; 4]; 4] {
    let h = pose.to_homogeneous();
    std::array::from_fn(|i| std::array::from_fn(|j| h[(i, j)]))
}

/// `pose` as a 4 x 4 numpy array.
pub fn pose_array<'py>(py: Python<'py>, pose: &Isometry3<f64>) -> Bound<'py, PyArray2<f64>> {
    let m = matrix_of(pose);
    Array2::from_shape_fn((4, 4), |(i, j)| m[i][j]).into_pyarray(py)
}

/// `(now, next)` as a (2, 4, 4) numpy array.
pub fn pose_pair_array<'py>(
    py: Python<'py>,
    now: &Isometry3<f64>,
    next: &Isometry3<f64>,
) -> Bound<'py, PyArray3<f64>> {
    let (a, b) = (matrix_of(now), matrix_of(next));
    Array3::from_shape_fn(
        (2, 4, 4),
        |(k, i, j)| if k == 0 { a[i][j] } else { b[i][j] },
    )
    .into_pyarray(py)
}

/// A 6 x nv Jacobian as a numpy array.
pub fn jacobian_array<'py>(py: Python<'py>, j: &Matrix6xX<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((6, j.ncols()), |(r, c)| j[(r, c)]).into_pyarray(py)
}

/// The pose of a 4 x 4 homogeneous matrix, whose rotation must be orthonormal to 1e-6; the
/// error says what is wrong with it.
pub fn pose_of(m: &[f64]) -> Result<Isometry3<f64>, String> {
    if m.iter().any(|x| !x.is_finite()) {
        return Err("a value is not finite".into());
    }
    let bottom = [m[12], m[13], m[14], m[15]];
    if bottom != [0.0, 0.0, 0.0, 1.0] {
        return Err(format!(
            "the last row of a homogeneous pose must be [0, 0, 0, 1], not {bottom:?}"
        ));
    }
    let r = Matrix3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]);
    let orthogonality = (r.transpose() * r - Matrix3::identity()).amax();
    if orthogonality > 1e-6 || r.determinant() < 0.0 {
        return Err(format!(
            "the rotation block is not a rotation (|R^T R - I| = {orthogonality:.1e}, det R = \
             {})",
            nullspace_fmt::Significant(r.determinant(), 4)
        ));
    }
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Isometry3::from_parts(
        Translation3::new(m[3], m[7], m[11]),
        rotation,
    ))
}

/// A target `(h_d(k), h_d(k+1))` from a numpy value: a 4 x 4 pose, a 3-vector position, or a
/// pair of either (shape (2, 4, 4) or (2, 3)); one value is a target that does not move.
/// `what` names it in errors (called only then: the step's path formats nothing).
pub fn target_of(
    value: &Bound<'_, PyAny>,
    what: impl Fn() -> String,
) -> PyResult<(Isometry3<f64>, Isometry3<f64>)> {
    let converted;
    let array = match value.cast::<PyArrayDyn<f64>>() {
        Ok(array) => array,
        Err(_) => {
            let numpy = value.py().import("numpy")?;
            converted = numpy
                .call_method1("asarray", (value, "float64"))
                .map_err(|e| PyValueError::new_err(format!("{}: expected numbers ({e})", what())))?
                .cast_into::<PyArrayDyn<f64>>()
                .map_err(|_| {
                    PyValueError::new_err(format!("{}: expected an array of numbers", what()))
                })?;
            &converted
        }
    };
    // Copied out element by element into the stack, through fixed-rank views: no borrow to
    // register with numpy and nothing allocated, which would cost more than the rest of the call.
    let mut buffer = [0.0; 32];
    let shape = array.shape();
    let count: usize = shape.iter().product();
    if count <= buffer.len() {
        copy_elements(array, shape, &mut buffer[..count]);
    }
    let values = &buffer[..count.min(buffer.len())];
    let position = |p: &[f64]| -> PyResult<Isometry3<f64>> {
        if p.iter().any(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "{}: a value is not finite",
                what()
            )));
        }
        Ok(Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::identity(),
        ))
    };
    let pose = |m: &[f64], part: &str| {
        pose_of(m).map_err(|problem| PyValueError::new_err(format!("{}{part}: {problem}", what())))
    };
    match array.shape() {
        [3] => position(values).map(|p| (p, p)),
        [4, 4] => pose(values, "").map(|p| (p, p)),
        [2, 3] => Ok((position(&values[..3])?, position(&values[3..])?)),
        [2, 4, 4] => Ok((
            pose(&values[..16], " (now)")?,
            pose(&values[16..], " (next)")?,
        )),
        other => Err(PyValueError::new_err(format!(
            "{}: expected a 4 x 4 pose, a 3-vector position, or a pair of them (shape (2, 4, \
             4) or (2, 3)), not an array of shape {other:?}",
            what()
        ))),
    }
}

/// Copies the elements of an array of rank 1 to 3 into `out`, in C order.
fn copy_elements(array: &Bound<'_, PyArrayDyn<f64>>, shape: &[usize], out: &mut [f64]) {
    let mut slots = out.iter_mut();
    if let Ok(a) = array.cast::<PyArray1<f64>>() {
        for i in 0..shape[0] {
            if let Some(slot) = slots.next() {
                *slot = a.get_owned([i]).unwrap_or(f64::NAN);
            }
        }
    } else if let Ok(a) = array.cast::<PyArray2<f64>>() {
        for i in 0..shape[0] {
            for j in 0..shape[1] {
                if let Some(slot) = slots.next() {
                    *slot = a.get_owned([i, j]).unwrap_or(f64::NAN);
                }
            }
        }
    } else if let Ok(a) = array.cast::<PyArray3<f64>>() {
        for i in 0..shape[0] {
            for j in 0..shape[1] {
                for k in 0..shape[2] {
                    if let Some(slot) = slots.next() {
                        *slot = a.get_owned([i, j, k]).unwrap_or(f64::NAN);
                    }
                }
            }
        }
    }
}

/// Copies a 1-D array of numbers (any strides; a list is converted first) into `out`, which
/// is resized to its length (allocating only when it grows).
pub fn read_vector(value: &Bound<'_, PyAny>, out: &mut Vec<f64>, what: &str) -> PyResult<()> {
    let converted;
    let array = match value.cast::<PyArray1<f64>>() {
        Ok(array) => array,
        Err(_) => {
            let numpy = value.py().import("numpy")?;
            let any = numpy
                .call_method1("asarray", (value, "float64"))
                .map_err(|e| PyValueError::new_err(format!("{what}: expected numbers ({e})")))?;
            let shape: Vec<usize> = any.getattr("shape")?.extract()?;
            converted = any.cast_into::<PyArray1<f64>>().map_err(|_| {
                PyValueError::new_err(format!(
                    "{what}: expected a 1-D array of numbers, not one of shape {shape:?}"
                ))
            })?;
            &converted
        }
    };
    let n = array.len();
    out.resize(n, 0.0);
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = array.get_owned([i]).unwrap_or(f64::NAN);
    }
    Ok(())
}

//! Reading Python array-likes into checked Rust values, with messages that name the
//! argument and the expected shape and type.

use hull_core::nalgebra::{Matrix3, Point3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyAnyMethods;

use crate::errors::argument;

/// A float array's data (C order, f64) and shape. float64 and float32 arrays are read in
/// place; other array-likes go through `numpy.asarray`, and must have a real or integer
/// dtype. Every value must be finite.
pub fn floats(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let (data, shape) = if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        let r = a.try_readonly().map_err(|e| argument(format!("{name}: {e}")))?;
        (r.as_array().iter().copied().collect::<Vec<f64>>(), r.shape().to_vec())
    } else if let Ok(a) = obj.cast::<PyArrayDyn<f32>>() {
        let r = a.try_readonly().map_err(|e| argument(format!("{name}: {e}")))?;
        (r.as_array().iter().map(|&x| x as f64).collect(), r.shape().to_vec())
    } else {
        let py = obj.py();
        let np = py.import("numpy")?;
        let array = np
            .call_method1("asarray", (obj,))
            .map_err(|_| argument(format!("{name}: expected a float array, got {}", type_name(obj))))?;
        let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
        if !matches!(kind.as_str(), "f" | "i" | "u") {
            let dtype: String = array.getattr("dtype")?.str()?.extract()?;
            return Err(argument(format!("{name}: expected a float array, got dtype {dtype}")));
        }
        let array = array.call_method1("astype", ("float64",))?;
        let a = array.cast::<PyArrayDyn<f64>>().map_err(|_| argument(format!("{name}: expected a float array")))?;
        let r = a.readonly();
        (r.as_array().iter().copied().collect(), r.shape().to_vec())
    };
    if let Some(i) = data.iter().position(|x| !x.is_finite()) {
        return Err(argument(format!("{name}: value {i} (in C order) is NaN or infinite")));
    }
    Ok((data, shape))
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "an object".into())
}

fn shape_text(shape: &[usize]) -> String {
    let inner: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    if inner.len() == 1 { format!("({},)", inner[0]) } else { format!("({})", inner.join(", ")) }
}

/// An `(n, 3)` float array as points.
pub fn points(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Point3<f64>>> {
    let (data, shape) = floats(obj, name)?;
    if shape.len() != 2 || shape[1] != 3 {
        return Err(argument(format!("{name}: expected shape (n, 3), got {}", shape_text(&shape))));
    }
    Ok(data.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])).collect())
}

/// A `(3,)` float vector.
pub fn vec3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector3<f64>> {
    let (data, shape) = floats(obj, name)?;
    if shape != [3] {
        return Err(argument(format!("{name}: expected shape (3,), got {}", shape_text(&shape))));
    }
    Ok(Vector3::new(data[0], data[1], data[2]))
}

/// A time step for a rapier world, which is f32: positive, finite, and normal in f32 (a
/// step that rounds to zero or to infinity there would step on it); an `ArgumentError`
/// naming `dt` otherwise.
pub fn time_step_f32(dt: f64) -> PyResult<f32> {
    if dt.is_finite() && dt > 0.0 && (dt as f32).is_normal() {
        Ok(dt as f32)
    } else {
        Err(argument(format!(
            "dt: expected a positive time step (s) that is normal in f32, 1.2e-38 to 3.4e38, got {dt}"
        )))
    }
}

/// A 3-vector argument `name` for a rapier world, which is f32: finite and within f32's
/// range (±3.4e38), where it would otherwise turn into an infinity; an `ArgumentError`
/// naming the argument and the range otherwise.
pub fn vec3_f32(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector3<f64>> {
    let v = vec3(obj, name)?;
    if !v.iter().all(|&x| within_f32(x)) {
        return Err(argument(format!("{name}: expected values within ±3.4e38 (f32), got {:?}", [v.x, v.y, v.z])));
    }
    Ok(v)
}

/// Whether a finite `x` stays finite as an f32 (`|x| < f32::MAX`).
pub fn within_f32(x: f64) -> bool {
    x.abs() < f32::MAX as f64
}

/// A finite float scalar.
pub fn scalar(value: f64, name: &str) -> PyResult<f64> {
    if value.is_finite() { Ok(value) } else { Err(argument(format!("{name}: expected a finite number, got {value}"))) }
}

/// A non-negative integer argument (an index, a count, a seed) that fits in 64 bits. A
/// negative or too-large Python int, or a non-integer, is an `ArgumentError` (pyo3 adds a
/// note naming the argument), not Python's `OverflowError` / `TypeError`.
#[derive(Clone, Copy, Debug)]
pub struct NonNegative(pub u64);

/// A non-negative integer argument `name` (a count, an index, a seed): an `ArgumentError`
/// naming it for anything else (pyo3 names only the `TypeError`s of its own extraction).
pub fn non_negative(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<NonNegative> {
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        return Err(argument(format!("{name}: expected a non-negative integer, got a bool ({obj})")));
    }
    obj.extract::<u64>().map(NonNegative).map_err(|_| {
        let shown = obj.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into());
        argument(format!("{name}: expected a non-negative integer below 2^64, got {shown}"))
    })
}

/// `non_negative` of an optional argument, `default` when it is not given.
pub fn non_negative_or(obj: Option<&Bound<'_, PyAny>>, name: &str, default: u64) -> PyResult<NonNegative> {
    obj.map_or(Ok(NonNegative(default)), |o| non_negative(o, name))
}

impl NonNegative {
    /// As an index or count; beyond `usize` (32-bit targets) it is an `ArgumentError`.
    pub fn to_usize(self, name: &str) -> PyResult<usize> {
        usize::try_from(self.0).map_err(|_| argument(format!("{name}: {} is too large", self.0)))
    }
}

/// A `time` argument, s: any real Python number (an int, a float, a numpy scalar), finite.
/// Anything else is an `ArgumentError` naming the argument and what it got, not pyo3's bare
/// `TypeError` ("must be real number, not str").
#[derive(Clone, Copy, Debug)]
pub struct Seconds(pub f64);

impl<'a, 'py> FromPyObject<'a, 'py> for Seconds {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let shown = || {
            let kind = obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
            format!("{kind} {}", obj.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into()))
        };
        let value = obj
            .extract::<f64>()
            .map_err(|_| argument(format!("time: expected a real number of seconds, got {}", shown())))?;
        scalar(value, "time").map(Seconds)
    }
}

/// Tolerance on `|q| = 1` and on `RᵀR = 𝟙` for rotations given by the caller.
const ROTATION_TOLERANCE: f64 = 1e-6;

fn quaternion(c: &[f64], name: &str) -> PyResult<UnitQuaternion<f64>> {
    let q = Quaternion::new(c[3], c[0], c[1], c[2]);
    let norm = q.norm();
    if (norm - 1.0).abs() > ROTATION_TOLERANCE {
        return Err(argument(format!(
            "{name}: expected a unit quaternion in the order (x, y, z, w), scalar last as scipy's \
             Rotation.as_quat() gives it; its norm is {norm} (normalise it, or check the order)"
        )));
    }
    Ok(UnitQuaternion::from_quaternion(q))
}

fn matrix(c: &[f64], name: &str) -> PyResult<UnitQuaternion<f64>> {
    let m = Matrix3::from_row_slice(c);
    let orthogonality = (m.transpose() * m - Matrix3::identity()).abs().max();
    if orthogonality > ROTATION_TOLERANCE || m.determinant() <= 0.0 {
        return Err(argument(format!("{name}: expected a rotation matrix (orthonormal, determinant +1)")));
    }
    Ok(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)))
}

/// A `scipy.spatial.transform.Rotation` as its matrices (`(3, 3)` or `(n, 3, 3)`), `None` for
/// anything else. The matrices, not `as_quat()`, whose order scipy lets the caller choose.
fn scipy_rotation<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Option<Bound<'py, PyAny>>> {
    let module: String = obj.get_type().getattr("__module__").and_then(|m| m.extract()).unwrap_or_default();
    if !module.starts_with("scipy.spatial.transform") || !obj.hasattr("as_matrix")? {
        return Ok(None);
    }
    obj.call_method0("as_matrix").map(Some)
}

/// A rotation: a scalar-last unit quaternion `(x, y, z, w)`, a 3×3 rotation matrix or a
/// single `scipy.spatial.transform.Rotation`.
pub fn rotation(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<UnitQuaternion<f64>> {
    if let Some(matrices) = scipy_rotation(obj)? {
        let (data, shape) = floats(&matrices, name)?;
        return match shape.as_slice() {
            [3, 3] => matrix(&data, name),
            _ => Err(argument(format!(
                "{name}: expected one rotation, got a scipy Rotation of {} (index it: rotation[i])",
                shape.first().copied().unwrap_or(0)
            ))),
        };
    }
    let (data, shape) = floats(obj, name)?;
    match shape.as_slice() {
        [4] => quaternion(&data, name),
        [3, 3] => matrix(&data, name),
        _ => Err(argument(format!(
            "{name}: expected a quaternion (x, y, z, w) of shape (4,) or a rotation matrix of shape (3, 3), got {}",
            shape_text(&shape)
        ))),
    }
}

/// `n` rotations: `(n, 4)` quaternions, `(n, 3, 3)` matrices or a scipy `Rotation` of `n`.
pub fn rotations(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<UnitQuaternion<f64>>> {
    let matrices = scipy_rotation(obj)?;
    let (data, shape) = floats(matrices.as_ref().unwrap_or(obj), name)?;
    match shape.as_slice() {
        [m, 4] if *m == n => {
            data.chunks_exact(4).enumerate().map(|(i, c)| quaternion(c, &format!("{name}[{i}]"))).collect()
        }
        [m, 3, 3] if *m == n => {
            data.chunks_exact(9).enumerate().map(|(i, c)| matrix(c, &format!("{name}[{i}]"))).collect()
        }
        _ => Err(argument(format!("{name}: expected shape ({n}, 4) or ({n}, 3, 3), got {}", shape_text(&shape)))),
    }
}

/// `n` vectors of shape `(n, 3)`.
pub fn vectors(obj: &Bound<'_, PyAny>, name: &str, n: Option<usize>) -> PyResult<Vec<Vector3<f64>>> {
    let (data, shape) = floats(obj, name)?;
    let ok = shape.len() == 2 && shape[1] == 3 && n.is_none_or(|n| shape[0] == n);
    if !ok {
        let expected = n.map_or("(n, 3)".to_string(), |n| format!("({n}, 3)"));
        return Err(argument(format!("{name}: expected shape {expected}, got {}", shape_text(&shape))));
    }
    Ok(data.chunks_exact(3).map(|c| Vector3::new(c[0], c[1], c[2])).collect())
}

/// An `(m, 3)` integer array of vertex indices.
pub fn triangles(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[u32; 3]>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let array = np
        .call_method1("asarray", (obj,))
        .map_err(|_| argument(format!("{name}: expected an integer array, got {}", type_name(obj))))?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u") {
        let dtype: String = array.getattr("dtype")?.str()?.extract()?;
        return Err(argument(format!("{name}: expected an integer array, got dtype {dtype}")));
    }
    if shape.len() != 2 || shape[1] != 3 {
        return Err(argument(format!("{name}: expected shape (m, 3), got {}", shape_text(&shape))));
    }
    let array = array.call_method1("astype", ("int64",))?;
    let a = array.cast::<PyArrayDyn<i64>>().map_err(|_| argument(format!("{name}: expected an integer array")))?;
    let r = a.readonly();
    let flat: Vec<i64> = r.as_array().iter().copied().collect();
    flat.chunks_exact(3)
        .enumerate()
        .map(|(t, c)| {
            let mut tri = [0u32; 3];
            for (k, &v) in c.iter().enumerate() {
                tri[k] = u32::try_from(v).map_err(|_| {
                    argument(format!("{name}: triangle {t}, corner {k}: index {v} is not a valid vertex index"))
                })?;
            }
            Ok(tri)
        })
        .collect()
}

/// A one-dimensional float64 array (a copy of `values`) for returning to Python.
pub fn to_numpy<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArrayDyn<f64>> {
    values.to_pyarray(py).to_dyn().clone()
}

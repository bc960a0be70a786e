//! `Pose`: the contract's state vector, with its names as keyword arguments and attributes.

use gaitrs_body::{JOINT_COUNT, Joint, Pose};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{body_error, guard};
use crate::number::Real;

/// A pose in the contract of method.md §7: the pelvis centre `(x, y)` in image pixels and
/// ten sagittal joint angles in degrees (hip, knee, ankle, shoulder, elbow; `_l`/`_r` the
/// subject's own sides), measured from the direction the person faces.
#[pyclass(name = "Pose", module = "gaitrs", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyPose {
    pub inner: Pose,
}

impl PyPose {
    /// A validated pose.
    pub fn checked(inner: Pose) -> PyResult<PyPose> {
        guard(|| inner.validate().map_err(body_error))?;
        Ok(PyPose { inner })
    }
}

#[pymethods]
impl PyPose {
    #[new]
    #[pyo3(signature = (
        x, y, hip_l = Real(0.0), knee_l = Real(0.0), ankle_l = Real(0.0), hip_r = Real(0.0), knee_r = Real(0.0), ankle_r = Real(0.0),
        shoulder_l = Real(0.0), elbow_l = Real(0.0), shoulder_r = Real(0.0), elbow_r = Real(0.0)
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        x: Real,
        y: Real,
        hip_l: Real,
        knee_l: Real,
        ankle_l: Real,
        hip_r: Real,
        knee_r: Real,
        ankle_r: Real,
        shoulder_l: Real,
        elbow_l: Real,
        shoulder_r: Real,
        elbow_r: Real,
    ) -> PyResult<Self> {
        let angles =
            [hip_l, knee_l, ankle_l, hip_r, knee_r, ankle_r, shoulder_l, elbow_l, shoulder_r, elbow_r]
                .map(|a| a.0);
        PyPose::checked(Pose { x: x.0, y: y.0, angles })
    }

    /// Pelvis centre, image x in pixels.
    #[getter]
    fn x(&self) -> f64 {
        self.inner.x
    }

    /// Pelvis centre, image y in pixels.
    #[getter]
    fn y(&self) -> f64 {
        self.inner.y
    }

    /// Left hip, degrees: φ(thigh), forward positive.
    #[getter]
    fn hip_l(&self) -> f64 {
        self.inner.get(Joint::HipL)
    }

    /// Left knee, degrees, flexion positive.
    #[getter]
    fn knee_l(&self) -> f64 {
        self.inner.get(Joint::KneeL)
    }

    /// Left ankle, degrees, dorsiflexion positive.
    #[getter]
    fn ankle_l(&self) -> f64 {
        self.inner.get(Joint::AnkleL)
    }

    /// Right hip, degrees.
    #[getter]
    fn hip_r(&self) -> f64 {
        self.inner.get(Joint::HipR)
    }

    /// Right knee, degrees.
    #[getter]
    fn knee_r(&self) -> f64 {
        self.inner.get(Joint::KneeR)
    }

    /// Right ankle, degrees.
    #[getter]
    fn ankle_r(&self) -> f64 {
        self.inner.get(Joint::AnkleR)
    }

    /// Left shoulder, degrees: φ(upper arm), forward positive.
    #[getter]
    fn shoulder_l(&self) -> f64 {
        self.inner.get(Joint::ShoulderL)
    }

    /// Left elbow, degrees, flexion positive.
    #[getter]
    fn elbow_l(&self) -> f64 {
        self.inner.get(Joint::ElbowL)
    }

    /// Right shoulder, degrees.
    #[getter]
    fn shoulder_r(&self) -> f64 {
        self.inner.get(Joint::ShoulderR)
    }

    /// Right elbow, degrees.
    #[getter]
    fn elbow_r(&self) -> f64 {
        self.inner.get(Joint::ElbowR)
    }

    /// The pose as a dict in the contract's column order: `x`, `y`, then the ten angles.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("x", self.inner.x)?;
        dict.set_item("y", self.inner.y)?;
        for joint in Joint::ALL {
            dict.set_item(joint.name(), self.inner.get(joint))?;
        }
        Ok(dict)
    }

    /// A copy with some fields changed: `pose.replace(knee_r=40.0)`.
    #[pyo3(signature = (**changes))]
    fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<PyPose> {
        let mut pose = self.inner;
        for (key, value) in changes.into_iter().flatten() {
            let name: String = key.extract()?;
            let Real(value) = value.extract()?;
            match name.as_str() {
                "x" => pose.x = value,
                "y" => pose.y = value,
                other => match Joint::from_name(other) {
                    Some(joint) => pose.set(joint, value),
                    None => {
                        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                            "Pose has no field {other:?}"
                        )));
                    }
                },
            }
        }
        PyPose::checked(pose)
    }

    fn __repr__(&self) -> String {
        let angles: Vec<String> =
            Joint::ALL.iter().map(|j| format!("{}={}", j.name(), self.inner.get(*j))).collect();
        format!("Pose(x={}, y={}, {})", self.inner.x, self.inner.y, angles.join(", "))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let pose = &slf.get().inner;
        let mut fields = Vec::with_capacity(2 + JOINT_COUNT);
        fields.extend([pose.x, pose.y]);
        fields.extend(pose.angles);
        Ok((slf.get_type().into_any(), PyTuple::new(slf.py(), fields)?))
    }
}

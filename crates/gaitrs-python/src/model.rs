//! `BodyModel` and `Camera`.

use gaitrs_body::{BodyError, BodyModel, Camera, MAX_IMAGE_SIDE};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{body_error, guard};
use crate::number::{Int, Real};

/// A person-specific body model: generic proportions scaled to `stature` pixels (top of head
/// to sole, standing, at the walking plane) with radii times `width` (the head's and the feet's
/// kept; the joints' spacing in depth follows the stature).
#[pyclass(name = "BodyModel", module = "gaitrs", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyBodyModel {
    pub inner: BodyModel,
}

#[pymethods]
impl PyBodyModel {
    #[new]
    #[pyo3(signature = (stature, width = Real(1.0)))]
    fn new(stature: Real, width: Real) -> PyResult<Self> {
        guard(|| Ok(PyBodyModel { inner: BodyModel::new(stature.0, width.0).map_err(body_error)? }))
    }

    /// Stature in pixels at the walking plane.
    #[getter]
    fn stature(&self) -> f64 {
        self.inner.stature()
    }

    /// The width (build) factor.
    #[getter]
    fn width(&self) -> f64 {
        self.inner.width()
    }

    fn __repr__(&self) -> String {
        format!("BodyModel(stature={}, width={})", self.inner.stature(), self.inner.width())
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let args = (slf.get().inner.stature(), slf.get().inner.width());
        Ok((slf.get_type().into_any(), PyTuple::new(slf.py(), [args.0, args.1])?))
    }
}

/// An image side, 1 to `MAX_IMAGE_SIDE` pixels, or the error naming the value given.
fn side(name: &'static str, Int(value): Int) -> PyResult<usize> {
    usize::try_from(value).ok().filter(|v| (1..=MAX_IMAGE_SIDE).contains(v)).ok_or_else(|| {
        body_error(BodyError::OutOfRange { name, value: value as f64, min: 1.0, max: MAX_IMAGE_SIDE as f64 })
    })
}

/// A pinhole camera: image size in pixels, focal length in pixels (default: the image
/// diagonal, a normal lens) and principal point (default: the image centre).
#[pyclass(name = "Camera", module = "gaitrs", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyCamera {
    pub inner: Camera,
}

#[pymethods]
impl PyCamera {
    #[new]
    #[pyo3(signature = (width, height, focal = None, cx = None, cy = None))]
    fn new(
        width: Int,
        height: Int,
        focal: Option<Real>,
        cx: Option<Real>,
        cy: Option<Real>,
    ) -> PyResult<Self> {
        let (width, height) = (side("width", width)?, side("height", height)?);
        let (focal, cx, cy) = (focal.map(|r| r.0), cx.map(|r| r.0), cy.map(|r| r.0));
        guard(|| {
            let default = Camera::new(width, height).map_err(body_error)?;
            let (dx, dy) = default.principal_point();
            let (focal, cx, cy) = (focal.unwrap_or(default.focal()), cx.unwrap_or(dx), cy.unwrap_or(dy));
            let inner = Camera::with_intrinsics(width, height, focal, cx, cy).map_err(body_error)?;
            Ok(PyCamera { inner })
        })
    }

    /// Image width in pixels.
    #[getter]
    fn width(&self) -> usize {
        self.inner.width()
    }

    /// Image height in pixels.
    #[getter]
    fn height(&self) -> usize {
        self.inner.height()
    }

    /// Focal length in pixels.
    #[getter]
    fn focal(&self) -> f64 {
        self.inner.focal()
    }

    /// Principal point x in pixels.
    #[getter]
    fn cx(&self) -> f64 {
        self.inner.principal_point().0
    }

    /// Principal point y in pixels.
    #[getter]
    fn cy(&self) -> f64 {
        self.inner.principal_point().1
    }

    fn __repr__(&self) -> String {
        let (cx, cy) = self.inner.principal_point();
        format!(
            "Camera(width={}, height={}, focal={}, cx={cx}, cy={cy})",
            self.inner.width(),
            self.inner.height(),
            self.inner.focal()
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let c = &slf.get().inner;
        let (cx, cy) = c.principal_point();
        let args = (c.width(), c.height(), c.focal(), cx, cy).into_pyobject(slf.py())?;
        Ok((slf.get_type().into_any(), args))
    }
}

//! `PefConfig`, `Observation`, `evaluate` and their results.

use gaitrs_body::{Facing, Part, Projection};
use gaitrs_pef::{Evaluator, Observation, PefConfig, Score};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict, PyTuple};

use crate::errors::{body_error, detach, invalid, pef_error};
use crate::image::Image;
use crate::model::{PyBodyModel, PyCamera};
use crate::number::{Int, Real};
use crate::pose::PyPose;

/// The constants of the pose evaluation function: μ and ρ in pixels, α per limb class and for
/// the whole body.
#[pyclass(name = "PefConfig", module = "gaitrs", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyPefConfig {
    pub inner: PefConfig,
}

#[pymethods]
impl PyPefConfig {
    #[new]
    #[pyo3(signature = (*, mu = None, rho = None, alpha_arm = None, alpha_leg = None, alpha_trunk = None, alpha_body = None))]
    fn new(
        mu: Option<Real>,
        rho: Option<Real>,
        alpha_arm: Option<Real>,
        alpha_leg: Option<Real>,
        alpha_trunk: Option<Real>,
        alpha_body: Option<Real>,
    ) -> PyResult<Self> {
        let d = PefConfig::default();
        let inner = PefConfig {
            mu: mu.map_or(d.mu, |r| r.0),
            rho: rho.map_or(d.rho, |r| r.0),
            alpha_arm: alpha_arm.map_or(d.alpha_arm, |r| r.0),
            alpha_leg: alpha_leg.map_or(d.alpha_leg, |r| r.0),
            alpha_trunk: alpha_trunk.map_or(d.alpha_trunk, |r| r.0),
            alpha_body: alpha_body.map_or(d.alpha_body, |r| r.0),
        };
        inner.validate().map_err(pef_error)?;
        Ok(PyPefConfig { inner })
    }

    /// μ: cap on a boundary pixel's error and the search range, pixels.
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu
    }

    /// ρ: springs are clipped to this length, pixels.
    #[getter]
    fn rho(&self) -> f64 {
        self.inner.rho
    }

    /// α for the arms.
    #[getter]
    fn alpha_arm(&self) -> f64 {
        self.inner.alpha_arm
    }

    /// α for the legs.
    #[getter]
    fn alpha_leg(&self) -> f64 {
        self.inner.alpha_leg
    }

    /// α for the torso, neck and head.
    #[getter]
    fn alpha_trunk(&self) -> f64 {
        self.inner.alpha_trunk
    }

    /// α for the whole body.
    #[getter]
    fn alpha_body(&self) -> f64 {
        self.inner.alpha_body
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let c = slf.get().inner;
        let fields = [
            ("mu", c.mu),
            ("rho", c.rho),
            ("alpha_arm", c.alpha_arm),
            ("alpha_leg", c.alpha_leg),
            ("alpha_trunk", c.alpha_trunk),
            ("alpha_body", c.alpha_body),
        ];
        keyword_constructor(slf.get_type().into_any(), fields.into_py_dict(slf.py())?)
    }

    fn __repr__(&self) -> String {
        let c = &self.inner;
        format!(
            "PefConfig(mu={}, rho={}, alpha_arm={}, alpha_leg={}, alpha_trunk={}, alpha_body={})",
            c.mu, c.rho, c.alpha_arm, c.alpha_leg, c.alpha_trunk, c.alpha_body
        )
    }
}

/// The PEF of one part or of the whole body.
#[pyclass(name = "PartScore", module = "gaitrs", frozen)]
#[derive(Clone)]
pub struct PyScore {
    inner: Score,
}

#[pymethods]
impl PyScore {
    /// `S = (1 − α) E_b / μ + α E_r`, in [0, 1]; 0 is a perfect match.
    #[getter]
    fn score(&self) -> f64 {
        self.inner.score
    }

    /// `E_b`: mean distance from the visible outline to the nearest edge along its normal,
    /// pixels, capped at μ.
    #[getter]
    fn boundary_error(&self) -> f64 {
        self.inner.boundary_error
    }

    /// `E_r`: the fraction of the model's region off the foreground.
    #[getter]
    fn region_error(&self) -> f64 {
        self.inner.region_error
    }

    /// `F = (1 − α) F_b + α F_r`, `(fx, fy)` in pixels, image axes.
    #[getter]
    fn force(&self) -> (f64, f64) {
        (self.inner.force.x, self.inner.force.y)
    }

    /// `F_b`, `(fx, fy)`.
    #[getter]
    fn boundary_force(&self) -> (f64, f64) {
        (self.inner.boundary_force.x, self.inner.boundary_force.y)
    }

    /// `F_r = c1 − c2`, `(fx, fy)`.
    #[getter]
    fn region_force(&self) -> (f64, f64) {
        (self.inner.region_force.x, self.inner.region_force.y)
    }

    /// Visible outline pixels.
    #[getter]
    fn boundary_pixels(&self) -> usize {
        self.inner.boundary_pixels
    }

    /// Outline pixels that found an edge within μ.
    #[getter]
    fn matched_pixels(&self) -> usize {
        self.inner.matched_pixels
    }

    /// Region pixels inside the image.
    #[getter]
    fn area(&self) -> u64 {
        self.inner.area
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "PartScore(score={:.6}, boundary_error={:.4}, region_error={:.4})",
            s.score, s.boundary_error, s.region_error
        )
    }
}

/// The PEF of a pose: the whole body's numbers, and `parts`, a dict from part name to its
/// `PartScore`.
#[pyclass(name = "Evaluation", module = "gaitrs", frozen)]
pub struct PyEvaluation {
    body: Score,
    parts: Py<PyDict>,
}

#[pymethods]
impl PyEvaluation {
    /// The whole body's S.
    #[getter]
    fn score(&self) -> f64 {
        self.body.score
    }

    /// The whole body's `E_b`, pixels.
    #[getter]
    fn boundary_error(&self) -> f64 {
        self.body.boundary_error
    }

    /// The whole body's `E_r`.
    #[getter]
    fn region_error(&self) -> f64 {
        self.body.region_error
    }

    /// The whole body as a `PartScore`.
    #[getter]
    fn body(&self) -> PyScore {
        PyScore { inner: self.body }
    }

    /// Each part's `PartScore`, by name (see `gaitrs.PART_NAMES`).
    #[getter]
    fn parts(&self, py: Python<'_>) -> Py<PyDict> {
        self.parts.clone_ref(py)
    }

    fn __repr__(&self) -> String {
        let b = &self.body;
        format!(
            "Evaluation(score={:.6}, boundary_error={:.4}, region_error={:.4})",
            b.score, b.boundary_error, b.region_error
        )
    }
}

/// A frame prepared for evaluation: its foreground mask and edge map (uint8 `H × W`, nonzero
/// meaning foreground and edge), prepared once and evaluated against any number of poses.
#[pyclass(name = "Observation", module = "gaitrs", frozen)]
pub struct PyObservation {
    pub inner: Observation,
    pub config: PefConfig,
}

#[pymethods]
impl PyObservation {
    #[new]
    #[pyo3(signature = (mask, edges, config = None))]
    fn new(
        py: Python<'_>,
        mask: &Bound<'_, PyAny>,
        edges: &Bound<'_, PyAny>,
        config: Option<&PyPefConfig>,
    ) -> PyResult<Self> {
        let config = config.map_or_else(PefConfig::default, |c| c.inner);
        let (mask, edges) = (Image::extract("mask", mask)?, Image::extract("edges", edges)?);
        let (shape, other) = (mask.shape(), edges.shape());
        if shape != other {
            return Err(invalid(format!("mask is {shape:?} (height, width) but edges is {other:?}")));
        }
        let (height, width) = shape;
        // Copied, so that no other thread can change them while they are read without the GIL.
        let (mask, edges) = (mask.pixels().into_owned(), edges.pixels().into_owned());
        let inner = detach(py, move || Observation::new(&mask, &edges, width, height, config.mu))?;
        Ok(PyObservation { inner: inner.map_err(pef_error)?, config })
    }

    /// The first and last image rows holding foreground, `None` without foreground.
    #[getter]
    fn foreground_rows(&self) -> Option<(usize, usize)> {
        self.inner.foreground_rows()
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

    /// The PEF of `model` at `pose`, facing `direction`, seen by `camera`.
    #[pyo3(signature = (pose, model, camera, direction = Int(1)))]
    fn evaluate(
        &self,
        py: Python<'_>,
        pose: &PyPose,
        model: &PyBodyModel,
        camera: &PyCamera,
        direction: Int,
    ) -> PyResult<PyEvaluation> {
        let facing = Facing::from_direction(direction.0).map_err(body_error)?;
        let camera = camera.inner;
        let frame = (self.inner.width(), self.inner.height());
        if frame != (camera.width(), camera.height()) {
            let camera = (camera.width(), camera.height());
            return Err(invalid(format!(
                "the frame is {frame:?} (width, height) but the camera's image is {camera:?}"
            )));
        }
        let (pose, model) = (pose.inner, &model.inner);
        let evaluation = detach(py, || {
            let projection = Projection::render(model, &pose, &camera, facing);
            Evaluator::new(self.config).map(|mut evaluator| evaluator.evaluate(&self.inner, &projection))
        })?;
        let evaluation = evaluation.map_err(pef_error)?;
        let parts = PyDict::new(py);
        for part in Part::ALL {
            parts.set_item(part.name(), PyScore { inner: evaluation.parts[part.index()] })?;
        }
        Ok(PyEvaluation { body: evaluation.body, parts: parts.unbind() })
    }
}

/// The PEF of `model` at `pose` against one frame's `mask` and `edges` (uint8 `H × W`).
#[pyfunction]
#[pyo3(signature = (mask, edges, pose, model, camera, direction = Int(1), config = None))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    py: Python<'_>,
    mask: &Bound<'_, PyAny>,
    edges: &Bound<'_, PyAny>,
    pose: &PyPose,
    model: &PyBodyModel,
    camera: &PyCamera,
    direction: Int,
    config: Option<&PyPefConfig>,
) -> PyResult<PyEvaluation> {
    PyObservation::new(py, mask, edges, config)?.evaluate(py, pose, model, camera, direction)
}

/// `(functools.partial(cls, **kwargs), ())`: how a class built by keywords pickles.
pub fn keyword_constructor<'py>(
    cls: Bound<'py, PyAny>,
    kwargs: Bound<'py, PyDict>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
    let py = cls.py();
    let partial = py.import("functools")?.getattr("partial")?.call((cls,), Some(&kwargs))?;
    Ok((partial, PyTuple::empty(py)))
}

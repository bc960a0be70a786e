//! `fit_width`: the walker's build from the first frames tracked.

use gaitrs_body::{Camera, Facing};
use gaitrs_track::build::fit_width as fit;
use pyo3::prelude::*;

use crate::errors::{body_error, detach, invalid};
use crate::evaluate::PyObservation;
use crate::model::PyCamera;
use crate::number::{Int, Real};
use crate::pose::PyPose;

/// The width factor (build) of a body model of `stature` whose projections at `poses` (facing
/// `directions`, ±1 each) overlap the silhouettes of `observations` best, by mean intersection
/// over union; `None` without frames. Widths from 0.6 to 1.6 are searched.
#[pyfunction]
#[pyo3(signature = (observations, poses, directions, stature, camera = None))]
pub fn fit_width(
    py: Python<'_>,
    observations: Vec<PyRef<'_, PyObservation>>,
    poses: Vec<PyRef<'_, PyPose>>,
    directions: Vec<Int>,
    stature: Real,
    camera: Option<&PyCamera>,
) -> PyResult<Option<f64>> {
    if observations.len() != poses.len() || poses.len() != directions.len() {
        return Err(invalid(format!(
            "fit_width takes as many poses and directions as observations; got {}, {} and {}",
            observations.len(),
            poses.len(),
            directions.len()
        )));
    }
    let Some(first) = observations.first() else { return Ok(None) };
    let size = (first.inner.width(), first.inner.height());
    if let Some(other) = observations.iter().find(|o| (o.inner.width(), o.inner.height()) != size) {
        let other = (other.inner.width(), other.inner.height());
        return Err(invalid(format!("observations differ in size: {size:?} and {other:?} (width, height)")));
    }
    let camera = match camera {
        Some(camera) if (camera.inner.width(), camera.inner.height()) != size => {
            let camera = (camera.inner.width(), camera.inner.height());
            return Err(invalid(format!(
                "the frames are {size:?} (width, height) but the camera's is {camera:?}"
            )));
        }
        Some(camera) => camera.inner,
        None => Camera::new(size.0, size.1).map_err(body_error)?,
    };
    let facings = directions.iter().map(|&Int(d)| Facing::from_direction(d)).collect::<Result<Vec<_>, _>>();
    let facings = facings.map_err(body_error)?;
    let frames: Vec<_> =
        observations.iter().zip(&poses).zip(facings).map(|((o, p), f)| (&o.inner, p.inner, f)).collect();
    let config = first.config;
    detach(py, || fit(stature.0, &camera, &frames, config))?.map_err(body_error)
}

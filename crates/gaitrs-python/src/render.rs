//! `render` and `landmarks`: a posed model through a camera, as numpy arrays.

use gaitrs_body::{BACKGROUND, Facing, Landmarks, Projection, SideLandmarks, floor};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{body_error, detach, guard};
use crate::model::{PyBodyModel, PyCamera};
use crate::number::{Int, Real};
use crate::pose::PyPose;

/// A uint8 `height × width` numpy image.
type Image<'py> = Bound<'py, PyArray2<u8>>;

/// Renders `model` at `pose` through `camera`, facing `direction` (+1 image right, −1 image
/// left). Returns `(mask, labels)`, both uint8 `height × width`: mask 255 on the body, labels
/// 0 for background and `i + 1` for part `PART_NAMES[i]`, far limbs hidden behind nearer parts.
#[pyfunction]
#[pyo3(signature = (model, pose, camera, direction = Int(1)))]
pub fn render<'py>(
    py: Python<'py>,
    model: &PyBodyModel,
    pose: &PyPose,
    camera: &PyCamera,
    direction: Int,
) -> PyResult<(Image<'py>, Image<'py>)> {
    let facing = Facing::from_direction(direction.0).map_err(body_error)?;
    let (model, pose, camera) = (&model.inner, &pose.inner, &camera.inner);
    let (mask, labels) = detach(py, || {
        let labels = Projection::render(model, pose, camera, facing).labels();
        let mask = labels.iter().map(|&label| if label == BACKGROUND { 0 } else { 255 }).collect();
        (mask, labels)
    })?;
    let shape = [camera.height(), camera.width()];
    let image = |data: Vec<u8>| PyArray1::from_vec(py, data).reshape(shape);
    Ok((image(mask)?, image(labels)?))
}

/// The image points `(x, y)` of the joints, heels and toes of `model` at `pose`: a dict keyed
/// `hip_l`, `knee_l`, `ankle_l`, `heel_l`, `toe_l`, `shoulder_l`, `elbow_l`, `wrist_l` and the
/// same with `_r`.
#[pyfunction]
#[pyo3(signature = (model, pose, camera, direction = Int(1)))]
pub fn landmarks<'py>(
    py: Python<'py>,
    model: &PyBodyModel,
    pose: &PyPose,
    camera: &PyCamera,
    direction: Int,
) -> PyResult<Bound<'py, PyDict>> {
    let facing = Facing::from_direction(direction.0).map_err(body_error)?;
    let points = guard(|| Ok(Landmarks::of_pose(&model.inner, &pose.inner, &camera.inner, facing)))?;
    let dict = PyDict::new(py);
    for (suffix, side) in [("l", &points.left), ("r", &points.right)] {
        for (name, point) in named(side) {
            dict.set_item(format!("{name}_{suffix}"), point)?;
        }
    }
    Ok(dict)
}

/// One side's landmarks with their names.
fn named(side: &SideLandmarks) -> [(&'static str, (f64, f64)); 8] {
    [
        ("hip", side.hip),
        ("knee", side.knee),
        ("ankle", side.ankle),
        ("heel", side.heel),
        ("toe", side.toe),
        ("shoulder", side.shoulder),
        ("elbow", side.elbow),
        ("wrist", side.wrist),
    ]
    .map(|(name, point)| (name, (point.x, point.y)))
}

/// `pose` moved vertically so that the body's lowest point touches a level floor, given by
/// `floor_row`, the image row where the floor crosses the walking plane.
#[pyfunction]
pub fn place_on_floor(
    model: &PyBodyModel,
    pose: &PyPose,
    camera: &PyCamera,
    floor_row: Real,
) -> PyResult<PyPose> {
    let mut placed = pose.inner;
    placed.y = guard(|| Ok(floor::pose_y_on_floor(&model.inner, &pose.inner, &camera.inner, floor_row.0)))?;
    PyPose::checked(placed)
}

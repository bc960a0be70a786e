//! `Floor`: which foot is the near one, told by a run's footprints (`gaitrs_track::footing`).

use gaitrs_body::Facing;
use gaitrs_track::footing::{Floor, FloorConfig, Sole};
use pyo3::prelude::*;

use crate::errors::invalid;
use crate::number::Real;

/// A sole as Python sees it: `(first column, last column, model sole's lowest row, silhouette's
/// sole row or None)`.
pub type SoleTuple = (f64, f64, f64, Option<f64>);

/// A sole as Python gives it back ([`SoleTuple`], any real numbers).
type SoleInput = (Real, Real, Real, Option<Real>);

/// `sole` as Python sees it.
pub fn sole_tuple(sole: Sole) -> SoleTuple {
    (sole.columns.0, sole.columns.1, sole.model_row, sole.image_row)
}

/// A sole from Python, or why not: every number finite, the columns in order.
fn sole_from((first, last, model_row, image_row): SoleInput) -> PyResult<Sole> {
    let numbers = [first.0, last.0, model_row.0, image_row.map_or(0.0, |r| r.0)];
    if numbers.iter().any(|n| !n.is_finite()) || first.0 > last.0 {
        return Err(invalid(format!(
            "a sole is (first column, last column, model row, image row or None), finite, in order; got {numbers:?}"
        )));
    }
    Ok(Sole { columns: (first.0, last.0), model_row: model_row.0, image_row: image_row.map(|r| r.0) })
}

/// The footprints of one run of frames: each frame's foot standing lower in the silhouette,
/// where the model's foot stood still since the frame before. The near foot, nearer the camera,
/// stands lower in the image: `verdict()` says by how much the footprints of the foot labelled
/// near stand below the other's, and how surely.
#[pyclass(name = "Floor", module = "gaitrs")]
pub struct PyFloor {
    inner: Floor,
}

#[pymethods]
impl PyFloor {
    #[new]
    fn new() -> PyFloor {
        PyFloor { inner: Floor::new(FloorConfig::default()) }
    }

    /// Takes the next frame's `soles` (left, right; as `_Tracker.soles` gives them, None for a
    /// frame without a pose) and its `direction` (+1 facing image right, whose right side is
    /// the near one; -1 left).
    #[pyo3(signature = (soles, direction = 1))]
    fn push(&mut self, soles: Option<[SoleInput; 2]>, direction: i64) -> PyResult<()> {
        let soles = match soles {
            None => None,
            Some([left, right]) => Some([sole_from(left)?, sole_from(right)?]),
        };
        let facing = if direction > 0 { Facing::Right } else { Facing::Left };
        self.inner.push(soles.as_ref(), facing);
        Ok(())
    }

    /// `(lower, t)`: pixels the near foot's footprints stand below the far one's, and that over
    /// its standard error (a stance's footprints counted once); None until each foot has three.
    fn verdict(&self) -> Option<(f64, f64)> {
        self.inner.verdict().map(|v| (v.lower, v.t))
    }

    /// Forgets the run's footprints.
    fn reset(&mut self) {
        self.inner.reset();
    }
}

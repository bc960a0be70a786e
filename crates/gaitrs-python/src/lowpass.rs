//! `lowpass`: the joint-angle curves' zero-lag Butterworth low-pass
//! (`gaitrs_track::Butterworth`) over the columns of a numpy array.

use numpy::ndarray::Array2;
use numpy::{PyArray2, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;

use crate::errors::{detach, invalid};

/// `values` (float64, `samples × curves`) with each column filtered forward and backward by a
/// Butterworth low-pass of `order` cut off at `cutoff` Hz, the samples taken `rate` times a
/// second: scipy's `sosfiltfilt(butter(order, cutoff, fs=rate, output="sos"), values, axis=0,
/// padlen=min(3 * (2 * sections + 1), samples - 1))`.
#[pyfunction]
pub fn lowpass<'py>(
    py: Python<'py>,
    values: PyReadonlyArray2<'py, f64>,
    order: usize,
    cutoff: f64,
    rate: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let filter = gaitrs_track::Butterworth::new(order, cutoff, rate).map_err(|e| invalid(e.to_string()))?;
    let values = values.as_array().to_owned();
    if values.iter().any(|v| !v.is_finite()) {
        return Err(invalid("lowpass takes finite values only".to_string()));
    }
    let filtered = detach(py, move || {
        let mut out = Array2::zeros(values.raw_dim());
        for (column, mut target) in values.columns().into_iter().zip(out.columns_mut()) {
            let curve: Vec<f64> = column.iter().copied().collect();
            target.iter_mut().zip(filter.filtfilt(&curve)).for_each(|(t, v)| *t = v);
        }
        out
    })?;
    Ok(filtered.to_pyarray(py))
}

//! `shadow_pixels`: the shadow test of `gaitrs.shadow.ShadowTest` on a blob's crop.

use numpy::ndarray::{ArrayView2, ArrayView3, Axis};
use numpy::{PyArray1, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{guard, invalid};
use crate::halo::row;

/// Pixels as numpy arrays of rows and of columns.
type Pixels<'py> = (Bound<'py, PyArray1<isize>>, Bound<'py, PyArray1<isize>>);

/// The `(rows, columns)`, in raster order, of the pixels of a crop that are on the blob
/// (`mask` nonzero, uint8 `height × width`), whose every channel of `image` lies within
/// `[low, high]` (the ratio test's levels) and whose chromaticity (each channel's share of the
/// sum, of levels plus one) is within `chroma` of `background`'s: uint8 `height × width × 3`
/// each; the arithmetic is numpy's in float32.
#[pyfunction]
pub fn shadow_pixels<'py>(
    py: Python<'py>,
    image: PyReadonlyArray3<'py, u8>,
    bounds: (PyReadonlyArray3<'py, u8>, PyReadonlyArray3<'py, u8>),
    background: PyReadonlyArray3<'py, u8>,
    mask: PyReadonlyArray2<'py, u8>,
    chroma: f32,
) -> PyResult<Pixels<'py>> {
    let shape = image.shape().to_vec();
    let colours = [bounds.0.shape(), bounds.1.shape(), background.shape()];
    if shape[2] != 3 || colours.iter().any(|&other| other != &shape[..]) || mask.shape() != &shape[..2] {
        return Err(invalid(format!(
            "shadow_pixels takes colour crops of one shape and a mask of it: got {shape:?}, {:?}, {:?}, {:?} and {:?}",
            colours[0],
            colours[1],
            colours[2],
            mask.shape()
        )));
    }
    let crop = Crop {
        image: image.as_array(),
        low: bounds.0.as_array(),
        high: bounds.1.as_array(),
        background: background.as_array(),
        mask: mask.as_array(),
    };
    let (rows, columns) = guard(|| Ok(crop.shadows(chroma)))?;
    Ok((PyArray1::from_vec(py, rows), PyArray1::from_vec(py, columns)))
}

/// [`shadow_pixels`]'s arrays.
struct Crop<'a> {
    image: ArrayView3<'a, u8>,
    low: ArrayView3<'a, u8>,
    high: ArrayView3<'a, u8>,
    background: ArrayView3<'a, u8>,
    mask: ArrayView2<'a, u8>,
}

impl Crop<'_> {
    /// The shadow pixels, as rows and columns.
    fn shadows(&self, chroma: f32) -> (Vec<isize>, Vec<isize>) {
        let (mut rows, mut columns) = (Vec::new(), Vec::new());
        for y in 0..self.mask.nrows() {
            let mask = row(self.mask.row(y));
            let [image, low, high, background] = [&self.image, &self.low, &self.high, &self.background]
                .map(|crop| row(crop.index_axis(Axis(0), y)));
            for (x, _) in mask.iter().enumerate().filter(|&(_, &on)| on != 0) {
                let at = 3 * x..3 * x + 3;
                let pixel = &image[at.clone()];
                let darker = (0..3).all(|c| (low[at.start + c]..=high[at.start + c]).contains(&pixel[c]));
                if darker && shift(pixel, &background[at]) <= chroma {
                    rows.push(y as isize);
                    columns.push(x as isize);
                }
            }
        }
        (rows, columns)
    }
}

/// The largest change of a channel's share from `background` to `pixel` (sums of whole
/// numbers: exact).
fn shift(pixel: &[u8], background: &[u8]) -> f32 {
    let levels = |pixel: &[u8]| [0, 1, 2].map(|c| f32::from(pixel[c]) + 1.0);
    let (a, b) = (levels(pixel), levels(background));
    let (sum_a, sum_b) = (a[0] + a[1] + a[2], b[0] + b[1] + b[2]);
    let shift = [0, 1, 2].map(|c| (a[c] / sum_a - b[c] / sum_b).abs());
    shift[0].max(shift[1]).max(shift[2])
}

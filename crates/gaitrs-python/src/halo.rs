//! `halo_blends`: the per-pixel test of `gaitrs.halo.HaloTrim`, after OpenCV's distance
//! transforms.

use std::borrow::Cow;

use numpy::ndarray::{ArrayView, ArrayView2, ArrayView3, Axis, Dimension};
use numpy::{PyArray1, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{guard, invalid};

/// The halo test's settings: `(band, core, reach, alpha, min_contrast²)`.
type Settings = (f32, f32, f32, f32, f32);

/// Pixels as numpy arrays of rows and of columns.
type Pixels<'py> = (Bound<'py, PyArray1<isize>>, Bound<'py, PyArray1<isize>>);

/// The `(rows, columns)` of the pixels `HaloTrim` drops from a crop, in raster order: those
/// with `0 < inside <= band` and `to_core <= reach` whose colour in `image` lies less than
/// `alpha` of the way from `background`'s to that of their nearest core pixel, and less than
/// `alpha` of it the other way (a pixel changed further away is another material; `labels`
/// numbers the core pixels, `inside >= core`, from 1 in raster order), where that core pixel
/// differs from the background by `min_contrast` or more (its square is the last setting). `inside` and `to_core` are float32
/// and `labels` int32 `height × width`, `image` and `background` uint8 `height × width × 3`;
/// the arithmetic is numpy's in float32 (every sum a whole number, exact).
#[pyfunction]
pub fn halo_blends<'py>(
    py: Python<'py>,
    inside: PyReadonlyArray2<'py, f32>,
    to_core: PyReadonlyArray2<'py, f32>,
    labels: PyReadonlyArray2<'py, i32>,
    image: PyReadonlyArray3<'py, u8>,
    background: PyReadonlyArray3<'py, u8>,
    settings: Settings,
) -> PyResult<Pixels<'py>> {
    let shape = inside.shape().to_vec();
    let same = |other: &[usize]| other[..2] == shape[..];
    let colour = |other: &[usize]| same(other) && other[2] == 3;
    if !(same(to_core.shape()) && same(labels.shape()) && colour(image.shape()) && colour(background.shape()))
    {
        return Err(invalid(format!(
            "halo_blends takes maps of one shape and colour crops of it: got {shape:?}, {:?}, {:?}, {:?} and {:?}",
            to_core.shape(),
            labels.shape(),
            image.shape(),
            background.shape()
        )));
    }
    let maps = Maps {
        inside: inside.as_array(),
        to_core: to_core.as_array(),
        labels: labels.as_array(),
        image: image.as_array(),
        background: background.as_array(),
    };
    let (rows, columns) = guard(|| maps.blends(settings))?;
    Ok((PyArray1::from_vec(py, rows), PyArray1::from_vec(py, columns)))
}

/// [`halo_blends`]'s arrays.
struct Maps<'a> {
    inside: ArrayView2<'a, f32>,
    to_core: ArrayView2<'a, f32>,
    labels: ArrayView2<'a, i32>,
    image: ArrayView3<'a, u8>,
    background: ArrayView3<'a, u8>,
}

impl Maps<'_> {
    /// The pixels dropped, as rows and columns.
    fn blends(
        &self,
        (band, core, reach, alpha, min_contrast): Settings,
    ) -> PyResult<(Vec<isize>, Vec<isize>)> {
        let cores = self.cores(core);
        let (mut rows, mut columns) = (Vec::new(), Vec::new());
        for y in 0..self.inside.nrows() {
            let (inside, to_core, labels) =
                (row(self.inside.row(y)), row(self.to_core.row(y)), row(self.labels.row(y)));
            let image = row(self.image.index_axis(Axis(0), y));
            let background = row(self.background.index_axis(Axis(0), y));
            for (x, (&d, &to_core)) in inside.iter().zip(to_core.iter()).enumerate() {
                if !(d > 0.0 && d <= band && to_core <= reach) {
                    continue;
                }
                let label = labels[x];
                let Some(&(cy, cx)) = usize::try_from(label - 1).ok().and_then(|i| cores.get(i)) else {
                    return Err(invalid(format!(
                        "label {label} numbers none of the {} core pixels",
                        cores.len()
                    )));
                };
                let walker = [0, 1, 2].map(|c| self.image[[cy, cx, c]]);
                let (contrast, blend) =
                    blend(&image[3 * x..3 * x + 3], walker, &background[3 * x..3 * x + 3]);
                if contrast >= min_contrast && -alpha < blend && blend < alpha {
                    rows.push(y as isize);
                    columns.push(x as isize);
                }
            }
        }
        Ok((rows, columns))
    }

    /// The core pixels, `inside >= core`, in raster order (the order `labels` numbers them in).
    fn cores(&self, core: f32) -> Vec<(usize, usize)> {
        let mut cores = Vec::new();
        for y in 0..self.inside.nrows() {
            let inside = row(self.inside.row(y));
            cores.extend(inside.iter().enumerate().filter(|&(_, &d)| d >= core).map(|(x, _)| (y, x)));
        }
        cores
    }
}

/// The squared contrast of the `walker`'s colour with the `background`'s, and the fraction of
/// it that `pixel` has changed by (projected on it), each of the three channels in turn.
fn blend(pixel: &[u8], walker: [u8; 3], background: &[u8]) -> (f32, f32) {
    let (mut contrast, mut dot) = (0.0f32, 0.0f32);
    for c in 0..3 {
        let back = f32::from(background[c]);
        let (change, walker) = (f32::from(pixel[c]) - back, f32::from(walker[c]) - back);
        contrast += walker * walker;
        dot += change * walker;
    }
    (contrast, dot / contrast.max(1e-6))
}

/// One row of a crop (a lane, or a colour row's pixels one after another) as a slice: borrowed
/// when contiguous, as a crop's rows are, copied otherwise. A loop over slices runs about four
/// times as fast as one indexing the crop pixel by pixel.
pub(crate) fn row<'a, A: Clone, D: Dimension>(view: ArrayView<'a, A, D>) -> Cow<'a, [A]> {
    match view.to_slice() {
        Some(slice) => Cow::Borrowed(slice),
        None => Cow::Owned(view.iter().cloned().collect()),
    }
}

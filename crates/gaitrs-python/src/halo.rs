//! `halo_blends`: the per-pixel test of `gaitrs.halo.HaloTrim`, after OpenCV's distance
//! transforms.

use numpy::ndarray::{ArrayView2, ArrayView3};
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
        let cores: Vec<(usize, usize)> =
            self.inside.indexed_iter().filter(|&(_, &d)| d >= core).map(|(at, _)| at).collect();
        let (mut rows, mut columns) = (Vec::new(), Vec::new());
        for ((y, x), &d) in self.inside.indexed_iter() {
            if !(d > 0.0 && d <= band && self.to_core[[y, x]] <= reach) {
                continue;
            }
            let label = self.labels[[y, x]];
            let Some(&(cy, cx)) = usize::try_from(label - 1).ok().and_then(|i| cores.get(i)) else {
                return Err(invalid(format!(
                    "label {label} numbers none of the {} core pixels",
                    cores.len()
                )));
            };
            let (mut contrast, mut dot) = (0.0f32, 0.0f32);
            for c in 0..3 {
                let back = f32::from(self.background[[y, x, c]]);
                let (change, walker) =
                    (f32::from(self.image[[y, x, c]]) - back, f32::from(self.image[[cy, cx, c]]) - back);
                contrast += walker * walker;
                dot += change * walker;
            }
            let blend = dot / contrast.max(1e-6);
            if contrast >= min_contrast && -alpha < blend && blend < alpha {
                rows.push(y as isize);
                columns.push(x as isize);
            }
        }
        Ok((rows, columns))
    }
}

//! `draw_label_outline`: a label image's outlines drawn over a colour image, for the overlay.

use numpy::{PyReadonlyArray2, PyReadwriteArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{guard, invalid};
use crate::image::Image;

/// Colours, in place, each pixel of `image` (uint8 `height × width × channels`) on the outline
/// of `labels` (uint8 `height × width`) with `palette[label]` (uint8 `labels × channels`, a row
/// for every label present): the nonzero pixels with a 4-neighbour of another label (0
/// included) inside the image; pixels past the image's border count as no neighbour.
#[pyfunction]
pub fn draw_label_outline(
    mut image: PyReadwriteArray3<'_, u8>,
    labels: &Bound<'_, PyAny>,
    palette: PyReadonlyArray2<'_, u8>,
) -> PyResult<()> {
    let labels = Image::extract("labels", labels)?;
    let (height, width) = labels.shape();
    let (shape, colours) = (image.shape().to_vec(), palette.shape()[1]);
    if shape[..2] != [height, width] || shape[2] != colours {
        return Err(invalid(format!(
            "the image must be {height}×{width}×{colours} for labels {height}×{width} and a palette of \
             {colours} channels; got {shape:?}"
        )));
    }
    let (pixels, palette) = (labels.pixels(), palette.as_array());
    let outline = guard(|| Ok(outline(&pixels, width, height)))?;
    if let Some(&(_, _, label)) = outline.iter().find(|&&(_, _, label)| label as usize >= palette.nrows()) {
        return Err(invalid(format!("label {label} has no colour in a palette of {} rows", palette.nrows())));
    }
    let mut image = image.as_array_mut();
    for (y, x, label) in outline {
        for channel in 0..colours {
            image[[y, x, channel]] = palette[[label as usize, channel]];
        }
    }
    Ok(())
}

/// The outline pixels `(row, column, label)` of row-major `labels`, in raster order.
fn outline(labels: &[u8], width: usize, height: usize) -> Vec<(usize, usize, u8)> {
    let mut pixels = Vec::new();
    for y in 0..height {
        let row = &labels[y * width..(y + 1) * width];
        if row.iter().fold(0, |any, &label| any | label) == 0 {
            continue; // most rows are empty: or-ed without a branch, this is vectorized
        }
        let first = row.iter().position(|&label| label != 0).expect("a nonzero row");
        let last = row.iter().rposition(|&label| label != 0).expect("a nonzero row");
        let above = (y > 0).then(|| &labels[(y - 1) * width..y * width]);
        let below = (y + 1 < height).then(|| &labels[(y + 1) * width..(y + 2) * width]);
        for x in first..=last {
            let label = row[x];
            let differs = |other: Option<&u8>| other.is_some_and(|&other| other != label);
            if label != 0
                && ((x > 0 && row[x - 1] != label)
                    || differs(row.get(x + 1))
                    || differs(above.map(|r| &r[x]))
                    || differs(below.map(|r| &r[x])))
            {
                pixels.push((y, x, label));
            }
        }
    }
    pixels
}

//! numpy images in, borrowed without a copy where their layout allows.

use std::borrow::Cow;

use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::invalid;

/// A read-only uint8 `height × width` image from Python.
pub struct Image<'py> {
    array: PyReadonlyArray2<'py, u8>,
}

impl<'py> Image<'py> {
    /// Takes `value` as a 2-D uint8 numpy array, or says clearly what it is instead.
    pub fn extract(name: &str, value: &Bound<'py, PyAny>) -> PyResult<Image<'py>> {
        match value.extract::<PyReadonlyArray2<'py, u8>>() {
            Ok(array) => Ok(Image { array }),
            Err(_) => Err(invalid(format!(
                "{name} must be a 2-D uint8 numpy array (height, width); got {}",
                describe(value)
            ))),
        }
    }

    /// `(height, width)`.
    pub fn shape(&self) -> (usize, usize) {
        let shape = self.array.shape();
        (shape[0], shape[1])
    }

    /// The pixels, row-major: borrowed when the array is C-contiguous, else copied.
    pub fn pixels(&self) -> Cow<'_, [u8]> {
        match self.array.as_slice() {
            Ok(slice) => Cow::Borrowed(slice),
            Err(_) => Cow::Owned(self.array.as_array().iter().copied().collect()),
        }
    }
}

/// What a Python value is, for an error message: dtype and shape of an array, else its type.
fn describe(value: &Bound<'_, PyAny>) -> String {
    let attribute = |name: &str| value.getattr(name).and_then(|a| a.str().map(|s| s.to_string()));
    match (attribute("dtype"), attribute("shape")) {
        (Ok(dtype), Ok(shape)) => format!("dtype {dtype}, shape {shape}"),
        _ => value.get_type().name().map_or_else(|_| "an object".to_string(), |n| n.to_string()),
    }
}

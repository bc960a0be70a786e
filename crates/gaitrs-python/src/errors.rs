//! Rust errors as the Python exceptions of `gaitrs.errors`.

use gaitrs_body::BodyError;
use pyo3::PyErr;

pyo3::import_exception!(gaitrs.errors, InvalidInputError);

/// A body-model error as `gaitrs.errors.InvalidInputError` (a `ValueError`).
pub fn body_error(error: BodyError) -> PyErr {
    InvalidInputError::new_err(error.to_string())
}

//! Rust errors as the Python exceptions of `gaitrs.errors`.

use gaitrs_body::BodyError;
use gaitrs_pef::PefError;
use pyo3::PyErr;

pyo3::import_exception!(gaitrs.errors, InvalidInputError);

/// A body-model error as `gaitrs.errors.InvalidInputError` (a `ValueError`).
pub fn body_error(error: BodyError) -> PyErr {
    InvalidInputError::new_err(error.to_string())
}

/// A PEF error as `gaitrs.errors.InvalidInputError` (a `ValueError`).
pub fn pef_error(error: PefError) -> PyErr {
    InvalidInputError::new_err(error.to_string())
}

/// An `InvalidInputError` with `message`.
pub fn invalid(message: String) -> PyErr {
    InvalidInputError::new_err(message)
}

//! Numbers from Python: whole numbers and reals that a Python `int` of any size may give.

use pyo3::exceptions::PyOverflowError;
use pyo3::prelude::*;

use crate::errors::invalid;

/// Any Python `int` as an `i64`: one that does not fit raises `InvalidInputError`, where pyo3's
/// own conversion raises `OverflowError` (an `ArithmeticError`, neither the `ValueError` nor the
/// `TypeError` the API documents). Bindings check the value's range themselves, so that
/// `-1` or `2**70` for a width or a count reads as the out-of-range value it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Int(pub i64);

impl FromPyObject<'_, '_> for Int {
    type Error = PyErr;

    fn extract(value: Borrowed<'_, '_, PyAny>) -> PyResult<Int> {
        match value.extract::<i64>() {
            Ok(number) => Ok(Int(number)),
            Err(error) if error.is_instance_of::<PyOverflowError>(value.py()) => {
                let bits: u64 = value.call_method0("bit_length")?.extract()?;
                Err(invalid(format!("an integer of {bits} bits is beyond the 64-bit range gaitrs takes")))
            }
            Err(error) => Err(error),
        }
    }
}

/// A Python number as an `f64`; an `int` beyond the floats' range is taken as the infinity it
/// rounds to (pyo3's own conversion raises `OverflowError`), which the bindings' range checks
/// then refuse as `InvalidInputError`, as they refuse `float("inf")`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Real(pub f64);

impl FromPyObject<'_, '_> for Real {
    type Error = PyErr;

    fn extract(value: Borrowed<'_, '_, PyAny>) -> PyResult<Real> {
        match value.extract::<f64>() {
            Ok(number) => Ok(Real(number)),
            Err(error) if error.is_instance_of::<PyOverflowError>(value.py()) => {
                let negative = value.lt(0)?;
                Ok(Real(if negative { f64::NEG_INFINITY } else { f64::INFINITY }))
            }
            Err(error) => Err(error),
        }
    }
}

//! Errors of the body model.

use thiserror::Error;

/// What can be wrong with the arguments of the body model, its poses and its camera.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BodyError {
    /// A number that must be finite is NaN or infinite.
    #[error("{name} must be a finite number, got {value}")]
    NotFinite {
        /// The argument's name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A number lies outside the interval it must lie in.
    #[error("{name} = {value} is outside its valid range [{min}, {max}]")]
    OutOfRange {
        /// The argument's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The smallest valid value.
        min: f64,
        /// The largest valid value.
        max: f64,
    },
    /// A walking direction other than +1 or −1.
    #[error("direction must be +1 (facing image right) or -1 (facing image left), got {0}")]
    InvalidDirection(i64),
}

/// Checks that `value` is finite and within `[min, max]`.
pub(crate) fn check_range(name: &'static str, value: f64, min: f64, max: f64) -> Result<f64, BodyError> {
    if !value.is_finite() {
        return Err(BodyError::NotFinite { name, value });
    }
    if value < min || value > max {
        return Err(BodyError::OutOfRange { name, value, min, max });
    }
    Ok(value)
}

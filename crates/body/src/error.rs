//! Errors of the body model.

use std::fmt;

use thiserror::Error;

/// A number as an error message shows it: as Rust prints it, or in scientific notation when it
/// is huge or tiny (`1e300`, not three hundred digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let value = self.0;
        if value != 0.0 && value.is_finite() && !(1e-6..1e15).contains(&value.abs()) {
            write!(f, "{value:e}")
        } else {
            write!(f, "{value}")
        }
    }
}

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
    #[error("{name} = {} is outside its valid range [{min}, {max}]", Shown(*.value))]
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_numbers_are_shown_short() {
        let shown = |v: f64| Shown(v).to_string();
        assert_eq!(
            (shown(1e300), shown(-2.5e-300), shown(12.5), shown(0.0)),
            ("1e300".into(), "-2.5e-300".into(), "12.5".into(), "0".into())
        );
        let error = check_range("stature", 1e300, 8.0, 20000.0).unwrap_err();
        assert_eq!(error.to_string(), "stature = 1e300 is outside its valid range [8, 20000]");
    }
}

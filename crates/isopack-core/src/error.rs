//! The error of a parameter that failed validation.

use thiserror::Error;

/// A parameter that failed validation. Names the field and the offending
/// value so the user can find it in their input.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid parameter `{field}` = {value}: {reason}")]
pub struct ParamError {
    /// Name of the field as the user wrote it (`kappa`, `nu`, `mu`, ...).
    pub field: &'static str,
    /// The rejected value.
    pub value: f64,
    /// What the value should have been.
    pub reason: &'static str,
}

impl ParamError {
    /// Checks that `value` is finite and strictly positive.
    pub fn positive(field: &'static str, value: f64) -> Result<f64, ParamError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(ParamError {
                field,
                value,
                reason: "must be finite and > 0",
            })
        }
    }

    /// Checks that `value` is finite and non-negative.
    pub fn non_negative(field: &'static str, value: f64) -> Result<f64, ParamError> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(ParamError {
                field,
                value,
                reason: "must be finite and >= 0",
            })
        }
    }
}

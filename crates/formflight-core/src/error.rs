//! Typed errors: every invalid input names its field, the value and what is allowed.

use thiserror::Error;

#[derive(Debug, Clone, Error, PartialEq)]
pub enum FfError {
    /// An input outside its valid domain.
    #[error("{field} = {value}: {allowed}")]
    InvalidInput {
        field: String,
        value: String,
        allowed: String,
    },
    /// A spacecraft went below the surface during the run; what was recorded before is kept.
    #[error("{body} below the surface at t = {t_s} s: |r| = {radius_m:.1} m")]
    Impact {
        t_s: f64,
        body: String,
        radius_m: f64,
    },
    /// The integration produced a non-finite state; what was recorded before is kept.
    #[error("numerical blow-up at t = {t_s} s: state {state}")]
    NumericalBlowup { t_s: f64, state: String },
    /// A body's state left what the models describe (re-entered under drag, or off every
    /// bound Earth orbit: crate::stop_rule); what was recorded before is kept.
    #[error("{body} {reason} at t = {t_s} s: {detail}")]
    Stopped {
        t_s: f64,
        body: String,
        reason: String,
        detail: String,
    },
}

pub type FfResult<T> = Result<T, FfError>;

impl FfError {
    /// The same error with the name of the input field at fault rewritten by `rename`
    /// (e.g. to say which item of a batch it was); other errors pass unchanged.
    pub fn rename_field(self, rename: impl FnOnce(&str) -> String) -> Self {
        match self {
            FfError::InvalidInput {
                field,
                value,
                allowed,
            } => FfError::InvalidInput {
                field: rename(&field),
                value,
                allowed,
            },
            other => other,
        }
    }

    pub fn invalid(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        FfError::InvalidInput {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

/// Reject a non-finite or non-positive scalar.
pub fn require_positive(field: &str, value: f64) -> FfResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FfError::invalid(
            field,
            value,
            "must be a finite number > 0",
        ))
    }
}

/// Reject a non-finite or negative scalar.
pub fn require_non_negative(field: &str, value: f64) -> FfResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(FfError::invalid(
            field,
            value,
            "must be a finite number >= 0",
        ))
    }
}

/// Reject a slice with any non-finite entry.
pub fn require_finite(field: &str, values: &[f64]) -> FfResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(FfError::invalid(
            &format!("{field}[{k}]"),
            values[k],
            "must be finite (no NaN or infinity)",
        )),
    }
}

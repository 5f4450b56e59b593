//! Errors of the model crate.

use thiserror::Error;

/// What can go wrong in the model: always a field and the bound it breaks.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A configuration or sensor field is out of range.
    #[error("field `{field}`: {reason}")]
    Field { field: String, reason: String },
    /// The input is too short or too degenerate for the estimator.
    #[error("{0}")]
    Degenerate(String),
}

impl ModelError {
    /// A [`ModelError::Field`].
    pub fn field(field: &str, reason: &str) -> Self {
        ModelError::Field { field: field.to_string(), reason: reason.to_string() }
    }
}

//! Errors of the analytical stiffness methods.

use thiserror::Error;

use crate::error::GeometryError;

/// Why an analytical stiffness cannot be computed for the given input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StiffnessError {
    /// A parameter outside its valid range (non-positive modulus, NaN angle, ...).
    #[error("{param} = {}: {valid}", crate::error::g6(*.value))]
    InvalidParameter {
        param: &'static str,
        value: f64,
        valid: String,
    },
    /// A crack that does not fit the tooth or leaves the method's validity.
    #[error("crack: {0}")]
    Crack(String),
    /// The gear or pair lies outside what the method models (tip relief, an
    /// internal pair for a fit made for external gears, ...).
    #[error("outside the method's validity: {0}")]
    Unsupported(String),
    /// A request refused up front: its memory estimate exceeds the limit.
    #[error("{0}")]
    Resource(String),
    /// The geometry the method needs could not be built.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

pub type Result<T> = std::result::Result<T, StiffnessError>;

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(param: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(StiffnessError::InvalidParameter {
            param,
            value,
            valid: "must be a finite number > 0".into(),
        })
    }
}

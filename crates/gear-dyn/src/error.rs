//! Errors of gear-dyn; the binding maps them onto `oxgear.errors` classes.
//!
//! [`ModelError`] is the lumped planetary set's; [`DynError`] that of the integrators,
//! tables and spur model: `InvalidParameter` and `Table` map to `InputError`,
//! `Lumped` (the planetary set's parameters) to `InputError`, `OutOfRange` to
//! `RangeError`, `Convergence` to `ConvergenceError`, `Numerical` to
//! `NumericalError`; `AtStep` adds the step and time to any of them.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A model parameter outside its valid range.
    #[error("{param} = {value}: {valid}")]
    InvalidParameter {
        param: String,
        value: f64,
        valid: String,
    },
}

pub(crate) fn check_positive(param: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter {
            param: param.into(),
            value,
            valid: "must be a finite number > 0".into(),
        })
    }
}

pub(crate) fn check_non_negative(param: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter {
            param: param.into(),
            value,
            valid: "must be a finite number >= 0".into(),
        })
    }
}

// -- integrators, tables, spur model

#[derive(Debug, Clone, PartialEq, Error)]
pub enum DynError {
    /// A parameter outside its valid range.
    #[error("{param} = {value}: {valid}")]
    InvalidParameter {
        param: &'static str,
        value: f64,
        valid: String,
    },
    /// A stiffness table that cannot be interpolated as given (shape, ordering,
    /// coverage of the period).
    #[error("{0}")]
    Table(String),
    /// A table look-up outside the range the table covers, with extrapolation off.
    #[error(
        "{variable} = {value:.6e} lies outside the table range [{lo:.6e}, {hi:.6e}]{}",
        hint
    )]
    OutOfRange {
        variable: &'static str,
        value: f64,
        lo: f64,
        hi: f64,
        hint: &'static str,
    },
    /// A per-step fixed-point iteration that reached its cap.
    #[error("the fixed-point iteration did not converge in {iterations} iterations: {detail}; reduce dt or raise max_iterations")]
    Convergence { iterations: usize, detail: String },
    /// A failed computation: singular effective matrix, non-finite state, ...
    #[error("{0}")]
    Numerical(String),
    /// A parameter of the lumped planetary set (planetary model).
    #[error(transparent)]
    Lumped(#[from] ModelError),
    /// Any of the above, raised while integrating `step` (time `time`).
    #[error("at step {step} (t = {time:.9} s): {source}")]
    AtStep {
        step: usize,
        time: f64,
        source: Box<DynError>,
    },
}

impl DynError {
    /// Wraps the error with the step and time it occurred at (once: an error that
    /// already names its step is returned unchanged).
    pub fn at_step(self, step: usize, time: f64) -> Self {
        match self {
            e @ DynError::AtStep { .. } => e,
            e => DynError::AtStep {
                step,
                time,
                source: Box::new(e),
            },
        }
    }

    /// The underlying error, without the step context.
    pub fn root(&self) -> &DynError {
        match self {
            DynError::AtStep { source, .. } => source.root(),
            e => e,
        }
    }
}

/// `Result<T>` of the integrators, tables and spur model (the error type defaults to
/// [`DynError`]).
pub type Result<T, E = DynError> = std::result::Result<T, E>;

/// Checks `value` is finite and strictly positive.
pub fn positive(param: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DynError::InvalidParameter {
            param,
            value,
            valid: "must be a finite number > 0".into(),
        })
    }
}

/// Checks `value` is finite and not negative.
pub fn non_negative(param: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(DynError::InvalidParameter {
            param,
            value,
            valid: "must be a finite number >= 0".into(),
        })
    }
}

/// Checks `value` is finite and lies in `[lo, hi]`.
pub fn in_range(param: &'static str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(DynError::InvalidParameter {
            param,
            value,
            valid: format!("must lie in [{lo}, {hi}]"),
        })
    }
}

//! Maps the engine's error enums onto the Python exception hierarchy defined in
//! `python/oxgear/errors.py` (kept in Python so that user-input errors can be both
//! `oxgear.InputError` and `ValueError`, which `create_exception!` cannot express).

use gear_fe::error::g6;
use gear_fe::{GeometryError, StiffnessError};
use pyo3::prelude::*;
use pyo3::types::PyType;

/// A Python exception of class `oxgear.errors.<class>` carrying `msg`.
pub fn oxgear_err(py: Python<'_>, class: &str, msg: String) -> PyErr {
    let msg = shorten_numbers(&msg);
    let ty = py
        .import("oxgear.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from));
    match ty {
        Ok(ty) => PyErr::from_type(ty, msg),
        Err(e) => e,
    }
}

/// Rewrites every decimal of more than 16 characters (or integer of more than 24) in
/// `msg` as `%.6g` would print it.
/// Rust's `{}` writes every decimal digit of an f64, so a subnormal input formatted
/// with it somewhere in the engine would otherwise fill a message with hundreds of
/// zeros; the engine's own messages use [`g6`], this is the net under them.
fn shorten_numbers(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len());
    let mut rest = msg;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let len = tail
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(tail.len());
        let number = &tail[..len];
        match number.parse::<f64>() {
            Ok(v) if len > 24 || (len > 16 && number.contains('.')) => out.push_str(&g6(v)),
            _ => out.push_str(number),
        }
        rest = &tail[len..];
    }
    out.push_str(rest);
    out
}

/// Conversion of an engine error into the matching `oxgear` exception.
pub trait IntoPyErrWith {
    fn into_py_err(self, py: Python<'_>) -> PyErr;
}

impl IntoPyErrWith for GeometryError {
    fn into_py_err(self, py: Python<'_>) -> PyErr {
        let class = match &self {
            GeometryError::InvalidParameter { .. } => "GeometryError",
            GeometryError::Undercut(_) => "UndercutError",
            GeometryError::PointedTip(_) => "PointedToothError",
            GeometryError::Interference(_) => "InterferenceError",
            GeometryError::ContactRatio { .. } => "ContactRatioError",
            GeometryError::Assembly(_) => "AssemblyError",
        };
        oxgear_err(py, class, self.to_string())
    }
}

impl IntoPyErrWith for StiffnessError {
    fn into_py_err(self, py: Python<'_>) -> PyErr {
        let class = match &self {
            StiffnessError::InvalidParameter { .. } | StiffnessError::Unsupported(_) => {
                "InputError"
            }
            StiffnessError::Crack(_) => "CrackError",
            StiffnessError::Resource(_) => "ResourceError",
            StiffnessError::Geometry(g) => return g.clone().into_py_err(py),
        };
        oxgear_err(py, class, self.to_string())
    }
}

/// `Result` adaptor: `core_call().py_err(py)?`.
pub trait PyResultExt<T> {
    fn py_err(self, py: Python<'_>) -> PyResult<T>;
}

impl<T, E: IntoPyErrWith> PyResultExt<T> for Result<T, E> {
    fn py_err(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| e.into_py_err(py))
    }
}

/// Runs `f` without the GIL and turns a Rust panic into `oxgear.InternalError`
/// instead of letting it cross into Python as a `PanicException`.
pub fn detached<T: Send, F: FnOnce() -> T + Send>(py: Python<'_>, f: F) -> PyResult<T> {
    let out = py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
    out.map_err(|payload| panic_err(py, payload))
}

/// Like [`detached`] for short calls that keep the GIL (they may build Python
/// objects): a panic becomes `oxgear.InternalError`.
pub fn guarded<T, F: FnOnce() -> PyResult<T>>(py: Python<'_>, f: F) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .unwrap_or_else(|payload| Err(panic_err(py, payload)))
}

fn panic_err(py: Python<'_>, payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    oxgear_err(
        py,
        "InternalError",
        format!("internal error in the oxgear engine (please report): {what}"),
    )
}

#[cfg(test)]
mod tests {
    use super::shorten_numbers;

    #[test]
    fn long_decimals_are_shortened_and_the_rest_kept() {
        let tiny = format!("profile_shift_coef = {}: bad", 5e-324);
        assert!(tiny.len() > 300);
        assert_eq!(
            shorten_numbers(&tiny),
            "profile_shift_coef = 4.94066e-324: bad"
        );
        assert_eq!(shorten_numbers(&format!("w = {}", 1e300)), "w = 1e300");
        let keep = "teeth = 9223372036854775808 with x = 0.25 at 1.5e-3 m (pair 7)";
        assert_eq!(shorten_numbers(keep), keep);
        // A sign in front of a number stays where it is.
        assert_eq!(shorten_numbers(&format!("x = -{}", 1e-300)), "x = -1e-300");
    }
}

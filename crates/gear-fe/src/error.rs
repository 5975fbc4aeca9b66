//! Error types of gear-fe. The binding crate maps each variant to a Python
//! exception class of the `oxgear.errors` hierarchy (all of them `ValueError`s).

use thiserror::Error;

/// A gear, pair or planetary set that cannot exist as specified.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A parameter outside its valid range (non-positive size, NaN, ...).
    #[error("{param} = {}: {valid}", g6(*.value))]
    InvalidParameter {
        param: &'static str,
        value: f64,
        valid: String,
    },
    /// The generating cutter undercuts the involute.
    #[error("undercut: {0}")]
    Undercut(String),
    /// The tooth is pointed (or negative) at the tip circle.
    #[error("pointed tooth: {0}")]
    PointedTip(String),
    /// A tooth tip reaches into the fillet, the base circle or the mating teeth.
    #[error("interference: {0}")]
    Interference(String),
    /// The transverse contact ratio is below one: the pair cannot transmit motion.
    #[error("contact ratio {value:.4} < 1: {detail}")]
    ContactRatio { value: f64, detail: String },
    /// A planetary set that cannot be assembled (spacing, coaxiality, collisions).
    #[error("assembly: {0}")]
    Assembly(String),
}

pub type Result<T> = std::result::Result<T, GeometryError>;

/// A number as C's `%.6g` prints it (six significant digits, exponent form outside
/// [1e-4, 1e6)): Rust's `{}` writes every decimal digit, so a subnormal would fill
/// hundreds of characters of an error message.
pub fn g6(v: f64) -> String {
    let a = v.abs();
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let trim = |s: String| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        trim(format!("{v:.decimals$}"))
    } else {
        let s = format!("{v:.5e}");
        let (mantissa, exponent) = s.split_once('e').expect("exponent form");
        format!("{}e{exponent}", trim(mantissa.to_string()))
    }
}

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(param: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GeometryError::InvalidParameter {
            param,
            value,
            valid: "must be a finite number > 0".into(),
        })
    }
}

/// Checks `value` is finite and lies in `[lo, hi]`.
pub(crate) fn in_range(param: &'static str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(GeometryError::InvalidParameter {
            param,
            value,
            valid: format!("must lie in [{}, {}]", g6(lo), g6(hi)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::g6;

    #[test]
    fn numbers_print_as_percent_six_g() {
        let cases = [
            (0.0, "0"),
            (1.0, "1"),
            (-2.5, "-2.5"),
            (123456.0, "123456"),
            (1234567.0, "1.23457e6"),
            (0.000123456789, "0.000123457"),
            (0.0000123, "1.23e-5"),
            (5e-324, "4.94066e-324"),
            (1e300, "1e300"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
        ];
        for (v, want) in cases {
            assert_eq!(g6(v), want, "{v:e}");
        }
    }

    #[test]
    fn a_subnormal_parameter_gives_a_short_message() {
        let e = super::GeometryError::InvalidParameter {
            param: "module",
            value: 5e-324,
            valid: "must be > 1e-6".into(),
        };
        assert_eq!(e.to_string(), "module = 4.94066e-324: must be > 1e-6");
    }
}

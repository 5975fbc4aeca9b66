//! The memory budget of a factorisation: a request whose Cholesky factor would not fit
//! is refused before the numeric factorisation starts (the symbolic analysis already
//! knows the factor's size), instead of swapping for minutes and being killed.
//!
//! The limit is `OXGEAR_MAX_MEMORY` (bytes, or with a K/M/G/T suffix, powers of 1024)
//! when set, otherwise three quarters of the machine's physical memory.

use crate::fe_error::{FeError, FeResult};

/// Used when neither the environment nor `/proc/meminfo` gives a limit.
const FALLBACK_LIMIT: usize = 16 << 30;

/// The memory limit of one factorisation, in bytes.
pub fn memory_limit() -> FeResult<usize> {
    match std::env::var("OXGEAR_MAX_MEMORY") {
        Ok(s) => parse_bytes(&s).ok_or_else(|| FeError::InvalidParameter {
            param: "OXGEAR_MAX_MEMORY",
            value: f64::NAN,
            valid: format!("{s:?} is not a size: a positive number of bytes, optionally with a K, M, G or T suffix (e.g. 8G)"),
        }),
        Err(_) => Ok(physical_memory().map_or(FALLBACK_LIMIT, |total| total / 4 * 3)),
    }
}

/// Refuses `estimate` bytes for `what` when it exceeds the limit.
pub fn check(what: &str, estimate: usize, limit: usize) -> FeResult<()> {
    if estimate > limit {
        return Err(FeError::MemoryLimit {
            what: what.to_string(),
            estimate: human(estimate),
            limit: human(limit),
        });
    }
    Ok(())
}

/// "8G", "512M", "1.5G", "1000000" -> bytes; None for anything else or a size of zero.
pub fn parse_bytes(s: &str) -> Option<usize> {
    let s = s.trim();
    let (number, scale) = match s.char_indices().last()? {
        (i, c) if c.is_ascii_alphabetic() => {
            let power = match c.to_ascii_uppercase() {
                'K' => 1,
                'M' => 2,
                'G' => 3,
                'T' => 4,
                _ => return None,
            };
            (&s[..i], 1024f64.powi(power))
        }
        _ => (s, 1.0),
    };
    let value: f64 = number.trim().parse().ok()?;
    let bytes = value * scale;
    (bytes.is_finite() && bytes >= 1.0 && bytes < usize::MAX as f64).then_some(bytes as usize)
}

fn physical_memory() -> Option<usize> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Bytes in binary units, two decimals.
pub fn human(bytes: usize) -> String {
    let mut n = bytes as f64;
    for unit in ["B", "KiB", "MiB", "GiB"] {
        if n < 1024.0 {
            return format!("{n:.2} {unit}");
        }
        n /= 1024.0;
    }
    format!("{n:.2} TiB")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_binary_suffixes() {
        assert_eq!(parse_bytes("1000"), Some(1000));
        assert_eq!(parse_bytes("8G"), Some(8 << 30));
        assert_eq!(parse_bytes(" 512m "), Some(512 << 20));
        assert_eq!(parse_bytes("1.5K"), Some(1536));
        for bad in ["", "G", "-1G", "0", "nan", "1X", "1e400"] {
            assert_eq!(parse_bytes(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn an_estimate_over_the_limit_is_refused_with_both_sizes() {
        assert!(check("x", 10, 10).is_ok());
        let e = check("the Cholesky factor", 3 << 30, 1 << 30).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("3.00 GiB") && msg.contains("1.00 GiB"),
            "{msg}"
        );
    }

    #[test]
    fn the_default_limit_is_positive() {
        assert!(memory_limit().unwrap() > 0);
    }
}

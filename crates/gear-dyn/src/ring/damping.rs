//! Rayleigh damping C = αM + βK: diagonal in the modes (cⱼ = α + βωⱼ²), which is what
//! lets the ring be integrated mode by mode.

use crate::error::{DynError, Result};

/// Rayleigh damping C = α M + β K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rayleigh {
    /// Mass-proportional coefficient α (1/s).
    pub alpha: f64,
    /// Stiffness-proportional coefficient β (s).
    pub beta: f64,
}

impl Rayleigh {
    /// α, β giving damping ratios ζ₁ at ω₁ and ζ₂ at ω₂ (rad/s, ω₁ ≠ ω₂):
    /// ζ(ω) = α/(2ω) + βω/2.
    pub fn from_ratios(zeta1: f64, omega1: f64, zeta2: f64, omega2: f64) -> Result<Self> {
        for (p, v) in [("omega1", omega1), ("omega2", omega2)] {
            crate::error::positive(p, v)?;
        }
        for (p, v) in [("zeta1", zeta1), ("zeta2", zeta2)] {
            crate::error::non_negative(p, v)?;
        }
        if (omega1 - omega2).abs() <= 1e-12 * omega1.max(omega2) {
            return Err(DynError::InvalidParameter {
                param: "omega2",
                value: omega2,
                valid: format!("must differ from omega1 = {omega1}"),
            });
        }
        let det = omega2 / omega1 - omega1 / omega2;
        let alpha = 2.0 * (zeta1 * omega2 - zeta2 * omega1) / det;
        let beta = 2.0 * (zeta2 / omega1 - zeta1 / omega2) / det;
        let d = Self { alpha, beta };
        d.validate()?;
        Ok(d)
    }

    pub fn validate(&self) -> Result<()> {
        crate::error::non_negative("damping alpha", self.alpha)?;
        crate::error::non_negative("damping beta", self.beta)?;
        Ok(())
    }

    /// Damping ratio at ω (rad/s).
    pub fn ratio_at(&self, omega: f64) -> f64 {
        0.5 * (self.alpha / omega + self.beta * omega)
    }
}

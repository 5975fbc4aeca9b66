//! How the ring is held: free, on a uniform elastic foundation, or on pins.

use std::f64::consts::TAU;

use crate::error::{DynError, Result};

/// Pins closer than this (rad, ≈ 0.5 µm on a 0.5 m ring) count as coinciding.
pub const PIN_SEPARATION_MIN: f64 = 1e-6;

/// Stiffness of one pin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PinStiffness {
    /// An isotropic spring Kxx = Kyy (N/m) between the rim mid-circle and ground.
    Spring(f64),
    /// Zero displacement at the pin (rotation free): the two displacement components
    /// are eliminated exactly, not by a penalty.
    Rigid,
}

/// The ring's support.
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// No support: modal analysis only (three rigid-body modes at zero frequency).
    Free,
    /// Winkler foundation on the rim mid-circle, per unit length of it (N/m²):
    /// radial and tangential.
    Foundation { radial: f64, tangential: f64 },
    /// Pins at `angles` (rad, counter-clockwise, the frame of the nodes), on the rim
    /// mid-circle like the thesis's pin holes (Appendix D).
    Pins {
        angles: Vec<f64>,
        stiffness: PinStiffness,
    },
}

impl Support {
    /// `n` pins equally spaced from `first_angle` (rad).
    pub fn equally_spaced_pins(n: usize, first_angle: f64, stiffness: PinStiffness) -> Self {
        Support::Pins {
            angles: (0..n)
                .map(|k| first_angle + TAU * k as f64 / n as f64)
                .collect(),
            stiffness,
        }
    }

    pub fn validate(&self) -> Result<()> {
        match self {
            Support::Free => Ok(()),
            Support::Foundation { radial, tangential } => {
                for (param, v) in [
                    ("foundation radial stiffness", *radial),
                    ("foundation tangential stiffness", *tangential),
                ] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(DynError::InvalidParameter {
                            param,
                            value: v,
                            valid: "must be a finite number >= 0 (N/m per m of mid-circle)".into(),
                        });
                    }
                }
                if *radial == 0.0 && *tangential == 0.0 {
                    return Err(DynError::InvalidParameter {
                        param: "foundation stiffness",
                        value: 0.0,
                        valid: "radial and tangential are both 0: that is a free ring (use \
                                Support::Free)"
                            .into(),
                    });
                }
                Ok(())
            }
            Support::Pins { angles, stiffness } => {
                if angles.is_empty() {
                    return Err(DynError::InvalidParameter {
                        param: "pin count",
                        value: 0.0,
                        valid: "needs at least one pin (or use Support::Free)".into(),
                    });
                }
                if let PinStiffness::Spring(k) = *stiffness {
                    if !(k.is_finite() && k > 0.0) {
                        return Err(DynError::InvalidParameter {
                            param: "pin stiffness",
                            value: k,
                            valid: "must be a finite number > 0 (N/m), or rigid".into(),
                        });
                    }
                }
                if let Some((i, a)) = angles.iter().enumerate().find(|(_, a)| !a.is_finite()) {
                    return Err(DynError::InvalidParameter {
                        param: "pin angle",
                        value: *a,
                        valid: format!("pin {i}: must be finite"),
                    });
                }
                check_separation(angles)
            }
        }
    }
}

/// Refuses two pins at the same place on the circumference (angles modulo 2π).
fn check_separation(angles: &[f64]) -> Result<()> {
    let mut wrapped: Vec<(f64, usize)> = angles
        .iter()
        .enumerate()
        .map(|(i, a)| (a.rem_euclid(TAU), i))
        .collect();
    wrapped.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = wrapped.len();
    if n < 2 {
        return Ok(());
    }
    for k in 0..n {
        let (a, i) = wrapped[k];
        let (b, j) = wrapped[(k + 1) % n];
        let gap = (b - a).rem_euclid(TAU);
        let gap = gap.min(TAU - gap);
        if gap < PIN_SEPARATION_MIN {
            let (i, j) = (i.min(j), i.max(j));
            return Err(DynError::InvalidParameter {
                param: "pin angles",
                value: angles[j],
                valid: format!(
                    "pins {i} and {j} coincide ({:.9} and {:.9} rad, {:.3e} rad apart, \
                     modulo 2π); pins must be at least {PIN_SEPARATION_MIN:e} rad apart",
                    angles[i], angles[j], gap
                ),
            });
        }
    }
    Ok(())
}

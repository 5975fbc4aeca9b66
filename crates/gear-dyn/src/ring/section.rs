//! The rim cross-section: face width × rim thickness, the rim running from the root
//! circle to the outer radius (the teeth are load paths, not part of the beam).

use crate::error::{positive, DynError, Result};

/// Rim geometry and material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingSection {
    /// Inner radius of the rim: the ring's root radius (m).
    pub inner_radius: f64,
    /// Outer radius of the rim (m).
    pub outer_radius: f64,
    /// Face width (m).
    pub face_width: f64,
    /// E (Pa).
    pub youngs_modulus: f64,
    /// ρ (kg/m³).
    pub density: f64,
}

impl RingSection {
    pub fn new(
        inner_radius: f64,
        outer_radius: f64,
        face_width: f64,
        youngs_modulus: f64,
        density: f64,
    ) -> Result<Self> {
        positive("inner_radius", inner_radius)?;
        positive("outer_radius", outer_radius)?;
        if outer_radius <= inner_radius {
            return Err(DynError::InvalidParameter {
                param: "outer_radius",
                value: outer_radius,
                valid: format!("must exceed the rim's inner (root) radius {inner_radius}"),
            });
        }
        Ok(Self {
            inner_radius,
            outer_radius,
            face_width: positive("face_width", face_width)?,
            youngs_modulus: positive("youngs_modulus", youngs_modulus)?,
            density: positive("density", density)?,
        })
    }

    /// Mid-circle radius R, on which the beam's nodes lie (m).
    pub fn radius(&self) -> f64 {
        0.5 * (self.inner_radius + self.outer_radius)
    }
    /// Rim thickness h (m).
    pub fn thickness(&self) -> f64 {
        self.outer_radius - self.inner_radius
    }
    /// A = b·h (m²).
    pub fn area(&self) -> f64 {
        self.face_width * self.thickness()
    }
    /// I = b·h³/12 (m⁴), in-plane bending.
    pub fn inertia(&self) -> f64 {
        self.face_width * self.thickness().powi(3) / 12.0
    }
    /// Mass of the rim (kg).
    pub fn mass(&self) -> f64 {
        self.density * self.area() * std::f64::consts::TAU * self.radius()
    }
}

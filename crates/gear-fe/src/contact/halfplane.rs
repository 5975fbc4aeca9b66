//! The elastic half-plane under normal surface loads (Flamant), the near field of the
//! contact model.
//!
//! A normal line load P (per unit thickness, compressive) at the origin of the surface
//! of a half-plane displaces the point at tangential offset X and depth z >= 0 into the
//! body by (inward normal component; Barber, *Elasticity*, §12.3, from the Michell
//! stress function of Flamant's solution)
//!
//! ```text
//!   v(X, z) = -(P / (4 pi mu)) [ (kappa + 1) ln r + (X^2 - z^2) / r^2 ] + const,   r^2 = X^2 + z^2
//! ```
//!
//! (mu the shear modulus, kappa the Kolosov constant: (3 - nu)/(1 + nu) in plane stress,
//! 3 - 4 nu in plane strain). On the surface this is the classical
//! -(kappa + 1) P ln|X| / (4 pi mu) = -2 P ln|X| / (pi E') with E' = E (plane stress) or
//! E / (1 - nu^2) (plane strain). The constant (a rigid translation) is undetermined in
//! 2-D; the contact model only ever uses differences of v at two points under the same
//! load, in which it cancels, as does the rigid rotation (whose normal component is zero
//! between two points on one normal).
//!
//! A uniform pressure over a strip of width w integrates in closed form:
//! `integral ln r dX = (X ln(X^2 + z^2) - 2 X + 2 z atan(X / z)) / 2` and
//! `integral (X^2 - z^2) / r^2 dX = X - 2 z atan(X / z)`.

use std::f64::consts::PI;

use crate::element::Material;

/// Flamant kernels of one material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    pub kappa: f64,
    pub shear_modulus: f64,
}

impl HalfPlane {
    pub fn new(material: &Material) -> Self {
        Self {
            kappa: material.kolosov(),
            shear_modulus: material.shear_modulus(),
        }
    }

    /// Inward normal displacement (m) at offset `x` along the surface and depth `z >= 0`
    /// under a unit line load (1 N per metre of thickness) at the origin, up to the
    /// common constant.
    pub fn point_load(&self, x: f64, z: f64) -> f64 {
        let r2 = x * x + z * z;
        -((self.kappa + 1.0) * 0.5 * r2.ln() + (x * x - z * z) / r2)
            / (4.0 * PI * self.shear_modulus)
    }

    /// Inward normal displacement (m) at offset `x` from the centre of a strip of width
    /// `w` and depth `z >= 0`, under a unit force per metre of thickness spread uniformly
    /// over the strip, up to the common constant.
    pub fn strip_load(&self, x: f64, z: f64, w: f64) -> f64 {
        debug_assert!(w > 0.0 && z >= 0.0);
        let antiderivative = |xx: f64| -> f64 {
            let r2 = xx * xx + z * z;
            // z atan(X / z) -> 0 as z -> 0 (atan2 keeps the limit and the sign).
            let za = z * xx.atan2(z);
            let xl = if r2 > 0.0 { xx * r2.ln() } else { 0.0 };
            (self.kappa + 1.0) * 0.5 * (xl - 2.0 * xx + 2.0 * za) + xx - 2.0 * za
        };
        -(antiderivative(x + 0.5 * w) - antiderivative(x - 0.5 * w))
            / (4.0 * PI * self.shear_modulus * w)
    }

    /// Near-field correction of the matching-surface split: the difference between the
    /// surface displacement at offset `x` and the displacement at depth `depth` under it,
    /// for the unit strip load of width `w`.
    ///
    /// (A first-order Taylor extrapolation of the FE field from the matching point, tried
    /// to remove the residual bias that grows with d, made things worse: the FE gradient
    /// two elements from a load is much less accurate than the FE displacement.)
    pub fn strip_surface_minus_depth(&self, x: f64, depth: f64, w: f64) -> f64 {
        self.strip_load(x, 0.0, w) - self.strip_load(x, depth, w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::PlaneKind;

    fn hp(plane: PlaneKind) -> HalfPlane {
        HalfPlane::new(&Material::new(206e9, 0.3, 1e-3, plane).unwrap())
    }

    #[test]
    fn surface_point_load_is_the_classical_log() {
        // v(x, 0) = -2 ln|x| / (pi E') + const.
        for (plane, e_prime) in [
            (PlaneKind::Stress, 206e9),
            (PlaneKind::Strain, 206e9 / (1.0 - 0.09)),
        ] {
            let h = hp(plane);
            let (a, b) = (1e-4, 3e-3);
            let dv = h.point_load(a, 0.0) - h.point_load(b, 0.0);
            let want = -2.0 * (a / b).ln() / (PI * e_prime);
            assert!((dv / want - 1.0).abs() < 1e-12, "{plane:?}: {dv} vs {want}");
        }
    }

    #[test]
    fn strip_kernel_is_the_integral_of_the_point_kernel() {
        let h = hp(PlaneKind::Stress);
        // 20-point Gauss-Legendre over sub-intervals, away from the singularity.
        let w = 2e-4;
        for &(x, z) in &[(0.0, 1e-4), (3e-4, 5e-5), (-1e-3, 2e-3), (5e-4, 1e-6)] {
            let n = 4000;
            let mut s = 0.0;
            for k in 0..n {
                let xi = -0.5 * w + w * (k as f64 + 0.5) / n as f64;
                s += h.point_load(x - xi, z) / n as f64;
            }
            let exact = h.strip_load(x, z, w);
            // Differences (the constant is arbitrary): compare against a far point.
            let far_num = h.point_load(x - 0.0, z + 0.05);
            let far = h.strip_load(x, z + 0.05, w);
            assert!(
                ((s - far_num) - (exact - far)).abs() < 1e-6 * (exact - far).abs(),
                "x = {x}, z = {z}: {} vs {}",
                s - far_num,
                exact - far
            );
        }
    }

    #[test]
    fn strip_kernel_tends_to_the_point_kernel_far_away_and_is_even() {
        let h = hp(PlaneKind::Strain);
        let w = 1e-5;
        let (x, z) = (2e-3, 1e-3);
        let d_strip = h.strip_load(x, z, w) - h.strip_load(3.0 * x, z, w);
        let d_point = h.point_load(x, z) - h.point_load(3.0 * x, z);
        assert!((d_strip / d_point - 1.0).abs() < 1e-6);
        assert!((h.strip_load(4e-4, 2e-4, 1e-4) - h.strip_load(-4e-4, 2e-4, 1e-4)).abs() < 1e-22);
        // The surface displacement under the strip is largest at its centre.
        let c = h.strip_load(0.0, 0.0, 1e-4);
        assert!(c > h.strip_load(4e-5, 0.0, 1e-4) && c > h.strip_load(0.0, 1e-5, 1e-4));
    }
}

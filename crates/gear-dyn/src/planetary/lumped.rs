//! The planar lumped-parameter planetary model (Lin & Parker 1999, J. Vib. Acoust.
//! 121:316), derived in docs/dynamics.md.
//!
//! Degrees of freedom, 3 per body, in the frame rotating with the carrier at speed
//! Omega: sun, ring, carrier (x, y, u) then planet n (zeta_n radial, eta_n
//! tangential, u_n), where u = r theta is a rotation measured as a displacement on
//! the base radius (the carrier: on the planet-centre radius). Planet translations
//! are absolute (in the rotating frame); the planet bearing couples them to the
//! carrier pin, which moves with the carrier's translation and rotation.
//!
//! Equations: M q'' + Omega G q' + (K_b + K_m(t) - Omega^2 K_Omega) q = F, with
//! K_m = sum over meshes of k b b^T, the mesh deflection delta = b . q (positive in
//! compression) and
//!   delta_sn = -x_s sin(psi_n - a_s) + y_s cos(psi_n - a_s) - zeta_n sin a_s
//!              - eta_n cos a_s + u_s + u_n
//!   delta_rn = -x_r sin(psi_n + a_r) + y_r cos(psi_n + a_r) + zeta_n sin a_r
//!              - eta_n cos a_r + u_r - u_n
//! for a sun turning counter-clockwise relative to the carrier (reducer drive).

use nalgebra::{DMatrix, DVector};

use crate::error::{check_non_negative, check_positive, ModelError};

/// A body of the set, for per-body parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Body<T> {
    pub sun: T,
    pub ring: T,
    pub carrier: T,
    pub planet: T,
}

/// Parameters of the literature (Lin & Parker) parameterisation. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanetaryParams {
    /// Planet angles psi_n (rad, counter-clockwise), planet 1 first.
    pub planet_angles: Vec<f64>,
    pub mass: Body<f64>,
    /// Rotational inertia over the squared radius of `base_radius` (kg).
    pub inertia_over_r2: Body<f64>,
    /// Base radii of sun, ring and planet; for the carrier the planet-centre radius.
    pub base_radius: Body<f64>,
    /// Isotropic translational bearing stiffness (N/m); the planet's is its bearing
    /// on the carrier pin.
    pub bearing_stiffness: Body<f64>,
    /// Torsional stiffness to ground on u (N/m) of sun, ring, carrier (`planet`
    /// unused).
    pub torsional_stiffness: Body<f64>,
    /// Mean mesh stiffness (N/m) of the sun-planet (`sun`) and ring-planet (`ring`)
    /// meshes, used for modes.
    pub mesh_stiffness: Body<f64>,
    /// Pressure angles (rad) of the sun-planet (`sun`) and ring-planet (`ring`)
    /// meshes.
    pub pressure_angle: Body<f64>,
}

/// Offsets of the bodies in the DOF vector.
pub const SUN: usize = 0;
pub const RING: usize = 3;
pub const CARRIER: usize = 6;
pub const FIRST_PLANET: usize = 9;

/// A validated lumped model with its constant matrices.
#[derive(Debug, Clone)]
pub struct LumpedPlanetary {
    pub params: PlanetaryParams,
    /// Diagonal of the mass matrix.
    pub mass_diagonal: DVector<f64>,
    /// Bearing and torsional stiffness K_b.
    pub bearing_matrix: DMatrix<f64>,
    /// G in Omega G q': skew-symmetric, 2 m [[0, -1], [1, 0]] per translation pair.
    pub gyroscopic_matrix: DMatrix<f64>,
    /// K_Omega in -Omega^2 K_Omega q: the masses on the translational DOFs.
    pub centripetal_matrix: DMatrix<f64>,
    /// Mesh projection vectors b_sn (delta_sn = b_sn . q).
    pub sun_mesh: Vec<DVector<f64>>,
    /// Mesh projection vectors b_rn.
    pub ring_mesh: Vec<DVector<f64>>,
    /// Planet bearing deflection vectors (radial, tangential) per planet: the planet's
    /// displacement minus its carrier pin's, so K_b holds k_p (r r^T + t t^T) for each.
    pub planet_bearings: Vec<(DVector<f64>, DVector<f64>)>,
}

fn invalid(param: &str, value: f64, valid: impl Into<String>) -> ModelError {
    ModelError::InvalidParameter {
        param: param.into(),
        value,
        valid: valid.into(),
    }
}

impl LumpedPlanetary {
    pub fn new(params: PlanetaryParams) -> Result<Self, ModelError> {
        let n = params.planet_angles.len();
        if n == 0 {
            return Err(invalid("n_planets", 0.0, "must be at least 1"));
        }
        for (name, b) in [
            ("mass", &params.mass),
            ("inertia_over_r2", &params.inertia_over_r2),
            ("base_radius", &params.base_radius),
        ] {
            for (body, v) in b.named() {
                check_positive(&format!("{name}.{body}"), v)?;
            }
        }
        for (body, v) in params.bearing_stiffness.named() {
            check_non_negative(&format!("bearing_stiffness.{body}"), v)?;
        }
        for (body, v) in params.torsional_stiffness.named() {
            if body != "planet" {
                check_non_negative(&format!("torsional_stiffness.{body}"), v)?;
            }
        }
        check_positive("mesh_stiffness.sun", params.mesh_stiffness.sun)?;
        check_positive("mesh_stiffness.ring", params.mesh_stiffness.ring)?;
        for (body, a) in [
            ("sun", params.pressure_angle.sun),
            ("ring", params.pressure_angle.ring),
        ] {
            if !(a.is_finite() && a > 0.0 && a < 1.2) {
                return Err(invalid(
                    &format!("pressure_angle_deg.{body}"),
                    a.to_degrees(),
                    "must lie in (0, 68.75) degrees",
                ));
            }
        }
        // The torque balance needs consistent radii: r_c cos(a_s) = r_bs + r_bp and
        // r_c cos(a_r) = r_br - r_bp. Allow rounding of literature values (1 %).
        let (rc, rp) = (params.base_radius.carrier, params.base_radius.planet);
        let (rs, rr) = (params.base_radius.sun, params.base_radius.ring);
        let (a_s, a_r) = (params.pressure_angle.sun, params.pressure_angle.ring);
        for (mesh, from_mesh) in [
            ("sun", (rs + rp) / a_s.cos()),
            ("ring", (rr - rp) / a_r.cos()),
        ] {
            if (from_mesh - rc).abs() > 0.01 * rc {
                return Err(invalid(
                    "base_radius.carrier",
                    rc,
                    format!(
                        "inconsistent with the {mesh}-planet mesh, whose base radii and pressure \
                         angle put the planet centre at {from_mesh:.6e} m (must agree within 1 %)"
                    ),
                ));
            }
        }
        // Planets must not overlap: their base circles are a lower bound of their size.
        for i in 0..n {
            if !params.planet_angles[i].is_finite() {
                return Err(invalid(
                    "planet_angles_deg",
                    params.planet_angles[i],
                    "must be finite",
                ));
            }
            for j in (i + 1)..n {
                let d = params.planet_angles[j] - params.planet_angles[i];
                let dist = 2.0 * rc * (0.5 * d).sin().abs();
                if dist <= 2.0 * rp {
                    return Err(invalid(
                        "planet_angles_deg",
                        params.planet_angles[j].to_degrees(),
                        format!(
                            "planets {} and {} overlap: centres {dist:.4e} m apart, planet base \
                             diameter {:.4e} m",
                            i + 1,
                            j + 1,
                            2.0 * rp
                        ),
                    ));
                }
            }
        }
        let dof = 3 * (n + 3);
        let p = &params;
        let mut mass = DVector::zeros(dof);
        let mut kb = DMatrix::zeros(dof, dof);
        let mut g = DMatrix::zeros(dof, dof);
        let mut kw = DMatrix::zeros(dof, dof);
        let bodies = [
            (SUN, p.mass.sun, p.inertia_over_r2.sun),
            (RING, p.mass.ring, p.inertia_over_r2.ring),
            (CARRIER, p.mass.carrier, p.inertia_over_r2.carrier),
        ]
        .into_iter()
        .chain((0..n).map(|k| {
            (
                FIRST_PLANET + 3 * k,
                p.mass.planet,
                p.inertia_over_r2.planet,
            )
        }));
        for (o, m, j) in bodies {
            mass[o] = m;
            mass[o + 1] = m;
            mass[o + 2] = j;
            g[(o, o + 1)] = -2.0 * m;
            g[(o + 1, o)] = 2.0 * m;
            kw[(o, o)] = m;
            kw[(o + 1, o + 1)] = m;
        }
        for (o, kt, kr) in [
            (SUN, p.bearing_stiffness.sun, p.torsional_stiffness.sun),
            (RING, p.bearing_stiffness.ring, p.torsional_stiffness.ring),
            (
                CARRIER,
                p.bearing_stiffness.carrier,
                p.torsional_stiffness.carrier,
            ),
        ] {
            kb[(o, o)] += kt;
            kb[(o + 1, o + 1)] += kt;
            kb[(o + 2, o + 2)] += kr;
        }
        let mut sun_mesh = Vec::with_capacity(n);
        let mut ring_mesh = Vec::with_capacity(n);
        let mut planet_bearings = Vec::with_capacity(n);
        for (k, &psi) in p.planet_angles.iter().enumerate() {
            let o = FIRST_PLANET + 3 * k;
            // Planet bearing: planet displacement minus the carrier pin's, radial and
            // tangential at psi.
            let (s, c) = psi.sin_cos();
            let mut radial = DVector::zeros(dof);
            radial[o] = 1.0;
            radial[CARRIER] = -c;
            radial[CARRIER + 1] = -s;
            let mut tangential = DVector::zeros(dof);
            tangential[o + 1] = 1.0;
            tangential[CARRIER] = s;
            tangential[CARRIER + 1] = -c;
            tangential[CARRIER + 2] = -1.0;
            let kp = p.bearing_stiffness.planet;
            kb += &radial * radial.transpose() * kp + &tangential * tangential.transpose() * kp;
            planet_bearings.push((radial, tangential));

            let mut bs = DVector::zeros(dof);
            let (ss, cs) = (psi - a_s).sin_cos();
            bs[SUN] = -ss;
            bs[SUN + 1] = cs;
            bs[SUN + 2] = 1.0;
            bs[o] = -a_s.sin();
            bs[o + 1] = -a_s.cos();
            bs[o + 2] = 1.0;
            let mut br = DVector::zeros(dof);
            let (sr, cr) = (psi + a_r).sin_cos();
            br[RING] = -sr;
            br[RING + 1] = cr;
            br[RING + 2] = 1.0;
            br[o] = a_r.sin();
            br[o + 1] = -a_r.cos();
            br[o + 2] = -1.0;
            sun_mesh.push(bs);
            ring_mesh.push(br);
        }
        Ok(Self {
            params,
            mass_diagonal: mass,
            bearing_matrix: kb,
            gyroscopic_matrix: g,
            centripetal_matrix: kw,
            sun_mesh,
            ring_mesh,
            planet_bearings,
        })
    }

    pub fn n_planets(&self) -> usize {
        self.params.planet_angles.len()
    }

    pub fn dof(&self) -> usize {
        self.mass_diagonal.len()
    }

    /// K_b + sum_n (k_sn b_sn b_sn^T + k_rn b_rn b_rn^T) for the given mesh
    /// stiffnesses (one per planet).
    pub fn stiffness_matrix(&self, k_sun: &[f64], k_ring: &[f64]) -> DMatrix<f64> {
        let mut k = self.bearing_matrix.clone();
        for (b, &kk) in self.sun_mesh.iter().zip(k_sun) {
            k.ger(kk, b, b, 1.0);
        }
        for (b, &kk) in self.ring_mesh.iter().zip(k_ring) {
            k.ger(kk, b, b, 1.0);
        }
        k
    }

    /// The time-invariant stiffness with the mean mesh stiffnesses.
    pub fn mean_stiffness_matrix(&self) -> DMatrix<f64> {
        let n = self.n_planets();
        self.stiffness_matrix(
            &vec![self.params.mesh_stiffness.sun; n],
            &vec![self.params.mesh_stiffness.ring; n],
        )
    }

    /// Names of the DOFs, in order.
    pub fn dof_labels(&self) -> Vec<String> {
        let mut v: Vec<String> = ["sun", "ring", "carrier"]
            .iter()
            .flat_map(|b| [format!("{b}.x"), format!("{b}.y"), format!("{b}.u")])
            .collect();
        for k in 1..=self.n_planets() {
            v.extend([
                format!("planet{k}.zeta"),
                format!("planet{k}.eta"),
                format!("planet{k}.u"),
            ]);
        }
        v
    }
}

impl<T: Copy> Body<T> {
    pub fn named(&self) -> [(&'static str, T); 4] {
        [
            ("sun", self.sun),
            ("ring", self.ring),
            ("carrier", self.carrier),
            ("planet", self.planet),
        ]
    }
}

//! The meshes as time- and state-dependent springs: each mesh's stiffness curve,
//! computed with the carrier held (the sub-system convention of `ox.mesh_stiffness`:
//! driver rotation from its pitch point), read at the angle the kinematics give for
//! the current carrier angle relative to the ring, θ_cr.
//!
//! With the ring held, the sun turns (Zr/Zs)·θ_cr relative to the carrier and each
//! planet (Zr/Zp)·θ_cr. A feature fixed on the sun reaches planet n after a further
//! sun rotation ψ_n (planets counter-clockwise, sun counter-clockwise relative to the
//! carrier); a feature fixed on the ring (a tooth, a pin) reaches planet n a carrier
//! rotation ψ_n *earlier* (the ring turns clockwise relative to the carrier). Hence
//! the look-up angles
//!
//! ```text
//! sun-planet n:  φ_sn = (Zr/Zs) θ_cr − ψ_n                      (sun angle)
//! ring-planet n: φ_rn = (Zr/Zp) (θ_cr + ψ_n) − γ_rs · 2π/Zp      (planet angle)
//! ```
//!
//! which reduce, for healthy curves of one mesh cycle, to Parker's phasing
//! k_sn(t) = k_s1(t − γ_sn T_m), k_rn(t) = k_r(t − (γ_rn + γ_rs) T_m) with
//! γ_sn = frac(Zs ψ_n/2π), γ_rn = frac(−Zr ψ_n/2π), and keep a cracked sun tooth or a
//! cracked ring tooth (curves over a whole sun revolution, or a carrier revolution)
//! moving from mesh to mesh. Derivation and the comparison with the thesis's eqs.
//! 3.30–3.33 in docs/dynamics.md.

use std::f64::consts::PI;
use std::sync::Arc;

use crate::error::{DynError, Result};
use crate::integrate::SparseVector;
use crate::table::StiffnessTable;

/// Which mesh of a planet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshKind {
    /// Sun-planet: the curve is over the sun's rotation (the sun drives).
    Sun,
    /// Ring-planet: the curve is over the planet's rotation (the planet drives the
    /// held ring).
    Ring,
}

/// One torsional stiffness curve per mesh (N·m/rad at the driver hub), planet 1
/// first.
#[derive(Debug, Clone)]
pub struct MeshCurves {
    pub sun: Vec<Arc<StiffnessTable>>,
    pub ring: Vec<Arc<StiffnessTable>>,
}

/// A mesh of the model.
#[derive(Debug, Clone)]
pub struct Mesh {
    pub kind: MeshKind,
    /// Planet index (0 = planet 1).
    pub planet: usize,
    table: Arc<StiffnessTable>,
    /// The look-up angle is `ratio · θ_cr + offset` (rad of the driver).
    ratio: f64,
    offset: f64,
    /// 1 / r_b,driver²: torsional → linear stiffness (as `MeshStiffness.linear`).
    inv_rb2: f64,
    /// δ = w · q (+ `frame_coef` · Φ in the nominal frame), positive in compression.
    pub vector: SparseVector,
    /// Coefficient of the frame angle Φ in δ (nominal frame only, else 0).
    pub frame_coef: f64,
    /// m_e of the proportional damping c = 2ζ √(k m_e) (kg).
    pub damping_mass: f64,
}

impl Mesh {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kind: MeshKind,
        planet: usize,
        table: Arc<StiffnessTable>,
        teeth: [u32; 3],
        psi: f64,
        ring_sun_phase: f64,
        driver_base_radius: f64,
        vector: SparseVector,
        frame_coef: f64,
        damping_mass: f64,
    ) -> Result<Self> {
        let [zs, zp, zr] = teeth.map(f64::from);
        let (ratio, offset, z_driver, driver) = match kind {
            MeshKind::Sun => (zr / zs, -psi, zs, "sun"),
            MeshKind::Ring => (
                zr / zp,
                zr / zp * psi - ring_sun_phase * 2.0 * PI / zp,
                zp,
                "planet",
            ),
        };
        check_curve(kind, planet, &table, z_driver, driver)?;
        Ok(Self {
            kind,
            planet,
            table,
            ratio,
            offset,
            inv_rb2: 1.0 / (driver_base_radius * driver_base_radius),
            vector,
            frame_coef,
            damping_mass,
        })
    }

    /// The driver angle its curve is read at, for carrier angle θ_cr relative to the
    /// ring (rad).
    #[inline]
    pub fn lookup_angle(&self, theta_cr: f64) -> f64 {
        self.ratio * theta_cr + self.offset
    }

    /// (torsional N·m/rad, linear N/m) stiffness at θ_cr.
    #[inline]
    pub fn stiffness(&self, theta_cr: f64) -> Result<(f64, f64)> {
        let a = self.lookup_angle(theta_cr);
        let k = self.table.eval(a, 0.0)?;
        if k.is_nan() || k <= 0.0 {
            return Err(DynError::Numerical(format!(
                "{} mesh stiffness at look-up angle {a:.6} rad is {k:.6e} N·m/rad: the curve's \
                 interpolant is not positive there",
                self.name()
            )));
        }
        Ok((k, k * self.inv_rb2))
    }

    /// Mean torsional stiffness of the curve (N·m/rad).
    pub fn mean_torsional(&self) -> Result<f64> {
        self.table.mean(0.0)
    }

    pub fn inv_rb2(&self) -> f64 {
        self.inv_rb2
    }

    pub fn name(&self) -> String {
        let k = match self.kind {
            MeshKind::Sun => "sun-planet",
            MeshKind::Ring => "ring-planet",
        };
        format!("{k} {}", self.planet + 1)
    }
}

/// A curve must be a positive stiffness over whole mesh cycles of its driver: its
/// period must be k · 2π/z_driver for an integer k >= 1.
fn check_curve(
    kind: MeshKind,
    planet: usize,
    table: &StiffnessTable,
    z_driver: f64,
    driver: &str,
) -> Result<()> {
    let which = match kind {
        MeshKind::Sun => "sun",
        MeshKind::Ring => "ring",
    };
    if !table.is_curve() {
        return Err(DynError::Table(format!(
            "{which} curve of planet {}: a table over centre-distance offsets is not supported \
             by the planetary model; give one curve over angle",
            planet + 1
        )));
    }
    let cycle = 2.0 * PI / z_driver;
    let cycles = table.period() / cycle;
    if cycles.round() < 1.0 || (cycles - cycles.round()).abs() > 1e-6 * cycles.max(1.0) {
        return Err(DynError::Table(format!(
            "{which} curve of planet {}: its period {:.9e} rad is {cycles:.6} mesh cycles of \
             the {driver} (2π/{} = {cycle:.9e} rad); it must be a whole number of them (a curve \
             of another gear, or of a fraction of a cycle?)",
            planet + 1,
            table.period(),
            z_driver
        )));
    }
    if let Some(k) = table.values().iter().position(|&v| v <= 0.0) {
        return Err(DynError::Table(format!(
            "{which} curve of planet {}: value {k} is {:.6e} N·m/rad; a mesh stiffness must be \
             > 0 (contact loss is modelled separately)",
            planet + 1,
            table.values()[k]
        )));
    }
    Ok(())
}

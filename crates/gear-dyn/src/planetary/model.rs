//! The planetary drive line as a [`DynamicSystem`]: the lumped set of [`lumped`] (sun,
//! ring, carrier, N planets; 3 DOF each) plus the motor and the load on shafts, with
//! the mesh stiffness of each mesh read from its curve at the current carrier angle,
//! proportional mesh damping, contact loss, and the input and load torques. The
//! thesis's 20-DOF model for N = 3; derivation in docs/dynamics.md.
//!
//! State q = [lumped DOFs (sun x, y, u; ring; carrier; planet n ζ, η, u), θm, θout].
//! Rotations are **absolute** (u = r θ with θ the inertial angle; θm, θout in rad),
//! translations are in the frame that turns with the carrier (angle Φ):
//!
//! * [`CarrierFrame::Nominal`]: Φ = Φ0 + Ω t at a constant Ω (Lin & Parker). Springs
//!   whose deflection involves the frame (meshes, planet bearings) carry a term in Φ:
//!   δ = w·q + s Φ with s = −r_c cos α for a mesh and +r_c for a planet's tangential
//!   bearing; it enters F.
//! * [`CarrierFrame::Solution`]: Φ = θc. The same terms fold into the vectors
//!   (w = b − cos α e_uc, the carrier rotation leaves the planet bearings), the
//!   planets' mass rides on the carrier (M couples η_n and u_c), and the gyroscopic,
//!   centripetal and Coriolis terms use Ω = θ̇c of the iterate.
//!
//! [`lumped`]: super::lumped

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};

use super::lumped::{LumpedPlanetary, CARRIER, FIRST_PLANET, RING, SUN};
use super::meshes::{Mesh, MeshCurves, MeshKind};
use super::params::{CarrierFrame, PlanetaryDynamicsParams};
use crate::error::{positive, DynError, Result};
use crate::integrate::{DynamicSystem, Iterate, LowRankTerms, Operators, SparseVector};

/// Options besides the physical parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanetaryOptions {
    pub frame: CarrierFrame,
    /// Contact loss: a mesh whose deflection is negative carries no force.
    pub tooth_separation: bool,
    /// A step is re-solved when the carrier angle the curves were read at moved by
    /// more than this (rad) or a contact flag changed.
    pub angle_tol: f64,
    /// Nominal frame: the largest |θc − Φ| (rad) tolerated before the run stops (the
    /// planet bearings are linearised about the frame).
    pub max_frame_deviation: f64,
    /// Re-factorise K and C densely at every iterate instead of the low-rank
    /// (Woodbury) solve: slower, for cross-checks.
    pub dense_solver: bool,
}

/// Deflection (m) within which a mesh is at the contact boundary: a flag that flips
/// there changes the mesh force by at most k·1e-10 m (≈ 0.05 N at 5e8 N/m, 1e-5 of the
/// thesis's static mesh force) and the damping force for one step. Accepting the
/// iterate there ends the chattering of a mesh that touches and leaves within one step
/// (the damping term pushes it across the boundary whichever flag is used).
pub const SEPARATION_BOUNDARY: f64 = 1e-10;

impl Default for PlanetaryOptions {
    fn default() -> Self {
        Self {
            frame: CarrierFrame::Solution,
            tooth_separation: true,
            angle_tol: 1e-7,
            max_frame_deviation: 1e-2,
            dense_solver: false,
        }
    }
}

/// The base matrices of the low-rank form hold the carrier frame's gyroscopic and
/// centripetal terms at Ω_ref and the load's torque slope at T'_ref; the difference
/// to the iterate's values goes to F (at the iterate, so a step accepted after one
/// solve is off by the difference times the predictor's O(Δt³) error), and the base
/// follows when either moves by more than this fraction.
const BASE_REFRESH: f64 = 0.01;

/// A mesh as evaluated at the last iterate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshState {
    /// Curve value (N·m/rad at the driver hub).
    pub torsional: f64,
    /// Along the line of action (N/m).
    pub linear: f64,
    /// c = 2ζ √(k m_e) (N·s/m).
    pub damping: f64,
    /// δ at the iterate (m).
    pub deflection: f64,
    pub in_contact: bool,
}

/// M q̈ + Ω G q̇ + (K − Ω² K_Ω) q = 0 of the whole drive line (motor, load included).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalMatrices {
    /// The diagonal of M.
    pub mass: DVector<f64>,
    pub stiffness: DMatrix<f64>,
    pub gyroscopic: DMatrix<f64>,
    pub centripetal: DMatrix<f64>,
    /// The geometric stiffness of the planets' centripetal preload per Ω² (on the
    /// carrier row; see [`PlanetarySystem::new`]): K(Ω) = K − Ω² (K_Ω − K_g).
    pub geometric: DMatrix<f64>,
}

/// How the load torque is given to [`PlanetarySystem::assemble`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Load {
    /// The model's load law at the iterate's output speed (linearised into C).
    Law,
    /// A fixed torque (N·m), e.g. the reaction of a static test.
    Fixed(f64),
}

/// The model.
#[derive(Debug, Clone)]
pub struct PlanetarySystem {
    pub params: PlanetaryDynamicsParams,
    pub options: PlanetaryOptions,
    pub lumped: LumpedPlanetary,
    curves: MeshCurves,
    /// Sun-planet meshes (planet order), then ring-planet meshes.
    pub meshes: Vec<Mesh>,
    mass: DMatrix<f64>,
    k0: DMatrix<f64>,
    c0: DMatrix<f64>,
    /// Nominal frame: forces per radian of Φ and per rad/s of Ω from the planet
    /// bearings' frame terms.
    f_phi: DVector<f64>,
    f_omega: DVector<f64>,
    /// Planet centripetal force per (rad/s)² on the ζ DOFs (m_p r_c).
    f_centripetal: DVector<f64>,
    rigid: DVector<f64>,
    /// Nominal frame: Ω (rad/s) and Φ at t = 0 (rad).
    pub frame_speed: f64,
    pub frame_angle0: f64,
    /// Low-rank form: K = K_b + Σ k_i w_i w_iᵀ, C likewise, over the meshes.
    k_base: DMatrix<f64>,
    c_base: DMatrix<f64>,
    base_version: u64,
    /// Carrier frame: Ω the base matrices were built at (rad/s).
    omega_ref: f64,
    /// The load's torque slope in the base (N·m·s/rad).
    slope_ref: f64,
    lr_vectors: Vec<SparseVector>,
    lr_k: Vec<f64>,
    lr_c: Vec<f64>,
    /// The meshes at the last evaluation.
    pub mesh_state: Vec<MeshState>,
    /// θ_cr at the last evaluation (rad).
    pub lookup_angle: f64,
    /// Time of the last evaluation (s).
    last_t: f64,
}

impl PlanetarySystem {
    pub fn new(
        mut params: PlanetaryDynamicsParams,
        curves: MeshCurves,
        options: PlanetaryOptions,
    ) -> Result<Self> {
        params.validate()?;
        positive("angle_tol", options.angle_tol)?;
        positive("max_frame_deviation", options.max_frame_deviation)?;
        let n = params.lumped.planet_angles.len();
        for (name, c) in [("sun curves", &curves.sun), ("ring curves", &curves.ring)] {
            if c.len() != n {
                return Err(DynError::InvalidParameter {
                    param: name,
                    value: c.len() as f64,
                    valid: format!("one curve per planet: {n} expected"),
                });
            }
        }
        let r = params.lumped.base_radius;
        // The lumped model's mean mesh stiffnesses (used for modes) are the curves'.
        let mean = |tables: &[Arc<crate::table::StiffnessTable>], rb: f64| -> Result<f64> {
            let s: f64 = tables.iter().map(|t| t.mean(0.0)).sum::<Result<f64>>()?;
            Ok(s / (tables.len() as f64 * rb * rb))
        };
        params.lumped.mesh_stiffness.sun = mean(&curves.sun, r.sun)?;
        params.lumped.mesh_stiffness.ring = mean(&curves.ring, r.planet)?;
        let lumped = LumpedPlanetary::new(params.lumped.clone())?;
        let solution = matches!(options.frame, CarrierFrame::Solution);
        let l = lumped.dof();
        let dim = l + 2;
        let (motor, load) = (l, l + 1);
        let uc = CARRIER + 2;
        let p = &params;
        let (rs, rc) = (r.sun, r.carrier);

        // Mass: the lumped diagonal, the drive line, and (carrier frame) the planets
        // riding on the carrier: their tangential velocity is η̇ + u̇_c.
        let mut mass = DMatrix::zeros(dim, dim);
        for i in 0..l {
            mass[(i, i)] = lumped.mass_diagonal[i];
        }
        mass[(motor, motor)] = p.drive.motor_inertia;
        mass[(load, load)] = p.drive.load_inertia;
        let mp = p.lumped.mass.planet;
        if solution {
            for k in 0..n {
                let eta = FIRST_PLANET + 3 * k + 1;
                mass[(eta, uc)] = mp;
                mass[(uc, eta)] = mp;
                mass[(uc, uc)] += mp;
            }
        }

        let pad = |v: &DVector<f64>| {
            let mut out = DVector::zeros(dim);
            out.rows_mut(0, l).copy_from(v);
            out
        };
        let mut k0 = embed(&lumped.bearing_matrix, dim);
        let mut c0 = DMatrix::zeros(dim, dim);
        let mut f_phi = DVector::zeros(dim);
        let mut f_omega = DVector::zeros(dim);
        let (kp, cp) = (p.lumped.bearing_stiffness.planet, p.damping.bearing.planet);
        for (radial, tangential) in &lumped.planet_bearings {
            let (rad, mut tan) = (pad(radial), pad(tangential));
            if solution {
                // The frame is the carrier: its rotation no longer moves the pin.
                let t0 = tan.clone();
                tan[uc] += 1.0;
                k0 += (&tan * tan.transpose() - &t0 * t0.transpose()) * kp;
            } else {
                f_phi.axpy(-kp * rc, &tan, 1.0);
                f_omega.axpy(-cp * rc, &tan, 1.0);
            }
            c0 += (&rad * rad.transpose() + &tan * tan.transpose()) * cp;
        }
        for (o, cb, ct) in [
            (SUN, p.damping.bearing.sun, p.damping.torsional.sun),
            (RING, p.damping.bearing.ring, p.damping.torsional.ring),
            (
                CARRIER,
                p.damping.bearing.carrier,
                p.damping.torsional.carrier,
            ),
        ] {
            c0[(o, o)] += cb;
            c0[(o + 1, o + 1)] += cb;
            c0[(o + 2, o + 2)] += ct;
        }
        // Shafts: motor θm to the sun θs = u_s / r_s, carrier θc = u_c / r_c to the
        // load θout; a torque k Δθ acts on u as a force k Δθ / r.
        for (j, i, ri, ks, cs) in [
            (
                motor,
                SUN + 2,
                rs,
                p.drive.input_shaft_stiffness,
                p.drive.input_shaft_damping,
            ),
            (
                load,
                uc,
                rc,
                p.drive.output_shaft_stiffness,
                p.drive.output_shaft_damping,
            ),
        ] {
            let mut w = DVector::zeros(dim);
            w[j] = 1.0;
            w[i] = -1.0 / ri;
            k0.ger(ks, &w, &w, 1.0);
            c0.ger(cs, &w, &w, 1.0);
        }
        let mut f_centripetal = DVector::zeros(dim);
        for k in 0..n {
            f_centripetal[FIRST_PLANET + 3 * k] = mp * rc;
        }
        let frame_speed = match options.frame {
            CarrierFrame::Nominal { speed: Some(w) } => {
                if !w.is_finite() {
                    return Err(DynError::InvalidParameter {
                        param: "carrier_speed",
                        value: w,
                        valid: "the nominal frame speed must be finite".into(),
                    });
                }
                w
            }
            CarrierFrame::Nominal { speed: None } => {
                p.load.balancing_speed(p.input_torque, ratio(p))?
            }
            CarrierFrame::Solution => 0.0,
        };
        if !solution {
            let w = frame_speed;
            k0 -= embed(&lumped.centripetal_matrix, dim) * (w * w);
            c0 += embed(&lumped.gyroscopic_matrix, dim) * w;
            // Geometric stiffness of the planets' centripetal preload F = m_p r_c Ω²: it
            // acts on the carrier along the true radial line through the pin, so when
            // the pin moves tangentially by s it has a moment −F s about the centre
            // that the linear bearing force (fixed in the frame) misses. Without it
            // the frame's centripetal softening of the planets' η turns the drive
            // line's rigid rotation into a slow divergence.
            k0 += geometric_stiffness(&lumped, dim) * (w * w);
            f_phi[uc] += n as f64 * mp * w * w * rc;
        }

        let (a_s, a_r) = (p.lumped.pressure_angle.sun, p.lumped.pressure_angle.ring);
        let iu = &p.lumped.inertia_over_r2;
        let series = |a: f64, b: f64| a * b / (a + b);
        let mut meshes = Vec::with_capacity(2 * n);
        for (kind, vectors, tables, alpha, rb, m_e) in [
            (
                MeshKind::Sun,
                &lumped.sun_mesh,
                &curves.sun,
                a_s,
                r.sun,
                series(iu.sun, iu.planet),
            ),
            (
                MeshKind::Ring,
                &lumped.ring_mesh,
                &curves.ring,
                a_r,
                r.planet,
                series(iu.ring, iu.planet),
            ),
        ] {
            for (k, (b, table)) in vectors.iter().zip(tables).enumerate() {
                let mut w = SparseVector::from_dense(b);
                let frame_coef = if solution {
                    w.add(uc, -alpha.cos());
                    0.0
                } else {
                    -rc * alpha.cos()
                };
                meshes.push(Mesh::new(
                    kind,
                    k,
                    table.clone(),
                    p.teeth,
                    p.lumped.planet_angles[k] - p.lumped.planet_angles[0],
                    p.ring_sun_phase,
                    rb,
                    w,
                    frame_coef,
                    m_e,
                )?);
            }
        }
        let rigid = rigid_rotation(&lumped, dim);
        let lr_vectors: Vec<SparseVector> = meshes.iter().map(|m| m.vector.clone()).collect();
        let r = lr_vectors.len();
        Ok(Self {
            k_base: k0.clone(),
            c_base: c0.clone(),
            base_version: 0,
            omega_ref: 0.0,
            slope_ref: 0.0,
            lr_vectors,
            lr_k: vec![0.0; r],
            lr_c: vec![0.0; r],
            mesh_state: vec![MeshState::default(); meshes.len()],
            params,
            options,
            lumped,
            curves,
            meshes,
            mass,
            k0,
            c0,
            f_phi,
            f_omega,
            f_centripetal,
            rigid,
            frame_speed,
            frame_angle0: 0.0,
            lookup_angle: 0.0,
            last_t: 0.0,
        })
    }

    /// The same model in another frame or with other options.
    pub fn with_options(&self, options: PlanetaryOptions) -> Result<Self> {
        let mut p = self.params.clone();
        p.lumped = self.lumped.params.clone();
        Self::new(p, self.curves.clone(), options)
    }

    pub fn n_planets(&self) -> usize {
        self.lumped.n_planets()
    }

    pub fn motor(&self) -> usize {
        self.lumped.dof()
    }

    pub fn load(&self) -> usize {
        self.lumped.dof() + 1
    }

    /// The linear time-invariant model of the whole drive line for modal analysis,
    /// in Lin & Parker's nominal frame, each mesh at its curve's mean stiffness.
    pub fn modal_matrices(&self) -> Result<ModalMatrices> {
        let sys = self.with_options(PlanetaryOptions {
            frame: CarrierFrame::Nominal { speed: Some(0.0) },
            ..self.options
        })?;
        let mut k = sys.k0.clone();
        for m in &sys.meshes {
            m.vector
                .add_outer(&mut k, m.mean_torsional()? * m.inv_rb2());
        }
        let dim = k.nrows();
        Ok(ModalMatrices {
            mass: sys.mass.diagonal(),
            stiffness: k,
            gyroscopic: embed(&self.lumped.gyroscopic_matrix, dim),
            centripetal: embed(&self.lumped.centripetal_matrix, dim),
            geometric: geometric_stiffness(&self.lumped, dim),
        })
    }

    /// Torsional stiffness (N·m/rad) of every mesh (sun-planet, then ring-planet) at
    /// carrier angle `theta` relative to the ring: the phasing without the dynamics.
    pub fn mesh_stiffness_at(&self, theta: f64) -> Result<Vec<f64>> {
        self.meshes
            .iter()
            .map(|m| m.stiffness(theta).map(|k| k.0))
            .collect()
    }

    /// K, C and F (dense, exact) of the equations M q̈ + C q̇ + K q = F at time `t` and
    /// state (u, v), as the integrator sees them (for independent integrators and
    /// checks).
    pub fn operators(&mut self, t: f64, u: &DVector<f64>, v: &DVector<f64>) -> Result<Operators> {
        let mut ops = Operators::zeros(self.mass.nrows());
        let tin = self.params.input_torque;
        self.assemble(t, u, v, &mut ops, true, tin, Load::Law)?;
        Ok(ops)
    }

    /// The mass matrix M.
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// Names of the DOFs, in order.
    pub fn dof_labels(&self) -> Vec<String> {
        let mut v = self.lumped.dof_labels();
        v.extend(["motor".to_string(), "load".to_string()]);
        v
    }

    /// Carrier angle relative to the ring, θ_cr = θc − θr (rad).
    #[inline]
    pub fn carrier_angle_on_ring(&self, u: &DVector<f64>) -> f64 {
        let r = &self.lumped.params.base_radius;
        u[CARRIER + 2] / r.carrier - u[RING + 2] / r.ring
    }

    /// The rigid rotation of the drive line per radian of carrier with the ring held:
    /// rotations only (sun, motor (1 + r_r/r_s), carrier, load 1, planets
    /// 1 − r_r/r_p), every mesh and bearing undeformed.
    pub fn rigid_rotation(&self) -> &DVector<f64> {
        &self.rigid
    }

    /// ω_motor / ω_carrier with the ring held, 1 + Zr/Zs.
    pub fn ratio(&self) -> f64 {
        ratio(&self.params)
    }

    /// Frame angle Φ and speed Ω at time `t` and state (u, v).
    #[inline]
    pub fn frame(&self, t: f64, u: &DVector<f64>, v: &DVector<f64>) -> (f64, f64) {
        let rc = self.lumped.params.base_radius.carrier;
        match self.options.frame {
            CarrierFrame::Nominal { .. } => {
                (self.frame_angle0 + self.frame_speed * t, self.frame_speed)
            }
            CarrierFrame::Solution => (u[CARRIER + 2] / rc, v[CARRIER + 2] / rc),
        }
    }

    /// Mesh deflection δ (m) of mesh `i` at displacement `u`, frame angle `phi`.
    #[inline]
    pub fn deflection(&self, i: usize, u: &DVector<f64>, phi: f64) -> f64 {
        let m = &self.meshes[i];
        m.vector.dot(u) + m.frame_coef * phi
    }

    /// Mesh deflection rate (m/s) of mesh `i` at velocity `v`, frame speed `omega`.
    #[inline]
    pub fn deflection_rate(&self, i: usize, v: &DVector<f64>, omega: f64) -> f64 {
        let m = &self.meshes[i];
        m.vector.dot(v) + m.frame_coef * omega
    }

    /// Mesh force (N, positive in compression) of mesh `i` as last evaluated, at (u, v).
    pub fn mesh_force(&self, i: usize, t: f64, u: &DVector<f64>, v: &DVector<f64>) -> f64 {
        let s = &self.mesh_state[i];
        if !s.in_contact {
            return 0.0;
        }
        let (phi, omega) = self.frame(t, u, v);
        s.linear * self.deflection(i, u, phi) + s.damping * self.deflection_rate(i, v, omega)
    }

    fn contact(&self, delta: f64) -> bool {
        !self.options.tooth_separation || delta >= 0.0
    }

    /// Adds the carrier frame's speed-dependent terms at speed `omega`: centripetal
    /// softening −Ω² m on the translations, gyroscopic ±2mΩ, and the planets'
    /// angular-momentum term 2 m_p Ω ζ̇ on the carrier.
    fn add_rotation_terms(&self, k: &mut DMatrix<f64>, c: &mut DMatrix<f64>, omega: f64) {
        let uc = CARRIER + 2;
        for (o, m) in self.bodies() {
            k[(o, o)] -= omega * omega * m;
            k[(o + 1, o + 1)] -= omega * omega * m;
            c[(o, o + 1)] -= 2.0 * m * omega;
            c[(o + 1, o)] += 2.0 * m * omega;
            if o >= FIRST_PLANET {
                c[(uc, o)] += 2.0 * m * omega;
            }
        }
    }

    /// F += the change of those terms from Ω_ref to Ω, acting on (u, v).
    fn add_rotation_correction(
        &self,
        f: &mut DVector<f64>,
        u: &DVector<f64>,
        v: &DVector<f64>,
        omega: f64,
    ) {
        let uc = CARRIER + 2;
        let (d2, d1) = (
            omega * omega - self.omega_ref * self.omega_ref,
            omega - self.omega_ref,
        );
        if d1 == 0.0 {
            return;
        }
        for (o, m) in self.bodies() {
            f[o] += d2 * m * u[o] + 2.0 * m * d1 * v[o + 1];
            f[o + 1] += d2 * m * u[o + 1] - 2.0 * m * d1 * v[o];
            if o >= FIRST_PLANET {
                f[uc] -= 2.0 * m * d1 * v[o];
            }
        }
    }

    /// (offset of the x DOF, mass) of every body with translations.
    fn bodies(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        let p = &self.lumped.params;
        [
            (SUN, p.mass.sun),
            (RING, p.mass.ring),
            (CARRIER, p.mass.carrier),
        ]
        .into_iter()
        .chain((0..self.n_planets()).map(|k| (FIRST_PLANET + 3 * k, p.mass.planet)))
    }

    /// Rebuilds the base matrices at the current Ω (carrier frame) and load slope when
    /// either has moved more than [`BASE_REFRESH`] from the base's.
    fn refresh_base(&mut self, omega: f64, slope: f64) {
        let solution = matches!(self.options.frame, CarrierFrame::Solution);
        let moved = |x: f64, r: f64, floor: f64| (x - r).abs() > BASE_REFRESH * r.abs().max(floor);
        let stale = self.base_version == 0
            || (solution && moved(omega, self.omega_ref, 1.0))
            || moved(slope, self.slope_ref, 1e-3 * self.params.drive.load_inertia);
        if !stale {
            return;
        }
        let mut k = self.k0.clone();
        let mut c = self.c0.clone();
        if solution {
            self.add_rotation_terms(&mut k, &mut c, omega);
            self.omega_ref = omega;
        }
        let ld = self.load();
        c[(ld, ld)] += slope;
        self.slope_ref = slope;
        self.k_base = k;
        self.c_base = c;
        self.base_version += 1;
    }

    /// K, C and F at (t, u, v) with input torque `tin` and the load `load`. With
    /// `matrices` the dense K and C are formed exactly; without, only F and the
    /// low-rank coefficients are updated and F carries the difference between the
    /// iterate's Ω and the base's Ω_ref (see [`DynamicSystem::low_rank`]).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble(
        &mut self,
        t: f64,
        u: &DVector<f64>,
        v: &DVector<f64>,
        ops: &mut Operators,
        matrices: bool,
        tin: f64,
        load: Load,
    ) -> Result<()> {
        let (phi, omega) = self.frame(t, u, v);
        let theta = self.carrier_angle_on_ring(u);
        self.lookup_angle = theta;
        self.last_t = t;
        let zeta = self.params.mesh_damping_ratio;
        for i in 0..self.meshes.len() {
            let m = &self.meshes[i];
            let (torsional, linear) = m.stiffness(theta)?;
            let deflection = self.deflection(i, u, phi);
            let s = MeshState {
                torsional,
                linear,
                damping: 2.0 * zeta * (linear * m.damping_mass).sqrt(),
                deflection,
                in_contact: self.contact(deflection),
            };
            let h = if s.in_contact { 1.0 } else { 0.0 };
            self.lr_k[i] = h * s.linear;
            self.lr_c[i] = h * s.damping;
            self.mesh_state[i] = s;
        }
        let solution = matches!(self.options.frame, CarrierFrame::Solution);
        let ld = self.load();
        let w_out = v[ld];
        let (t_load, slope) = match load {
            Load::Law => self.params.load.torque(w_out)?,
            Load::Fixed(tq) => (tq, 0.0),
        };
        // Newton-linearised load: T(ω*) + T'(ω*)(ω − ω*), the slope a damper on θout
        // (the base's slope in the low-rank form, the difference in F).
        let slope_in_c = if matrices {
            ops.k.copy_from(&self.k0);
            ops.c.copy_from(&self.c0);
            if solution {
                self.add_rotation_terms(&mut ops.k, &mut ops.c, omega);
            }
            for ((w, &k), &c) in self.lr_vectors.iter().zip(&self.lr_k).zip(&self.lr_c) {
                w.add_outer(&mut ops.k, k);
                w.add_outer(&mut ops.c, c);
            }
            ops.c[(ld, ld)] += slope;
            slope
        } else {
            self.refresh_base(omega, slope);
            self.slope_ref
        };
        ops.f.fill(0.0);
        ops.f[self.motor()] = tin;
        ops.f[ld] = -t_load + slope_in_c * w_out;
        ops.f.axpy(omega * omega, &self.f_centripetal, 1.0);
        if solution {
            if !matrices {
                self.add_rotation_correction(&mut ops.f, u, v, omega);
            }
        } else {
            ops.f.axpy(phi, &self.f_phi, 1.0);
            ops.f.axpy(omega, &self.f_omega, 1.0);
            for (m, s) in self.meshes.iter().zip(&self.mesh_state) {
                if s.in_contact {
                    m.vector.axpy(
                        &mut ops.f,
                        -m.frame_coef * (s.linear * phi + s.damping * omega),
                    );
                }
            }
        }
        Ok(())
    }
}

/// A lumped-model matrix in the top-left corner of a drive-line matrix of size `dim`.
fn embed(m: &DMatrix<f64>, dim: usize) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(dim, dim);
    out.view_mut((0, 0), (m.nrows(), m.ncols())).copy_from(m);
    out
}

/// The geometric stiffness per Ω² of the planets' centripetal preload m_p r_c Ω² on
/// the carrier: a force m_p Ω² s on u_c per planet whose pin moves tangentially by s.
fn geometric_stiffness(lumped: &LumpedPlanetary, dim: usize) -> DMatrix<f64> {
    let mp = lumped.params.mass.planet;
    let uc = CARRIER + 2;
    let mut k = DMatrix::zeros(dim, dim);
    for (n, (_, tangential)) in lumped.planet_bearings.iter().enumerate() {
        // The pin's tangential displacement: the planet's η minus its bearing's
        // tangential deflection.
        for (j, &t) in tangential.iter().enumerate() {
            k[(uc, j)] -= mp * t;
        }
        k[(uc, FIRST_PLANET + 3 * n + 1)] += mp;
    }
    k
}

fn ratio(p: &PlanetaryDynamicsParams) -> f64 {
    let r = &p.lumped.base_radius;
    1.0 + r.ring / r.sun
}

fn rigid_rotation(lumped: &LumpedPlanetary, dim: usize) -> DVector<f64> {
    let r = &lumped.params.base_radius;
    let i = 1.0 + r.ring / r.sun;
    let mut v = DVector::zeros(dim);
    v[SUN + 2] = r.sun * i;
    v[CARRIER + 2] = r.carrier;
    for k in 0..lumped.n_planets() {
        v[FIRST_PLANET + 3 * k + 2] = r.planet - r.ring;
    }
    v[dim - 2] = i;
    v[dim - 1] = 1.0;
    v
}

impl DynamicSystem for PlanetarySystem {
    fn dim(&self) -> usize {
        self.mass.nrows()
    }

    fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }

    fn evaluate(
        &mut self,
        t: f64,
        x: Iterate<'_>,
        ops: &mut Operators,
        matrices: bool,
    ) -> Result<()> {
        let tin = self.params.input_torque;
        self.assemble(t, x.u, x.v, ops, matrices, tin, Load::Law)
    }

    fn low_rank(&self) -> Option<LowRankTerms<'_>> {
        if self.options.dense_solver {
            return None;
        }
        Some(LowRankTerms {
            version: self.base_version,
            k_base: &self.k_base,
            c_base: &self.c_base,
            vectors: &self.lr_vectors,
            k: &self.lr_k,
            c: &self.lr_c,
        })
    }

    fn converged(&mut self, t: f64, _used: Iterate<'_>, new: Iterate<'_>) -> Result<bool> {
        if (self.carrier_angle_on_ring(new.u) - self.lookup_angle).abs() > self.options.angle_tol {
            return Ok(false);
        }
        let (phi, _) = self.frame(t, new.u, new.v);
        Ok((0..self.meshes.len()).all(|i| {
            let delta = self.deflection(i, new.u, phi);
            self.contact(delta) == self.mesh_state[i].in_contact
                || delta.abs() <= SEPARATION_BOUNDARY
        }))
    }

    fn describe_change(&self, _used: Iterate<'_>, new: Iterate<'_>) -> String {
        let (phi, _) = self.frame(self.last_t, new.u, new.v);
        let flipped: Vec<String> = (0..self.meshes.len())
            .filter_map(|i| {
                let delta = self.deflection(i, new.u, phi);
                (self.contact(delta) != self.mesh_state[i].in_contact)
                    .then(|| format!("{} at deflection {delta:.3e} m", self.meshes[i].name()))
            })
            .collect();
        format!(
            "the carrier angle moved by {:.3e} rad (tolerance {:.1e}); contact flags changing: \
             [{}] (chattering contact: reduce dt or turn tooth separation off)",
            (self.carrier_angle_on_ring(new.u) - self.lookup_angle).abs(),
            self.options.angle_tol,
            flipped.join(", ")
        )
    }
}

//! Equilibria (static load sharing, steady running at the balancing speed) and the
//! time response of the planetary model.

use nalgebra::{DMatrix, DVector};

use super::lumped::CARRIER;
use super::model::{Load, PlanetaryOptions, PlanetarySystem};
use super::params::CarrierFrame;
use crate::error::{DynError, Result};
use crate::integrate::{Integrator, Operators, Settings};

/// An equilibrium of the drive line.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    pub u: DVector<f64>,
    pub v: DVector<f64>,
    /// Carrier speed (rad/s).
    pub carrier_speed: f64,
    /// Mesh forces (N): sun-planet meshes in planet order, then ring-planet meshes.
    pub mesh_force: Vec<f64>,
    /// Passes of the look-up-angle fixed point.
    pub passes: usize,
}

/// Where a simulation starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// Running steadily at the balancing speed with the static deflections of that
    /// load, carrier at `angle` (rad, from sun-planet mesh 1 at its pitch point).
    Steady { angle: f64 },
    /// At rest and undeflected (needs [`CarrierFrame::Solution`]).
    Rest { angle: f64 },
    /// A given state (displacement, velocity).
    State { u: Vec<f64>, v: Vec<f64> },
}

/// Time histories, one row per recorded step (the start included). Mesh arrays hold
/// 2N values per row: sun-planet meshes (planet order), then ring-planet meshes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlanetaryResponse {
    pub dim: usize,
    pub n_planets: usize,
    pub t: Vec<f64>,
    /// Row-major (samples × dim).
    pub displacement: Vec<f64>,
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    /// Angle Φ of the frame the translations are measured in (rad).
    pub frame_angle: Vec<f64>,
    /// Curve value (N·m/rad at the driver hub).
    pub mesh_torsional: Vec<f64>,
    /// Linear stiffness along the line of action (N/m).
    pub mesh_stiffness: Vec<f64>,
    /// Deflection δ (m, positive in compression): the dynamic transmission error.
    pub mesh_deflection: Vec<f64>,
    /// Force k δ + c δ̇ (N), 0 out of contact.
    pub mesh_force: Vec<f64>,
    pub in_contact: Vec<bool>,
    /// Solves per step (the largest since the previous record).
    pub iterations: Vec<u32>,
    pub total_solves: u64,
    /// The balancing carrier speed of a steady start (rad/s).
    pub steady_speed: Option<f64>,
}

impl PlanetarySystem {
    /// Carrier speed (rad/s) at which the load balances the input: T_out(Ω) =
    /// (1 + Zr/Zs) Tin (nothing else dissipates power in a rigid rotation).
    pub fn steady_speed(&self) -> Result<f64> {
        self.params
            .load
            .balancing_speed(self.params.input_torque, self.ratio())
    }

    /// Steady running at [`Self::steady_speed`], carrier at `angle`.
    pub fn steady_state(&mut self, angle: f64) -> Result<Equilibrium> {
        let w = self.steady_speed()?;
        if let CarrierFrame::Nominal { .. } = self.options.frame {
            if (self.frame_speed - w).abs() > 1e-9 * w.abs().max(1e-9) {
                return Err(DynError::InvalidParameter {
                    param: "carrier_speed",
                    value: self.frame_speed,
                    valid: format!(
                        "a steady start in the nominal frame needs the frame to turn at the \
                         balancing speed {w:.9} rad/s"
                    ),
                });
            }
            self.frame_angle0 = angle;
        }
        let v = self.rigid_rotation() * w;
        let tin = self.params.input_torque;
        self.equilibrium(angle, v, tin, Load::Law, w)
    }

    /// Static equilibrium with `torque` on the motor and the balancing (1 + Zr/Zs)
    /// `torque` on the load, carrier held at `angle`.
    pub fn static_equilibrium(&self, angle: f64, torque: f64) -> Result<Equilibrium> {
        let mut sys = self.with_options(PlanetaryOptions {
            frame: CarrierFrame::Solution,
            ..self.options
        })?;
        let v = DVector::zeros(sys.rigid_rotation().len());
        let tl = sys.ratio() * torque;
        sys.equilibrium(angle, v, torque, Load::Fixed(tl), 0.0)
    }

    /// Solves K u = F − C v (the deflections of motion v) with the carrier angle
    /// pinned at `angle` (the rigid rotation is a null vector of K), iterating on the
    /// curves' look-up angle; the pinned carrier must carry no reaction.
    fn equilibrium(
        &mut self,
        angle: f64,
        v: DVector<f64>,
        tin: f64,
        load: Load,
        speed: f64,
    ) -> Result<Equilibrium> {
        let dim = v.len();
        let uc = CARRIER + 2;
        let rc = self.lumped.params.base_radius.carrier;
        let mut u = self.rigid_rotation() * angle;
        let mut ops = Operators::zeros(dim);
        // Solve in contact; whether the teeth stay in contact is checked on the answer.
        let separation = self.options.tooth_separation;
        self.options.tooth_separation = false;
        let free: Vec<usize> = (0..dim).filter(|&i| i != uc).collect();
        let max_passes = 50;
        let mut passes = 0;
        let outcome = loop {
            passes += 1;
            if let Err(e) = self.assemble(0.0, &u, &v, &mut ops, true, tin, load) {
                break Err(e);
            }
            let rhs = &ops.f - &ops.c * &v;
            let kr = DMatrix::from_fn(free.len(), free.len(), |i, j| ops.k[(free[i], free[j])]);
            let b = DVector::from_fn(free.len(), |i, _| {
                rhs[free[i]] - ops.k[(free[i], uc)] * rc * angle
            });
            let Some(sol) = kr.lu().solve(&b) else {
                break Err(DynError::Numerical(
                    "the stiffness matrix of the equilibrium is singular".into(),
                ));
            };
            let mut next = DVector::zeros(dim);
            next[uc] = rc * angle;
            for (i, &k) in free.iter().enumerate() {
                next[k] = sol[i];
            }
            let change = (self.carrier_angle_on_ring(&next) - self.carrier_angle_on_ring(&u)).abs();
            // The look-up angle comes from absolute rotations r·θ: far from angle 0 its
            // round-off (a few ε·|θ|) is the finest change the iteration can resolve.
            let floor = 64.0 * f64::EPSILON * self.carrier_angle_on_ring(&next).abs();
            u = next;
            if passes > 1 && change <= 1e-3 * self.options.angle_tol + floor {
                break Ok(());
            }
            if passes >= max_passes {
                break Err(DynError::Convergence {
                    iterations: passes,
                    detail: format!(
                        "the equilibrium's look-up angle still moves by {change:.3e} rad"
                    ),
                });
            }
        };
        self.options.tooth_separation = separation;
        outcome?;
        self.assemble(0.0, &u, &v, &mut ops, true, tin, load)?;
        // The pinned carrier must carry no reaction: the torques balance. Lin & Parker's
        // nominal frame misses a second-order moment (the tangential bearing force on
        // the arm lengthened by the radial preload deflection, (m_p r_c Ω²/k_p)·F_t
        // per planet: 1e-4 of the load torque for the thesis set), so it is held to
        // 1e-3 and the carrier drifts slowly from it (docs/dynamics.md).
        let reaction = ((&ops.k * &u + &ops.c * &v - &ops.f)[uc] * rc).abs();
        let scale = (self.ratio() * tin.abs()).max(1e-9);
        let tol = match self.options.frame {
            CarrierFrame::Solution => 1e-6,
            CarrierFrame::Nominal { .. } => 1e-3,
        };
        // The residual is a sum of terms as large as K·u, and u holds the absolute
        // rotations r·θ: far from angle 0 (or with a small torque) its round-off alone
        // exceeds tol·scale. Accept what round-off explains (100 ε × the terms' size).
        let terms: f64 = (0..u.len())
            .map(|j| (ops.k[(uc, j)] * u[j]).abs() + (ops.c[(uc, j)] * v[j]).abs())
            .sum::<f64>()
            + ops.f[uc].abs();
        let roundoff = 100.0 * f64::EPSILON * terms * rc.abs();
        if reaction > tol * scale + roundoff {
            return Err(DynError::Numerical(format!(
                "no equilibrium: the carrier would need a reaction torque of {reaction:.6e} N·m \
                 (input {tin} N·m × {:.6} against the load)",
                self.ratio()
            )));
        }
        let (phi, _) = self.frame(0.0, &u, &v);
        if separation {
            if let Some(i) = (0..self.meshes.len()).find(|&i| self.deflection(i, &u, phi) < 0.0) {
                return Err(DynError::Numerical(format!(
                    "the {} mesh separates under this load (deflection {:.3e} m < 0): no \
                     equilibrium in contact",
                    self.meshes[i].name(),
                    self.deflection(i, &u, phi)
                )));
            }
        }
        let mesh_force = (0..self.meshes.len())
            .map(|i| self.mesh_force(i, 0.0, &u, &v))
            .collect();
        Ok(Equilibrium {
            u,
            v,
            carrier_speed: speed,
            mesh_force,
            passes,
        })
    }

    /// Integrates `n_steps` steps of `settings.dt` from `start`, recording every
    /// `output_every`-th step (and the start).
    pub fn simulate(
        &mut self,
        settings: Settings,
        n_steps: usize,
        output_every: usize,
        start: Start,
    ) -> Result<PlanetaryResponse> {
        if output_every == 0 {
            return Err(DynError::InvalidParameter {
                param: "output_every",
                value: 0.0,
                valid: "must be at least 1".into(),
            });
        }
        let dim = self.rigid_rotation().len();
        let rc = self.lumped.params.base_radius.carrier;
        let nominal = matches!(self.options.frame, CarrierFrame::Nominal { .. });
        let (u0, v0, steady_speed) = match start {
            Start::Steady { angle } => {
                let e = self.steady_state(angle)?;
                (e.u, e.v, Some(e.carrier_speed))
            }
            Start::Rest { angle } => {
                if nominal {
                    return Err(DynError::InvalidParameter {
                        param: "start",
                        value: angle,
                        valid: "a start from rest needs the frame to follow the carrier \
                                (carrier frame 'solution'): the nominal frame turns at a fixed \
                                speed the carrier does not have"
                            .into(),
                    });
                }
                (self.rigid_rotation() * angle, DVector::zeros(dim), None)
            }
            Start::State { u, v } => {
                if u.len() != dim || v.len() != dim {
                    return Err(DynError::InvalidParameter {
                        param: "initial state length",
                        value: u.len().min(v.len()) as f64,
                        valid: format!("the model has {dim} degrees of freedom"),
                    });
                }
                let u = DVector::from_vec(u);
                if nominal {
                    self.frame_angle0 = u[CARRIER + 2] / rc;
                }
                (u, DVector::from_vec(v), None)
            }
        };
        let mut integrator = Integrator::new(settings, dim)?;
        let mut state = integrator.initial_state(self, 0.0, u0, v0)?;
        let samples = n_steps / output_every + 1;
        let mut out = PlanetaryResponse {
            dim,
            n_planets: self.n_planets(),
            steady_speed,
            ..Default::default()
        };
        out.reserve(samples, dim, self.meshes.len());
        out.record(self, state.t, &state.u, &state.v, &state.a, 0);
        let max_dev = self.options.max_frame_deviation;
        let mut block_iter = 0u32;
        let mut total = 0u64;
        integrator.run(self, &mut state, n_steps, |info, s, sys| {
            total += info.iterations as u64;
            block_iter = block_iter.max(info.iterations as u32);
            if nominal {
                let (phi, _) = sys.frame(s.t, &s.u, &s.v);
                let dev = s.u[CARRIER + 2] / rc - phi;
                if dev.abs() > max_dev {
                    return Err(DynError::Numerical(format!(
                        "the carrier strayed {dev:.3e} rad from the nominal frame (limit \
                         {max_dev:.1e} rad): the frame turns at {:.6} rad/s, which is not the \
                         carrier's speed; use the carrier frame 'solution'",
                        sys.frame_speed
                    )));
                }
            }
            if info.step % output_every == 0 {
                out.record(sys, s.t, &s.u, &s.v, &s.a, block_iter);
                block_iter = 0;
            }
            Ok(())
        })?;
        out.total_solves = total;
        Ok(out)
    }
}

impl PlanetaryResponse {
    fn reserve(&mut self, n: usize, dim: usize, meshes: usize) {
        self.t.reserve(n);
        self.frame_angle.reserve(n);
        self.iterations.reserve(n);
        for v in [
            &mut self.displacement,
            &mut self.velocity,
            &mut self.acceleration,
        ] {
            v.reserve(n * dim);
        }
        for v in [
            &mut self.mesh_torsional,
            &mut self.mesh_stiffness,
            &mut self.mesh_deflection,
            &mut self.mesh_force,
        ] {
            v.reserve(n * meshes);
        }
        self.in_contact.reserve(n * meshes);
    }

    /// Records the state; the mesh stiffness and contact flags are those of the last
    /// evaluation (the iterate the step was accepted at), deflection and force are of
    /// the accepted state.
    fn record(
        &mut self,
        sys: &PlanetarySystem,
        t: f64,
        u: &DVector<f64>,
        v: &DVector<f64>,
        a: &DVector<f64>,
        iterations: u32,
    ) {
        let (phi, _) = sys.frame(t, u, v);
        self.t.push(t);
        self.frame_angle.push(phi);
        self.displacement.extend(u.iter());
        self.velocity.extend(v.iter());
        self.acceleration.extend(a.iter());
        for (i, s) in sys.mesh_state.iter().enumerate() {
            self.mesh_torsional.push(s.torsional);
            self.mesh_stiffness.push(s.linear);
            self.mesh_deflection.push(sys.deflection(i, u, phi));
            self.mesh_force.push(sys.mesh_force(i, t, u, v));
            self.in_contact.push(s.in_contact);
        }
        self.iterations.push(iterations);
    }
}

//! Loads on the ring: the ring–planet mesh forces moving with the carrier, and
//! fixed point loads for static solutions.
//!
//! Sign convention (that of the lumped model, docs/dynamics.md): the mesh force F of
//! planet n (along the line of action, positive in compression) acts on the ring
//! along −n_r = −cos α e_t + sin α e_r at the planet's angle φ_n: a tangential part
//! −F cos α (clockwise: the ring reacts the drive torque of a carrier turning
//! counter-clockwise) and a radial part +F sin α (outwards, the separating force).

use std::f64::consts::FRAC_PI_2;

use super::mesh::RingMesh;
use crate::error::{positive, DynError, Result};

/// A force fixed on the ring at `angle` (rad): tangential (counter-clockwise
/// positive) and radial (outwards positive) components (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLoad {
    pub angle: f64,
    pub tangential: f64,
    pub radial: f64,
}

impl PointLoad {
    pub(crate) fn validate(&self, i: usize) -> Result<()> {
        if [self.angle, self.tangential, self.radial]
            .iter()
            .all(|x| x.is_finite())
        {
            Ok(())
        } else {
            Err(DynError::InvalidParameter {
                param: "point load",
                value: f64::NAN,
                valid: format!("load {i}: angle and components must be finite"),
            })
        }
    }
}

/// Ring–planet mesh forces of N planets sampled at t₀ + k·Δt, k = 0…samples − 1,
/// with each planet's angle on the ring (rad, counter-clockwise, any number of
/// turns: positions wrap around the circumference).
#[derive(Debug, Clone, PartialEq)]
pub struct MovingLoads {
    t0: f64,
    dt: f64,
    planets: usize,
    /// Row-major (samples × planets).
    positions: Vec<f64>,
    forces: Vec<f64>,
    /// Operating pressure angle α of the ring–planet mesh (rad).
    pressure_angle: f64,
}

impl MovingLoads {
    /// `positions` and `forces` are row-major (samples × planets).
    pub fn new(
        t0: f64,
        dt: f64,
        planets: usize,
        positions: Vec<f64>,
        forces: Vec<f64>,
        pressure_angle: f64,
    ) -> Result<Self> {
        positive("dt", dt)?;
        if !t0.is_finite() {
            return Err(DynError::InvalidParameter {
                param: "t0",
                value: t0,
                valid: "must be finite".into(),
            });
        }
        if planets == 0 {
            return Err(DynError::InvalidParameter {
                param: "planets",
                value: 0.0,
                valid: "needs at least one planet".into(),
            });
        }
        if positions.len() != forces.len() || positions.len() % planets != 0 {
            return Err(DynError::InvalidParameter {
                param: "load history length",
                value: forces.len() as f64,
                valid: format!(
                    "positions ({}) and forces ({}) must both hold samples × {planets} values",
                    positions.len(),
                    forces.len()
                ),
            });
        }
        if positions.len() / planets < 2 {
            return Err(DynError::InvalidParameter {
                param: "load samples",
                value: (positions.len() / planets) as f64,
                valid: "needs at least 2 samples (one step)".into(),
            });
        }
        for (name, v) in [("planet positions", &positions), ("mesh forces", &forces)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(DynError::InvalidParameter {
                    param: name,
                    value: v[i],
                    valid: format!(
                        "sample {}, planet {}: must be finite",
                        i / planets,
                        i % planets
                    ),
                });
            }
        }
        if !(pressure_angle > 0.0 && pressure_angle < FRAC_PI_2) {
            return Err(DynError::InvalidParameter {
                param: "pressure_angle",
                value: pressure_angle,
                valid: "must lie in (0, π/2) rad".into(),
            });
        }
        Ok(Self {
            t0,
            dt,
            planets,
            positions,
            forces,
            pressure_angle,
        })
    }

    /// Planets at ψₙ + Ω·t (constant carrier speed Ω, rad/s), forces from `force(t,
    /// n)`: synthetic histories for tests and benchmarks.
    pub fn constant_speed(
        t0: f64,
        dt: f64,
        samples: usize,
        carrier_speed: f64,
        planet_angles: &[f64],
        pressure_angle: f64,
        force: impl Fn(f64, usize) -> f64,
    ) -> Result<Self> {
        let n = planet_angles.len();
        let mut positions = Vec::with_capacity(samples * n);
        let mut forces = Vec::with_capacity(samples * n);
        for k in 0..samples {
            let t = t0 + k as f64 * dt;
            for (p, psi) in planet_angles.iter().enumerate() {
                positions.push(psi + carrier_speed * (t - t0));
                forces.push(force(t, p));
            }
        }
        Self::new(t0, dt, n, positions, forces, pressure_angle)
    }

    pub fn t0(&self) -> f64 {
        self.t0
    }
    pub fn dt(&self) -> f64 {
        self.dt
    }
    pub fn planets(&self) -> usize {
        self.planets
    }
    pub fn samples(&self) -> usize {
        self.forces.len() / self.planets
    }
    pub fn pressure_angle(&self) -> f64 {
        self.pressure_angle
    }
    pub fn position(&self, sample: usize, planet: usize) -> f64 {
        self.positions[sample * self.planets + planet]
    }
    pub fn force(&self, sample: usize, planet: usize) -> f64 {
        self.forces[sample * self.planets + planet]
    }

    /// The sample at time `t`, which must be on the grid (no interpolation).
    pub fn sample_at(&self, t: f64) -> Result<usize> {
        let x = (t - self.t0) / self.dt;
        let k = x.round();
        if (x - k).abs() > 1e-6 || k < 0.0 || k as usize >= self.samples() {
            return Err(DynError::InvalidParameter {
                param: "time",
                value: t,
                valid: format!(
                    "the loads are sampled at {} + k·{} s, k = 0…{}",
                    self.t0,
                    self.dt,
                    self.samples() - 1
                ),
            });
        }
        Ok(k as usize)
    }

    /// Calls `add(dofs, values)` with each planet's six consistent nodal loads.
    pub(crate) fn for_each_nodal_load(
        &self,
        mesh: &RingMesh,
        sample: usize,
        mut add: impl FnMut(&[usize; 6], &[f64; 6]),
    ) {
        let (sa, ca) = self.pressure_angle.sin_cos();
        for p in 0..self.planets {
            let f = self.force(sample, p);
            if f == 0.0 {
                continue;
            }
            let rows = mesh.point(self.position(sample, p));
            let (ft, fr) = (-f * ca, f * sa);
            let w: [f64; 6] =
                std::array::from_fn(|k| ft * rows.tangential[k] + fr * rows.radial[k]);
            add(&rows.dofs, &w);
        }
    }
}

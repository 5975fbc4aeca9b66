//! Time response of the ring under moving planet loads.
//!
//! The equations `M ü + C u̇ + K u = F(t)` are linear with constant matrices and
//! Rayleigh damping C = αM + βK, so they are integrated in modal coordinates with
//! all modes kept ([`ModalIntegrator`]): the result is the shared scheme's
//! physical-coordinate step to round-off (checked against [`Integrator`](crate::integrate::Integrator) through
//! [`DenseRing`]), at O(modes) per step instead of a dense back-substitution.

use nalgebra::{DMatrix, DVector};

use super::damping::Rayleigh;
use super::loads::MovingLoads;
use super::model::RingModel;
use super::recorder::{Recorder, RingResponse};
use super::sensors::{Sensor, SensorOperator};
use crate::error::{DynError, Result};
use crate::integrate::{DynamicSystem, Iterate, ModalIntegrator, ModalSystem, Operators};
use crate::integrate::{Scheme, Settings};

/// Where the simulation starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RingStart {
    /// The static deflection under the loads at t₀, at rest: no start-up transient
    /// from suddenly applied loads.
    Static,
    /// Undeflected and at rest.
    Rest,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingOptions {
    pub scheme: Scheme,
    pub damping: Rayleigh,
    pub start: RingStart,
    /// Record every n-th step (≥ 1); the start is always recorded.
    pub output_every: usize,
}

/// The moving loads projected on the modes.
struct ModalLoads<'a> {
    model: &'a RingModel,
    loads: &'a MovingLoads,
    /// Φ row-major (dof × mode): a DOF's row is contiguous.
    phi: Vec<f64>,
    modes: usize,
    k: Vec<f64>,
    c: Vec<f64>,
}

impl ModalLoads<'_> {
    fn project(&self, sample: usize, p: &mut [f64]) {
        p.fill(0.0);
        let m = self.modes;
        let p = &mut p[..m];
        self.loads
            .for_each_nodal_load(self.model.mesh(), sample, |dofs, w| {
                // One pass over p per planet (six rows at once) instead of six.
                let r: [&[f64]; 6] = std::array::from_fn(|i| &self.phi[dofs[i] * m..][..m]);
                for j in 0..m {
                    p[j] += w[0] * r[0][j]
                        + w[1] * r[1][j]
                        + w[2] * r[2][j]
                        + w[3] * r[3][j]
                        + w[4] * r[4][j]
                        + w[5] * r[5][j];
                }
            });
    }

    /// A sensor as a row over modal coordinates.
    fn modal_row(&self, op: &SensorOperator) -> Vec<f64> {
        let m = self.modes;
        let mut row = vec![0.0; m];
        for &(dof, w) in &op.entries {
            for (r, &x) in row.iter_mut().zip(&self.phi[dof * m..(dof + 1) * m]) {
                *r += w * x;
            }
        }
        row
    }
}

impl ModalSystem for ModalLoads<'_> {
    fn modes(&self) -> usize {
        self.modes
    }
    fn modal_stiffness(&self) -> &[f64] {
        &self.k
    }
    fn modal_damping(&self) -> &[f64] {
        &self.c
    }
    fn modal_force(&mut self, t: f64, p: &mut [f64]) -> Result<()> {
        let sample = self.loads.sample_at(t)?;
        self.project(sample, p);
        Ok(())
    }
}

impl RingModel {
    /// Sensor operators, validated (angle finite, radius on the rim).
    pub fn sensor_operators(&self, sensors: &[Sensor]) -> Result<Vec<SensorOperator>> {
        sensors
            .iter()
            .enumerate()
            .map(|(i, s)| s.operator(i, self.mesh(), self.section()))
            .collect()
    }

    /// Integrates over the whole load history (samples − 1 steps of the loads' Δt)
    /// and records the sensors.
    pub fn simulate(
        &self,
        loads: &MovingLoads,
        sensors: &[Sensor],
        options: &RingOptions,
    ) -> Result<RingResponse> {
        self.require_restrained("a time simulation")?;
        options.damping.validate()?;
        if options.output_every == 0 {
            return Err(DynError::InvalidParameter {
                param: "output_every",
                value: 0.0,
                valid: "must be at least 1".into(),
            });
        }
        let ops = self.sensor_operators(sensors)?;
        let modes = self.modes()?;
        let m = modes.omega.len();
        let dim = self.dim();
        let mut phi = vec![0.0; dim * m];
        for j in 0..m {
            for (d, &x) in modes.shapes.column(j).iter().enumerate() {
                phi[d * m + j] = x;
            }
        }
        let k = modes.omega_squared();
        let c: Vec<f64> = k
            .iter()
            .map(|kj| options.damping.alpha + options.damping.beta * kj)
            .collect();
        let mut sys = ModalLoads {
            model: self,
            loads,
            phi,
            modes: m,
            k,
            c,
        };
        let q0 = match options.start {
            RingStart::Rest => DVector::zeros(m),
            RingStart::Static => {
                let mut p = vec![0.0; m];
                sys.project(0, &mut p);
                DVector::from_iterator(m, p.iter().zip(&sys.k).map(|(p, k)| p / k))
            }
        };
        let settings = Settings::new(options.scheme, loads.dt());
        let mut integ = ModalIntegrator::new(settings)?;
        let mut state = integ.initial_state(&mut sys, loads.t0(), q0, DVector::zeros(m))?;

        let steps = loads.samples() - 1;
        let every = options.output_every;
        let rows: Vec<Vec<f64>> = ops.iter().map(|op| sys.modal_row(op)).collect();
        let mut rec = Recorder::new(&rows, &ops, steps / every + 1);
        rec.push(&state);
        integ.run(&mut sys, &mut state, steps, |info, st, _| {
            if info.step % every == 0 {
                rec.push(st);
            }
            Ok(())
        })?;
        Ok(rec.finish())
    }

    /// The same model as a [`DynamicSystem`] for the general [`Integrator`]
    /// (dense, in the coordinates left by rigid pins): the reference the modal path
    /// is tested against, and the way to a ring with state-dependent terms.
    ///
    /// [`Integrator`]: crate::integrate::Integrator
    pub fn dense_system<'a>(
        &'a self,
        loads: &'a MovingLoads,
        damping: Rayleigh,
    ) -> Result<DenseRing<'a>> {
        self.require_restrained("a time simulation")?;
        damping.validate()?;
        let (mass, k) = self.reduced_matrices();
        let c = &mass * damping.alpha + &k * damping.beta;
        Ok(DenseRing {
            model: self,
            loads,
            mass,
            k,
            c,
        })
    }
}

/// The ring as a dense [`DynamicSystem`] (constant matrices: factorised once).
pub struct DenseRing<'a> {
    model: &'a RingModel,
    loads: &'a MovingLoads,
    mass: DMatrix<f64>,
    k: DMatrix<f64>,
    c: DMatrix<f64>,
}

impl DenseRing<'_> {
    /// Physical load vector at a load sample.
    pub fn load(&self, sample: usize) -> DVector<f64> {
        let mut f = DVector::zeros(self.model.dim());
        self.loads
            .for_each_nodal_load(self.model.mesh(), sample, |dofs, w| {
                for (&d, &x) in dofs.iter().zip(w) {
                    f[d] += x;
                }
            });
        f
    }

    /// Static state under the loads at t₀, in this system's coordinates.
    pub fn static_state(&self) -> Result<DVector<f64>> {
        let f = self.model.reduce(&self.load(0));
        let chol = self.k.clone().cholesky().ok_or_else(|| {
            DynError::Numerical("the ring's stiffness matrix is not positive definite".into())
        })?;
        Ok(chol.solve(&f))
    }
}

impl DynamicSystem for DenseRing<'_> {
    fn dim(&self) -> usize {
        self.mass.nrows()
    }
    fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }
    fn constant_matrices(&self) -> bool {
        true
    }
    fn evaluate(
        &mut self,
        t: f64,
        _x: Iterate<'_>,
        ops: &mut Operators,
        matrices: bool,
    ) -> Result<()> {
        if matrices {
            ops.k.copy_from(&self.k);
            ops.c.copy_from(&self.c);
        }
        let f = self.load(self.loads.sample_at(t)?);
        ops.f.copy_from(&self.model.reduce(&f));
        Ok(())
    }
}

//! The fast path for linear systems with constant matrices and modal damping
//! (Rayleigh damping, for instance): integration in mass-normalised modal
//! coordinates.
//!
//! With Φ the mass-normalised modes (ΦᵀMΦ = I, ΦᵀKΦ = diag(kⱼ) = diag(ωⱼ²)) and a
//! damping matrix they diagonalise (ΦᵀCΦ = diag(cⱼ)), `M ü + C u̇ + K u = F(t)`
//! falls apart into `q̈ⱼ + cⱼ q̇ⱼ + kⱼ qⱼ = pⱼ(t)`, p = ΦᵀF. Every scheme of the
//! family is linear in the state and the load, so stepping each mode with the
//! scheme's coefficients reproduces the physical-coordinate step of
//! [`super::Integrator`] to round-off (tested) when all modes are kept. The
//! effective matrix is diagonal, "factorised" once as reciprocals, and a step costs
//! O(modes) plus what the model spends projecting its load: there is no matrix
//! product at all.

use nalgebra::DVector;

use super::scheme::Coefficients;
use super::stepper::{Settings, State, StepInfo};
use crate::error::{positive, DynError, Result};

/// A linear system in mass-normalised modal coordinates:
/// `q̈ⱼ + cⱼ q̇ⱼ + kⱼ qⱼ = pⱼ(t)`.
pub trait ModalSystem {
    /// Number of modal coordinates.
    fn modes(&self) -> usize;
    /// kⱼ = ωⱼ² (rad²/s²).
    fn modal_stiffness(&self) -> &[f64];
    /// cⱼ = 2ζⱼωⱼ (1/s); α + βωⱼ² for Rayleigh damping C = αM + βK.
    fn modal_damping(&self) -> &[f64];
    /// Fills `p` with the modal loads Φᵀ F(t).
    fn modal_force(&mut self, t: f64, p: &mut [f64]) -> Result<()>;
}

/// The modal integrator: one scalar recurrence per mode.
pub struct ModalIntegrator {
    settings: Settings,
    c: Coefficients,
    /// 1 / [(1 − αm) a0 + (1 − αf)(a1 cⱼ + kⱼ)], set by [`Self::initial_state`].
    inv_keff: Vec<f64>,
    k: Vec<f64>,
    damping: Vec<f64>,
    p: Vec<f64>,
}

impl ModalIntegrator {
    /// `settings.max_iterations` is not used: a linear step needs one solve.
    pub fn new(settings: Settings) -> Result<Self> {
        positive("dt", settings.dt)?;
        let c = settings.scheme.coefficients()?;
        Ok(Self {
            settings,
            c,
            inv_keff: Vec::new(),
            k: Vec::new(),
            damping: Vec::new(),
            p: Vec::new(),
        })
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The consistent initial state (q̈₀ = p(t₀) − c q̇₀ − k q₀); it also takes the
    /// system's modal stiffness and damping, which must stay constant afterwards.
    pub fn initial_state<S: ModalSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        q0: DVector<f64>,
        qd0: DVector<f64>,
    ) -> Result<State> {
        let n = sys.modes();
        let (k, c) = (sys.modal_stiffness(), sys.modal_damping());
        if k.len() != n || c.len() != n || q0.len() != n || qd0.len() != n {
            return Err(DynError::InvalidParameter {
                param: "initial state length",
                value: q0.len().min(qd0.len()) as f64,
                valid: format!("the model has {n} modal coordinates"),
            });
        }
        if !(q0.iter().chain(qd0.iter()).all(|x| x.is_finite()) && t0.is_finite()) {
            return Err(DynError::Numerical(
                "the initial state is not finite".into(),
            ));
        }
        if let Some(j) = (0..n).find(|&j| !(k[j] >= 0.0 && c[j] >= 0.0 && c[j].is_finite())) {
            return Err(DynError::InvalidParameter {
                param: "modal stiffness/damping",
                value: if k[j] < 0.0 { k[j] } else { c[j] },
                valid: format!("mode {j}: k and c must be finite and >= 0"),
            });
        }
        self.k = k.to_vec();
        self.damping = c.to_vec();
        let Coefficients {
            beta,
            gamma,
            alpha_m,
            alpha_f,
        } = self.c;
        let dt = self.settings.dt;
        let (a0, a1) = (1.0 / (beta * dt * dt), gamma / (beta * dt));
        self.inv_keff = (0..n)
            .map(|j| 1.0 / ((1.0 - alpha_m) * a0 + (1.0 - alpha_f) * (a1 * c[j] + k[j])))
            .collect();
        self.p = vec![0.0; n];
        sys.modal_force(t0, &mut self.p)?;
        let mut a = DVector::zeros(n);
        let mut g = DVector::zeros(n);
        for j in 0..n {
            g[j] = self.k[j] * q0[j] + self.damping[j] * qd0[j] - self.p[j];
            a[j] = -g[j];
        }
        Ok(State {
            t: t0,
            u: q0,
            v: qd0,
            a,
            g,
        })
    }

    /// Advances `state` by one step to `t_new` (pass t0 + (n + 1)·Δt).
    pub fn step<S: ModalSystem>(
        &mut self,
        sys: &mut S,
        state: &mut State,
        t_new: f64,
    ) -> Result<()> {
        let n = self.inv_keff.len();
        if state.u.len() != n {
            return Err(DynError::InvalidParameter {
                param: "state length",
                value: state.u.len() as f64,
                valid: format!("initial_state set up {n} modal coordinates"),
            });
        }
        let Coefficients {
            beta,
            gamma,
            alpha_m,
            alpha_f,
        } = self.c;
        let dt = self.settings.dt;
        let a0 = 1.0 / (beta * dt * dt);
        let a1 = gamma / (beta * dt);
        let a2 = 1.0 / (beta * dt);
        let a3 = 0.5 / beta - 1.0;
        sys.modal_force(t_new, &mut self.p)?;
        let (u, v, a, g) = (
            state.u.as_mut_slice(),
            state.v.as_mut_slice(),
            state.a.as_mut_slice(),
            state.g.as_mut_slice(),
        );
        // The same recurrence as Integrator::step with M = 1 and scalar K, C: Δu from
        // (1−αm)a0 + (1−αf)(a1 c + k) times Δu = −[(1−αm)â + αm aₙ] − (1−αf)(k uₙ + c v̂
        // − pₙ₊₁) − αf gₙ.
        // Re-sliced to one length so the loop has no bounds checks and vectorises.
        let (u, v, a, g) = (&mut u[..n], &mut v[..n], &mut a[..n], &mut g[..n]);
        let (ks, cs, ps, inv) = (
            &self.k[..n],
            &self.damping[..n],
            &self.p[..n],
            &self.inv_keff[..n],
        );
        for j in 0..n {
            let (k, c, p) = (ks[j], cs[j], ps[j]);
            let a_hat = -a2 * v[j] - a3 * a[j];
            let v_hat = v[j] + dt * (1.0 - gamma) * a[j] + gamma * dt * a_hat;
            let rhs = -((1.0 - alpha_m) * a_hat + alpha_m * a[j])
                - (1.0 - alpha_f) * (k * u[j] + c * v_hat - p)
                - alpha_f * g[j];
            let du = rhs * inv[j];
            u[j] += du;
            v[j] = v_hat + a1 * du;
            a[j] = a_hat + a0 * du;
            g[j] = k * u[j] + c * v[j] - p;
        }
        if !u.iter().all(|x| x.is_finite()) {
            return Err(DynError::Numerical(
                "the step produced a non-finite state (non-finite load?)".into(),
            ));
        }
        state.t = t_new;
        Ok(())
    }

    /// Runs `n_steps` steps from `state`, calling `observer` after each; errors name
    /// the step and the time.
    pub fn run<S, O>(
        &mut self,
        sys: &mut S,
        state: &mut State,
        n_steps: usize,
        mut observer: O,
    ) -> Result<()>
    where
        S: ModalSystem,
        O: FnMut(StepInfo, &State, &S) -> Result<()>,
    {
        let t0 = state.t;
        let dt = self.settings.dt;
        for n in 1..=n_steps {
            let t = t0 + n as f64 * dt;
            self.step(sys, state, t).map_err(|e| e.at_step(n, t))?;
            observer(
                StepInfo {
                    step: n,
                    iterations: 1,
                },
                state,
                sys,
            )
            .map_err(|e| e.at_step(n, t))?;
        }
        Ok(())
    }
}

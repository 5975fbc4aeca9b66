//! Fixed-step integration of a [`DynamicSystem`] with a scheme of the Newmark family
//! and an optional fixed-point iteration per step.
//!
//! Each step solves for the displacement increment Δu = u_{n+1} − u_n (not for
//! u_{n+1} itself): gear models carry absolute rotations of thousands of radians,
//! and the increment form keeps a0·M·u_n ≈ 10¹³ out of the right-hand side, so the
//! accelerations do not lose digits to cancellation.

use nalgebra::linalg::LU;
use nalgebra::{DMatrix, DVector, Dyn};

use super::lowrank::LowRankTerms;
use super::scheme::{Coefficients, Scheme};
use super::system::{DynamicSystem, Iterate, Operators};
use super::woodbury::Woodbury;
use crate::error::{positive, DynError, Result};

/// Integration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub scheme: Scheme,
    /// Time step (s), > 0.
    pub dt: f64,
    /// Cap on the solves per step; reaching it without convergence is an error.
    pub max_iterations: usize,
}

impl Settings {
    pub fn new(scheme: Scheme, dt: f64) -> Self {
        Self {
            scheme,
            dt,
            max_iterations: 50,
        }
    }
}

/// The state at one time: displacement, velocity, acceleration and the internal
/// force g = K u + C v − F that the α-schemes average (kept up to date only when
/// αf ≠ 0, the only case that reads it).
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub t: f64,
    pub u: DVector<f64>,
    pub v: DVector<f64>,
    pub a: DVector<f64>,
    pub g: DVector<f64>,
}

/// What happened in one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepInfo {
    /// Index of the step just completed (1 for the first).
    pub step: usize,
    /// Linear solves the step took (1: accepted at the first solve).
    pub iterations: usize,
}

/// The integrator with its work buffers (no allocation per step for constant
/// matrices; one LU per iterate for dense ones; an r × r solve per iterate for
/// low-rank ones).
pub struct Integrator {
    settings: Settings,
    c: Coefficients,
    ops: Operators,
    mass: DMatrix<f64>,
    lu: Option<LU<f64, Dyn, Dyn>>,
    woodbury: Option<Woodbury>,
    rhs: DVector<f64>,
    tmp: DVector<f64>,
    a_hat: DVector<f64>,
    v_hat: DVector<f64>,
    u_it: DVector<f64>,
    v_it: DVector<f64>,
    u_new: DVector<f64>,
    v_new: DVector<f64>,
}

impl Integrator {
    pub fn new(settings: Settings, dim: usize) -> Result<Self> {
        positive("dt", settings.dt)?;
        if settings.max_iterations == 0 {
            return Err(DynError::InvalidParameter {
                param: "max_iterations",
                value: 0.0,
                valid: "must be at least 1".into(),
            });
        }
        let c = settings.scheme.coefficients()?;
        let z = || DVector::zeros(dim);
        Ok(Self {
            settings,
            c,
            ops: Operators::zeros(dim),
            mass: DMatrix::zeros(dim, dim),
            lu: None,
            woodbury: None,
            rhs: z(),
            tmp: z(),
            a_hat: z(),
            v_hat: z(),
            u_it: z(),
            v_it: z(),
            u_new: z(),
            v_new: z(),
        })
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn coefficients(&self) -> &Coefficients {
        &self.c
    }

    /// The consistent initial state: a0 = M⁻¹ (F − C v0 − K u0). Call it before
    /// [`Self::step`]; it also takes the model's mass matrix.
    pub fn initial_state<S: DynamicSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        u0: DVector<f64>,
        v0: DVector<f64>,
    ) -> Result<State> {
        let n = sys.dim();
        if n != self.mass.nrows() || u0.len() != n || v0.len() != n {
            return Err(DynError::InvalidParameter {
                param: "initial state length",
                value: u0.len().min(v0.len()) as f64,
                valid: format!("the model has {n} degrees of freedom"),
            });
        }
        if !(u0.iter().chain(v0.iter()).all(|x| x.is_finite()) && t0.is_finite()) {
            return Err(DynError::Numerical(
                "the initial state is not finite".into(),
            ));
        }
        self.lu = None;
        self.woodbury = None;
        self.mass.copy_from(sys.mass());
        // A low-rank model's dense K and C are never formed (see `low_rank`).
        let dense = sys.low_rank().is_none();
        sys.evaluate(t0, Iterate { u: &u0, v: &v0 }, &mut self.ops, dense)?;
        let g = match sys.low_rank() {
            Some(lr) => {
                let mut r = DVector::zeros(n);
                self.ensure_woodbury(&lr)?;
                let wb = self.woodbury.as_ref().expect("built above");
                wb.residual(&lr, &self.ops.f, &u0, &v0, &mut r);
                -r
            }
            None => &self.ops.k * &u0 + &self.ops.c * &v0 - &self.ops.f,
        };
        let mut a = -&g;
        if !self.mass.clone().lu().solve_mut(&mut a) {
            return Err(DynError::Numerical("the mass matrix is singular".into()));
        }
        Ok(State {
            t: t0,
            u: u0,
            v: v0,
            a,
            g,
        })
    }

    /// Advances `state` by one step to time `t_new` (pass t0 + (n + 1)·Δt, not an
    /// accumulated sum). Returns the number of solves the step took.
    pub fn step<S: DynamicSystem>(
        &mut self,
        sys: &mut S,
        state: &mut State,
        t_new: f64,
    ) -> Result<usize> {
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
        let constant = sys.constant_matrices();

        // a_{n+1} = a0 Δu + â and v_{n+1} = a1 Δu + v̂.
        self.a_hat.copy_from(&state.v);
        self.a_hat *= -a2;
        self.a_hat.axpy(-a3, &state.a, 1.0);
        self.v_hat.copy_from(&state.v);
        self.v_hat.axpy(dt * (1.0 - gamma), &state.a, 1.0);
        self.v_hat.axpy(gamma * dt, &self.a_hat, 1.0);

        // Predictor: Δu = Δt v + Δt²/2 a, whose Newmark velocity is v + Δt a. The
        // operators are first evaluated within O(Δt³) of the answer.
        self.tmp.copy_from(&state.v);
        self.tmp *= dt;
        self.tmp.axpy(0.5 * dt * dt, &state.a, 1.0);
        self.u_it.copy_from(&state.u);
        self.u_it += &self.tmp;
        self.v_it.copy_from(&self.v_hat);
        self.v_it.axpy(a1, &self.tmp, 1.0);

        let low_rank = sys.low_rank().is_some();
        let mut iterations = 0;
        loop {
            iterations += 1;
            let need_matrices = !low_rank && (!constant || self.lu.is_none());
            sys.evaluate(
                t_new,
                Iterate {
                    u: &self.u_it,
                    v: &self.v_it,
                },
                &mut self.ops,
                need_matrices,
            )?;
            if need_matrices {
                let mut keff: DMatrix<f64> = &self.ops.c * (a1 * (1.0 - alpha_f));
                keff += &self.ops.k * (1.0 - alpha_f);
                keff += &self.mass * ((1.0 - alpha_m) * a0);
                let lu = keff.lu();
                if !lu.is_invertible() {
                    return Err(DynError::Numerical(
                        "the effective stiffness matrix is singular".into(),
                    ));
                }
                self.lu = Some(lu);
            }
            // rhs = −M[(1−αm) â + αm a_n] − (1−αf)(K u_n + C v̂ − F) − αf g_n
            self.tmp.copy_from(&self.a_hat);
            self.tmp *= 1.0 - alpha_m;
            self.tmp.axpy(alpha_m, &state.a, 1.0);
            self.rhs.gemv(-1.0, &self.mass, &self.tmp, 0.0);
            let lr = sys.low_rank();
            match &lr {
                Some(lr) => {
                    self.ensure_woodbury(lr)?;
                    let wb = self.woodbury.as_ref().expect("built above");
                    wb.residual(lr, &self.ops.f, &state.u, &self.v_hat, &mut self.tmp);
                }
                None => {
                    self.tmp.copy_from(&self.ops.f);
                    self.tmp.gemv(-1.0, &self.ops.k, &state.u, 1.0);
                    self.tmp.gemv(-1.0, &self.ops.c, &self.v_hat, 1.0);
                }
            }
            self.rhs.axpy(1.0 - alpha_f, &self.tmp, 1.0);
            if alpha_f != 0.0 {
                self.rhs.axpy(-alpha_f, &state.g, 1.0);
            }
            let solved = match &lr {
                Some(lr) => {
                    let (ka, ca) = (1.0 - alpha_f, a1 * (1.0 - alpha_f));
                    let wb = self.woodbury.as_mut().expect("built for the residual");
                    wb.solve(lr, ka, ca, &mut self.rhs)
                }
                None => {
                    let lu = self.lu.as_ref().expect("factorised above");
                    lu.solve_mut(&mut self.rhs)
                }
            };
            if !solved || !self.rhs.iter().all(|x| x.is_finite()) {
                return Err(DynError::Numerical(
                    "the step produced a non-finite state (unstable or singular system)".into(),
                ));
            }
            // rhs now holds Δu.
            self.u_new.copy_from(&state.u);
            self.u_new += &self.rhs;
            self.v_new.copy_from(&self.v_hat);
            self.v_new.axpy(a1, &self.rhs, 1.0);
            let used = Iterate {
                u: &self.u_it,
                v: &self.v_it,
            };
            let new = Iterate {
                u: &self.u_new,
                v: &self.v_new,
            };
            if sys.converged(t_new, used, new)? {
                break;
            }
            if iterations >= self.settings.max_iterations {
                return Err(DynError::Convergence {
                    iterations,
                    detail: sys.describe_change(used, new),
                });
            }
            std::mem::swap(&mut self.u_it, &mut self.u_new);
            std::mem::swap(&mut self.v_it, &mut self.v_new);
        }

        // Accept: a_{n+1} = a0 Δu + â; g_{n+1} with the operators of the last solve.
        state.a.copy_from(&self.a_hat);
        state.a.axpy(a0, &self.rhs, 1.0);
        std::mem::swap(&mut state.u, &mut self.u_new);
        std::mem::swap(&mut state.v, &mut self.v_new);
        if alpha_f != 0.0 {
            match sys.low_rank() {
                Some(lr) => {
                    self.ensure_woodbury(&lr)?;
                    let wb = self.woodbury.as_ref().expect("built above");
                    wb.residual(&lr, &self.ops.f, &state.u, &state.v, &mut state.g);
                    state.g.neg_mut();
                }
                None => {
                    state.g.copy_from(&self.ops.f);
                    state.g.gemv(1.0, &self.ops.k, &state.u, -1.0);
                    state.g.gemv(1.0, &self.ops.c, &state.v, 1.0);
                }
            }
        }
        state.t = t_new;
        Ok(iterations)
    }

    /// The Woodbury solver of the model's current base, rebuilt when its version
    /// changed.
    fn ensure_woodbury(&mut self, lr: &LowRankTerms<'_>) -> Result<()> {
        if self.woodbury.as_ref().map(|w| w.version) != Some(lr.version) {
            let Coefficients {
                beta,
                gamma,
                alpha_m,
                alpha_f,
            } = self.c;
            let dt = self.settings.dt;
            let (a0, a1) = (1.0 / (beta * dt * dt), gamma / (beta * dt));
            self.woodbury = Some(Woodbury::new(
                lr,
                &self.mass,
                1.0 - alpha_f,
                a1 * (1.0 - alpha_f),
                (1.0 - alpha_m) * a0,
            )?);
        }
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
        S: DynamicSystem,
        O: FnMut(StepInfo, &State, &S) -> Result<()>,
    {
        let t0 = state.t;
        let dt = self.settings.dt;
        for n in 1..=n_steps {
            let t = t0 + n as f64 * dt;
            let iterations = self.step(sys, state, t).map_err(|e| e.at_step(n, t))?;
            observer(
                StepInfo {
                    step: n,
                    iterations,
                },
                state,
                sys,
            )
            .map_err(|e| e.at_step(n, t))?;
        }
        Ok(())
    }
}

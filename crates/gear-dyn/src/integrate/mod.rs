//! Fixed-step time integrators for `M ü + C(t, u, v) u̇ + K(t, u, v) u = F(t, u, v)`:
//! Newmark-β (average acceleration), HHT-α and generalised-α, with an optional
//! fixed-point iteration per step.
//!
//! A model implements [`DynamicSystem`]; [`Integrator`] advances it. Models with
//! constant K and C (a ring on its supports) have their effective matrix factorised
//! once; models whose stiffness depends on time or state (mesh stiffness, contact
//! loss, centre distance) are re-assembled and re-factorised per iterate, unless they
//! declare the low-rank form K = K_b + Σ k_i w_i w_iᵀ ([`LowRankTerms`]), which is
//! solved by the Woodbury identity on a base factorised once.
//!
//! [`ModalIntegrator`] is the fast path for linear systems with modal (e.g. Rayleigh)
//! damping: the same schemes stepped mode by mode, which reproduces [`Integrator`] to
//! round-off without any matrix product (the ring model uses it).

mod lowrank;
mod modal;
mod scheme;
mod stepper;
mod system;
mod woodbury;

pub use lowrank::{LowRankTerms, SparseVector};
pub use modal::{ModalIntegrator, ModalSystem};
pub use scheme::{Coefficients, Scheme};
pub use stepper::{Integrator, Settings, State, StepInfo};
pub use system::{DynamicSystem, Iterate, Operators};

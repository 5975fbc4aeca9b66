//! What the integrator needs from a model: `M ü + C(t, u, v) u̇ + K(t, u, v) u = F(t, u, v)`.

use nalgebra::{DMatrix, DVector};

use super::lowrank::LowRankTerms;
use crate::error::Result;

/// K, C and F evaluated at one time and state.
#[derive(Debug, Clone)]
pub struct Operators {
    pub k: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub f: DVector<f64>,
}

impl Operators {
    pub fn zeros(n: usize) -> Self {
        Self {
            k: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            f: DVector::zeros(n),
        }
    }
}

/// A displacement–velocity pair: the point at which operators are evaluated.
#[derive(Debug, Clone, Copy)]
pub struct Iterate<'a> {
    pub u: &'a DVector<f64>,
    pub v: &'a DVector<f64>,
}

/// A second-order model the integrators can advance.
///
/// Nonlinear forces (a load torque that depends on speed, contact that opens and
/// closes, stiffness looked up at the current angle and centre distance) enter
/// through `K`, `C` and `F` evaluated at the current iterate; the integrator repeats
/// the step until [`DynamicSystem::converged`] accepts it (a fixed-point iteration per
/// step, as the thesis's Fig. 4.13).
pub trait DynamicSystem {
    /// Number of degrees of freedom.
    fn dim(&self) -> usize;

    /// The (constant) mass matrix.
    fn mass(&self) -> &DMatrix<f64>;

    /// True when K and C depend neither on time nor on the state: the integrator then
    /// factorises the effective matrix once and only asks for F at each step.
    fn constant_matrices(&self) -> bool {
        false
    }

    /// Fills `ops` at time `t` and the iterate `x`. With `matrices == false` only `ops.f`
    /// is needed (K and C are left as they are: see [`Self::constant_matrices`] and
    /// [`Self::low_rank`]).
    fn evaluate(
        &mut self,
        t: f64,
        x: Iterate<'_>,
        ops: &mut Operators,
        matrices: bool,
    ) -> Result<()>;

    /// K = K_b + Σ k_i w_i w_iᵀ and C = C_b + Σ c_i w_i w_iᵀ as evaluated last, for a
    /// model whose few springs change every step while K_b and C_b change rarely. A
    /// model returning `Some` is evaluated with `matrices == false` (only F and its own
    /// low-rank coefficients are updated) and solved with the Woodbury identity on the
    /// base effective matrix, factorised once per `version`. Default: `None` (dense K
    /// and C from [`Self::evaluate`]).
    fn low_rank(&self) -> Option<LowRankTerms<'_>> {
        None
    }

    /// Called after each solve of a step: `used` is the iterate the operators were
    /// evaluated at, `new` the solution they gave. Return `true` to accept `new`,
    /// `false` to evaluate the operators at `new` and solve again.
    ///
    /// The default accepts the first solve: a linearly implicit step with the
    /// operators evaluated at the predictor.
    fn converged(&mut self, t: f64, used: Iterate<'_>, new: Iterate<'_>) -> Result<bool> {
        let _ = (t, used, new);
        Ok(true)
    }

    /// A description of how far `new` is from `used`, for the error raised when the
    /// iteration cap is reached.
    fn describe_change(&self, used: Iterate<'_>, new: Iterate<'_>) -> String {
        let d = (new.u - used.u).amax();
        format!("the last iterate changed the displacements by up to {d:.3e}")
    }
}

//! Low-rank structure of a model's operators, K = K_b + Σ k_i w_i w_iᵀ and
//! C = C_b + Σ c_i w_i w_iᵀ, for models where a few springs change every step (mesh
//! stiffness, contact) while the rest (K_b, C_b) changes rarely. The integrator then
//! factorises the base effective matrix once per change and solves each iterate with
//! the Woodbury identity: one r × r system instead of an n × n factorisation.

use nalgebra::{DMatrix, DVector};

/// A vector with few non-zero entries (a mesh or bearing direction).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SparseVector {
    pub index: Vec<usize>,
    pub value: Vec<f64>,
}

impl SparseVector {
    pub fn from_dense(v: &DVector<f64>) -> Self {
        let (index, value) = v
            .iter()
            .enumerate()
            .filter(|(_, &x)| x != 0.0)
            .map(|(i, &x)| (i, x))
            .unzip();
        Self { index, value }
    }

    /// Adds `scale` at entry `i` (merging with an existing entry).
    pub fn add(&mut self, i: usize, scale: f64) {
        match self.index.iter().position(|&j| j == i) {
            Some(k) => self.value[k] += scale,
            None => {
                self.index.push(i);
                self.value.push(scale);
            }
        }
    }

    #[inline]
    pub fn dot(&self, x: &DVector<f64>) -> f64 {
        self.index
            .iter()
            .zip(&self.value)
            .map(|(&i, &v)| v * x[i])
            .sum()
    }

    /// m += scale · w wᵀ.
    #[inline]
    pub fn add_outer(&self, m: &mut DMatrix<f64>, scale: f64) {
        for (&i, &vi) in self.index.iter().zip(&self.value) {
            let s = scale * vi;
            for (&j, &vj) in self.index.iter().zip(&self.value) {
                m[(i, j)] += s * vj;
            }
        }
    }

    /// x += scale · w.
    #[inline]
    pub fn axpy(&self, x: &mut DVector<f64>, scale: f64) {
        for (&i, &v) in self.index.iter().zip(&self.value) {
            x[i] += scale * v;
        }
    }

    /// The dense vector of length `n`.
    pub fn to_dense(&self, n: usize) -> DVector<f64> {
        let mut v = DVector::zeros(n);
        self.axpy(&mut v, 1.0);
        v
    }
}

/// The low-rank form of a model's K and C at the last evaluation.
#[derive(Debug, Clone, Copy)]
pub struct LowRankTerms<'a> {
    /// Changes whenever `k_base` or `c_base` change: the integrator refactorises then.
    pub version: u64,
    pub k_base: &'a DMatrix<f64>,
    pub c_base: &'a DMatrix<f64>,
    /// The vectors w_i (fixed for the model's life).
    pub vectors: &'a [SparseVector],
    /// k_i and c_i at the last evaluation (0 for a spring out of action).
    pub k: &'a [f64],
    pub c: &'a [f64],
}

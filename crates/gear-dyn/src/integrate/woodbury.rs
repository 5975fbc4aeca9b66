//! The Woodbury solve of a low-rank model's step: (A + U D Uᵀ) x = b with A the base
//! effective matrix (constant between base versions), U = [w_1 … w_r] the model's
//! spring vectors and D the diagonal of their current coefficients.
//!
//! Per base version: A⁻¹ (kept explicitly: A is dominated by a0·M and well
//! conditioned, and one dense product beats two triangular solves at this size),
//! Z = A⁻¹ U and S = Uᵀ Z, and the base K and C in sparse form for the residual.
//! Per iterate: y = A⁻¹ b, (I + D S) ζ = D Uᵀ y (an r × r elimination in place),
//! x = y − Z ζ.

use nalgebra::{DMatrix, DVector};

use super::lowrank::LowRankTerms;
use crate::error::{DynError, Result};

/// A matrix in compressed sparse rows (the base K and C: bearings, shafts).
struct Csr {
    start: Vec<usize>,
    col: Vec<usize>,
    val: Vec<f64>,
}

impl Csr {
    fn new(m: &DMatrix<f64>) -> Self {
        let mut start = Vec::with_capacity(m.nrows() + 1);
        let (mut col, mut val) = (Vec::new(), Vec::new());
        for i in 0..m.nrows() {
            start.push(col.len());
            for j in 0..m.ncols() {
                if m[(i, j)] != 0.0 {
                    col.push(j);
                    val.push(m[(i, j)]);
                }
            }
        }
        start.push(col.len());
        Self { start, col, val }
    }

    /// out −= M x.
    #[inline]
    fn sub_product(&self, x: &DVector<f64>, out: &mut DVector<f64>) {
        for i in 0..self.start.len() - 1 {
            let mut s = 0.0;
            for k in self.start[i]..self.start[i + 1] {
                s += self.val[k] * x[self.col[k]];
            }
            out[i] -= s;
        }
    }
}

pub(super) struct Woodbury {
    pub version: u64,
    inv: DMatrix<f64>,
    z: DMatrix<f64>,
    s: DMatrix<f64>,
    k_base: Csr,
    c_base: Csr,
    small: Vec<f64>,
    zeta: DVector<f64>,
    y: DVector<f64>,
}

impl Woodbury {
    /// Factorises A = ka·K_b + ca·C_b + ma·M for the model's current base.
    pub fn new(
        lr: &LowRankTerms<'_>,
        mass: &DMatrix<f64>,
        ka: f64,
        ca: f64,
        ma: f64,
    ) -> Result<Self> {
        let mut a: DMatrix<f64> = lr.c_base * ca;
        a += lr.k_base * ka;
        a += mass * ma;
        let inv = a.try_inverse().ok_or_else(|| {
            DynError::Numerical("the base effective stiffness matrix is singular".into())
        })?;
        let n = mass.nrows();
        let r = lr.vectors.len();
        let mut u = DMatrix::zeros(n, r);
        for (j, w) in lr.vectors.iter().enumerate() {
            u.set_column(j, &w.to_dense(n));
        }
        let z = &inv * &u;
        let s = u.transpose() * &z;
        Ok(Self {
            version: lr.version,
            inv,
            z,
            s,
            k_base: Csr::new(lr.k_base),
            c_base: Csr::new(lr.c_base),
            small: vec![0.0; r * r],
            zeta: DVector::zeros(r),
            y: DVector::zeros(n),
        })
    }

    /// out = f − K u − C v with K = K_b + Σ k_i w_i w_iᵀ, C likewise.
    pub fn residual(
        &self,
        lr: &LowRankTerms<'_>,
        f: &DVector<f64>,
        u: &DVector<f64>,
        v: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        out.copy_from(f);
        self.k_base.sub_product(u, out);
        self.c_base.sub_product(v, out);
        for ((w, &k), &c) in lr.vectors.iter().zip(lr.k).zip(lr.c) {
            w.axpy(out, -(k * w.dot(u) + c * w.dot(v)));
        }
    }

    /// Solves (A + U D Uᵀ) x = rhs in place, D_i = ka·k_i + ca·c_i. False when the
    /// r × r system is singular.
    pub fn solve(
        &mut self,
        lr: &LowRankTerms<'_>,
        ka: f64,
        ca: f64,
        rhs: &mut DVector<f64>,
    ) -> bool {
        self.y.gemv(1.0, &self.inv, rhs, 0.0);
        let r = lr.vectors.len();
        // (I + D S) ζ = D Uᵀ y, row i scaled by D_i.
        for i in 0..r {
            let d = ka * lr.k[i] + ca * lr.c[i];
            for j in 0..r {
                self.small[i * r + j] = d * self.s[(i, j)] + if i == j { 1.0 } else { 0.0 };
            }
            self.zeta[i] = d * lr.vectors[i].dot(&self.y);
        }
        if !eliminate(&mut self.small, self.zeta.as_mut_slice(), r) {
            return false;
        }
        rhs.copy_from(&self.y);
        rhs.gemv(-1.0, &self.z, &self.zeta, 1.0);
        true
    }
}

/// Gaussian elimination with partial pivoting of the row-major r × r system a x = b,
/// in place (b becomes x).
fn eliminate(a: &mut [f64], b: &mut [f64], r: usize) -> bool {
    for k in 0..r {
        let p = (k..r)
            .max_by(|&i, &j| a[i * r + k].abs().total_cmp(&a[j * r + k].abs()))
            .expect("k < r");
        if a[p * r + k] == 0.0 || !a[p * r + k].is_finite() {
            return false;
        }
        if p != k {
            for j in 0..r {
                a.swap(k * r + j, p * r + j);
            }
            b.swap(k, p);
        }
        let inv = 1.0 / a[k * r + k];
        for i in k + 1..r {
            let f = a[i * r + k] * inv;
            if f != 0.0 {
                for j in k..r {
                    a[i * r + j] -= f * a[k * r + j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for k in (0..r).rev() {
        let mut s = b[k];
        for j in k + 1..r {
            s -= a[k * r + j] * b[j];
        }
        b[k] = s / a[k * r + k];
    }
    true
}

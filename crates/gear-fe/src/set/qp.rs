//! The contact problem of a set, decomposed by mesh.
//!
//! ```text
//!   gap  g = g0 + C x - H q >= 0,  x >= 0,  x . g = 0
//!   H_r^T x = R              (rigid unknowns: input rotation, planet rotations)
//!   H_s^T x + K q_s = 0      (spring unknowns: pin / sun translations along the
//!                             principal directions of their compliance)
//! ```
//!
//! The body compliance C is block diagonal over the meshes (each mesh has its own
//! bodies, see the module docs of `set`), so for fixed q the strip forces of every
//! mesh follow from a small non-negative QP of their own. The unknowns q maximise the
//! concave dual
//!
//! ```text
//!   d(q) = sum_m min_{x_m >= 0} [1/2 x_m^T C_m x_m + (g0 - H q)_m^T x_m]
//!          + q_r^T R - 1/2 q_s^T K q_s
//! ```
//!
//! whose gradient is (R - H_r^T x, -H_s^T x - K q_s) and whose negative Hessian is
//! sum_m H_P^T C_PP^-1 H_P + diag(0, K): Newton's method with backtracking, exact once
//! the loaded sets are right. Solving the meshes separately keeps every factorisation
//! at the size of one mesh's loaded strips instead of the whole set's.

use faer::Mat;

use crate::contact::solver::{nnqp, Chol, ContactFailure};

/// The strips of one mesh and their (symmetrised) compliance.
pub struct Block {
    pub idx: Vec<usize>,
    pub c: Mat<f64>,
}

/// The solution.
pub struct QpSolution {
    pub force: Vec<f64>,
    pub q: Vec<f64>,
    pub iterations: usize,
}

/// Solves the decomposed problem. `h[k]` is column k of H (length n); the first
/// `r.len()` unknowns carry the loads `r`, the others are springs of stiffness `k`.
/// `q0` is a starting point (e.g. the previous regridding round).
#[allow(clippy::too_many_arguments)]
pub fn solve_blocks(
    n: usize,
    blocks: &[Block],
    g0: &[f64],
    h: &[Vec<f64>],
    r: &[f64],
    k: &[f64],
    q0: Option<&[f64]>,
    tol: f64,
) -> Result<QpSolution, ContactFailure> {
    let nr = r.len();
    let nq = h.len();
    assert_eq!(nq, nr + k.len());
    let rnorm = r.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let cmax = blocks
        .iter()
        .flat_map(|b| (0..b.idx.len()).map(move |i| b.c[(i, i)]))
        .fold(0.0, f64::max);
    // Fallback curvature where no strip of an unknown carries load yet: as if every
    // strip were loaded on its own (an upper bound of the stiffness).
    let mut fallback = vec![0.0; nq];
    for b in blocks {
        for (i, &s) in b.idx.iter().enumerate() {
            let cii = b.c[(i, i)];
            if cii > 0.0 {
                for (a, col) in h.iter().enumerate() {
                    fallback[a] += col[s] * col[s] / cii;
                }
            }
        }
    }
    for (a, f) in fallback.iter_mut().enumerate() {
        *f = if a < nr { 0.01 * *f } else { k[a - nr] };
        if f.is_nan() || *f <= 0.0 {
            *f = 1.0;
        }
    }
    let mut q: Vec<f64> = match q0 {
        Some(v) if v.len() == nq => v.to_vec(),
        _ => vec![0.0; nq],
    };
    let mut x = vec![0.0; n];
    type Inner = Vec<(Vec<usize>, Chol)>;
    let inner = |q: &[f64], x: &mut [f64]| -> Result<Inner, ContactFailure> {
        let mut out = Vec::with_capacity(blocks.len());
        for b in blocks {
            let bv: Vec<f64> = b
                .idx
                .iter()
                .map(|&i| g0[i] - (0..nq).map(|a| h[a][i] * q[a]).sum::<f64>())
                .collect();
            let gscale = bv.iter().map(|v| v.abs()).fold(0.0, f64::max) + cmax * rnorm;
            let mut xb: Vec<f64> = b.idx.iter().map(|&i| x[i]).collect();
            let (p, ch) = nnqp(&b.c, &bv, &mut xb, 1e-13 * gscale)?;
            for (j, &i) in b.idx.iter().enumerate() {
                x[i] = xb[j];
            }
            // Passive set as global strip indices.
            out.push((p, ch));
        }
        Ok(out)
    };
    let dual = |q: &[f64], x: &[f64]| -> f64 {
        let mut v = 0.0;
        for b in blocks {
            for (ii, &i) in b.idx.iter().enumerate() {
                if x[i] == 0.0 {
                    continue;
                }
                let cx: f64 = b
                    .idx
                    .iter()
                    .enumerate()
                    .map(|(jj, &j)| b.c[(ii, jj)] * x[j])
                    .sum();
                let bi = g0[i] - (0..nq).map(|a| h[a][i] * q[a]).sum::<f64>();
                v += x[i] * (0.5 * cx + bi);
            }
        }
        v + (0..nr).map(|a| q[a] * r[a]).sum::<f64>()
            - 0.5 * (nr..nq).map(|a| k[a - nr] * q[a] * q[a]).sum::<f64>()
    };
    let gradient = |q: &[f64], x: &[f64]| -> (Vec<f64>, f64) {
        let mut g = vec![0.0; nq];
        let mut worst: f64 = 0.0;
        for a in 0..nq {
            let f: f64 = (0..n).map(|i| h[a][i] * x[i]).sum();
            let scale: f64 = (0..n).map(|i| (h[a][i] * x[i]).abs()).sum();
            if a < nr {
                g[a] = r[a] - f;
                worst = worst.max(g[a].abs() / r[a].abs().max(scale).max(f64::MIN_POSITIVE));
            } else {
                let s = k[a - nr] * q[a];
                g[a] = -f - s;
                let sc = scale.max(s.abs()).max(1e-12 * rnorm);
                worst = worst.max(g[a].abs() / sc);
            }
        }
        (g, worst)
    };
    let jacobian = |inn: &Inner| -> Vec<f64> {
        let mut j = vec![0.0; nq * nq];
        for (b, (p, ch)) in blocks.iter().zip(inn) {
            if p.is_empty() {
                continue;
            }
            for a in 0..nq {
                let mut z: Vec<f64> = p.iter().map(|&i| h[a][b.idx[i]]).collect();
                ch.solve(&mut z);
                for bb in 0..nq {
                    j[a * nq + bb] += p
                        .iter()
                        .zip(&z)
                        .map(|(&i, v)| h[bb][b.idx[i]] * v)
                        .sum::<f64>();
                }
            }
        }
        for a in nr..nq {
            j[a * nq + a] += k[a - nr];
        }
        j
    };
    let mut inn = inner(&q, &mut x)?;
    let mut dval = dual(&q, &x);
    for it in 1..=200 {
        let (grad, res) = gradient(&q, &x);
        if res <= tol {
            return Ok(QpSolution {
                force: x,
                q,
                iterations: it,
            });
        }
        let mut jac = jacobian(&inn);
        let diag = (0..nq).map(|a| jac[a * nq + a]).fold(0.0, f64::max);
        for a in 0..nq {
            let d = jac[a * nq + a];
            jac[a * nq + a] += if d > 1e-9 * diag && d > 0.0 {
                1e-12 * diag
            } else {
                fallback[a]
            };
        }
        let jc = Chol::new(|a, b| jac[a * nq + b], nq).ok_or(ContactFailure::Indefinite)?;
        let mut step = grad.clone();
        jc.solve(&mut step);
        let slope: f64 = step.iter().zip(&grad).map(|(a, b)| a * b).sum();
        let mut t = 1.0;
        loop {
            let qt: Vec<f64> = (0..nq).map(|a| q[a] + t * step[a]).collect();
            let mut xt = x.clone();
            let it_inner = inner(&qt, &mut xt)?;
            let dt = dual(&qt, &xt);
            if dt >= dval + 1e-4 * t * slope - 1e-14 * dval.abs() || t < 1e-10 {
                q = qt;
                x = xt;
                inn = it_inner;
                dval = dt;
                break;
            }
            t *= 0.5;
        }
        if t < 1e-10 {
            return Err(ContactFailure::NotConverged {
                iterations: it,
                residual: res,
            });
        }
    }
    let (_, res) = gradient(&q, &x);
    Err(ContactFailure::NotConverged {
        iterations: 200,
        residual: res,
    })
}

//! The contact problem of one position: strip forces x >= 0 and rigid-body unknowns q
//! (e.g. the driver rotation) with
//!
//! ```text
//!   gap  g = g0 + C x - H q >= 0,   x >= 0,   x . g = 0     (frictionless contact)
//!   equilibrium  H^T x = R                                   (applied loads on q)
//! ```
//!
//! C (symmetric positive definite) is the summed compliance of the bodies at the
//! strips, g0 the rigid gaps, column k of H the gap closure per unit of q_k and R the
//! load conjugate to q. These are the optimality conditions of the strictly convex
//! quadratic programme min 1/2 x^T C x + g0^T x over x >= 0 with H^T x = R, whose
//! multipliers are q; the solution is unique.
//!
//! Method: for fixed q the inner problem (min 1/2 x^T C x + (g0 - H q)^T x, x >= 0) is
//! solved exactly by a primal active-set method (Lawson-Hanson style, warm started);
//! its solution x(q) is continuous and piecewise linear, and H^T x(q) is monotone.
//! The outer equation H^T x(q) = R is solved by Newton's method with the exact
//! piecewise Jacobian H_P^T C_PP^-1 H_P, safeguarded by bracketing when q is a scalar
//! and by backtracking on the concave dual otherwise. Everything is finite and exact
//! to round-off once the active set is right (typically 3-8 outer steps).

use faer::Mat;

/// Why the contact problem could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum ContactFailure {
    /// No strip can carry the load (every lever arm is zero or points away).
    NoContact,
    /// The iteration cap was reached.
    NotConverged { iterations: usize, residual: f64 },
    /// The active compliance matrix is not positive definite.
    Indefinite,
}

impl std::fmt::Display for ContactFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoContact => write!(f, "no candidate strip can carry the load"),
            Self::NotConverged {
                iterations,
                residual,
            } => write!(
                f,
                "not converged after {iterations} iterations (relative load residual {residual:.2e})"
            ),
            Self::Indefinite => write!(f, "the compliance matrix is not positive definite"),
        }
    }
}

/// The solution of one contact problem.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSolution {
    /// Strip forces (N).
    pub force: Vec<f64>,
    /// Rigid-body unknowns.
    pub rigid: Vec<f64>,
    /// Gaps after deformation (m): zero where loaded, >= 0 elsewhere.
    pub gap: Vec<f64>,
    /// Outer (load) iterations.
    pub iterations: usize,
}

/// Dense Cholesky factor of a small SPD matrix (lower triangle, row-major).
pub(crate) struct Chol {
    n: usize,
    l: Vec<f64>,
}

impl Chol {
    pub(crate) fn new(a: impl Fn(usize, usize) -> f64, n: usize) -> Option<Self> {
        let mut l = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let mut s = a(i, j);
                for k in 0..j {
                    s -= l[i * n + k] * l[j * n + k];
                }
                if i == j {
                    if s.is_nan() || s <= 0.0 {
                        return None;
                    }
                    l[i * n + i] = s.sqrt();
                } else {
                    l[i * n + j] = s / l[j * n + j];
                }
            }
        }
        Some(Self { n, l })
    }
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let (n, l) = (self.n, &self.l);
        for i in 0..n {
            let mut s = b[i];
            for k in 0..i {
                s -= l[i * n + k] * b[k];
            }
            b[i] = s / l[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n {
                s -= l[k * n + i] * b[k];
            }
            b[i] = s / l[i * n + i];
        }
    }
}

/// Inner problem: min 1/2 x^T C x + b^T x over x >= 0, warm started from `x` (>= 0).
/// Returns the passive (loaded) set and its Cholesky factor.
pub(crate) fn nnqp(
    c: &Mat<f64>,
    b: &[f64],
    x: &mut [f64],
    tol: f64,
) -> Result<(Vec<usize>, Chol), ContactFailure> {
    let n = b.len();
    let mut passive: Vec<usize> = (0..n).filter(|&i| x[i] > 0.0).collect();
    let grad =
        |x: &[f64], i: usize| -> f64 { b[i] + (0..n).map(|j| c[(i, j)] * x[j]).sum::<f64>() };
    let solve_on = |p: &[usize]| -> Result<(Vec<f64>, Chol), ContactFailure> {
        let ch = Chol::new(|i, j| c[(p[i], p[j])], p.len()).ok_or(ContactFailure::Indefinite)?;
        let mut z: Vec<f64> = p.iter().map(|&i| -b[i]).collect();
        ch.solve(&mut z);
        Ok((z, ch))
    };
    for _ in 0..(4 * n + 20) {
        // Bring x to the minimiser on the passive set, dropping variables that go <= 0.
        let mut inner = 0;
        let ch = loop {
            inner += 1;
            if inner > 4 * n + 20 {
                return Err(ContactFailure::NotConverged {
                    iterations: inner,
                    residual: f64::NAN,
                });
            }
            if passive.is_empty() {
                x.fill(0.0);
                break Chol::new(|_, _| 0.0, 0).expect("empty");
            }
            let (z, ch) = solve_on(&passive)?;
            if z.iter().all(|&v| v > 0.0) {
                x.fill(0.0);
                for (k, &i) in passive.iter().enumerate() {
                    x[i] = z[k];
                }
                break ch;
            }
            // Step from x towards z until the first variable reaches zero.
            let mut alpha = 1.0_f64;
            for (k, &i) in passive.iter().enumerate() {
                if z[k] <= 0.0 {
                    alpha = alpha.min(x[i] / (x[i] - z[k]));
                }
            }
            for (k, &i) in passive.iter().enumerate() {
                x[i] += alpha * (z[k] - x[i]);
            }
            let scale = passive.iter().map(|&i| x[i]).fold(0.0, f64::max);
            passive.retain(|&i| x[i] > 1e-14 * scale);
            for (i, xi) in x.iter_mut().enumerate() {
                if !passive.contains(&i) {
                    *xi = 0.0;
                }
            }
        };
        // Optimality: no zero variable has a negative gradient (negative gap).
        let mut best = (usize::MAX, -tol);
        for i in 0..n {
            if x[i] == 0.0 {
                let g = grad(x, i);
                if g < best.1 {
                    best = (i, g);
                }
            }
        }
        if best.0 == usize::MAX {
            return Ok((passive, ch));
        }
        passive.push(best.0);
    }
    Err(ContactFailure::NotConverged {
        iterations: 4 * n + 20,
        residual: f64::NAN,
    })
}

/// Solves the contact problem (see the module docs). `h[k]` is column k of H.
/// `tol` is the relative tolerance on the load balance (e.g. 1e-10).
pub fn solve_contact(
    c: &Mat<f64>,
    g0: &[f64],
    h: &[Vec<f64>],
    r: &[f64],
    tol: f64,
) -> Result<ContactSolution, ContactFailure> {
    let n = g0.len();
    let m = h.len();
    assert!(c.nrows() == n && c.ncols() == n && r.len() == m);
    assert!(h.iter().all(|col| col.len() == n));
    // Symmetrise (the near-field split is symmetric only to its accuracy).
    let mut cs = Mat::<f64>::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            cs[(i, j)] = 0.5 * (c[(i, j)] + c[(j, i)]);
        }
    }
    let cmax = (0..n).map(|i| cs[(i, i)]).fold(0.0, f64::max);
    let rnorm = r.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let mut x = vec![0.0; n];
    let mut q = vec![0.0; m];
    let inner = |q: &[f64], x: &mut Vec<f64>| -> Result<(Vec<usize>, Chol), ContactFailure> {
        let b: Vec<f64> = (0..n)
            .map(|i| g0[i] - (0..m).map(|k| h[k][i] * q[k]).sum::<f64>())
            .collect();
        let gscale = b.iter().map(|v| v.abs()).fold(0.0, f64::max) + cmax * rnorm;
        nnqp(&cs, &b, x, 1e-13 * gscale)
    };
    let load = |x: &[f64]| -> Vec<f64> {
        (0..m)
            .map(|k| (0..n).map(|i| h[k][i] * x[i]).sum::<f64>())
            .collect()
    };
    // Jacobian of H^T x(q): H_P^T C_PP^-1 H_P.
    let jacobian = |p: &[usize], ch: &Chol| -> Vec<f64> {
        let mut j = vec![0.0; m * m];
        for a in 0..m {
            let mut z: Vec<f64> = p.iter().map(|&i| h[a][i]).collect();
            ch.solve(&mut z);
            for bb in 0..m {
                j[a * m + bb] = p.iter().zip(&z).map(|(&i, v)| h[bb][i] * v).sum();
            }
        }
        j
    };
    let resid = |f: &[f64]| -> f64 {
        (0..m).map(|k| (r[k] - f[k]).abs()).fold(0.0, f64::max) / rnorm.max(f64::MIN_POSITIVE)
    };

    if m == 1 {
        // Start where the first strip closes: all gaps open, no force.
        let start = (0..n)
            .filter(|&i| h[0][i] > 0.0)
            .map(|i| g0[i] / h[0][i])
            .fold(f64::INFINITY, f64::min);
        if !start.is_finite() {
            return Err(ContactFailure::NoContact);
        }
        let target = r[0];
        let (mut lo, mut hi) = (start, f64::INFINITY);
        // First trial: the single most compliant-free strip carrying everything.
        let i0 = (0..n)
            .filter(|&i| h[0][i] > 0.0)
            .min_by(|&a, &b| (g0[a] / h[0][a]).total_cmp(&(g0[b] / h[0][b])))
            .unwrap();
        let mut phi = start + cs[(i0, i0)] * target / (h[0][i0] * h[0][i0]);
        for it in 1..=200 {
            q[0] = phi;
            let (p, ch) = inner(&q, &mut x)?;
            let f = load(&x)[0];
            let res = (target - f).abs() / target.abs();
            if res <= tol {
                let gap = gaps(&cs, g0, h, &q, &x);
                return Ok(ContactSolution {
                    force: x,
                    rigid: q,
                    gap,
                    iterations: it,
                });
            }
            if f < target {
                lo = lo.max(phi);
            } else {
                hi = hi.min(phi);
            }
            let j = if p.is_empty() {
                0.0
            } else {
                jacobian(&p, &ch)[0]
            };
            let mut next = if j > 0.0 {
                phi + (target - f) / j
            } else {
                f64::NAN
            };
            if !(next > lo && next < hi) {
                next = if hi.is_finite() {
                    0.5 * (lo + hi)
                } else {
                    // Expand the bracket.
                    lo + 2.0 * (phi - start).max(f64::MIN_POSITIVE) + (phi - lo).abs()
                };
            }
            if hi.is_finite() && (hi - lo) <= 1e-15 * hi.abs().max(lo.abs()) {
                return Err(ContactFailure::NotConverged {
                    iterations: it,
                    residual: res,
                });
            }
            phi = next;
        }
        return Err(ContactFailure::NotConverged {
            iterations: 200,
            residual: resid(&load(&x)),
        });
    }

    // Several rigid unknowns: Newton on the concave dual d(q) = min_x L(x, q), whose
    // gradient is R - H^T x(q), with backtracking.
    let dual = |q: &[f64], x: &[f64]| -> f64 {
        let mut v = 0.0;
        for i in 0..n {
            if x[i] == 0.0 {
                continue;
            }
            let cx: f64 = (0..n).map(|j| cs[(i, j)] * x[j]).sum();
            let b = g0[i] - (0..m).map(|k| h[k][i] * q[k]).sum::<f64>();
            v += x[i] * (0.5 * cx + b);
        }
        v + (0..m).map(|k| q[k] * r[k]).sum::<f64>()
    };
    let (mut p, mut ch) = inner(&q, &mut x)?;
    let mut dval = dual(&q, &x);
    for it in 1..=200 {
        let f = load(&x);
        let res = resid(&f);
        if res <= tol {
            let gap = gaps(&cs, g0, h, &q, &x);
            return Ok(ContactSolution {
                force: x,
                rigid: q,
                gap,
                iterations: it,
            });
        }
        let grad: Vec<f64> = (0..m).map(|k| r[k] - f[k]).collect();
        let mut jac = if p.is_empty() {
            vec![0.0; m * m]
        } else {
            jacobian(&p, &ch)
        };
        // Levenberg shift keeps the step defined while some rigid unknown has no contact.
        let diag = (0..m).map(|k| jac[k * m + k]).fold(0.0, f64::max);
        let shift = if diag > 0.0 { 1e-12 * diag } else { 1.0 };
        for k in 0..m {
            jac[k * m + k] += shift;
        }
        let jc = Chol::new(|a, b| jac[a * m + b], m).ok_or(ContactFailure::Indefinite)?;
        let mut step = grad.clone();
        jc.solve(&mut step);
        let slope: f64 = step.iter().zip(&grad).map(|(a, b)| a * b).sum();
        let mut t = 1.0;
        loop {
            let qt: Vec<f64> = (0..m).map(|k| q[k] + t * step[k]).collect();
            let mut xt = x.clone();
            let (pt, cht) = inner(&qt, &mut xt)?;
            let dt = dual(&qt, &xt);
            if dt >= dval + 1e-4 * t * slope - 1e-14 * dval.abs() || t < 1e-10 {
                q = qt;
                x = xt;
                p = pt;
                ch = cht;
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
    Err(ContactFailure::NotConverged {
        iterations: 200,
        residual: resid(&load(&x)),
    })
}

fn gaps(c: &Mat<f64>, g0: &[f64], h: &[Vec<f64>], q: &[f64], x: &[f64]) -> Vec<f64> {
    let n = g0.len();
    (0..n)
        .map(|i| {
            g0[i] + (0..n).map(|j| c[(i, j)] * x[j]).sum::<f64>()
                - h.iter().zip(q).map(|(col, qk)| col[i] * qk).sum::<f64>()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A compliance-like SPD matrix (decaying coupling) with rigid gaps of a curved
    /// contact and random lever arms.
    fn problem(n: usize, seed: u64) -> (Mat<f64>, Vec<f64>, Vec<f64>) {
        let mut s = seed;
        let c = Mat::from_fn(n, n, |i, j| {
            let d = (i as f64 - j as f64).abs();
            1e-9 * (1.0 / (1.0 + 0.3 * d) + if i == j { 0.5 } else { 0.0 })
        });
        let g0 = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 - 0.4;
                1e-5 * t * t + 1e-7 * lcg(&mut s)
            })
            .collect();
        let h = (0..n).map(|_| 0.08 + 0.02 * lcg(&mut s)).collect();
        (c, g0, h)
    }

    fn check_kkt(c: &Mat<f64>, g0: &[f64], h: &[Vec<f64>], r: &[f64], s: &ContactSolution) {
        let n = g0.len();
        let fscale = s.force.iter().fold(0.0_f64, |a, &b| a.max(b));
        let gscale = g0.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
        for i in 0..n {
            assert!(s.force[i] >= 0.0);
            assert!(s.gap[i] >= -1e-9 * gscale, "gap {i} = {}", s.gap[i]);
            assert!((s.force[i] / fscale) * (s.gap[i] / gscale) < 1e-9);
        }
        let direct = super::gaps(c, g0, h, &s.rigid, &s.force);
        for (d, g) in direct.iter().zip(&s.gap) {
            assert!((d - g).abs() < 1e-9 * gscale);
        }
        for (k, col) in h.iter().enumerate() {
            let f: f64 = col.iter().zip(&s.force).map(|(a, b)| a * b).sum();
            assert!((f / r[k] - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn scalar_rigid_unknown_satisfies_the_contact_conditions() {
        for seed in 1..20 {
            let (c, g0, h) = problem(60, seed);
            let hs = vec![h];
            for load in [1.0, 100.0, 1e4] {
                let s = solve_contact(&c, &g0, &hs, &[load], 1e-12).unwrap();
                check_kkt(&c, &g0, &hs, &[load], &s);
                assert!(s.iterations < 40, "{} iterations", s.iterations);
            }
        }
    }

    #[test]
    fn optimum_beats_random_feasible_points() {
        // The solution minimises the energy 1/2 x C x + g0 x over the feasible set.
        let (c, g0, h) = problem(30, 7);
        let hs = vec![h.clone()];
        let s = solve_contact(&c, &g0, &hs, &[50.0], 1e-12).unwrap();
        let energy = |x: &[f64]| {
            let n = x.len();
            (0..n)
                .map(|i| x[i] * (0.5 * (0..n).map(|j| c[(i, j)] * x[j]).sum::<f64>() + g0[i]))
                .sum::<f64>()
        };
        let e0 = energy(&s.force);
        let mut seed = 3;
        for _ in 0..200 {
            let mut x: Vec<f64> = (0..30).map(|_| lcg(&mut seed)).collect();
            let f: f64 = x.iter().zip(&h).map(|(a, b)| a * b).sum();
            x.iter_mut().for_each(|v| *v *= 50.0 / f);
            assert!(energy(&x) >= e0);
        }
    }

    #[test]
    fn several_rigid_unknowns_are_balanced() {
        // Two loads: the total and an unbalanced moment across the strips.
        let (c, g0, h) = problem(50, 11);
        let h2: Vec<f64> = (0..50).map(|i| (i as f64 - 20.0) * 1e-3).collect();
        let hs = vec![h, h2];
        let r = [100.0, 0.05];
        let s = solve_contact(&c, &g0, &hs, &r, 1e-11).unwrap();
        check_kkt(&c, &g0, &hs, &r, &s);
    }

    #[test]
    fn no_lever_arm_is_refused() {
        let (c, g0, _) = problem(10, 1);
        let hs = vec![vec![-0.1; 10]];
        assert_eq!(
            solve_contact(&c, &g0, &hs, &[1.0], 1e-12),
            Err(ContactFailure::NoContact)
        );
    }
}

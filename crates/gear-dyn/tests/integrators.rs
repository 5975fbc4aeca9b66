//! The Newmark / HHT-α / generalised-α integrators against closed forms: convergence
//! order on a forced damped oscillator, exact energy conservation of the average
//! acceleration rule, the spectral radius of the dissipative schemes, and the
//! fixed-point iteration (convergence, cap, error context).

use gear_dyn::error::{DynError, Result};
use gear_dyn::integrate::{DynamicSystem, Integrator, Iterate, Operators, Scheme, Settings, State};
use nalgebra::{DMatrix, DVector};

/// A linear system with constant M, C, K and a time-dependent force.
struct Linear {
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    k: DMatrix<f64>,
    force: fn(f64) -> f64,
    /// Whether to declare the matrices constant (factorise once).
    constant: bool,
}

impl DynamicSystem for Linear {
    fn dim(&self) -> usize {
        self.m.nrows()
    }
    fn mass(&self) -> &DMatrix<f64> {
        &self.m
    }
    fn constant_matrices(&self) -> bool {
        self.constant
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
        ops.f.fill(0.0);
        ops.f[0] = (self.force)(t);
        Ok(())
    }
}

fn sdof(m: f64, c: f64, k: f64, force: fn(f64) -> f64) -> Linear {
    Linear {
        m: DMatrix::from_element(1, 1, m),
        c: DMatrix::from_element(1, 1, c),
        k: DMatrix::from_element(1, 1, k),
        force,
        constant: true,
    }
}

fn run(
    sys: &mut Linear,
    scheme: Scheme,
    dt: f64,
    n: usize,
    u0: &[f64],
    v0: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let mut integ = Integrator::new(Settings::new(scheme, dt), sys.dim()).unwrap();
    let mut st = integ
        .initial_state(
            sys,
            0.0,
            DVector::from_column_slice(u0),
            DVector::from_column_slice(v0),
        )
        .unwrap();
    integ.run(sys, &mut st, n, |_, _, _| Ok(())).unwrap();
    (st.u.as_slice().to_vec(), st.v.as_slice().to_vec())
}

/// Least-squares slope of log(err) against log(dt).
fn fitted_order(dts: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = dts.iter().map(|x| x.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|x| x.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

const M: f64 = 2.0;
const K: f64 = 800.0; // ω0 = 20 rad/s
const C: f64 = 4.0; // ζ = 0.05
const W: f64 = 13.0; // forcing frequency
const F0: f64 = 10.0;

fn forcing(t: f64) -> f64 {
    F0 * (W * t).cos()
}

/// Closed-form response of m ü + c u̇ + k u = F0 cos(W t), u(0) = u0, v(0) = v0.
fn exact(t: f64, u0: f64, v0: f64) -> f64 {
    let w0 = (K / M).sqrt();
    let z = C / (2.0 * M * w0);
    let wd = w0 * (1.0 - z * z).sqrt();
    let (kk, cw) = (K - M * W * W, C * W);
    let det = kk * kk + cw * cw;
    let (a, b) = (F0 * kk / det, F0 * cw / det);
    let c1 = u0 - a;
    let c2 = (v0 + z * w0 * c1 - b * W) / wd;
    (-z * w0 * t).exp() * (c1 * (wd * t).cos() + c2 * (wd * t).sin())
        + a * (W * t).cos()
        + b * (W * t).sin()
}

#[test]
fn every_scheme_converges_at_second_order_on_a_forced_damped_oscillator() {
    let t_end = 1.0;
    let (u0, v0) = (0.01, -0.2);
    let steps = [400usize, 800, 1600, 3200, 6400];
    for scheme in [
        Scheme::AverageAcceleration,
        Scheme::Hht { alpha: 0.1 },
        Scheme::Hht { alpha: 1.0 / 3.0 },
        Scheme::GeneralizedAlpha { rho_inf: 0.5 },
        Scheme::GeneralizedAlpha { rho_inf: 0.0 },
    ] {
        let mut dts = vec![];
        let mut errs = vec![];
        for &n in &steps {
            let dt = t_end / n as f64;
            let (u, _) = run(&mut sdof(M, C, K, forcing), scheme, dt, n, &[u0], &[v0]);
            dts.push(dt);
            errs.push((u[0] - exact(t_end, u0, v0)).abs());
        }
        let p = fitted_order(&dts, &errs);
        assert!(
            (1.9..2.1).contains(&p),
            "{scheme:?}: fitted order {p:.3}, errors {errs:?}"
        );
        // and the finest error is small in absolute terms
        assert!(errs[errs.len() - 1] < 2e-6, "{scheme:?}: {errs:?}");
    }
    // Newmark with γ ≠ ½ is first order: the test can tell the difference.
    let mut errs = vec![];
    let mut dts = vec![];
    for &n in &steps {
        let dt = t_end / n as f64;
        let (u, _) = run(
            &mut sdof(M, C, K, forcing),
            Scheme::Newmark {
                beta: 0.3,
                gamma: 0.6,
            },
            dt,
            n,
            &[u0],
            &[v0],
        );
        dts.push(dt);
        errs.push((u[0] - exact(t_end, u0, v0)).abs());
    }
    let p = fitted_order(&dts, &errs);
    assert!(
        (0.9..1.1).contains(&p),
        "Newmark γ = 0.6: fitted order {p:.3}"
    );
}

#[test]
fn average_acceleration_conserves_the_energy_of_an_undamped_linear_system_to_round_off() {
    // A 4-DOF spring chain with widely spread frequencies (ω Δt from 0.01 to 30).
    let masses = [1.0, 0.01, 3.0, 0.5];
    let springs = [1e3, 5e6, 2e2, 7e4, 1e5];
    let n = masses.len();
    let mut k = DMatrix::zeros(n, n);
    for (i, &s) in springs.iter().enumerate() {
        // spring i joins mass i-1 and mass i (ground at both ends)
        if i < n {
            k[(i, i)] += s;
        }
        if i > 0 {
            k[(i - 1, i - 1)] += s;
        }
        if i > 0 && i < n {
            k[(i, i - 1)] -= s;
            k[(i - 1, i)] -= s;
        }
    }
    let m = DMatrix::from_diagonal(&DVector::from_column_slice(&masses));
    let mut sys = Linear {
        m: m.clone(),
        c: DMatrix::zeros(n, n),
        k: k.clone(),
        force: |_| 0.0,
        constant: true,
    };
    let energy = |u: &DVector<f64>, v: &DVector<f64>| 0.5 * (v.dot(&(&m * v)) + u.dot(&(&k * u)));
    let mut integ = Integrator::new(Settings::new(Scheme::AverageAcceleration, 1e-3), n).unwrap();
    let u0 = DVector::from_column_slice(&[0.01, -0.002, 0.03, 0.001]);
    let v0 = DVector::from_column_slice(&[0.5, 2.0, -0.1, 0.3]);
    let mut st = integ
        .initial_state(&mut sys, 0.0, u0.clone(), v0.clone())
        .unwrap();
    let e0 = energy(&u0, &v0);
    let mut worst = 0.0f64;
    integ
        .run(&mut sys, &mut st, 20_000, |_, s, _| {
            worst = worst.max((energy(&s.u, &s.v) - e0).abs() / e0);
            Ok(())
        })
        .unwrap();
    assert!(worst < 1e-12, "relative energy drift {worst:.3e}");

    // HHT on the same system loses energy (it damps the stiff modes): the check is not vacuous.
    let mut integ = Integrator::new(Settings::new(Scheme::Hht { alpha: 0.1 }, 1e-3), n).unwrap();
    let mut st = integ
        .initial_state(&mut sys, 0.0, u0.clone(), v0.clone())
        .unwrap();
    integ
        .run(&mut sys, &mut st, 20_000, |_, _, _| Ok(()))
        .unwrap();
    assert!(energy(&st.u, &st.v) < 0.99 * e0);
}

/// Spectral radius of the one-step amplification matrix of an undamped oscillator at
/// Ω = ω Δt, built column by column from the integrator itself.
fn spectral_radius(scheme: Scheme, omega_dt: f64) -> f64 {
    let k = omega_dt * omega_dt; // m = 1, Δt = 1
    let mut sys = sdof(1.0, 0.0, k, |_| 0.0);
    let mut integ = Integrator::new(Settings::new(scheme, 1.0), 1).unwrap();
    let mut st = integ
        .initial_state(
            &mut sys,
            0.0,
            DVector::from_element(1, 0.0),
            DVector::from_element(1, 0.0),
        )
        .unwrap();
    let mut a = DMatrix::zeros(3, 3);
    for col in 0..3 {
        let mut x = [0.0; 3];
        x[col] = 1.0;
        st.t = 0.0;
        st.u[0] = x[0];
        st.v[0] = x[1];
        st.a[0] = x[2];
        st.g[0] = k * x[0]; // internal force of the linear system
        integ.step(&mut sys, &mut st, 1.0).unwrap();
        a[(0, col)] = st.u[0];
        a[(1, col)] = st.v[0];
        a[(2, col)] = st.a[0];
    }
    a.complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

#[test]
fn hht_and_generalised_alpha_damp_high_frequencies_as_the_theory_says() {
    // Average acceleration: |λ| = 1 at every frequency (no numerical damping).
    for w in [0.01, 0.3, 1.0, 3.0, 100.0, 1e4] {
        let r = spectral_radius(Scheme::AverageAcceleration, w);
        assert!((r - 1.0).abs() < 1e-12, "avg acc Ω = {w}: ρ = {r}");
    }
    for alpha in [0.05, 0.1, 0.2, 1.0 / 3.0] {
        let s = Scheme::Hht { alpha };
        let theory = (1.0 - alpha) / (1.0 + alpha); // Hilber, Hughes & Taylor (1977)
        let r_inf = spectral_radius(s, 1e8);
        assert!(
            (r_inf - theory).abs() < 1e-4,
            "HHT α = {alpha}: ρ∞ = {r_inf}, theory {theory}"
        );
        assert_eq!(s.spectral_radius_at_infinity(), Some(theory));
        // Dissipation grows monotonically with frequency ...
        let ws = [0.05, 0.2, 1.0, 3.0, 10.0, 100.0];
        let rs: Vec<f64> = ws.iter().map(|&w| spectral_radius(s, w)).collect();
        assert!(
            rs.windows(2).all(|p| p[1] < p[0]),
            "HHT α = {alpha}: {rs:?}"
        );
        // ... and is tiny at low frequency: with γ = ½ + α the algorithmic damping
        // ratio is O(Ω³) (Chung & Hulbert 1993), so 1 − ρ = O(Ω⁴).
        let lo = [0.02, 0.04, 0.08];
        let d: Vec<f64> = lo.iter().map(|&w| 1.0 - spectral_radius(s, w)).collect();
        let p = fitted_order(&lo, &d);
        assert!((3.9..4.1).contains(&p), "HHT α = {alpha}: 1 − ρ ~ Ω^{p:.3}");
    }
    for rho in [0.0, 0.3, 0.8, 1.0] {
        let r_inf = spectral_radius(Scheme::GeneralizedAlpha { rho_inf: rho }, 1e9);
        assert!(
            (r_inf - rho).abs() < 1e-4,
            "generalised-α ρ∞ = {rho}: got {r_inf}"
        );
    }
}

#[test]
fn hht_removes_a_spurious_high_mode_and_keeps_the_low_one() {
    // Two uncoupled modes: ω Δt = 0.01 (resolved) and 1e4 (spurious, like a rigid
    // bearing at a step sized for the mesh).
    let dt = 1e-3;
    let (wl, wh) = (10.0, 1e7);
    let mut sys = Linear {
        m: DMatrix::identity(2, 2),
        c: DMatrix::zeros(2, 2),
        k: DMatrix::from_diagonal(&DVector::from_column_slice(&[wl * wl, wh * wh])),
        force: |_| 0.0,
        constant: false, // also exercises the re-factorising path
    };
    let alpha = 0.1;
    let mut integ = Integrator::new(Settings::new(Scheme::Hht { alpha }, dt), 2).unwrap();
    let mut st = integ
        .initial_state(
            &mut sys,
            0.0,
            DVector::from_column_slice(&[1.0, 1.0]),
            DVector::zeros(2),
        )
        .unwrap();
    let mut high = vec![];
    let mut low = 0.0;
    integ
        .run(&mut sys, &mut st, 300, |_, s, _| {
            high.push(s.u[1]);
            low = s.u[0];
            Ok(())
        })
        .unwrap();
    // High mode: shrinks by ρ∞ = (1 − α)/(1 + α) per step. The two principal roots
    // of HHT nearly coalesce at Ω ≫ 1, so the amplitude goes like n ρ∞ⁿ: between steps
    // 100 and 300 the rate lies between ρ∞ and ρ∞ · 3^(1/200).
    let rho = (1.0 - alpha) / (1.0 + alpha);
    let measured = (high[299] / high[99]).abs().powf(1.0 / 200.0);
    assert!(
        measured > rho - 1e-3 && measured < rho * 3f64.powf(1.0 / 200.0) + 1e-3,
        "decay per step {measured:.5}, theory {rho:.5}"
    );
    // Low mode: cos(ω t) to second-order accuracy.
    let t = 300.0 * dt;
    assert!(
        (low - (wl * t).cos()).abs() < 1e-4,
        "low mode {low} vs {}",
        (wl * t).cos()
    );
    // Average acceleration keeps the spurious mode at full amplitude.
    let (u, _) = run(
        &mut sys,
        Scheme::AverageAcceleration,
        dt,
        40,
        &[1.0, 1.0],
        &[0.0, 0.0],
    );
    assert!(u[1].abs() > 0.99);
}

#[test]
fn factorising_once_gives_the_same_answer_as_refactorising() {
    let go = |constant: bool| {
        let mut s = sdof(M, C, K, forcing);
        s.constant = constant;
        run(
            &mut s,
            Scheme::GeneralizedAlpha { rho_inf: 0.6 },
            1e-3,
            2000,
            &[0.01],
            &[0.0],
        )
    };
    let (a, b) = (go(true), go(false));
    assert!((a.0[0] - b.0[0]).abs() <= 1e-15 * a.0[0].abs().max(1e-3));
}

/// A hardening spring m ü + k (1 + e u²) u = 0 written as a state-dependent stiffness,
/// with an iteration tolerance on u between iterates.
struct Duffing {
    m: DMatrix<f64>,
    k: f64,
    e: f64,
    tol: f64,
    always_refuse: bool,
}

impl DynamicSystem for Duffing {
    fn dim(&self) -> usize {
        1
    }
    fn mass(&self) -> &DMatrix<f64> {
        &self.m
    }
    fn evaluate(&mut self, _t: f64, x: Iterate<'_>, ops: &mut Operators, _m: bool) -> Result<()> {
        ops.k[(0, 0)] = self.k * (1.0 + self.e * x.u[0] * x.u[0]);
        ops.c[(0, 0)] = 0.0;
        ops.f[0] = 0.0;
        Ok(())
    }
    fn converged(&mut self, _t: f64, used: Iterate<'_>, new: Iterate<'_>) -> Result<bool> {
        Ok(!self.always_refuse && (new.u[0] - used.u[0]).abs() <= self.tol)
    }
}

/// The Duffing oscillator from u = 0.3 at rest, with its integrator.
fn duffing(
    tol: f64,
    always_refuse: bool,
    dt: f64,
    max_iterations: usize,
) -> (Duffing, Integrator, State) {
    let mut sys = Duffing {
        m: DMatrix::identity(1, 1),
        k: 100.0,
        e: 50.0,
        tol,
        always_refuse,
    };
    let mut set = Settings::new(Scheme::AverageAcceleration, dt);
    set.max_iterations = max_iterations;
    let mut integ = Integrator::new(set, 1).unwrap();
    let st = integ
        .initial_state(
            &mut sys,
            0.0,
            DVector::from_element(1, 0.3),
            DVector::from_element(1, 0.0),
        )
        .unwrap();
    (sys, integ, st)
}

#[test]
fn the_fixed_point_iteration_converges_and_conserves_the_nonlinear_energy() {
    // With the iteration converged, average acceleration applied to K(u) u is the
    // midpoint-like rule; the Duffing energy ½ m v² + ½ k u² + ¼ k e u⁴ stays within the
    // scheme's O(Δt²) error, and far better than a one-solve (linearly implicit) step.
    let energy =
        |u: f64, v: f64| 0.5 * v * v + 0.5 * 100.0 * u * u + 0.25 * 100.0 * 50.0 * u.powi(4);
    let drift = |tol: f64, max_it: usize| {
        let (mut sys, mut integ, mut st) = duffing(tol, false, 2e-3, max_it);
        let e0 = energy(0.3, 0.0);
        let mut worst = 0.0f64;
        let mut solves = 0;
        integ
            .run(&mut sys, &mut st, 5000, |info, s, _| {
                solves += info.iterations;
                worst = worst.max((energy(s.u[0], s.v[0]) - e0).abs() / e0);
                Ok(())
            })
            .unwrap();
        (worst, solves)
    };
    let (iterated, solves) = drift(1e-13, 100);
    let (one_solve, _) = drift(f64::INFINITY, 1);
    assert!(
        solves > 2 * 5000,
        "the iteration did iterate ({solves} solves)"
    );
    assert!(iterated < 0.02, "iterated drift {iterated:.3e}");
    assert!(
        one_solve > 3.0 * iterated,
        "one solve {one_solve:.3e} vs iterated {iterated:.3e}"
    );
}

#[test]
fn a_non_converging_iteration_is_an_error_naming_the_step_and_time() {
    let (mut sys, mut integ, mut st) = duffing(0.0, true, 1e-3, 7);
    let err = integ
        .run(&mut sys, &mut st, 10, |_, _, _| Ok(()))
        .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("at step 1 (t = 0.001000000 s)"), "{msg}");
    assert!(msg.contains("did not converge in 7 iterations"), "{msg}");
    assert!(matches!(
        err.root(),
        DynError::Convergence { iterations: 7, .. }
    ));
}

#[test]
fn bad_settings_are_refused() {
    for dt in [0.0, -1e-5, f64::NAN, f64::INFINITY] {
        let err = Integrator::new(Settings::new(Scheme::AverageAcceleration, dt), 1)
            .err()
            .unwrap();
        assert!(err.to_string().starts_with("dt = "), "{err}");
    }
    let err = Integrator::new(Settings::new(Scheme::Hht { alpha: 0.5 }, 1e-3), 1)
        .err()
        .unwrap();
    assert!(err.to_string().contains("alpha = 0.5"), "{err}");
    let err = Integrator::new(
        Settings::new(Scheme::GeneralizedAlpha { rho_inf: 1.5 }, 1e-3),
        1,
    )
    .err()
    .unwrap();
    assert!(err.to_string().contains("rho_inf"), "{err}");
    let mut s = Settings::new(Scheme::AverageAcceleration, 1e-3);
    s.max_iterations = 0;
    assert!(Integrator::new(s, 1).is_err());
}

// -- the modal fast path (issue 9) --------------------------------------------------

/// A 3-DOF system with Rayleigh damping in modal coordinates (q = Φᵀ M u).
struct Modal3 {
    phi: DMatrix<f64>,
    k: Vec<f64>,
    c: Vec<f64>,
    load: DVector<f64>,
}

impl gear_dyn::integrate::ModalSystem for Modal3 {
    fn modes(&self) -> usize {
        3
    }
    fn modal_stiffness(&self) -> &[f64] {
        &self.k
    }
    fn modal_damping(&self) -> &[f64] {
        &self.c
    }
    fn modal_force(&mut self, t: f64, p: &mut [f64]) -> Result<()> {
        let f = &self.load * forcing(t);
        let q = self.phi.transpose() * f;
        p.copy_from_slice(q.as_slice());
        Ok(())
    }
}

#[test]
fn the_modal_integrator_reproduces_the_dense_one_for_every_scheme() {
    // M ü + (αM + βK) u̇ + K u = b F0 cos(W t): stepping each mode with the scheme's
    // coefficients is the dense step in modal coordinates (the schemes are linear).
    let m = DMatrix::from_row_slice(3, 3, &[2.0, 0.3, 0.0, 0.3, 1.5, 0.2, 0.0, 0.2, 1.0]);
    let k = DMatrix::from_row_slice(
        3,
        3,
        &[
            900.0, -400.0, 0.0, -400.0, 1200.0, -500.0, 0.0, -500.0, 700.0,
        ],
    );
    let (alpha, beta) = (0.8, 2e-3);
    let c = &m * alpha + &k * beta;
    // Mass-normalised modes: M = L Lᵀ, eig(L⁻¹ K L⁻ᵀ).
    let l = m.clone().cholesky().unwrap().l();
    let li = l.clone().try_inverse().unwrap();
    let eig = nalgebra::SymmetricEigen::new(&li * &k * li.transpose());
    let phi = li.transpose() * &eig.eigenvectors;
    let kq: Vec<f64> = eig.eigenvalues.iter().copied().collect();
    let cq: Vec<f64> = kq.iter().map(|w2| alpha + beta * w2).collect();
    let (u0, v0) = ([1e-3, -2e-3, 5e-4], [0.1, 0.0, -0.2]);
    for scheme in [
        Scheme::AverageAcceleration,
        Scheme::Newmark {
            beta: 0.3,
            gamma: 0.6,
        },
        Scheme::Hht { alpha: 0.2 },
        Scheme::GeneralizedAlpha { rho_inf: 0.6 },
    ] {
        let mut dense = Linear {
            m: m.clone(),
            c: c.clone(),
            k: k.clone(),
            force: forcing,
            constant: true,
        };
        // Linear applies F to DOF 0 only: the load vector is e₀.
        let mut modal = Modal3 {
            phi: phi.clone(),
            k: kq.clone(),
            c: cq.clone(),
            load: DVector::from_column_slice(&[1.0, 0.0, 0.0]),
        };
        let (u_dense, v_dense) = run(&mut dense, scheme, 2e-3, 400, &u0, &v0);
        let to_q = |x: &[f64]| phi.transpose() * &m * DVector::from_column_slice(x);
        let mut integ =
            gear_dyn::integrate::ModalIntegrator::new(Settings::new(scheme, 2e-3)).unwrap();
        let mut st = integ
            .initial_state(&mut modal, 0.0, to_q(&u0), to_q(&v0))
            .unwrap();
        integ
            .run(&mut modal, &mut st, 400, |_, _, _| Ok(()))
            .unwrap();
        let (u, v) = (&phi * &st.u, &phi * &st.v);
        let du = (u - DVector::from_vec(u_dense)).amax();
        let dv = (v - DVector::from_vec(v_dense)).amax();
        assert!(
            du < 1e-13 && dv < 1e-11,
            "{scheme:?}: Δu {du:.2e}, Δv {dv:.2e}"
        );
    }
}

//! The flexible ring against ring theory: rigid-body modes of the free ring, in-plane
//! bending frequencies against the thin-ring closed form (and the exact frequencies
//! of the extensible Euler–Bernoulli ring), static point loads against the Fourier
//! series solution of a ring on a Winkler foundation and against the closed form of a
//! ring pinched by diametral loads, strain gauges, rigid and elastic pins, the modal
//! time integration against the shared dense integrator, moving loads and the input
//! errors.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use gear_dyn::error::DynError;
use gear_dyn::integrate::{Integrator, Scheme, Settings};
use gear_dyn::ring::{
    ModeKind, MovingLoads, PinStiffness, PointLoad, Quantity, Rayleigh, RingModel, RingOptions,
    RingSection, RingSpec, RingStart, Sensor, Support,
};
use nalgebra::{DMatrix, DVector, Matrix2, Vector2};

/// The thesis ring (Table 5.2): root radius 507.5 mm, face width 17 mm, steel of the
/// FE scripts; `outer` 0.609 (thick rim) or 0.533 (thin rim).
fn section(outer: f64) -> RingSection {
    RingSection::new(0.5075, outer, 17e-3, 206e9, 7850.0).unwrap()
}

fn model(outer: f64, elements: usize, support: Support) -> RingModel {
    RingModel::new(RingSpec {
        section: section(outer),
        elements,
        support,
        first_node_angle: 0.0,
    })
    .unwrap()
}

const THIN: f64 = 0.533;
const THICK: f64 = 0.609;

// -- closed forms ---------------------------------------------------------------------

/// Inextensional thin ring: ω² = EI n²(n² − 1)² / (ρA R⁴ (n² + 1)).
fn thin_ring_omega(s: &RingSection, n: f64) -> f64 {
    let r = s.radius();
    let ei = s.youngs_modulus * s.inertia();
    let rho_a = s.density * s.area();
    (ei * n * n * (n * n - 1.0).powi(2) / (rho_a * r.powi(4) * (n * n + 1.0))).sqrt()
}

/// Per-unit-length stiffness of harmonic n (w = W cos nφ, v = V sin nφ) of the
/// extensible Euler–Bernoulli ring, ε = (v′ + w)/R, κ = (v′ − w″)/R², plus a
/// foundation (k_r, k_t).
fn harmonic_stiffness(s: &RingSection, n: f64, kr: f64, kt: f64) -> Matrix2<f64> {
    let r = s.radius();
    let ea = s.youngs_modulus * s.area() / (r * r);
    let ei = s.youngs_modulus * s.inertia() / r.powi(4);
    Matrix2::new(
        ea + ei * n.powi(4) + kr,
        ea * n + ei * n.powi(3),
        ea * n + ei * n.powi(3),
        ea * n * n + ei * n * n + kt,
    )
}

/// Lower (flexural) frequency of harmonic n of the extensible ring.
fn extensible_ring_omega(s: &RingSection, n: f64) -> f64 {
    let k = harmonic_stiffness(s, n, 0.0, 0.0) / (s.density * s.area());
    let ev = k.symmetric_eigenvalues();
    ev.min().sqrt()
}

/// Radial displacement w(φ) and membrane strain and curvature change (for the hoop
/// strain at an offset e: ε + e κ) of a ring on a foundation (k_r, k_t) under an
/// outward radial point load P at φ = 0, by the Fourier series (n ≤ 4000).
fn foundation_solution(s: &RingSection, kr: f64, kt: f64, p: f64, phi: f64) -> (f64, f64, f64) {
    let r = s.radius();
    let ea = s.youngs_modulus * s.area() / (r * r);
    let w0 = p / (TAU * r * (ea + kr));
    let (mut w, mut eps, mut kappa) = (w0, w0 / r, 0.0);
    for n in 1..=4000 {
        let nf = n as f64;
        let x = harmonic_stiffness(s, nf, kr, kt)
            .lu()
            .solve(&Vector2::new(p / (PI * r), 0.0))
            .unwrap();
        let c = (nf * phi).cos();
        w += x[0] * c;
        eps += (nf * x[1] + x[0]) * c / r;
        kappa += (nf * x[1] + nf * nf * x[0]) * c / (r * r);
    }
    (w, eps, kappa)
}

fn radial_at(m: &RingModel, u: &DVector<f64>, angle: f64, radius: f64) -> f64 {
    let ops = m
        .sensor_operators(&[Sensor {
            angle,
            radius,
            quantity: Quantity::RadialDisplacement,
        }])
        .unwrap();
    ops[0].apply(u.as_slice())
}

// -- element and assembly checks ------------------------------------------------------

#[test]
fn free_ring_has_three_rigid_modes_and_symmetric_matrices() {
    let m = model(THICK, 99, Support::Free);
    let (k, mass) = (m.stiffness_matrix(), m.mass_matrix());
    assert!((k - k.transpose()).amax() <= 1e-12 * k.amax());
    assert!((mass - mass.transpose()).amax() <= 1e-15 * mass.amax());
    // The polygon's rigid motions cost no strain energy, to round-off.
    let r = m.rigid_body_modes();
    let kr = k * &r;
    assert!(kr.amax() <= 1e-9 * k.amax(), "K·R = {:.3e}", kr.amax());
    assert_eq!(m.unrestrained_motions(), 3);

    let modes = m.modes().unwrap();
    assert_eq!(&modes.kinds[..3], &[ModeKind::Rigid; 3]);
    assert_eq!(&modes.omega[..3], &[0.0; 3]);
    let mut rigid_waves = modes.wave_numbers[..3].to_vec();
    rigid_waves.sort();
    assert_eq!(
        rigid_waves,
        vec![0, 1, 1],
        "rotation (n = 0) and two translations"
    );
    // Then the n = 2 flexural pair, degenerate.
    assert_eq!(modes.kinds[3], ModeKind::Flexural);
    assert_eq!(modes.wave_numbers[3..5], [2, 2]);
    assert!((modes.omega[3] - modes.omega[4]).abs() <= 1e-8 * modes.omega[3]);
    // Mass-normalised shapes.
    let phi = modes.shapes.columns(0, 8).into_owned();
    let g = phi.transpose() * mass * &phi;
    assert!((g - DMatrix::identity(8, 8)).amax() < 1e-9);
}

#[test]
fn free_bending_frequencies_match_thin_ring_closed_form() {
    // Fine discretisation, thin rim (h/R = 0.049): within 1 % of the inextensional
    // closed form and within 0.05 % of the extensible ring's exact frequencies, which
    // is what the polygon of straight elements converges to.
    let m = model(THIN, 240, Support::Free);
    let s = m.section();
    let modes = m.modes().unwrap();
    for n in [2usize, 3, 4] {
        let i = modes
            .wave_numbers
            .iter()
            .zip(&modes.kinds)
            .position(|(&w, &k)| w == n && k == ModeKind::Flexural)
            .unwrap();
        let fe = modes.omega[i];
        let closed = thin_ring_omega(s, n as f64);
        let exact = extensible_ring_omega(s, n as f64);
        let (e1, e2) = ((fe / closed - 1.0).abs(), (fe / exact - 1.0).abs());
        println!(
            "n = {n}: FE {:.4} Hz, thin ring {:.4} Hz ({:.3} %), extensible {:.4} Hz ({:.4} %)",
            fe / TAU,
            closed / TAU,
            100.0 * e1,
            exact / TAU,
            100.0 * e2
        );
        assert!(
            e1 < 0.01,
            "n = {n}: {:.3} % from the thin-ring formula",
            100.0 * e1
        );
        assert!(
            e2 < 5e-4,
            "n = {n}: {:.4} % from the extensible ring",
            100.0 * e2
        );
    }
}

#[test]
fn thick_rim_frequencies_at_default_discretisation() {
    // 99 elements (one per tooth) on the thick rim: the FE converges to the
    // extensible ring, which the thin-ring formula overestimates by a few per mille
    // at h/R = 0.18.
    let m = model(THICK, 99, Support::Free);
    let s = m.section();
    let modes = m.modes().unwrap();
    for n in [2usize, 3, 4] {
        let i = modes.wave_numbers.iter().position(|&w| w == n).unwrap();
        let exact = extensible_ring_omega(s, n as f64);
        let err = (modes.omega[i] / exact - 1.0).abs();
        assert!(err < 1e-3, "n = {n}: {:.4} %", 100.0 * err);
    }
}

#[test]
fn foundation_point_load_matches_fourier_series() {
    let (kr, kt, p) = (1e8, 2e7, 1000.0);
    for (outer, elements) in [(THIN, 99), (THICK, 99), (THIN, 396)] {
        let m = model(
            outer,
            elements,
            Support::Foundation {
                radial: kr,
                tangential: kt,
            },
        );
        let s = *m.section();
        let u = m
            .static_displacement(&[PointLoad {
                angle: 0.0,
                tangential: 0.0,
                radial: p,
            }])
            .unwrap();
        let (w_peak, ..) = foundation_solution(&s, kr, kt, p, 0.0);
        for phi in [0.0, 0.05, 0.2, FRAC_PI_2, PI] {
            let (w, ..) = foundation_solution(&s, kr, kt, p, phi);
            let fe = radial_at(&m, &u, phi, s.radius());
            let err = (fe - w).abs() / w_peak.abs();
            assert!(
                err < 0.02,
                "rim {outer}, {elements} elements, φ = {phi}: FE {fe:.6e} vs {w:.6e} ({:.3} % of peak)",
                100.0 * err
            );
        }
    }
}

#[test]
fn strain_gauge_matches_fourier_series() {
    // Hoop strain at the outer surface and at the root circle, away from the load,
    // on a fine mesh (the membrane strain is constant per element).
    let (kr, kt, p) = (1e8, 2e7, 1000.0);
    let m = model(
        THIN,
        360,
        Support::Foundation {
            radial: kr,
            tangential: kt,
        },
    );
    let s = *m.section();
    let u = m
        .static_displacement(&[PointLoad {
            angle: 0.0,
            tangential: 0.0,
            radial: p,
        }])
        .unwrap();
    let (_, e0, k0) = foundation_solution(&s, kr, kt, p, 0.0);
    let scale = (e0.abs() + 0.5 * s.thickness() * k0.abs()).max(1e-30);
    for phi in [0.1, 0.3, 1.0] {
        let (_, eps, kappa) = foundation_solution(&s, kr, kt, p, phi);
        for radius in [s.inner_radius, s.outer_radius] {
            let e = radius - s.radius();
            let ops = m
                .sensor_operators(&[Sensor {
                    angle: phi,
                    radius,
                    quantity: Quantity::HoopStrain,
                }])
                .unwrap();
            let fe = ops[0].apply(u.as_slice());
            let exact = eps + e * kappa;
            let err = (fe - exact).abs() / scale;
            assert!(
                err < 0.02,
                "φ = {phi}, r = {radius}: {fe:.4e} vs {exact:.4e}"
            );
        }
    }
}

#[test]
fn diametral_loads_match_closed_form() {
    // A thin ring pinched by two inward loads P: the loaded diameter shortens by
    // (π/4 − 2/π) P R³/EI (inextensional; Roark). A foundation 1e-6 of EI/R⁴ only
    // removes the rigid-body motions.
    let s = section(THIN);
    let r = s.radius();
    let ei = s.youngs_modulus * s.inertia();
    let k = 1e-6 * ei / r.powi(4);
    let m = model(
        THIN,
        198,
        Support::Foundation {
            radial: k,
            tangential: k,
        },
    );
    let p = 1000.0;
    let u = m
        .static_displacement(&[
            PointLoad {
                angle: 0.0,
                tangential: 0.0,
                radial: -p,
            },
            PointLoad {
                angle: PI,
                tangential: 0.0,
                radial: -p,
            },
        ])
        .unwrap();
    let dd = radial_at(&m, &u, 0.0, r) + radial_at(&m, &u, PI, r);
    let closed = -(PI / 4.0 - 2.0 / PI) * p * r.powi(3) / ei;
    let err = (dd / closed - 1.0).abs();
    assert!(
        err < 0.02,
        "ΔD = {dd:.6e} vs {closed:.6e} ({:.3} %)",
        100.0 * err
    );
    // The unloaded diameter grows by (2/π − 1/2) P R³/EI.
    let dd90 = radial_at(&m, &u, FRAC_PI_2, r) + radial_at(&m, &u, 1.5 * PI, r);
    let closed90 = (2.0 / PI - 0.5) * p * r.powi(3) / ei;
    assert!(
        (dd90 / closed90 - 1.0).abs() < 0.02,
        "{dd90:.6e} vs {closed90:.6e}"
    );
}

// -- pins -------------------------------------------------------------------------------

#[test]
fn rigid_pins_hold_their_points_and_stiff_springs_converge_to_them() {
    let pins = |k| Support::equally_spaced_pins(11, 0.0, k);
    let rigid = model(THIN, 99, pins(PinStiffness::Rigid));
    assert_eq!(rigid.reduced_dim(), 297 - 22);
    assert_eq!(rigid.unrestrained_motions(), 0);
    let load = [PointLoad {
        angle: 0.4,
        tangential: -300.0,
        radial: 800.0,
    }];
    let u = rigid.static_displacement(&load).unwrap();
    let r = rigid.section().radius();
    for k in 0..11 {
        let a = TAU * k as f64 / 11.0;
        assert!(radial_at(&rigid, &u, a, r).abs() < 1e-15);
        let node = 9 * k; // 99 / 11 teeth between pins: the pins sit on nodes
        assert!(u[3 * node].abs() < 1e-15 && u[3 * node + 1].abs() < 1e-15);
    }
    let peak = u.amax();
    let mut last = f64::INFINITY;
    for kp in [1e8, 1e10, 1e12] {
        let spring = model(THIN, 99, pins(PinStiffness::Spring(kp)));
        let diff = (spring.static_displacement(&load).unwrap() - &u).amax() / peak;
        assert!(diff < last, "k = {kp}: {diff}");
        last = diff;
    }
    assert!(last < 1e-3, "1e12 N/m pins differ from rigid by {last}");
    // Pins between nodes work too (interpolated), and the modes are clean: no
    // penalty modes, lowest mode elastic.
    let between = model(
        THIN,
        99,
        Support::equally_spaced_pins(11, 0.01, PinStiffness::Rigid),
    );
    let modes = between.modes().unwrap();
    assert!(modes.omega[0] > 0.0 && modes.omega.iter().all(|w| w.is_finite()));
}

#[test]
fn supports_that_leave_a_rigid_motion_free_are_refused_for_time_and_statics() {
    let cases = [
        (Support::Free, 3),
        (
            Support::Foundation {
                radial: 1e8,
                tangential: 0.0,
            },
            1,
        ),
        (
            Support::Pins {
                angles: vec![0.3],
                stiffness: PinStiffness::Spring(1e8),
            },
            1,
        ),
        (
            Support::Pins {
                angles: vec![0.3],
                stiffness: PinStiffness::Rigid,
            },
            1,
        ),
        (
            Support::Pins {
                angles: vec![0.3, 2.0],
                stiffness: PinStiffness::Rigid,
            },
            0,
        ),
        (
            Support::Foundation {
                radial: 0.0,
                tangential: 1e6,
            },
            0,
        ),
    ];
    for (support, free) in cases {
        let m = model(THICK, 33, support.clone());
        assert_eq!(m.unrestrained_motions(), free, "{support:?}");
        // Modal analysis is always allowed; it reports the free motions at 0 Hz.
        let modes = m.modes().unwrap();
        assert_eq!(
            modes
                .kinds
                .iter()
                .filter(|k| **k == ModeKind::Rigid)
                .count(),
            free
        );
        let loads =
            MovingLoads::constant_speed(0.0, 1e-4, 3, 10.0, &[0.0], 0.35, |_, _| 1.0).unwrap();
        let opts = options(Scheme::AverageAcceleration);
        let res = m.simulate(&loads, &[], &opts);
        if free > 0 {
            let err = res.unwrap_err();
            let msg = err.to_string();
            assert!(matches!(
                err,
                DynError::InvalidParameter {
                    param: "support",
                    ..
                }
            ));
            assert!(
                msg.contains("time simulation") && msg.contains("modal analysis"),
                "{msg}"
            );
            assert!(m.static_displacement(&[]).is_err());
        } else {
            res.unwrap();
        }
    }
}

// -- time integration -------------------------------------------------------------------

fn options(scheme: Scheme) -> RingOptions {
    RingOptions {
        scheme,
        damping: Rayleigh {
            alpha: 5.0,
            beta: 2e-6,
        },
        start: RingStart::Static,
        output_every: 1,
    }
}

/// Three planets at 27.6 rad/s with a mesh-frequency force ripple (99 per rev).
fn planet_loads(dt: f64, samples: usize) -> MovingLoads {
    let w = 27.6;
    let psi = [0.0, TAU / 3.0, 2.0 * TAU / 3.0];
    MovingLoads::constant_speed(
        0.0,
        dt,
        samples,
        w,
        &psi,
        20f64.to_radians(),
        move |t, _| 2000.0 * (1.0 + 0.1 * (99.0 * w * t).cos()),
    )
    .unwrap()
}

#[test]
fn modal_integration_matches_the_shared_dense_integrator() {
    let sensors: Vec<Sensor> = [0.0, 0.3, 1.7]
        .iter()
        .zip([
            Quantity::RadialDisplacement,
            Quantity::TangentialVelocity,
            Quantity::RadialAcceleration,
        ])
        .map(|(&angle, quantity)| Sensor {
            angle,
            radius: 0.609,
            quantity,
        })
        .collect();
    let supports = [
        Support::equally_spaced_pins(11, 0.0, PinStiffness::Rigid),
        Support::Foundation {
            radial: 1e9,
            tangential: 1e8,
        },
    ];
    for support in supports {
        for scheme in [Scheme::AverageAcceleration, Scheme::Hht { alpha: 0.1 }] {
            let m = model(THICK, 99, support.clone());
            let loads = planet_loads(1e-5, 801);
            let opts = options(scheme);
            let fast = m.simulate(&loads, &sensors, &opts).unwrap();

            let mut dense = m.dense_system(&loads, opts.damping).unwrap();
            let q0 = dense.static_state().unwrap();
            let ops = m.sensor_operators(&sensors).unwrap();
            let mut integ = Integrator::new(Settings::new(scheme, 1e-5), q0.len()).unwrap();
            let n = q0.len();
            let mut st = integ
                .initial_state(&mut dense, 0.0, q0, DVector::zeros(n))
                .unwrap();
            let mut worst = 0.0f64;
            let scale: Vec<f64> = (0..3)
                .map(|s| fast.signal(s).iter().fold(0.0f64, |a, x| a.max(x.abs())))
                .collect();
            integ
                .run(&mut dense, &mut st, 800, |info, st, _| {
                    let x = [m.expand(&st.u), m.expand(&st.v), m.expand(&st.a)];
                    for (s, op) in ops.iter().enumerate() {
                        let reading = op.apply(x[op.derivative].as_slice());
                        let d = (reading - fast.signals[info.step * 3 + s]).abs() / scale[s];
                        worst = worst.max(d);
                    }
                    Ok(())
                })
                .unwrap();
            assert!(
                worst < 1e-8,
                "{support:?} {scheme:?}: relative difference {worst:.3e}"
            );
        }
    }
}

#[test]
fn static_start_is_at_equilibrium_and_constant_loads_stay_static() {
    // Loads that do not move or change: the static start must not move at all.
    let m = model(
        THICK,
        99,
        Support::equally_spaced_pins(11, 0.0, PinStiffness::Spring(1e8)),
    );
    let loads =
        MovingLoads::constant_speed(0.0, 1e-5, 200, 0.0, &[0.5, 2.0], 0.35, |_, _| 5e3).unwrap();
    let s = [Sensor {
        angle: 0.5,
        radius: 0.609,
        quantity: Quantity::RadialDisplacement,
    }];
    let out = m
        .simulate(&loads, &s, &options(Scheme::AverageAcceleration))
        .unwrap();
    let x = out.signal(0);
    let u = m
        .static_displacement(&[
            PointLoad {
                angle: 0.5,
                tangential: -5e3 * 0.35f64.cos(),
                radial: 5e3 * 0.35f64.sin(),
            },
            PointLoad {
                angle: 2.0,
                tangential: -5e3 * 0.35f64.cos(),
                radial: 5e3 * 0.35f64.sin(),
            },
        ])
        .unwrap();
    let reference = radial_at(&m, &u, 0.5, 0.609);
    assert!(x
        .iter()
        .all(|v| (v - reference).abs() <= 1e-9 * reference.abs()));
}

#[test]
fn moving_constant_loads_give_one_peak_per_planet_pass() {
    // N equally spaced planets with constant forces at constant carrier speed: a
    // fixed transducer sees exactly N peaks per carrier revolution.
    let w = 27.6;
    let rev_steps = 2000;
    let dt = TAU / w / rev_steps as f64;
    for (support, n_planets) in [
        (
            Support::Foundation {
                radial: 1e9,
                tangential: 1e8,
            },
            3,
        ),
        (
            Support::Foundation {
                radial: 1e9,
                tangential: 1e8,
            },
            4,
        ),
        (
            Support::equally_spaced_pins(11, 0.0, PinStiffness::Spring(1e9)),
            3,
        ),
    ] {
        let m = model(THIN, 99, support.clone());
        let psi: Vec<f64> = (0..n_planets)
            .map(|k| TAU * k as f64 / n_planets as f64)
            .collect();
        let loads =
            MovingLoads::constant_speed(0.0, dt, 2 * rev_steps + 1, w, &psi, 0.35, |_, _| 2000.0)
                .unwrap();
        let s = [Sensor {
            angle: 0.15,
            radius: 0.533,
            quantity: Quantity::RadialDisplacement,
        }];
        let out = m
            .simulate(&loads, &s, &options(Scheme::AverageAcceleration))
            .unwrap();
        let x = out.signal(0);
        let rev = &x[rev_steps..2 * rev_steps]; // the second revolution, periodic
        let peaks = prominent_peaks(rev, 0.25);
        assert_eq!(peaks, n_planets, "{support:?}, {n_planets} planets");
    }
}

/// Local maxima of a periodic record whose prominence (height above the higher of
/// the two minima separating it from any higher point) is at least `fraction` of the
/// record's range: ringing on a flank is not a peak.
fn prominent_peaks(x: &[f64], fraction: f64) -> usize {
    let n = x.len();
    let (lo, hi) = x
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let need = fraction * (hi - lo);
    let walk = |i: usize, step: isize| {
        let mut low = x[i];
        for k in 1..n {
            let j = (i as isize + step * k as isize).rem_euclid(n as isize) as usize;
            if x[j] > x[i] {
                break;
            }
            low = low.min(x[j]);
        }
        low
    };
    (0..n)
        .filter(|&i| x[i] > x[(i + n - 1) % n] && x[i] >= x[(i + 1) % n])
        .filter(|&i| x[i] - walk(i, -1).max(walk(i, 1)) >= need)
        .count()
}

// -- input errors -------------------------------------------------------------------------

#[test]
fn bad_input_is_refused_with_clear_errors() {
    let msg = |e: DynError| e.to_string();
    // Coinciding pins, also modulo 2π.
    for angles in [vec![0.0, 1.0, 1.0], vec![0.2, 0.2 + TAU]] {
        let e = RingModel::new(RingSpec {
            section: section(THIN),
            elements: 99,
            support: Support::Pins {
                angles,
                stiffness: PinStiffness::Rigid,
            },
            first_node_angle: 0.0,
        })
        .unwrap_err();
        assert!(msg(e).contains("coincide"));
    }
    // Sensors off the ring (inside the root circle, outside the rim) or at no angle.
    let m = model(
        THIN,
        99,
        Support::Foundation {
            radial: 1e9,
            tangential: 1e8,
        },
    );
    for (angle, radius) in [(0.0, 0.45), (0.0, 0.6), (f64::NAN, 0.52)] {
        let e = m
            .sensor_operators(&[Sensor {
                angle,
                radius,
                quantity: Quantity::HoopStrain,
            }])
            .unwrap_err();
        let text = msg(e);
        assert!(text.contains("sensor"), "{text}");
        if angle.is_finite() {
            assert!(
                text.contains("off the ring") && text.contains("0.5075"),
                "{text}"
            );
        }
    }
    // Element count, section, foundation, pins, load histories.
    let spec = |elements, support| RingSpec {
        section: section(THIN),
        elements,
        support,
        first_node_angle: 0.0,
    };
    assert!(msg(RingModel::new(spec(4, Support::Free)).unwrap_err()).contains("elements"));
    assert!(RingSection::new(0.5, 0.49, 0.017, 2e11, 7850.0).is_err());
    let e = RingModel::new(spec(
        99,
        Support::Foundation {
            radial: 0.0,
            tangential: 0.0,
        },
    ));
    assert!(msg(e.unwrap_err()).contains("free ring"));
    let e = RingModel::new(spec(
        99,
        Support::Pins {
            angles: vec![0.0, 1.0],
            stiffness: PinStiffness::Spring(-1.0),
        },
    ));
    assert!(msg(e.unwrap_err()).contains("pin stiffness"));
    let e = MovingLoads::new(
        0.0,
        1e-5,
        2,
        vec![0.0; 4],
        vec![1.0, 1.0, f64::NAN, 1.0],
        0.35,
    );
    assert!(msg(e.unwrap_err()).contains("sample 1, planet 0"));
    let e = MovingLoads::new(0.0, 1e-5, 1, vec![0.0; 2], vec![1.0; 2], 1.7);
    assert!(msg(e.unwrap_err()).contains("pressure_angle"));
}

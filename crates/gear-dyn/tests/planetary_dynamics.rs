//! The planetary drive line against invariants that could fail: static load sharing,
//! the centred sun, the torque balance and the thesis's operating speeds, a steady
//! start that stays steady, the two carrier frames agreeing, a run-up from rest, and
//! bad input.

use std::f64::consts::PI;
use std::sync::Arc;

use gear_dyn::integrate::{Scheme, Settings};
use gear_dyn::planetary::lumped::{CARRIER, SUN};
use gear_dyn::planetary::{
    Body, CarrierFrame, DriveLine, LoadLaw, MeshCurves, PlanetaryDynamicsParams, PlanetaryOptions,
    PlanetaryParams, PlanetarySystem, Start, SupportDamping,
};
use gear_dyn::table::StiffnessTable;

const M: f64 = 10e-3;

fn alpha() -> f64 {
    20f64.to_radians()
}

/// Base radius of a z-tooth gear of the set.
fn rb(z: u32) -> f64 {
    M * z as f64 * alpha().cos() / 2.0
}

/// A torsional curve over one mesh cycle of a z-tooth driver: mean `mean`, a
/// `depth` ripple at the mesh frequency and its second harmonic (N·m/rad).
fn curve(z: u32, mean: f64, depth: f64) -> Arc<StiffnessTable> {
    let period = 2.0 * PI / z as f64;
    let n = 64;
    let a: Vec<f64> = (0..n).map(|i| i as f64 * period / n as f64).collect();
    let k: Vec<f64> = a
        .iter()
        .map(|&x| {
            let p = z as f64 * x;
            mean * (1.0 + depth * (p.cos() + 0.4 * (2.0 * p + 0.3).sin()))
        })
        .collect();
    Arc::new(StiffnessTable::curve(&a, period, &k).unwrap())
}

/// 21/39/99-like set (thesis Table 3.1) with `n` equally spaced planets (or the given
/// teeth), stiffness ripple `depth`.
fn params(teeth: [u32; 3], angles_deg: &[f64]) -> PlanetaryDynamicsParams {
    let [zs, zp, zr] = teeth;
    let (rs, rp, rr) = (rb(zs), rb(zp), rb(zr));
    PlanetaryDynamicsParams {
        lumped: PlanetaryParams {
            planet_angles: angles_deg.iter().map(|d| d.to_radians()).collect(),
            mass: Body {
                sun: 3.9,
                ring: 52.8,
                carrier: 25.4,
                planet: 13.4,
            },
            inertia_over_r2: Body {
                sun: 2.55,
                ring: 62.0,
                carrier: 8.5,
                planet: 8.0,
            },
            base_radius: Body {
                sun: rs,
                ring: rr,
                carrier: (rs + rp) / alpha().cos(),
                planet: rp,
            },
            bearing_stiffness: Body {
                sun: 1e8,
                ring: 1e8,
                carrier: 1e8,
                planet: 1e8,
            },
            torsional_stiffness: Body {
                sun: 0.0,
                ring: 1e9,
                carrier: 0.0,
                planet: 0.0,
            },
            mesh_stiffness: Body::default(),
            pressure_angle: Body {
                sun: alpha(),
                ring: alpha(),
                carrier: 0.0,
                planet: 0.0,
            },
        },
        teeth,
        ring_sun_phase: 0.0,
        drive: DriveLine::default(),
        damping: SupportDamping {
            bearing: Body {
                sun: 2e3,
                ring: 7e3,
                carrier: 5e3,
                planet: 3.7e3,
            },
            torsional: Body {
                sun: 0.0,
                ring: 2e4,
                carrier: 0.0,
                planet: 0.0,
            },
        },
        mesh_damping_ratio: 0.03,
        input_torque: 100.0,
        load: LoadLaw::Quadratic { coef: 0.75 },
    }
}

fn equal(n: usize) -> Vec<f64> {
    (0..n).map(|k| 360.0 * k as f64 / n as f64).collect()
}

fn curves(teeth: [u32; 3], n: usize, depth: f64) -> MeshCurves {
    MeshCurves {
        sun: vec![curve(teeth[0], 3.4e6, depth); n],
        ring: vec![curve(teeth[1], 1.4e7, depth); n],
    }
}

const THESIS: [u32; 3] = [21, 39, 99];
const TYPE2: [u32; 3] = [19, 32, 83];

fn system(teeth: [u32; 3], n: usize, depth: f64, frame: CarrierFrame) -> PlanetarySystem {
    PlanetarySystem::new(
        params(teeth, &equal(n)),
        curves(teeth, n, depth),
        PlanetaryOptions {
            frame,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn each_planet_carries_its_share_and_the_sun_stays_centred() {
    // (Zs + Zr)/N = 120/N is whole for N = 3, 4, 5, 6; five or six planets of this
    // size would overlap.
    for n in [3usize, 4] {
        let sys = system(THESIS, n, 0.2, CarrierFrame::Solution);
        let rs = sys.lumped.params.base_radius.sun;
        let share = 100.0 / (n as f64 * rs);
        // In-phase meshes (Zs/N whole for N = 3: every planet at the same mesh state):
        // equal shares at any angle; for N = 4 the phases are sequential (γ = k/4) and
        // the shares only average to the same value, but always sum to Tin / r_s.
        let mut mean = vec![0.0; n];
        let samples = 16;
        for j in 0..samples {
            let angle = j as f64 / samples as f64 * 2.0 * PI / 99.0;
            let e = sys.static_equilibrium(angle, 100.0).unwrap();
            let f = &e.mesh_force[..n];
            let total: f64 = f.iter().sum();
            assert!(
                (total - 100.0 / rs).abs() < 1e-9 * total,
                "N = {n}: {total}"
            );
            for (m, fk) in mean.iter_mut().zip(f) {
                *m += fk / samples as f64;
            }
            if n == 3 {
                for &fk in f {
                    assert!((fk - share).abs() < 1e-9 * share, "N = 3: {f:?} vs {share}");
                }
                let (x, y) = (e.u[SUN], e.u[SUN + 1]);
                assert!(x.hypot(y) < 1e-15, "sun moved {x:e} {y:e}");
            }
        }
        for (k, m) in mean.iter().enumerate() {
            assert!(
                (m - share).abs() < 1e-3 * share,
                "N = {n}, planet {}: mean {m} vs {share}",
                k + 1
            );
        }
    }
}

#[test]
fn unequal_spacing_loads_planets_unequally() {
    // The check above could fail: planets at 0/96/240 degrees (multiples of 3 degrees,
    // assemblable for 21/99) share unequally and push the sun off centre.
    let sys = PlanetarySystem::new(
        params(THESIS, &[0.0, 96.0, 240.0]),
        curves(THESIS, 3, 0.0),
        PlanetaryOptions::default(),
    )
    .unwrap();
    let e = sys.static_equilibrium(0.0, 100.0).unwrap();
    let f = &e.mesh_force[..3];
    assert!((f[0] - f[1]).abs() > 1e-3 * f[0], "{f:?}");
    assert!(e.u[SUN].hypot(e.u[SUN + 1]) > 1e-8);
}

#[test]
fn balancing_speed_is_the_thesis_27_6_rad_s_and_157_7_for_the_sun() {
    let sys = system(THESIS, 3, 0.2, CarrierFrame::Solution);
    let w = sys.steady_speed().unwrap();
    assert!((w - 27.60).abs() < 0.005, "{w}");
    let ws = w * (1.0 + 99.0 / 21.0);
    assert!((ws - 157.7).abs() < 0.05, "{ws}");
    // Tout = (1 + Zr/Zs) Tin
    assert!((0.75 * w * w - (1.0 + 99.0 / 21.0) * 100.0).abs() < 1e-9);
}

fn run(
    sys: &mut PlanetarySystem,
    seconds: f64,
    every: usize,
) -> gear_dyn::planetary::PlanetaryResponse {
    let n = (seconds / 1e-5).round() as usize;
    sys.simulate(
        Settings::new(Scheme::AverageAcceleration, 1e-5),
        n,
        every,
        Start::Steady { angle: 0.0 },
    )
    .unwrap()
}

#[test]
fn a_steady_start_with_constant_stiffness_stays_steady() {
    // With constant mesh stiffness the steady state is an exact solution: any error
    // in the equilibrium, the frame terms or the centripetal loads shows as a
    // transient.
    for frame in [
        CarrierFrame::Solution,
        CarrierFrame::Nominal { speed: None },
    ] {
        let mut sys = system(THESIS, 3, 0.0, frame);
        let w = sys.steady_speed().unwrap();
        let out = run(&mut sys, 0.02, 100);
        let d = out.dim;
        let uc = CARRIER + 2;
        let rc = sys.lumped.params.base_radius.carrier;
        let f0 = out.mesh_force[0];
        // Lin & Parker's nominal frame carries a second-order torque error (1e-4 of the
        // load, see `equilibrium`), which accelerates the carrier slightly.
        let tol = match frame {
            CarrierFrame::Solution => 1e-9,
            CarrierFrame::Nominal { .. } => 2e-5,
        };
        for (s, t) in out.t.iter().enumerate() {
            let speed = out.velocity[s * d + uc] / rc;
            assert!((speed - w).abs() < tol * w, "{frame:?} t = {t}: {speed}");
            let f = out.mesh_force[s * 6];
            assert!(
                (f - f0).abs() < 100.0 * tol * f0,
                "{frame:?} t = {t}: {f} vs {f0}"
            );
        }
        // The mesh forces are Tin/(N r_s) in steady running too.
        let share = 100.0 / (3.0 * sys.lumped.params.base_radius.sun);
        assert!((f0 - share).abs() < 1e-6 * share, "{f0} vs {share}");
    }
}

/// Largest mesh-force difference (N) between the carrier frame and the nominal frame
/// over 1.4 carrier radians from the same state, load coefficient `coef`, and the
/// force ripple (N) it is measured against.
fn frame_difference(coef: f64) -> (f64, f64) {
    let make = |frame| {
        let mut p = params(THESIS, &equal(3));
        p.load = LoadLaw::Quadratic { coef };
        let options = PlanetaryOptions {
            frame,
            ..Default::default()
        };
        PlanetarySystem::new(p, curves(THESIS, 3, 0.2), options).unwrap()
    };
    let mut a = make(CarrierFrame::Solution);
    let mut b = make(CarrierFrame::Nominal { speed: None });
    let e = a.steady_state(0.0).unwrap();
    let n = (1.4 / e.carrier_speed / 1e-5) as usize;
    let settings = Settings::new(Scheme::AverageAcceleration, 1e-5);
    let ra = a
        .simulate(settings, n, 10, Start::Steady { angle: 0.0 })
        .unwrap();
    let state = Start::State {
        u: e.u.iter().copied().collect(),
        v: e.v.iter().copied().collect(),
    };
    let rb_ = b.simulate(settings, n, 10, state).unwrap();
    let worst = ra
        .mesh_force
        .iter()
        .zip(&rb_.mesh_force)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let lo = ra.mesh_force.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ra.mesh_force.iter().copied().fold(0.0, f64::max);
    (worst, hi - lo)
}

#[test]
fn nominal_and_carrier_frames_differ_only_at_second_order() {
    // Lin & Parker's frame at the constant balancing speed and the frame glued to the
    // carrier share the first-order dynamics; they differ in terms of order m Ω²/k_p
    // (≈ 1e-4 here: the planets' tangential centrifugal force m Ω² η reaches the
    // carrier in the nominal frame), so the difference falls with Ω².
    let (d1, ripple) = frame_difference(0.75); // 27.6 rad/s
    let (d10, _) = frame_difference(75.0); // 2.76 rad/s
    assert!(ripple > 10.0, "no dynamics to compare: ripple {ripple} N");
    assert!(d1 < 2e-3 * 337.8, "{d1}");
    assert!(
        d10 < d1 / 50.0,
        "not second order: {d1} at 27.6 rad/s, {d10} at 2.76 rad/s"
    );
}

#[test]
fn a_run_up_from_rest_reaches_the_balancing_speed() {
    let mut sys = system(THESIS, 3, 0.0, CarrierFrame::Solution);
    // A light drive line and a heavy load coefficient make the run-up short.
    let w = sys.steady_speed().unwrap();
    let out = sys
        .simulate(
            Settings::new(Scheme::AverageAcceleration, 1e-4),
            20_000,
            100,
            Start::Rest { angle: 0.0 },
        )
        .unwrap();
    let rc = sys.lumped.params.base_radius.carrier;
    let last = out.t.len() - 1;
    let speed = out.velocity[last * out.dim + CARRIER + 2] / rc;
    assert!((speed - w).abs() < 0.01 * w, "{speed} vs {w}");
    assert!(out.t[last] > 1.99);
}

#[test]
fn the_nominal_frame_refuses_a_carrier_that_strays() {
    let mut sys = system(THESIS, 3, 0.0, CarrierFrame::Nominal { speed: Some(25.0) });
    let dim = sys.rigid_rotation().len();
    let v: Vec<f64> = (sys.rigid_rotation() * 25.0).iter().copied().collect();
    let err = sys
        .simulate(
            Settings::new(Scheme::AverageAcceleration, 1e-4),
            20_000,
            100,
            Start::State {
                u: vec![0.0; dim],
                v,
            },
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("strayed"), "{err}");
    let err = sys.steady_state(0.0).unwrap_err().to_string();
    assert!(err.contains("balancing speed"), "{err}");
}

#[test]
fn sequential_phasing_shifts_each_planets_stiffness_by_a_third_of_a_cycle() {
    // 19/32/83: γs = {0, 1/3, 2/3}, γr = {0, 1/3, 2/3} (thesis eq. 3.17).
    let sys = system(TYPE2, 3, 0.2, CarrierFrame::Solution);
    let tm = 2.0 * PI / 83.0;
    for &theta in &[0.0, 0.013, 0.05] {
        for (i, m) in sys.meshes.iter().enumerate() {
            let k = m.stiffness(theta).unwrap().0;
            let lag = [0.0, 1.0 / 3.0, 2.0 / 3.0][m.planet];
            let first = &sys.meshes[if i < 3 { 0 } else { 3 }];
            let k1 = first.stiffness(theta - lag * tm).unwrap().0;
            assert!(
                (k - k1).abs() < 1e-9 * k,
                "{} at {theta}: {k} vs {k1}",
                m.name()
            );
        }
    }
}

#[test]
fn bad_input_is_refused_with_the_parameter_named() {
    let n = 3;
    // A curve of another gear (23 teeth) as the sun's.
    let mut c = curves(THESIS, n, 0.1);
    c.sun[1] = curve(23, 3.4e6, 0.1);
    let e = PlanetarySystem::new(params(THESIS, &equal(n)), c, PlanetaryOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sun curve of planet 2") && e.contains("whole number"),
        "{e}"
    );
    // Overlapping planets.
    let e = PlanetarySystem::new(
        params(THESIS, &[0.0, 30.0, 180.0]),
        curves(THESIS, 3, 0.1),
        PlanetaryOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("overlap"), "{e}");
    // Non-positive mass, stiffness, inertia.
    let mut p = params(THESIS, &equal(n));
    p.lumped.mass.planet = 0.0;
    let e = PlanetarySystem::new(p, curves(THESIS, n, 0.1), PlanetaryOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("mass.planet"), "{e}");
    let mut p = params(THESIS, &equal(n));
    p.drive.output_shaft_stiffness = -1.0;
    let e = PlanetarySystem::new(p, curves(THESIS, n, 0.1), PlanetaryOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("output_shaft_stiffness"), "{e}");
    let mut p = params(THESIS, &equal(n));
    p.lumped.bearing_stiffness.sun = -1e8;
    let e = PlanetarySystem::new(p, curves(THESIS, n, 0.1), PlanetaryOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("bearing_stiffness.sun"), "{e}");
    // A curve with a non-positive value.
    let a: Vec<f64> = (0..8).map(|i| i as f64 * 2.0 * PI / 39.0 / 8.0).collect();
    let mut k = vec![1e7; 8];
    k[3] = 0.0;
    let mut c = curves(THESIS, n, 0.1);
    c.ring[0] = Arc::new(StiffnessTable::curve(&a, 2.0 * PI / 39.0, &k).unwrap());
    let e = PlanetarySystem::new(params(THESIS, &equal(n)), c, PlanetaryOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("ring curve of planet 1") && e.contains("> 0"),
        "{e}"
    );
    // Teeth that do not match the radii.
    let mut p = params(THESIS, &equal(n));
    p.teeth = [21, 40, 99];
    let e = PlanetarySystem::new(p, curves(THESIS, n, 0.1), PlanetaryOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("base_radius"), "{e}");
    // Wrong number of curves.
    let mut c = curves(THESIS, n, 0.1);
    c.ring.pop();
    let e = PlanetarySystem::new(params(THESIS, &equal(n)), c, PlanetaryOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("ring curves"), "{e}");
}

#[test]
fn the_low_rank_solve_equals_the_dense_one() {
    // The Woodbury path (base inverted once, an r × r solve per step) against a dense
    // factorisation per step: both frames, with contact and ripple, and HHT-α (whose
    // averaged internal force uses the low-rank residual too).
    for (frame, scheme) in [
        (CarrierFrame::Solution, Scheme::AverageAcceleration),
        (
            CarrierFrame::Nominal { speed: None },
            Scheme::AverageAcceleration,
        ),
        (CarrierFrame::Solution, Scheme::Hht { alpha: 0.1 }),
    ] {
        let make = |dense_solver| {
            PlanetarySystem::new(
                params(THESIS, &equal(3)),
                curves(THESIS, 3, 0.2),
                PlanetaryOptions {
                    frame,
                    dense_solver,
                    ..Default::default()
                },
            )
            .unwrap()
        };
        let run_with = |mut sys: PlanetarySystem| {
            sys.simulate(
                Settings::new(scheme, 1e-5),
                2000,
                10,
                Start::Steady { angle: 0.0 },
            )
            .unwrap()
        };
        let (a, b) = (run_with(make(false)), run_with(make(true)));
        let worst = a
            .displacement
            .iter()
            .zip(&b.displacement)
            .map(|(x, y)| (x - y).abs() / (1.0 + x.abs()))
            .fold(0.0, f64::max);
        let worst_f = a
            .mesh_force
            .iter()
            .zip(&b.mesh_force)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-12 && worst_f < 1e-6,
            "{frame:?} {scheme:?}: {worst:e} {worst_f:e}"
        );
    }
}

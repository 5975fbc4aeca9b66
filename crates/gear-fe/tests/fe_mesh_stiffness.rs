//! FE contact mesh stiffness of gear pairs: invariants that could fail.
//!
//! Periodicity over a mesh cycle, the symmetry of identical gears about the pitch
//! point, invariance of the linear stiffness per unit face width under geometric
//! scaling, exact linearity in face width and Young's modulus at a fixed strain state,
//! convergence with the mesh level, extended contact under load and the bad-input
//! errors.

use gear_fe::geometry::{Gear, GearPair, GearSpec};
use gear_fe::stiffness::{
    positions, Accuracy, FeMeshCurve, Hub, PairCrack, PairModel, PairSpec, Support,
};
use gear_fe::FeError;

fn gear(z: u32, m: f64, internal: bool, width: f64) -> Gear {
    let mut s = GearSpec::standard(z, m, 20.0, internal);
    s.tip_round_radius = 1e-4 * m / 10e-3; // 0.1 mm at m = 10 mm, scaled with m
    s.face_width = width;
    if internal {
        s.addendum_coef = 0.849;
        s.rim_outer_radius = Some(1.2 * (0.5 * z as f64 * m + 1.25 * m));
    }
    Gear::new(s).unwrap()
}

fn sun_planet(m: f64, width: f64) -> GearPair {
    GearPair::new(gear(21, m, false, width), gear(39, m, false, width), None).unwrap()
}

fn model(pair: &GearPair, e: f64, level: u32, angles: &[f64]) -> PairModel {
    let mut spec = PairSpec::new([(e, 0.3), (e, 0.3)], Accuracy::Fast, angles.to_vec());
    spec.level = level;
    if pair.driven.internal() {
        spec.driven_support = Support::FixedRim;
    }
    PairModel::new(pair, &spec).unwrap()
}

fn curve(pair: &GearPair, e: f64, level: u32, torque: f64, angles: &[f64]) -> FeMeshCurve {
    model(pair, e, level, angles)
        .sweep(pair, torque, angles, None)
        .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn stiffness_is_periodic_over_a_mesh_cycle() {
    for (name, pair, e) in [
        ("sun-planet", sun_planet(10e-3, 17e-3), 206e9),
        (
            "planet-ring",
            GearPair::new(
                gear(39, 10e-3, false, 17e-3),
                gear(99, 10e-3, true, 17e-3),
                None,
            )
            .unwrap(),
            206e9,
        ),
    ] {
        let angles = positions(&pair, 16, 2.0).unwrap();
        let c = curve(&pair, e, 2, 100.0, &angles);
        let mut worst: f64 = 0.0;
        for p in 0..8 {
            worst = worst.max(rel(c.torsional[p + 8], c.torsional[p]));
            assert_eq!(c.pairs_in_contact[p], c.pairs_in_contact[p + 8]);
        }
        println!("{name}: largest change over one mesh cycle {worst:.2e}");
        // Different teeth, meshed identically: only round-off and the coarse teeth
        // around them differ.
        assert!(worst < 2e-4, "{name}: {worst}");
    }
}

#[test]
fn identical_gears_are_symmetric_about_the_pitch_point() {
    // 23/23, m = 6 mm, E = 69 GPa (thesis type 1). The point reflection about the pitch
    // point swaps the gears and maps s to -s: the stiffness at the driver hub at s
    // equals the stiffness at the driven hub (torque there, driver held) at -s. Where a
    // tip corner carries load the force leaves the line of action, its lever arms about
    // the two centres differ, and K_driver(s) != K_driver(-s): the symmetry holds only
    // in this sense (stiffness-methods.md).
    let pair = GearPair::new(
        gear(23, 6e-3, false, 17e-3),
        gear(23, 6e-3, false, 17e-3),
        None,
    )
    .unwrap();
    let cycle = pair.mesh_cycle();
    let half: Vec<f64> = (1..=6).map(|k| k as f64 * 0.5 * cycle / 6.0).collect();
    let mut angles: Vec<f64> = half.iter().map(|a| -a).collect();
    angles.extend(&half);
    let m = model(&pair, 69e9, 2, &angles);
    let drv = m
        .sweep_at(&pair, 100.0, &angles, Hub::Driver, None)
        .unwrap();
    let dvn = m
        .sweep_at(&pair, 100.0, &angles, Hub::Driven, None)
        .unwrap();
    let mut corner_asymmetry: f64 = 0.0;
    for (k, a) in half.iter().enumerate() {
        let (plus, mirror) = (drv.torsional[6 + k], dvn.torsional[k]);
        let naive = drv.torsional[k];
        println!(
            "s = {:.3} mm: K_driver(s) = {:.6e}, K_driven(-s) = {:.6e} ({:.1e}); K_driver(-s) = {:.6e}; pairs {} / {}",
            a * pair.driver.base_radius * 1e3,
            plus,
            mirror,
            rel(plus, mirror),
            naive,
            drv.pairs_in_contact[6 + k],
            dvn.pairs_in_contact[k]
        );
        assert!(rel(plus, mirror) < 2e-4);
        assert_eq!(drv.pairs_in_contact[6 + k], dvn.pairs_in_contact[k]);
        corner_asymmetry = corner_asymmetry.max(rel(plus, naive));
    }
    // The naive mirror differs where corners are loaded.
    assert!(corner_asymmetry > 1e-3);
    // ... and a 21/39 pair is not symmetric in either sense.
    let sp = sun_planet(10e-3, 17e-3);
    let a = 0.3 * sp.mesh_cycle();
    let ms = model(&sp, 206e9, 2, &[-a, a]);
    let d = ms.sweep_at(&sp, 100.0, &[a], Hub::Driver, None).unwrap();
    let n = ms.sweep_at(&sp, 100.0, &[-a], Hub::Driven, None).unwrap();
    assert!(rel(d.torsional[0], n.torsional[0]) > 5e-3);
}

#[test]
fn linear_stiffness_per_face_width_is_invariant_under_scaling() {
    // All lengths x 1/2 (module, face width, tip round, hub and rim), torque x 1/8:
    // same stresses, deflections x 1/2, linear stiffness per unit width unchanged.
    let big = sun_planet(10e-3, 17e-3);
    let small = sun_planet(5e-3, 8.5e-3);
    let a = [0.0, 0.4 * big.mesh_cycle()];
    let cb = curve(&big, 206e9, 2, 100.0, &a);
    let cs = curve(&small, 206e9, 2, 12.5, &a);
    for p in 0..2 {
        let (kb, ks) = (cb.linear[p] / 17e-3, cs.linear[p] / 8.5e-3);
        println!(
            "position {p}: k/b = {kb:.6e} vs {ks:.6e} N/m^2 ({:.1e})",
            rel(kb, ks)
        );
        assert!(rel(kb, ks) < 1e-6);
        // Torsional: linear x r_b^2, so x 1/2 x 1/4.
        assert!(rel(cb.torsional[p], 8.0 * cs.torsional[p]) < 1e-6);
    }
}

#[test]
fn stiffness_is_linear_in_face_width_and_modulus_at_a_fixed_strain_state() {
    let a = [0.0, 0.45 * sun_planet(10e-3, 17e-3).mesh_cycle()];
    let base = curve(&sun_planet(10e-3, 17e-3), 206e9, 2, 100.0, &a);
    let wide = curve(&sun_planet(10e-3, 34e-3), 206e9, 2, 200.0, &a);
    let stiff = curve(&sun_planet(10e-3, 17e-3), 412e9, 2, 200.0, &a);
    let same_load_stiff = curve(&sun_planet(10e-3, 17e-3), 412e9, 2, 100.0, &a);
    for p in 0..2 {
        println!(
            "position {p}: K = {:.6e}; 2 x width {:.6e}; 2 x E {:.6e}; 2 x E at the same torque {:.6e} ({:+.2e} from linear)",
            base.torsional[p],
            wide.torsional[p] / 2.0,
            stiff.torsional[p] / 2.0,
            same_load_stiff.torsional[p] / 2.0,
            same_load_stiff.torsional[p] / (2.0 * base.torsional[p]) - 1.0
        );
        assert!(rel(wide.torsional[p], 2.0 * base.torsional[p]) < 1e-9);
        assert!(rel(stiff.torsional[p], 2.0 * base.torsional[p]) < 1e-9);
        // At the same torque the contact patch of the stiffer material is narrower (b
        // ~ E^-1/2) and the Hertzian approach, logarithmic in 1/b, relatively larger: a
        // departure from linearity of a few percent, stiffness below 2 x.
        let d = same_load_stiff.torsional[p] / (2.0 * base.torsional[p]) - 1.0;
        assert!(d < 0.0 && d > -0.05, "{d}");
    }
}

#[test]
fn mesh_stiffness_converges_with_the_mesh_level() {
    let pair = sun_planet(10e-3, 17e-3);
    let cycle = pair.mesh_cycle();
    // Pitch point (single contact), middle of the double zone, and the mean over a
    // cycle of 12 positions.
    let angles: Vec<f64> = (0..12).map(|k| k as f64 * cycle / 12.0).collect();
    let mut rows = Vec::new();
    for level in [2, 3, 4] {
        let c = curve(&pair, 206e9, level, 100.0, &angles);
        let mean = c.torsional.iter().sum::<f64>() / 12.0;
        rows.push((level, c.torsional[0], c.torsional[6], mean));
        println!(
            "level {level}: single {:.5e}, double {:.5e}, mean {mean:.5e} N m/rad",
            c.torsional[0], c.torsional[6]
        );
    }
    for w in rows.windows(2) {
        for (a, b) in [(w[0].1, w[1].1), (w[0].2, w[1].2), (w[0].3, w[1].3)] {
            assert!(
                rel(a, b) < 5e-3,
                "levels {} -> {}: {a} vs {b}",
                w[0].0,
                w[1].0
            );
        }
        // Monotone: each level a little softer (the matching depth shrinks with h).
        assert!(w[1].3 < w[0].3);
    }
}

#[test]
fn contact_extends_beyond_the_theoretical_path_under_load() {
    // Unit face width and 100 N m (thesis loading): the outgoing pair still touches
    // at its tip corner after the theoretical end of contact.
    let pair = sun_planet(10e-3, 1e-3);
    let rb = pair.driver.base_radius;
    let end = pair.path[1] / rb; // pair 0 leaves the theoretical path here
    let angles = [end + 0.002, end + 0.01];
    let c = curve(&pair, 206e9, 2, 100.0, &angles);
    let nk = c.pair_index.len();
    let col0 = c.pair_index.iter().position(|&k| k == 0).unwrap();
    for (p, angle) in angles.iter().enumerate() {
        let share = c.load_sharing[p * nk + col0];
        println!(
            "{:.3} deg past the end of the path: pair 0 carries {:.1} % (corner contact {})",
            (angle - end).to_degrees(),
            100.0 * share,
            c.corner_contact[p * nk + col0]
        );
        assert!(share > 0.02);
        assert_eq!(c.corner_contact[p * nk + col0], 1);
    }
    // ... and at a tenth of the load per width far less of it.
    let light = curve(&pair, 206e9, 2, 10.0, &angles[..1]);
    let col = light.pair_index.iter().position(|&k| k == 0);
    let s_light = col.map(|c| light.load_sharing[c]).unwrap_or(0.0);
    assert!(s_light < c.load_sharing[col0]);
}

#[test]
fn bad_input_is_refused_with_the_parameter_named() {
    let pair = sun_planet(10e-3, 17e-3);
    let angles = positions(&pair, 8, 1.0).unwrap();
    let spec = PairSpec::new([(206e9, 0.3), (206e9, 0.3)], Accuracy::Fast, angles.clone());
    let model = PairModel::new(&pair, &spec).unwrap();
    for t in [0.0, -5.0, f64::NAN] {
        match model.sweep(&pair, t, &angles, None) {
            Err(FeError::InvalidParameter { param, .. }) => assert_eq!(param, "torque"),
            other => panic!("torque {t}: {other:?}"),
        }
    }
    assert!(matches!(
        positions(&pair, 0, 1.0),
        Err(FeError::InvalidParameter {
            param: "positions",
            ..
        })
    ));
    // Positions the model was not built for.
    let far = vec![5.0 * pair.mesh_cycle()];
    assert!(matches!(
        model.sweep(&pair, 100.0, &far, None),
        Err(FeError::InvalidParameter { param: "angle", .. })
    ));
    // A crack on a tooth that never meshes in the window.
    let mut cracked = spec.clone();
    cracked.cracks[0] = Some(PairCrack {
        length: 5e-3,
        angle: 60f64.to_radians(),
        tooth: 7,
    });
    match PairModel::new(&pair, &cracked) {
        Err(FeError::Crack(msg)) => {
            println!("{msg}");
            assert!(msg.contains("never meshes"));
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
    // A different pair than the model's.
    let other = sun_planet(10e-3, 20e-3);
    assert!(matches!(
        model.sweep(&other, 100.0, &angles, None),
        Err(FeError::InvalidParameter { param: "pair", .. })
    ));
}

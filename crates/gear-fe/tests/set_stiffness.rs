//! The whole planetary set in FE: invariants that could fail.
//!
//! The isolated sub-systems are the pair models; equally phased planets share the
//! load equally and the overall stiffness is N times the single branch; the carrier
//! view is u_sc^2 times the sun view at the same state; a single branch with a rigid
//! carrier is the series combination of its sub-systems; bad input is refused.

use std::f64::consts::PI;

use gear_fe::geometry::{Gear, GearSpec, PlanetarySet};
use gear_fe::set::{CarrierSpec, Input, SetCracks, SetModel, SetSpec, Subsystem};
use gear_fe::stiffness::{Accuracy, Hub, PairModel, PairSpec, Support};
use gear_fe::FeError;

fn gear(z: u32, internal: bool, width: f64) -> Gear {
    let m = 10e-3;
    let mut s = GearSpec::standard(z, m, 20.0, internal);
    s.tip_round_radius = 1e-4;
    s.face_width = width;
    if internal {
        s.addendum_coef = 0.849;
        s.rim_outer_radius = Some(0.609 * z as f64 / 99.0);
    }
    Gear::new(s).unwrap()
}

fn set(zs: u32, zp: u32, zr: u32, n: usize) -> PlanetarySet {
    PlanetarySet::new(
        gear(zs, false, 1e-3),
        gear(zp, false, 1e-3),
        gear(zr, true, 1e-3),
        n,
        None,
    )
    .unwrap()
}

fn spec(
    ps: &PlanetarySet,
    sub: Subsystem,
    planets: Vec<usize>,
    input: Input,
    pos: Vec<f64>,
) -> SetSpec {
    let acc = Accuracy::Fast;
    SetSpec {
        materials: [(206e9, 0.3); 3],
        level: acc.level(),
        strips: acc.strips(),
        ring_support: Support::FixedRim,
        carrier: CarrierSpec::default(),
        cracks: SetCracks::default(),
        subsystem: sub,
        planets: if planets.is_empty() {
            (0..ps.n_planets()).collect()
        } else {
            planets
        },
        input,
        positions: pos,
    }
}

fn carrier_positions(ps: &PlanetarySet, n: usize, cycles: f64) -> Vec<f64> {
    let step = 2.0 * PI / ps.ring.teeth() as f64 * cycles / n as f64;
    (0..n).map(|i| step * i as f64).collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn set_isolated_sub_systems_are_the_pair_models() {
    let ps = set(21, 39, 99, 3);
    let pos = carrier_positions(&ps, 4, 1.0);
    // Sun-planet: planet 1, hub held.
    let sm = SetModel::new(
        &ps,
        &spec(&ps, Subsystem::SunPlanet, vec![0], Input::Sun, pos.clone()),
    )
    .unwrap();
    let c = sm.sweep(100.0, None).unwrap();
    let angles: Vec<f64> = pos
        .iter()
        .map(|&p| sm.pair_angle(gear_fe::set::MeshKind::SunPlanet, 0, p))
        .collect();
    let acc = Accuracy::Fast;
    // The set's pair models also load the neighbouring teeth (half a cycle each way).
    let reach = |angles: &[f64], cycle: f64| -> Vec<f64> {
        angles
            .iter()
            .flat_map(|&a| [a - 0.5 * cycle, a, a + 0.5 * cycle])
            .collect()
    };
    let pm = PairModel::new(
        &ps.sun_planet,
        &PairSpec::new(
            [(206e9, 0.3); 2],
            acc,
            reach(&angles, ps.sun_planet.mesh_cycle()),
        ),
    )
    .unwrap();
    let pc = pm.sweep(&ps.sun_planet, 100.0, &angles, None).unwrap();
    for i in 0..pos.len() {
        println!(
            "sun-planet {i}: set {:.6e} pair {:.6e}",
            c.torsional[i], pc.torsional[i]
        );
        assert!(rel(c.torsional[i], pc.torsional[i]) < 1e-6);
    }
    // Ring-planet: torque on the planet hub.
    let rm = SetModel::new(
        &ps,
        &spec(
            &ps,
            Subsystem::RingPlanet,
            vec![0],
            Input::Planet,
            pos.clone(),
        ),
    )
    .unwrap();
    let c = rm.sweep(100.0 * 39.0 / 21.0, None).unwrap();
    let angles: Vec<f64> = pos
        .iter()
        .map(|&p| rm.pair_angle(gear_fe::set::MeshKind::RingPlanet, 0, p))
        .collect();
    let mut s = PairSpec::new(
        [(206e9, 0.3); 2],
        acc,
        reach(&angles, ps.planet_ring.mesh_cycle()),
    );
    s.driven_support = Support::FixedRim;
    let pm = PairModel::new(&ps.planet_ring, &s).unwrap();
    let pc = pm
        .sweep_at(
            &ps.planet_ring,
            100.0 * 39.0 / 21.0,
            &angles,
            Hub::Driver,
            None,
        )
        .unwrap();
    for i in 0..pos.len() {
        println!(
            "ring-planet {i}: set {:.6e} pair {:.6e}",
            c.torsional[i], pc.torsional[i]
        );
        assert!(rel(c.torsional[i], pc.torsional[i]) < 1e-6);
    }
}

#[test]
fn set_branch_is_the_series_of_its_sub_systems_and_n_branches_act_in_parallel() {
    // Rigid carrier and bearings: the planet turns freely on a fixed pin, so the sun
    // rotation is the sun-planet deflection plus u_sp times the planet rotation, whose
    // torque is u_sp T: 1/K = 1/K_sp + u_sp^2/K_rp at the same pair angles and torques
    // (exact up to the lever arms of contact off the line of action).
    let ps = set(21, 39, 99, 3);
    let pos = carrier_positions(&ps, 3, 1.0);
    let t = 100.0;
    let u_sp = 39.0 / 21.0;
    let sub = |s: Subsystem, i: Input, tq: f64| {
        SetModel::new(&ps, &spec(&ps, s, vec![0], i, pos.clone()))
            .unwrap()
            .sweep(tq, None)
            .unwrap()
    };
    let sp = sub(Subsystem::SunPlanet, Input::Sun, t);
    let rp = sub(Subsystem::RingPlanet, Input::Planet, t * u_sp);
    let branch = sub(Subsystem::Set, Input::Sun, t);
    let all = SetModel::new(
        &ps,
        &spec(&ps, Subsystem::Set, vec![], Input::Sun, pos.clone()),
    )
    .unwrap()
    .sweep(3.0 * t, None)
    .unwrap();
    for i in 0..pos.len() {
        let series = 1.0 / (1.0 / sp.torsional[i] + u_sp * u_sp / rp.torsional[i]);
        println!(
            "{i}: branch {:.6e} series {:.6e} ({:.2e}); overall {:.6e} = {:.4} x branch",
            branch.torsional[i],
            series,
            rel(branch.torsional[i], series),
            all.torsional[i],
            all.torsional[i] / branch.torsional[i]
        );
        assert!(rel(branch.torsional[i], series) < 1e-3);
        // Equal phases (21/39/99): the three branches are identical and share equally.
        assert!(rel(all.torsional[i], 3.0 * branch.torsional[i]) < 1e-6);
        let f = &all.mesh_force[i * 6..i * 6 + 3];
        for p in 1..3 {
            assert!(rel(f[p], f[0]) < 1e-6, "load sharing {f:?}");
        }
    }
}

#[test]
fn set_carrier_view_is_u_sc_squared_times_the_sun_view() {
    // Nearly the same deformation state seen from the two hubs: T_c = u_sc T_s
    // (clockwise carrier torque, same flanks) gives K_c = u_sc^2 K_s (thesis eq. 3.38)
    // exactly where every contact normal lies on the line of action. Across a Hertz
    // patch (half-width ~0.4 mm at 1 000 N/mm on curvature radii of 15-30 mm) the
    // normals turn by b/rho ~ 1-3 %, so the pin translation and the sun rotation close
    // the strips in slightly different proportions: a few 1e-3 at most.
    let ps = set(21, 39, 99, 3);
    let pos = carrier_positions(&ps, 2, 1.0);
    let u_sc = 1.0 + 99.0 / 21.0;
    let mut s = spec(&ps, Subsystem::Set, vec![0], Input::Sun, pos.clone());
    s.carrier.arm_stiffness = Some(2.16e6);
    let ks = SetModel::new(&ps, &s).unwrap().sweep(100.0, None).unwrap();
    s.input = Input::Carrier;
    let kc = SetModel::new(&ps, &s)
        .unwrap()
        .sweep(100.0 * u_sc, None)
        .unwrap();
    for i in 0..pos.len() {
        println!(
            "{i}: sun {:.6e} carrier {:.6e}",
            ks.torsional[i], kc.torsional[i]
        );
        assert!(rel(kc.torsional[i], u_sc * u_sc * ks.torsional[i]) < 5e-3);
    }
}

#[test]
fn set_bad_input_is_refused_with_the_parameter_named() {
    let ps = set(21, 39, 99, 3);
    let pos = vec![0.0];
    let mut s = spec(&ps, Subsystem::Set, vec![], Input::Sun, pos.clone());
    s.carrier.arm_stiffness = Some(-1.0);
    let e = SetModel::new(&ps, &s).unwrap_err();
    assert!(
        matches!(
            e,
            FeError::InvalidParameter {
                param: "carrier.arm_stiffness",
                ..
            }
        ),
        "{e}"
    );
    let mut s = spec(&ps, Subsystem::Set, vec![], Input::Sun, pos.clone());
    s.carrier.planet_bearing = Some(0.0);
    assert!(SetModel::new(&ps, &s).is_err());
    let s = spec(&ps, Subsystem::Set, vec![3], Input::Sun, pos.clone());
    let e = SetModel::new(&ps, &s).unwrap_err();
    assert!(e.to_string().contains("planets"), "{e}");
    let s = spec(
        &ps,
        Subsystem::SunPlanet,
        vec![0],
        Input::Carrier,
        pos.clone(),
    );
    assert!(SetModel::new(&ps, &s).is_err());
    let s = spec(&ps, Subsystem::Set, vec![], Input::Sun, vec![]);
    assert!(SetModel::new(&ps, &s).is_err());
    let m = SetModel::new(
        &ps,
        &spec(&ps, Subsystem::SunPlanet, vec![0], Input::Sun, pos),
    )
    .unwrap();
    let e = m.sweep(0.0, None).unwrap_err();
    assert!(e.to_string().contains("torque"), "{e}");
}

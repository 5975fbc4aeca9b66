//! Development probe: where the time of one position of the whole set goes.
//! cargo run --release -p gear-fe --example set_timing -- [level] [positions]
use std::time::Instant;

use gear_fe::geometry::{Gear, GearSpec, PlanetarySet};
use gear_fe::set::{CarrierSpec, Input, SetCracks, SetModel, SetSpec, Subsystem};
use gear_fe::stiffness::{Accuracy, Support};

fn gear(z: u32, internal: bool) -> Gear {
    let mut s = GearSpec::standard(z, 10e-3, 20.0, internal);
    s.tip_round_radius = 1e-4;
    s.face_width = 1e-3;
    if internal {
        s.addendum_coef = 0.849;
        s.rim_outer_radius = Some(0.609);
    }
    Gear::new(s).unwrap()
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let level: u32 = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(5);
    let n: usize = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(4);
    let ps = PlanetarySet::new(gear(21, false), gear(39, false), gear(99, true), 3, None).unwrap();
    let cycle = 2.0 * std::f64::consts::PI / 99.0;
    let acc = Accuracy::Default;
    let spec = SetSpec {
        materials: [(206e9, 0.3); 3],
        level,
        strips: acc.strips(),
        ring_support: Support::FixedRim,
        carrier: CarrierSpec {
            arm_stiffness: Some(2.225e6),
            ..Default::default()
        },
        cracks: SetCracks::default(),
        subsystem: Subsystem::Set,
        planets: vec![0, 1, 2],
        input: Input::Sun,
        positions: (0..n).map(|i| 2.0 * cycle * i as f64 / n as f64).collect(),
    };
    let t = Instant::now();
    let m = SetModel::new(&ps, &spec).unwrap();
    println!("build {:.2} s", t.elapsed().as_secs_f64());
    for (name, s) in m.stats() {
        println!("  {name}: {s:?}");
    }
    for &c in &spec.positions {
        let t = Instant::now();
        let r = m.position(300.0, c).unwrap();
        println!(
            "position {:.3} deg: {:.3} s, {} strips, {} rounds, K {:.5e}",
            c.to_degrees(),
            t.elapsed().as_secs_f64(),
            r.strips,
            r.rounds,
            300.0 / r.rigid[0]
        );
    }
}

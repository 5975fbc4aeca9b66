//! Development probe: FE contact mesh stiffness of the thesis pairs.
//! cargo run --release -p gear-fe --example contact_probe -- [sp|rp|t1] [level] [positions] [torque] [width_mm]
use gear_fe::geometry::{Gear, GearPair, GearSpec};
use gear_fe::stiffness::{positions, Accuracy, PairModel, PairSpec, Support};

fn gear(z: u32, m: f64, internal: bool, width: f64) -> Gear {
    let mut s = GearSpec::standard(z, m, 20.0, internal);
    s.tip_round_radius = 1e-4;
    s.face_width = width;
    if internal {
        s.addendum_coef = 0.849;
        s.rim_outer_radius = Some(0.609);
    }
    Gear::new(s).unwrap()
}

fn main() {
    if std::env::var_os("DEBUG_OVERLAP").is_some() {
        debug_overlap();
        return;
    }
    let a: Vec<String> = std::env::args().collect();
    let which = a.get(1).map(String::as_str).unwrap_or("sp");
    let level: u32 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(3);
    let npos: usize = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(12);
    let torque: f64 = a.get(4).map(|s| s.parse().unwrap()).unwrap_or(100.0);
    let width: f64 = a
        .get(5)
        .map(|s| s.parse::<f64>().unwrap() * 1e-3)
        .unwrap_or(17e-3);
    let dd: f64 = std::env::var("DD")
        .map(|v| v.parse::<f64>().unwrap() * 1e-3)
        .unwrap_or(0.0);
    let (pair, e, support) = match which {
        "rp" => (
            GearPair::new(
                gear(39, 10e-3, false, width),
                gear(99, 10e-3, true, width),
                None,
            )
            .unwrap(),
            206e9,
            Support::FixedRim,
        ),
        "t1" => (
            GearPair::new(
                gear(23, 6e-3, false, width),
                gear(23, 6e-3, false, width),
                Some(0.138 + dd),
            )
            .unwrap(),
            69e9,
            Support::RigidHub,
        ),
        _ => (
            GearPair::new(
                gear(21, 10e-3, false, width),
                gear(39, 10e-3, false, width),
                None,
            )
            .unwrap(),
            206e9,
            Support::RigidHub,
        ),
    };
    let mut angles = positions(&pair, npos, 2.0).unwrap();
    if let Ok(a) = std::env::var("ANGLE") {
        angles = vec![a.parse::<f64>().unwrap().to_radians()];
    }
    let mut spec = PairSpec::new([(e, 0.3), (e, 0.3)], Accuracy::Default, angles.clone());
    spec.level = level;
    spec.driven_support = support;
    if let Ok(v) = std::env::var("STRIPS") {
        let w: Vec<usize> = v.split(',').map(|x| x.parse().unwrap()).collect();
        spec.strips.coarse = w[0];
        spec.strips.fine = w[1];
    }
    if let Ok(v) = std::env::var("MATCH") {
        let w: Vec<f64> = v.split(',').map(|x| x.parse().unwrap()).collect();
        spec.strips.matching.depth_factor = w[0];
        spec.strips.matching.thickness_factor = w[1];
    }
    let t = std::time::Instant::now();
    let model = PairModel::new(&pair, &spec).unwrap();
    println!(
        "build {:.2} s, pairs {:?}, flanks {:?} {:?}",
        t.elapsed().as_secs_f64(),
        model.pairs,
        model.driver.spec.flank,
        model.driven.spec.flank
    );
    for s in model.stats() {
        println!("  {s:?}");
    }
    let t = std::time::Instant::now();
    let c = model.sweep(&pair, torque, &angles, None).unwrap();
    println!(
        "sweep {:.2} s ({} positions)",
        t.elapsed().as_secs_f64(),
        angles.len()
    );
    let nk = c.pair_index.len();
    println!("pairs {:?}", c.pair_index);
    for (p, angle) in angles.iter().enumerate() {
        let shares: Vec<String> = (0..nk)
            .map(|j| format!("{:.3}", c.load_sharing[p * nk + j]))
            .collect();
        let w: Vec<String> = (0..nk)
            .map(|j| format!("{:.3}", c.contact_width[p * nk + j] * 1e3))
            .collect();
        println!(
            "{:7.3} deg  K = {:.4e} N m/rad  kl = {:.4e} N/m  TE = {:.3e}  close {:.2e}  n = {}  strips {}  share [{}]  width mm [{}]",
            angle.to_degrees(),
            c.torsional[p],
            c.linear[p],
            c.transmission_error[p],
            c.closing_rotation[p],
            c.pairs_in_contact[p],
            c.strips[p],
            shares.join(" "),
            w.join(" ")
        );
    }
    let mean = c.torsional.iter().sum::<f64>() / c.torsional.len() as f64;
    println!("mean K = {mean:.5e} N m/rad");
}

#[allow(dead_code)]
pub fn debug_overlap() {
    use gear_fe::mesh::Flank;
    use gear_fe::stiffness::outline::ToothOutline;
    let pair = GearPair::new(
        gear(21, 10e-3, false, 17e-3),
        gear(39, 10e-3, false, 17e-3),
        None,
    )
    .unwrap();
    let theta = 5.7143f64.to_radians();
    let place = pair.placement(theta);
    let k = 1;
    let t1 = pair.frame_tooth(0, k);
    let t2 = pair.frame_tooth(1, k);
    let o1 = ToothOutline::new(&pair.driver, Flank::Left).unwrap();
    let o2 = ToothOutline::new(&pair.driven, Flank::Left).unwrap();
    let a1 = place[0].1 + t1 as f64 * pair.driver.angular_pitch();
    let a2 = place[1].1 + t2 as f64 * pair.driven.angular_pitch();
    for i in 0..=40 {
        let u = o1.len() * i as f64 / 40.0;
        let p = place[0].0 + o1.point(u).rotated(a1);
        // depth of p inside the driven gear (gear frame)
        let pl = (p - place[1].0).rotated(-place[1].1);
        let depth = pair.driven.material_depth(pl);
        let lp = (p - place[1].0).rotated(-a2);
        let u2 = o2.project(lp);
        let q = place[1].0 + o2.point(u2).rotated(a2);
        let n2 = o2.normal(u2).rotated(a2);
        println!("u1 {u:.3} {:?} depth_in_driven {depth:.4e} proj u2 {u2:.4} {:?} dist {:.4e} signed {:.4e}", o1.kind(u), o2.kind(u2), (p - q).norm(), (p - q).dot(n2));
    }
}

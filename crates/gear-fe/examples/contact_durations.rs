//! Development probe: single-tooth-contact duration under load (thesis Tables 4.2/4.3).
//! cargo run --release -p gear-fe --example contact_durations -- [t1|t2] level torque width_mm dd_mm step_deg
use gear_fe::geometry::{Gear, GearPair, GearSpec};
use gear_fe::stiffness::{Accuracy, PairModel, PairSpec};

fn gear(z: u32, m: f64, width: f64) -> Gear {
    let mut s = GearSpec::standard(z, m, 20.0, false);
    s.tip_round_radius = 1e-4;
    s.face_width = width;
    Gear::new(s).unwrap()
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let which = a.get(1).map(String::as_str).unwrap_or("t1");
    let level: u32 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(3);
    let torque: f64 = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(100.0);
    let width: f64 = a
        .get(4)
        .map(|s| s.parse::<f64>().unwrap() * 1e-3)
        .unwrap_or(1e-3);
    let dds: Vec<f64> = a
        .get(5)
        .map(|s| {
            s.split(',')
                .map(|x| x.parse::<f64>().unwrap() * 1e-3)
                .collect()
        })
        .unwrap_or(vec![0.0]);
    let step: f64 = a.get(6).map(|s| s.parse().unwrap()).unwrap_or(0.05);
    let (g1, g2, e) = match which {
        "t2" => (gear(21, 10e-3, width), gear(39, 10e-3, width), 206e9),
        _ => (gear(23, 6e-3, width), gear(23, 6e-3, width), 69e9),
    };
    let base = GearPair::new(g1.clone(), g2.clone(), None).unwrap();
    // Thesis eq. 4.12: the designed centre distance (rb1 + rb2) / cos(alpha).
    let d0 = (g1.base_radius + g2.base_radius) / 20f64.to_radians().cos();
    let cycle = base.mesh_cycle();
    let n = (cycle.to_degrees() / step).round() as usize;
    // One cycle centred on the single-contact zone of pair 0 (around the pitch point).
    let angles: Vec<f64> = (0..n)
        .map(|i| -0.5 * cycle + cycle * i as f64 / n as f64)
        .collect();
    let spec = PairSpec {
        level,
        ..PairSpec::new([(e, 0.3), (e, 0.3)], Accuracy::Default, angles.clone())
    };
    let model = PairModel::new(&base, &spec).unwrap();
    if let Ok(a) = std::env::var("ANGLE") {
        let pair = GearPair::new(g1.clone(), g2.clone(), Some(d0 + dds[0])).unwrap();
        let r = model.sweep(
            &pair,
            torque,
            &[a.parse::<f64>().unwrap().to_radians()],
            None,
        );
        println!("{:?}", r.map(|c| c.torsional));
        return;
    }
    for dd in dds {
        let pair = GearPair::new(g1.clone(), g2.clone(), Some(d0 + dd)).unwrap();
        let c = model.sweep(&pair, torque, &angles, None).unwrap();
        let nk = c.pair_index.len();
        for thr in [0.0, 0.01] {
            let single: Vec<bool> = (0..n)
                .map(|p| {
                    (0..nk)
                        .filter(|&j| c.load_sharing[p * nk + j] > thr)
                        .count()
                        == 1
                })
                .collect();
            // Longest run of single contact.
            let (mut best, mut run, mut start, mut bstart) = (0, 0, 0, 0);
            for (i, &s) in single.iter().enumerate() {
                if s {
                    if run == 0 {
                        start = i;
                    }
                    run += 1;
                    if run > best {
                        best = run;
                        bstart = start;
                    }
                } else {
                    run = 0;
                }
            }
            let theory = pair
                .single_contact_zone()
                .map(|[a, b]| (b - a).to_degrees())
                .unwrap_or(0.0);
            println!(
                "{which} dd = {:.2} mm, T = {torque}, width {} mm, share > {thr}: single contact {:.2} deg (from {:.2} to {:.2}), theory {:.2} deg, mean K {:.4e}",
                dd * 1e3,
                width * 1e3,
                best as f64 * step,
                angles[bstart].to_degrees(),
                angles[(bstart + best).min(n - 1)].to_degrees(),
                theory,
                c.torsional.iter().sum::<f64>() / n as f64
            );
        }
    }
}

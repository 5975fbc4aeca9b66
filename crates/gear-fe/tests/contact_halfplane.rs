//! The contact model on a block (a finite half-plane): the matching-surface split of
//! the near field against a brute-force FE with elements 200x finer than the coarse
//! one, its independence of the matching depth, and Hertz's cylinder on a flat.
//!
//! Block: x in [-20, 20] mm, y in [-20, 0] mm, bottom fixed, plane stress, E = 206 GPa,
//! nu = 0.3, thickness 1 mm; the top surface y = 0 is loaded.

use std::sync::Arc;

use gear_fe::assembly::{Constraints, Loads};
use gear_fe::contact::surface::edge_shape;
use gear_fe::contact::{
    solve_contact, BodyInfluence, InfluenceOptions, LoadSurface, LoadedSurface, Observation,
    StripLoad,
};
use gear_fe::element::Material;
use gear_fe::geometry::Vec2;
use gear_fe::mesh::builder::Grid;
use gear_fe::mesh::shapes::{block, BlockMesh};
use gear_fe::solve::{Factorization, Model};

const HALF: f64 = 20e-3;
const DEPTH: f64 = 20e-3;

fn material() -> Material {
    Material::plane_stress(206e9, 0.3, 1e-3).unwrap()
}

/// Double-resolution 1-D positions in [0, 1] for `n` elements growing by `q` from 0.
fn geometric(n: usize, q: f64) -> Vec<f64> {
    let sizes: Vec<f64> = (0..n).map(|k| q.powi(k as i32)).collect();
    let total: f64 = sizes.iter().sum();
    let mut out = vec![0.0];
    let mut s = 0.0;
    for h in sizes {
        out.push((s + 0.5 * h) / total);
        s += h;
        out.push(s / total);
    }
    out
}

/// The block with `n` elements per half-width in x (symmetric about x = 0) and `n`
/// in depth, growing by `q` away from the top centre (q = 1: uniform).
fn block_mesh(n: usize, q: f64) -> BlockMesh {
    let f = geometric(n, q);
    // x: mirror of f on the left, f on the right; y: from the top down.
    let mut xs: Vec<f64> = f.iter().rev().map(|v| -v * HALF).collect();
    xs.extend(f.iter().skip(1).map(|v| v * HALF));
    let ys: Vec<f64> = f.iter().rev().map(|v| -v * DEPTH).collect();
    let pts = ys
        .iter()
        .flat_map(|&y| xs.iter().map(move |&x| Vec2::new(x, y)))
        .collect();
    block(Grid {
        ni: 2 * n,
        nj: n,
        pts,
    })
    .unwrap()
}

fn factorize(b: &BlockMesh) -> Factorization {
    let mut cons = Constraints::new();
    cons.fix_nodes(&b.row(0));
    let model = Model::new(Arc::new(b.mesh.clone()), material(), cons).unwrap();
    model.factorize(&model.assemble().unwrap()).unwrap()
}

fn top(b: &BlockMesh) -> LoadSurface {
    LoadSurface::new(&b.mesh, b.row(2 * b.grid.nj)).unwrap()
}

/// Consistent nodal forces of a unit force (N) in +y spread over [x - w/2, x + w/2] of
/// the (straight, uniformly parametrised) surface.
fn strip_loads(s: &LoadSurface, x: f64, w: f64) -> Loads {
    let mut l = Loads::new();
    let (a, b) = (x - 0.5 * w, x + 0.5 * w);
    let g = [
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.0, 0.568_888_888_888_888_9),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    for e in 0..s.n_edges() {
        let (x0, x1) = (s.point(e, -1.0).x, s.point(e, 1.0).x);
        let (lo, hi) = (a.max(x0), b.min(x1));
        if hi <= lo {
            continue;
        }
        let mut f = [0.0; 3];
        for (t, wt) in g {
            let xx = 0.5 * (lo + hi) + 0.5 * (hi - lo) * t;
            let xi = -1.0 + 2.0 * (xx - x0) / (x1 - x0);
            let n = edge_shape(xi);
            for k in 0..3 {
                f[k] += n[k] * wt * 0.5 * (hi - lo) / w;
            }
        }
        for (k, ln) in s.edge_nodes(e).iter().enumerate() {
            l.force(s.nodes[*ln], Vec2::new(0.0, f[k]));
        }
    }
    l
}

/// Surface displacement u_y at x (edge interpolation).
fn surface_uy(s: &LoadSurface, u: &[f64], x: f64) -> f64 {
    let p = s.locate(Vec2::new(x, 0.0));
    let n = edge_shape(p.xi);
    s.edge_nodes(p.edge)
        .iter()
        .enumerate()
        .map(|(k, &ln)| n[k] * u[2 * s.nodes[ln] as usize + 1])
        .sum()
}

const W: f64 = 40e-6;
const OBS: [f64; 5] = [0.0, 20e-6, 100e-6, 400e-6, 1.5e-3];

/// The reference: u_y at the observation points under the strip at x = 0, from FE
/// meshes graded from about `h0` at the top centre.
fn reference(n: usize, q: f64) -> (Vec<f64>, f64) {
    let b = block_mesh(n, q);
    let f = factorize(&b);
    let s = top(&b);
    let sol = f.solve(&strip_loads(&s, 0.0, W)).unwrap();
    let h0 = s.locate(Vec2::new(1e-9, 0.0)).edge_length;
    (OBS.iter().map(|&x| surface_uy(&s, &sol.u, x)).collect(), h0)
}

#[test]
fn matching_surface_split_reproduces_a_200_times_finer_fe_at_any_depth() {
    // Reference at two resolutions (to show it is converged).
    let (r1, h1) = reference(70, 1.08);
    let (r2, h2) = reference(90, 1.065);
    println!(
        "reference meshes: smallest element {:.2} um and {:.2} um",
        h1 * 1e6,
        h2 * 1e6
    );
    for k in 0..OBS.len() {
        println!(
            "  u_y({:7.1} um) = {:.6e} / {:.6e} m  ({:+.2e})",
            OBS[k] * 1e6,
            r1[k],
            r2[k],
            r2[k] / r1[k] - 1.0
        );
        assert!((r2[k] / r1[k] - 1.0).abs() < 2e-3);
    }
    // The coarse model: uniform 1 mm elements (20 per half-width).
    let b = block_mesh(20, 1.0);
    let f = factorize(&b);
    let s = top(&b);
    let h = s.locate(Vec2::default()).edge_length;
    let inf = BodyInfluence::compute(
        &f,
        vec![LoadedSurface::full(s.clone())],
        vec![],
        &InfluenceOptions::default(),
    )
    .unwrap();
    let strip = StripLoad {
        surface: 0,
        point: s.locate(Vec2::default()),
        width: W,
        direction: Vec2::new(0.0, 1.0),
    };
    // Without the correction, at the surface: what the coarse FE alone would give.
    let raw = f.solve(&strip_loads(&s, 0.0, W)).unwrap();
    let raw0 = surface_uy(&s, &raw.u, 0.0);
    println!(
        "coarse FE alone at the strip centre: {:.4e} m ({:+.1} %)",
        raw0,
        100.0 * (raw0 / r2[0] - 1.0)
    );
    assert!(
        raw0 / r2[0] < 0.8,
        "the coarse FE alone must be far too stiff"
    );
    let mut centre = Vec::new();
    for &df in &[1.0, 1.5, 2.0, 3.0, 4.0, 6.0] {
        let obs: Vec<Observation> = OBS
            .iter()
            .map(|&x| Observation {
                surface: 0,
                point: s.locate(Vec2::new(x, 0.0)),
                depth: df * h,
                direction: Vec2::new(0.0, 1.0),
            })
            .collect();
        let c = inf.compliance(&obs, &[strip]).unwrap();
        let errs: Vec<f64> = (0..OBS.len()).map(|k| c[(k, 0)] / r2[k] - 1.0).collect();
        println!(
            "depth {df} h = {:.1} mm: relative error {}",
            df * h * 1e3,
            errs.iter()
                .map(|e| format!("{:+.2e}", e))
                .collect::<Vec<_>>()
                .join(" ")
        );
        // Within the contact width (<= 0.4 mm) the split is good to 1 % (0.3-0.6 % at
        // 2-3 element sizes); 1.5 mm away the same small absolute error is a larger
        // fraction of a smaller displacement.
        for (k, &e) in errs.iter().enumerate() {
            if (2.0..=3.0).contains(&df) {
                let tol = if OBS[k] <= 4e-4 { 1e-2 } else { 2e-2 };
                assert!(
                    e.abs() < tol,
                    "depth factor {df}, x = {}: error {e}",
                    OBS[k]
                );
            }
        }
        centre.push((df, errs[0]));
    }
    // Independence of the matching depth over 2-4 element sizes (at the strip).
    let e2 = centre.iter().find(|c| c.0 == 2.0).unwrap().1;
    let e4 = centre.iter().find(|c| c.0 == 4.0).unwrap().1;
    assert!((e2 - e4).abs() < 3e-3, "depth dependence {e2} vs {e4}");
}

#[test]
fn hertz_cylinder_on_the_block() {
    // Rigid cylinder R = 20 mm pressed by P = 500 N (per 1 mm thickness) onto the block:
    // b = sqrt(4 P' R / (pi E)) (plane stress, one elastic body), p0 = 2 P' / (pi b).
    let (r, p) = (20e-3, 500.0);
    let mat = material();
    let pl = p / mat.thickness;
    let b_hertz = (4.0 * pl * r / (std::f64::consts::PI * mat.youngs_modulus)).sqrt();
    let p0 = 2.0 * pl / (std::f64::consts::PI * b_hertz);
    let gap = |x: f64| r - (r * r - x * x).sqrt();

    // Coarse body with the near-field correction, 1 mm elements.
    let blk = block_mesh(20, 1.0);
    let f = factorize(&blk);
    let s = top(&blk);
    let h = s.locate(Vec2::default()).edge_length;
    let inf = BodyInfluence::compute(
        &f,
        vec![LoadedSurface::full(s.clone())],
        vec![],
        &InfluenceOptions::default(),
    )
    .unwrap();
    let solve = |n: usize, half: f64, depth: f64| {
        let w = 2.0 * half / n as f64;
        let xs: Vec<f64> = (0..n).map(|k| -half + w * (k as f64 + 0.5)).collect();
        let loads: Vec<StripLoad> = xs
            .iter()
            .map(|&x| StripLoad {
                surface: 0,
                point: s.locate(Vec2::new(x, 0.0)),
                width: w,
                direction: Vec2::new(0.0, 1.0),
            })
            .collect();
        let obs: Vec<Observation> = loads
            .iter()
            .map(|l| Observation {
                surface: 0,
                point: l.point,
                depth,
                direction: l.direction,
            })
            .collect();
        let c = inf.compliance(&obs, &loads).unwrap();
        let g0: Vec<f64> = xs.iter().map(|&x| gap(x)).collect();
        let sol = solve_contact(&c, &g0, &[vec![1.0; n]], &[p], 1e-12).unwrap();
        (xs, w, sol)
    };
    // Brute force: node-to-surface contact on the reference mesh graded to 4.5 um (about
    // 55 elements across the contact), compliance of the surface nodes by FE alone.
    let fine = block_mesh(90, 1.065);
    let ff = factorize(&fine);
    let fs = top(&fine);
    let cand: Vec<u32> = fs
        .nodes
        .iter()
        .copied()
        .filter(|&n| fine.mesh.nodes[n as usize].x.abs() < 1.6 * b_hertz)
        .collect();
    let pts: Vec<(u32, Vec2)> = cand.iter().map(|&n| (n, Vec2::new(0.0, 1.0))).collect();
    let cf = ff.compliance(&pts).unwrap();
    let g0: Vec<f64> = cand
        .iter()
        .map(|&n| gap(fine.mesh.nodes[n as usize].x))
        .collect();
    let direct = solve_contact(&cf, &g0, &[vec![1.0; cand.len()]], &[p], 1e-12).unwrap();
    let approach_direct = direct.rigid[0];
    println!(
        "direct contact on the fine mesh ({} candidate nodes): approach {:.5e} m",
        cand.len(),
        approach_direct
    );
    for (n, depth) in [(40, 2.0 * h), (80, 2.0 * h), (80, 3.0 * h)] {
        let (xs, w, sol) = solve(n, 1.5 * b_hertz, depth);
        let pres: Vec<f64> = sol.force.iter().map(|f| f / (w * mat.thickness)).collect();
        // Half-width from the second moment of the pressure: b^2 / 4 for Hertz's ellipse.
        let m0: f64 = sol.force.iter().sum();
        let m2: f64 = xs.iter().zip(&sol.force).map(|(x, f)| x * x * f).sum();
        let b_num = 2.0 * (m2 / m0).sqrt();
        let pmax = pres.iter().fold(0.0_f64, |a, &b| a.max(b));
        let rms = (xs
            .iter()
            .zip(&pres)
            .map(|(&x, &pp)| {
                let e = if x.abs() < b_hertz {
                    p0 * (1.0 - (x / b_hertz).powi(2)).sqrt()
                } else {
                    0.0
                };
                (pp - e).powi(2)
            })
            .sum::<f64>()
            / n as f64)
            .sqrt();
        println!(
            "{n} strips, depth {:.1} mm: b = {:.4} mm (Hertz {:.4}, {:+.2} %), p0 = {:.1} MPa (Hertz {:.1}, {:+.2} %), pressure rms error {:.2} % of p0, approach {:.5e} m",
            depth * 1e3,
            b_num * 1e3,
            b_hertz * 1e3,
            100.0 * (b_num / b_hertz - 1.0),
            pmax * 1e-6,
            p0 * 1e-6,
            100.0 * (pmax / p0 - 1.0),
            100.0 * rms / p0,
            sol.rigid[0]
        );
        println!(
            "    approach vs direct fine-mesh contact: {:+.3} %",
            100.0 * (sol.rigid[0] / approach_direct - 1.0)
        );
        assert!((sol.rigid[0] / approach_direct - 1.0).abs() < 1e-2);
        assert!((b_num / b_hertz - 1.0).abs() < 0.01);
        assert!((pmax / p0 - 1.0).abs() < 0.01);
        assert!(rms / p0 < 0.01);
    }
}

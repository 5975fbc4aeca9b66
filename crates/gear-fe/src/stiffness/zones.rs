//! Contact zones of one position: for each tooth pair near the mesh, the closest
//! approach of the exact tooth outlines at the rigid (conjugate) placement, its common
//! normal, and strips along the common tangent with their rigid gaps, lever arms and
//! places on the two FE bodies.
//!
//! Conventions (pair frame, driver centre at the origin): the zone normal `n` points out
//! of the driver into the driven tooth; a strip at tangential coordinate tau lies on
//! the line c + tau t + lambda n, which meets the driver at lambda_1 and the driven gear
//! at lambda_2, so its rigid gap is lambda_2 - lambda_1 and a driver rotation phi
//! (counter-clockwise) closes it by h phi with h = p_1 x n. The same unit force along n
//! loads the driven tooth and, reversed, the driver; the compliance of both bodies is
//! therefore "unit force along n, displacement along n" in each body's frame.

use crate::contact::{Observation, StripLoad};
use crate::fe_error::{FeError, FeResult};
use crate::geometry::profile::SegmentKind;
use crate::geometry::Vec2;

use super::body::GearBody;
use super::outline::Placed;

/// Smallest |cos| between a strip line and a surface normal for a valid intersection.
const MIN_COS: f64 = 0.15;

/// A body tooth in the pair frame.
#[derive(Debug, Clone, Copy)]
pub struct ToothPlacement {
    pub center: Vec2,
    /// Orientation of the gear frame (rad).
    pub gear_angle: f64,
    /// Gear-frame index of the tooth.
    pub tooth: u32,
    pub surface: usize,
}

impl ToothPlacement {
    fn placed<'a>(&self, body: &'a GearBody) -> Placed<'a> {
        Placed {
            outline: &body.outline,
            center: self.center,
            angle: self.gear_angle + self.tooth as f64 * body.spec.gear.angular_pitch(),
        }
    }
    /// Pair-frame point to the gear frame of the body (the FE mesh's frame).
    fn to_gear(self, p: Vec2) -> Vec2 {
        (p - self.center).rotated(-self.gear_angle)
    }
    fn dir_to_gear(&self, d: Vec2) -> Vec2 {
        d.rotated(-self.gear_angle)
    }
}

/// Which hub carries the torque and rotates; the other is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hub {
    Driver,
    Driven,
}

impl Hub {
    pub fn index(self) -> usize {
        match self {
            Self::Driver => 0,
            Self::Driven => 1,
        }
    }
}

/// Gap closure per unit counter-clockwise rotation of the loaded hub: (p1 - c1) x n for
/// the driver, -(p2 - c2) x n for the driven gear (its points move along +n, away).
fn lever(hub: Hub, teeth: &[ToothPlacement; 2], p1: Vec2, p2: Vec2, n: Vec2) -> f64 {
    match hub {
        Hub::Driver => (p1 - teeth[0].center).cross(n),
        Hub::Driven => -(p2 - teeth[1].center).cross(n),
    }
}

/// The potential contact of tooth pair `k` at one position.
#[derive(Debug, Clone)]
pub struct Zone {
    pub k: i64,
    pub teeth: [ToothPlacement; 2],
    pub center: Vec2,
    pub normal: Vec2,
    pub tangent: Vec2,
    /// Rigid gap and lever arm (of the loaded hub) at the closest approach.
    pub gap: f64,
    pub lever: f64,
    pub hub: Hub,
    /// True if the closest approach is at a tip corner (outside the involutes).
    pub corner: bool,
}

/// One strip of a zone with what both bodies need.
#[derive(Debug, Clone)]
pub struct Strip {
    pub zone: usize,
    pub tau: f64,
    pub width: f64,
    /// Point on the driver (pair frame).
    pub point: Vec2,
    pub gap: f64,
    pub lever: f64,
    pub loads: [StripLoad; 2],
    pub obs: [Observation; 2],
}

/// How deep the matching points lie.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Matching {
    /// Depth in local FE edge lengths along the surface.
    pub depth_factor: f64,
    /// Upper bound as a fraction of the local tooth thickness.
    pub thickness_factor: f64,
}

/// Signed distance-based closest approach of the two tooth outlines.
pub fn find_zone(
    k: i64,
    teeth: [ToothPlacement; 2],
    bodies: [&GearBody; 2],
    hub: Hub,
) -> Option<Zone> {
    let p1 = teeth[0].placed(bodies[0]);
    let p2 = teeth[1].placed(bodies[1]);
    let driven = &bodies[1].spec.gear;
    // Distance to the driven tooth's loaded side, negative inside the driven gear (the
    // sign from the exact material depth, robust at corners).
    let signed = |u1: f64| -> (f64, f64) {
        let a = p1.point(u1);
        let u2 = p2.project(a);
        let dist = (a - p2.point(u2)).norm();
        let inside = driven.material_depth(teeth[1].to_gear(a)) > 0.0;
        (if inside { -dist } else { dist }, u2)
    };
    let o = p1.outline;
    let n = 200;
    let mut best = (f64::INFINITY, 0.0);
    for i in 0..=n {
        let u = o.len() * i as f64 / n as f64;
        let (d, _) = signed(u);
        if d < best.0 {
            best = (d, u);
        }
    }
    if !best.0.is_finite() {
        return None;
    }
    // Golden-section refinement around the best sample.
    let du = o.len() / n as f64;
    let (mut a, mut b) = ((best.1 - du).max(0.0), (best.1 + du).min(o.len()));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut f1, mut f2) = (signed(x1).0, signed(x2).0);
    for _ in 0..60 {
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = signed(x1).0;
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = signed(x2).0;
        }
    }
    let u1 = 0.5 * (a + b);
    let (gap, u2) = signed(u1);
    let (a_pt, b_pt) = (p1.point(u1), p2.point(u2));
    let k1 = o.kind(u1);
    let k2 = p2.outline.kind(u2);
    let at_corner = |k: SegmentKind| matches!(k, SegmentKind::TipRound | SegmentKind::TipArc);
    // The normal of the flatter side: the driven flank's under a driver tip corner,
    // the driver flank's otherwise.
    let normal = if at_corner(k1) {
        -p2.normal(u2)
    } else {
        p1.normal(u1)
    };
    let center = (a_pt + b_pt) * 0.5;
    let zone = Zone {
        k,
        teeth,
        center,
        normal,
        tangent: normal.perp(),
        gap,
        lever: lever(hub, &teeth, a_pt, b_pt, normal),
        hub,
        corner: at_corner(k1) || at_corner(k2),
    };
    // Teeth that do not face each other (closest approach at the end of an outline,
    // where the common normal misses a surface) cannot be in contact.
    let ends = |u: f64, len: f64| u < 1e-9 || u > len - 1e-9;
    if std::env::var_os("OXGEAR_CONTACT_DEBUG").is_some() {
        eprintln!(
            "find_zone k={k}: u1 {u1:.6} ({:?}) u2 {u2:.6} ({:?}) gap {gap:.4e} line {:?}",
            k1,
            k2,
            line_points(&zone, bodies, 0.0).map(|p| p.2)
        );
    }
    if ends(u1, o.len()) || ends(u2, p2.outline.len()) {
        return None;
    }
    let (_, _, g) = line_points(&zone, bodies, 0.0)?;
    Some(Zone { gap: g, ..zone })
}

/// Points of the strip line at `tau` on both outlines: (p1, p2, gap).
pub fn line_points(z: &Zone, bodies: [&GearBody; 2], tau: f64) -> Option<(Vec2, Vec2, f64)> {
    let origin = z.center + z.tangent * tau;
    let (_, l1) = z.teeth[0]
        .placed(bodies[0])
        .intersect(origin, z.normal, MIN_COS)?;
    let (_, l2) = z.teeth[1]
        .placed(bodies[1])
        .intersect(origin, z.normal, MIN_COS)?;
    Some((origin + z.normal * l1, origin + z.normal * l2, l2 - l1))
}

/// The strip line at `tau` if it meets both outlines on the parts of the FE surfaces
/// that carry unit loads.
pub fn usable_points(z: &Zone, bodies: [&GearBody; 2], tau: f64) -> Option<(Vec2, Vec2, f64)> {
    let (p1, p2, g) = line_points(z, bodies, tau)?;
    for (b, p) in [(0, p1), (1, p2)] {
        let tp = &z.teeth[b];
        let inf = &bodies[b].influence;
        if !inf.is_loaded(tp.surface, &inf.surface(tp.surface).locate(tp.to_gear(p))) {
            return None;
        }
    }
    Some((p1, p2, g))
}

/// The range of tau around the closest approach where the rigid gap exceeds its
/// minimum by at most `g_lim` (and the strip lines meet both outlines).
pub fn zone_extent(z: &Zone, bodies: [&GearBody; 2], g_lim: f64, max_half: f64) -> (f64, f64) {
    let g_ref = line_points(z, bodies, 0.0).map(|p| p.2).unwrap_or(z.gap);
    let ok = |tau: f64| match line_points(z, bodies, tau) {
        Some((_, _, g)) => g - g_ref <= g_lim,
        None => false,
    };
    let side = |s: f64| -> f64 {
        let mut good = 0.0;
        let mut step = 1e-3 * max_half;
        let mut bad = f64::NAN;
        while step <= max_half {
            if ok(s * step) {
                good = step;
                step *= 2.0;
            } else {
                bad = step;
                break;
            }
        }
        if bad.is_nan() {
            if ok(s * max_half) {
                return max_half;
            }
            bad = max_half;
        }
        let (mut lo, mut hi) = (good, bad);
        for _ in 0..30 {
            let m = 0.5 * (lo + hi);
            if ok(s * m) {
                lo = m;
            } else {
                hi = m;
            }
        }
        lo
    };
    (-side(-1.0), side(1.0))
}

fn local_thickness(body: &GearBody, p_gear: Vec2) -> f64 {
    let g = &body.spec.gear;
    let (lo, hi) = if g.internal() {
        (g.tip_radius, g.form_radius)
    } else {
        (g.form_radius, g.tip_radius)
    };
    let r = p_gear.norm().clamp(lo, hi);
    match g.profile.angle_at_radius(r) {
        Some(half) if half > 0.0 => 2.0 * r * half.sin(),
        _ => 0.1 * g.spec.module,
    }
}

/// `n` uniform strips over [tau_lo, tau_hi] of zone `zi`. With `strict`, a strip line
/// that misses an outline is an error; otherwise that strip is left out (check points).
#[allow(clippy::too_many_arguments)]
pub fn make_strips(
    zi: usize,
    z: &Zone,
    bodies: [&GearBody; 2],
    tau_lo: f64,
    tau_hi: f64,
    n: usize,
    matching: Matching,
    strict: bool,
) -> FeResult<Vec<Strip>> {
    let w = (tau_hi - tau_lo) / n as f64;
    if w.is_nan() || w <= 0.0 {
        return Err(FeError::Contact(format!(
            "tooth pair {}: empty strip range [{tau_lo:e}, {tau_hi:e}] m",
            z.k
        )));
    }
    let at = |tau: f64| {
        usable_points(z, bodies, tau).ok_or_else(|| {
            FeError::Contact(format!(
                "tooth pair {}: the strip line at {:.4} mm from the closest approach misses a \
                 tooth outline; the contact zone reaches the end of the modelled flank",
                z.k,
                tau * 1e3
            ))
        })
    };
    let edges: Vec<FeResult<(Vec2, Vec2, f64)>> =
        (0..=n).map(|e| at(tau_lo + w * e as f64)).collect();
    let mut out = Vec::with_capacity(n);
    for j in 0..n {
        let tau = tau_lo + w * (j as f64 + 0.5);
        let found = (|| Ok::<_, FeError>((at(tau)?, edges[j].clone()?, edges[j + 1].clone()?)))();
        let ((p1, p2, gap), edge0, edge1) = match found {
            Ok(v) => v,
            Err(e) if strict => return Err(e),
            Err(_) => continue,
        };
        let mut loads = Vec::with_capacity(2);
        let mut obs = Vec::with_capacity(2);
        for (b, body) in bodies.iter().enumerate() {
            let tp = &z.teeth[b];
            let surf = body.influence.surface(tp.surface);
            let pt = if b == 0 { p1 } else { p2 };
            let (e0, e1) = if b == 0 {
                (edge0.0, edge1.0)
            } else {
                (edge0.1, edge1.1)
            };
            let sp = surf.locate(tp.to_gear(pt));
            let s0 = surf.locate(tp.to_gear(e0)).sigma;
            let s1 = surf.locate(tp.to_gear(e1)).sigma;
            let dir = tp.dir_to_gear(z.normal);
            let depth = (matching.depth_factor * sp.edge_length)
                .min(matching.thickness_factor * local_thickness(body, sp.position));
            loads.push(StripLoad {
                surface: tp.surface,
                point: sp,
                width: (s1 - s0).abs().max(1e-3 * w),
                direction: dir,
            });
            obs.push(Observation {
                surface: tp.surface,
                point: sp,
                depth,
                direction: dir,
            });
        }
        out.push(Strip {
            zone: zi,
            tau,
            width: w,
            point: p1,
            gap,
            lever: lever(z.hub, &z.teeth, p1, p2, z.normal),
            loads: [loads[0], loads[1]],
            obs: [obs[0], obs[1]],
        });
    }
    Ok(out)
}

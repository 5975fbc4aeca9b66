//! One position: candidate zones -> coarse strips -> contact problem -> strips refined
//! on the loaded patch of each zone -> contact problem again, until every loaded patch
//! lies inside its strips; then a penetration check over the whole candidate range of
//! every tooth pair (a pair left out, or a patch wider than its strips, is added and the
//! problem solved again). Never a silent wrong result: a position that does not settle
//! is an error naming the position and what to change.

use faer::Mat;

use crate::contact::{solve_contact, StripLoad};
use crate::fe_error::{FeError, FeResult};
use crate::geometry::Vec2;

use super::body::GearBody;
use super::zones::{line_points, make_strips, usable_points, zone_extent, Matching, Strip, Zone};

/// Discretisation of the contact problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripSettings {
    /// Strips per zone over the whole candidate range (first pass and guards).
    pub coarse: usize,
    /// Strips per loaded patch (with its margins) in the refined passes.
    pub fine: usize,
    pub matching: Matching,
    /// Relative tolerance of the load balance of the contact problem.
    pub tolerance: f64,
}

impl Default for StripSettings {
    fn default() -> Self {
        // The stiffness changes by < 1e-4 from (12, 16) to (48, 64) strips
        // (docs/validation.md): the fine strips resolve the patch with 12-25 strips.
        Self {
            coarse: 16,
            fine: 24,
            matching: Matching {
                depth_factor: 2.5,
                thickness_factor: 0.3,
            },
            tolerance: 1e-11,
        }
    }
}

/// The contact of one tooth pair at one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZoneResult {
    pub k: i64,
    /// Normal force (N).
    pub force: f64,
    /// Force-weighted contact point on the driver (pair frame, m).
    pub point: Vec2,
    /// Largest strip pressure (Pa) over the narrower face width.
    pub max_pressure: f64,
    /// Width of the loaded patch along the common tangent (m).
    pub width: f64,
    /// Line-of-action-free description: true if the contact is on a tip corner.
    pub corner: bool,
}

/// The solution at one position.
#[derive(Debug, Clone, PartialEq)]
pub struct PositionResult {
    /// Driver rotation from the rigid placement (rad).
    pub rotation: f64,
    /// Rigid rotation that closes the gap of the first pair (rad; 0 for perfect
    /// involutes at their placement, the backlash share otherwise).
    pub closing: f64,
    pub zones: Vec<ZoneResult>,
    /// Smallest crack-face opening per body (m; NaN without a crack).
    pub crack_min_opening: [f64; 2],
    pub strips: usize,
    pub rounds: usize,
}

fn compliance(bodies: [&GearBody; 2], obs: &[Strip], loads: &[Strip]) -> FeResult<Mat<f64>> {
    let mut c = Mat::<f64>::zeros(obs.len(), loads.len());
    for (b, body) in bodies.iter().enumerate() {
        let o: Vec<_> = obs.iter().map(|s| s.obs[b]).collect();
        let l: Vec<_> = loads.iter().map(|s| s.loads[b]).collect();
        let cb = body.influence.compliance(&o, &l)?;
        c += &cb;
    }
    Ok(c)
}

/// The strip grid of one contact zone, refined adaptively on its loaded patch.
pub(crate) struct Grid {
    pub lo: f64,
    pub hi: f64,
    pub n: usize,
    pub coarse: bool,
    /// Refinements made only to tighten a grid much wider than its patch: capped, so
    /// that a patch whose extent flips by a strip between grids cannot cycle.
    pub shrinks: u32,
    /// The zone's whole candidate range, covered by its coarse grid.
    pub range: (f64, f64),
}

impl Grid {
    /// The coarse guard grid over a zone's whole candidate range.
    pub fn coarse(range: (f64, f64), settings: &StripSettings, shrinks: u32) -> Self {
        Self {
            lo: range.0,
            hi: range.1,
            n: settings.coarse,
            coarse: true,
            shrinks,
            range,
        }
    }
}

/// Regrids every zone on its loaded patch after a contact solution: a zone that lost
/// its load goes back to the coarse guard strips; a loaded one gets `settings.fine`
/// strips over its patch (with a margin), extended past an end of its grid when the
/// patch reaches it and `extends(zone, tau)` says a strip can exist there. `span[zi]`
/// are the zone's strips in `strips`, `loaded(k)` whether strip k carries load, and
/// `fine_w_min` the narrowest fine strip. Returns whether any grid changed.
pub(crate) fn regrid(
    grids: &mut [Grid],
    span: &[std::ops::Range<usize>],
    strips: &[Strip],
    loaded: impl Fn(usize) -> bool,
    extends: impl Fn(usize, f64) -> bool,
    settings: &StripSettings,
    fine_w_min: f64,
) -> bool {
    let mut changed = false;
    for (zi, r) in span.iter().enumerate() {
        if r.is_empty() {
            continue;
        }
        let idx: Vec<usize> = r.clone().filter(|&k| loaded(k)).collect();
        let g = &grids[zi];
        let w = (g.hi - g.lo) / g.n as f64;
        let (Some(&a), Some(&b)) = (idx.first(), idx.last()) else {
            if !g.coarse {
                grids[zi] = Grid::coarse(g.range, settings, g.shrinks);
                changed = true;
            }
            continue;
        };
        let (ta, tb) = (strips[a].tau - 0.5 * w, strips[b].tau + 0.5 * w);
        let patch = tb - ta;
        // A patch that reaches the last strip of its grid grows only where a strip
        // beyond it can exist.
        let at_lo = a == r.start && extends(zi, strips[a].tau - w);
        let at_hi = b == r.end - 1 && extends(zi, strips[b].tau + w);
        let margin = (0.2 * patch).max(0.5 * w);
        let mut lo = ta - margin;
        let mut hi = tb + margin;
        if at_lo {
            lo = g.lo - patch.max(2.0 * w);
        }
        if at_hi {
            hi = g.hi + patch.max(2.0 * w);
        }
        let shrink = !g.coarse && !at_lo && !at_hi && patch < 0.45 * (g.hi - g.lo);
        let refine = g.coarse || at_lo || at_hi || (shrink && g.shrinks < 2);
        if refine && hi > lo {
            let fine_min = settings.fine as f64 * fine_w_min;
            if hi - lo < fine_min {
                let c = 0.5 * (lo + hi);
                lo = c - 0.5 * fine_min;
                hi = c + 0.5 * fine_min;
            }
            grids[zi] = Grid {
                lo,
                hi,
                n: settings.fine,
                coarse: false,
                shrinks: g.shrinks + u32::from(shrink),
                range: g.range,
            };
            changed = true;
        }
    }
    changed
}

/// Solves one position. `zones` are the candidate tooth pairs (with valid closest
/// approaches), `g_lim` an upper estimate of how far the loaded teeth approach (m).
pub fn solve_position(
    bodies: [&GearBody; 2],
    zones: &[Zone],
    torque: f64,
    g_lim: f64,
    settings: &StripSettings,
    where_: &str,
) -> FeResult<PositionResult> {
    let closing = zones
        .iter()
        .filter(|z| z.lever > 0.0)
        .map(|z| z.gap / z.lever)
        .fold(f64::INFINITY, f64::min);
    if !closing.is_finite() {
        return Err(FeError::Contact(format!(
            "{where_}: no tooth pair can carry the torque (no candidate contact with a positive \
             lever arm); the pair does not mesh here"
        )));
    }
    let m = bodies[0].spec.gear.spec.module;
    let max_half = 0.6 * m;
    // Pairs further apart than a few approach estimates cannot touch (the penetration
    // check below covers the pairs within reach of the estimate). The floor: the
    // closest approach of a pair just past the start of contact at a rounded driven tip
    // can come out a few micrometres high (its strips, intersected with the exact
    // outlines, find the touching point), which at vanishing loads would otherwise drop
    // a touching pair unchecked.
    let reach = (4.0 * g_lim).max(5e-4 * m);
    let zones: Vec<Zone> = zones
        .iter()
        .filter(|z| z.gap - z.lever * closing < reach)
        .cloned()
        .collect();
    // Candidate range of every zone: where its rigid gap, less the closing rotation,
    // stays below the approach estimate.
    let offset: Vec<f64> = zones.iter().map(|z| z.gap - z.lever * closing).collect();
    let ranges: Vec<(f64, f64)> = zones
        .iter()
        .zip(&offset)
        .map(|(z, &o)| zone_extent(z, bodies, (g_lim - o).max(0.25 * g_lim), max_half))
        .collect();
    let mut active: Vec<bool> = offset.iter().map(|&o| o < g_lim).collect();
    if std::env::var_os("OXGEAR_CONTACT_DEBUG").is_some() {
        for (zi, z) in zones.iter().enumerate() {
            eprintln!(
                "{where_}: zone k={} gap {:.3e} lever {:.4e} offset {:.3e} g_lim {:.3e} range [{:.4e}, {:.4e}] corner {} active {}",
                z.k, z.gap, z.lever, offset[zi], g_lim, ranges[zi].0, ranges[zi].1, z.corner, active[zi]
            );
        }
    }
    let mut grids: Vec<Grid> = ranges
        .iter()
        .map(|&range| Grid::coarse(range, settings, 0))
        .collect();
    let fine_w_min = 1e-6 * m;
    for round in 1..=12 {
        // Strips of the active zones.
        let mut strips: Vec<Strip> = Vec::new();
        let mut span = Vec::with_capacity(zones.len());
        for (zi, z) in zones.iter().enumerate() {
            let start = strips.len();
            if active[zi] {
                let g = &grids[zi];
                strips.extend(make_strips(
                    zi,
                    z,
                    bodies,
                    g.lo,
                    g.hi,
                    g.n,
                    settings.matching,
                    false,
                )?);
            }
            span.push(start..strips.len());
        }
        let c = compliance(bodies, &strips, &strips)?;
        let g0: Vec<f64> = strips.iter().map(|s| s.gap).collect();
        let h = vec![strips.iter().map(|s| s.lever).collect::<Vec<f64>>()];
        let sol = solve_contact(&c, &g0, &h, &[torque], settings.tolerance).map_err(|e| {
            FeError::Contact(format!(
                "{where_}: {e} ({} strips); try a different accuracy or check the pair's geometry",
                strips.len()
            ))
        })?;
        let total: f64 = sol.force.iter().sum();
        let loaded = |k: usize| sol.force[k] > 1e-9 * total;

        // Regrid every loaded zone on its patch; extend where the patch reaches an end.
        let changed = regrid(
            &mut grids,
            &span,
            &strips,
            loaded,
            |zi, tau| usable_points(&zones[zi], bodies, tau).is_some(),
            settings,
            fine_w_min,
        );
        if changed {
            continue;
        }

        // Penetration check over the candidate range of every zone (active or not),
        // outside the strips that already carry the contact conditions.
        let mut checks: Vec<Strip> = Vec::new();
        for (zi, z) in zones.iter().enumerate() {
            let (lo, hi) = ranges[zi];
            for s in make_strips(
                zi,
                z,
                bodies,
                lo,
                hi,
                settings.coarse,
                settings.matching,
                false,
            )? {
                let g = &grids[zi];
                if !active[zi] || s.tau < g.lo || s.tau > g.hi {
                    checks.push(s);
                }
            }
        }
        let phi = sol.rigid[0];
        let approach = (phi - closing) * bodies[0].spec.gear.base_radius;
        let mut violated = false;
        if !checks.is_empty() {
            let cc = compliance(bodies, &checks, &strips)?;
            for (i, s) in checks.iter().enumerate() {
                let mut g = s.gap - s.lever * phi;
                for (j, f) in sol.force.iter().enumerate() {
                    g += cc[(i, j)] * f;
                }
                if g < -1e-4 * approach.abs() {
                    violated = true;
                    let zi = s.zone;
                    if !active[zi] {
                        active[zi] = true;
                    } else {
                        let gr = &mut grids[zi];
                        gr.lo = gr.lo.min(s.tau);
                        gr.hi = gr.hi.max(s.tau);
                    }
                }
            }
        }
        if violated {
            continue;
        }

        // Converged: the results of this round.
        let t_min = bodies[0]
            .spec
            .gear
            .spec
            .face_width
            .min(bodies[1].spec.gear.spec.face_width);
        let mut zres = Vec::new();
        for (zi, r) in span.iter().enumerate() {
            let f: f64 = r.clone().map(|k| sol.force[k]).sum();
            if r.is_empty() || f <= 1e-9 * total {
                continue;
            }
            let point = r
                .clone()
                .fold(Vec2::default(), |p, k| p + strips[k].point * sol.force[k])
                * (1.0 / f);
            let max_pressure = r
                .clone()
                .map(|k| sol.force[k] / (strips[k].width * t_min))
                .fold(0.0, f64::max);
            let idx: Vec<usize> = r.clone().filter(|&k| loaded(k)).collect();
            let width =
                strips[*idx.last().unwrap()].tau - strips[idx[0]].tau + strips[idx[0]].width;
            zres.push(ZoneResult {
                k: zones[zi].k,
                force: f,
                point,
                max_pressure,
                width,
                corner: zones[zi].corner,
            });
        }
        let mut crack_min_opening = [f64::NAN; 2];
        for (b, body) in bodies.iter().enumerate() {
            let loads: Vec<StripLoad> = strips.iter().map(|s| s.loads[b]).collect();
            // The strip loads are unit forces along n on both bodies (the compliance is
            // the same either way); the driver is really pushed along -n.
            let sign = if b == 0 { -1.0 } else { 1.0 };
            let forces: Vec<f64> = sol.force.iter().map(|f| sign * f).collect();
            if let Some(op) = body.crack_openings(&loads, &forces)? {
                crack_min_opening[b] = op.iter().copied().fold(f64::INFINITY, f64::min);
            }
        }
        return Ok(PositionResult {
            rotation: phi,
            closing,
            zones: zres,
            crack_min_opening,
            strips: strips.len(),
            rounds: round,
        });
    }
    Err(FeError::Contact(format!(
        "{where_}: the contact patches did not settle within 12 regridding rounds; try another \
         accuracy level"
    )))
}

/// The rigid gap at `tau` of zone `z` (for diagnostics and tests).
pub fn rigid_gap(z: &Zone, bodies: [&GearBody; 2], tau: f64) -> Option<f64> {
    line_points(z, bodies, tau).map(|p| p.2)
}

//! The mapped, structured Q8 mesh of a whole gear body from its exact outline.
//!
//! Per tooth (built in the tooth's own frame, centre line on +y, then rotated):
//!
//! ```text
//!            tip (top, n_a cells)
//!         +-------------------+
//!   left  |   tooth block     |  right flank: from the 30-degree fillet point F
//!   flank |   n_a x n_h       |  to the middle of the tip round (n_h cells)
//!        F_L-----------------F_R      <- root split line (a V through the tip of a crack)
//!   S_L--/ transition block   \--S_R  <- root arcs + lower fillets (n_r cells each)
//!    |    (2 n_r + n_a) x n_v   |     <- sector edges in the middle of the spaces
//!    +--------------------------+     <- band circle r_band
//! ```
//!
//! Below the teeth one polar band (all teeth together, n_b graded layers) runs down to
//! the bore (external gears) or out to the rim outer circle (internal gears), with
//! optional pin holes cut out of it and meshed by an O-grid. Teeth given full detail
//! use the refinement level; the other teeth are meshed coarsely but exactly on their
//! outline, so the whole body is always modelled. Sector edges and the band are shared,
//! so the mesh is conforming everywhere.

use std::f64::consts::PI;

use super::builder::{graded, quarter_point_rosette, split_seam, Grading, Grid, MeshBuilder, Path};
use super::crack::{CrackSeam, CrackSpec, Flank, CRACK_START_TANGENT_DEG};
use super::quality::{validate_elements, MeshQuality};
use super::{ElementTag, Mesh, Region};
use crate::fe_error::{invalid, FeError, FeResult};
use crate::geometry::profile::{Segment, SegmentKind};
use crate::geometry::{Gear, Vec2};

/// Which teeth get the full refinement.
#[derive(Debug, Clone, PartialEq)]
pub enum ToothDetail {
    All,
    /// Teeth `center - half_width ..= center + half_width` (modulo z).
    Window {
        center: u32,
        half_width: u32,
    },
    List(Vec<u32>),
}

impl ToothDetail {
    /// The default: five teeth around tooth 0.
    pub fn default_window() -> Self {
        Self::Window {
            center: 0,
            half_width: 2,
        }
    }

    fn mask(&self, z: u32) -> FeResult<Vec<bool>> {
        let mut m = vec![false; z as usize];
        match self {
            Self::All => m.fill(true),
            Self::Window { center, half_width } => {
                if *center >= z {
                    return Err(invalid(
                        "detail.center",
                        *center as f64,
                        format!("must be a tooth index in [0, {}]", z - 1),
                    ));
                }
                let h = (*half_width).min(z / 2) as i64;
                for d in -h..=h {
                    m[(*center as i64 + d).rem_euclid(z as i64) as usize] = true;
                }
            }
            Self::List(v) => {
                for &t in v {
                    if t >= z {
                        return Err(invalid(
                            "detail.teeth",
                            t as f64,
                            format!("must be tooth indices in [0, {}]", z - 1),
                        ));
                    }
                    m[t as usize] = true;
                }
            }
        }
        Ok(m)
    }
}

/// Pin holes through the rim of an internal gear (thesis Chapter 5: holes of diameter
/// about 10 mm on the rim mid-circle, each tied to a pilot node).
#[derive(Debug, Clone, PartialEq)]
pub struct PinHoles {
    /// Angular positions (rad, counter-clockwise from the centre line of tooth 0).
    pub angles: Vec<f64>,
    pub hole_radius: f64,
    /// Radius of the pin circle; `None`: the rim mid-circle (root + outer) / 2.
    pub circle_radius: Option<f64>,
}

impl PinHoles {
    /// `n` equally spaced pins, the first on tooth 0's centre line.
    pub fn equally_spaced(n: usize, hole_radius: f64) -> Self {
        Self {
            angles: (0..n).map(|k| 2.0 * PI * k as f64 / n as f64).collect(),
            hole_radius,
            circle_radius: None,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct GearMeshOptions {
    /// Refinement level, 1 (coarse) ..= 8: divisions grow linearly with it.
    pub level: u32,
    pub detail: ToothDetail,
    pub crack: Option<CrackSpec>,
    /// Quarter-point T6 rosette at the crack tip.
    pub quarter_point: bool,
    pub pins: Option<PinHoles>,
    /// Radial depth of the transition band below the root circle; `None`: automatic
    /// (0.8 m, reduced to fit pin holes, deepened for a crack).
    pub transition_depth: Option<f64>,
}

impl Default for GearMeshOptions {
    fn default() -> Self {
        Self {
            level: 3,
            detail: ToothDetail::default_window(),
            crack: None,
            quarter_point: false,
            pins: None,
            transition_depth: None,
        }
    }
}

pub const MAX_LEVEL: u32 = 8;

/// Ordered nodes of one flank from the root split point to the tip corner, with
/// outward unit normals (gear frame).
#[derive(Debug, Clone, PartialEq)]
pub struct FlankSurface {
    pub tooth: u32,
    pub flank: Flank,
    pub nodes: Vec<u32>,
    pub normals: Vec<Vec2>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PinHole {
    pub center: Vec2,
    pub radius: f64,
    /// Nodes on the hole's circle.
    pub nodes: Vec<u32>,
}

/// A meshed gear body and the node sets the boundary conditions and contact need.
#[derive(Debug, Clone)]
pub struct GearMesh {
    pub mesh: Mesh,
    pub teeth: u32,
    pub internal: bool,
    pub level: u32,
    pub detailed: Vec<bool>,
    /// Bore nodes (external gear) or rim outer-circle nodes (internal gear).
    pub support_nodes: Vec<u32>,
    /// Radius of the support circle (bore or rim outer circle).
    pub support_radius: f64,
    pub pins: Vec<PinHole>,
    /// Two per tooth: index 2k is tooth k's left flank, 2k + 1 its right flank.
    pub flanks: Vec<FlankSurface>,
    /// Per tooth, the nodes of the tip (top row of the tooth block) from the left tip
    /// corner (the last node of the left flank) to the right one.
    pub tips: Vec<Vec<u32>>,
    pub crack: Option<CrackSeam>,
    pub band_radius: f64,
}

impl GearMesh {
    pub fn flank(&self, tooth: u32, flank: Flank) -> &FlankSurface {
        let k = 2 * tooth as usize + usize::from(flank == Flank::Right);
        &self.flanks[k]
    }
    pub fn quality(&self) -> MeshQuality {
        MeshQuality::of(&self.mesh)
    }
}

/// Divisions of one tooth sector.
#[derive(Debug, Clone, Copy)]
struct Divisions {
    across: usize, // n_a
    height: usize, // n_h
    root: usize,   // n_r
}

fn divisions(level: u32, detailed: bool) -> Divisions {
    let l = level as usize;
    if detailed {
        Divisions {
            across: 2 + 2 * l,
            height: 4 + 4 * l,
            root: 1 + l,
        }
    } else {
        // Coarse teeth still refine slowly with the level, so that their root elements
        // stay commensurate with the transition layers (which all teeth share).
        let c = l / 3;
        Divisions {
            across: 2 + 2 * c,
            height: 3 + 3 * c,
            root: 1 + c,
        }
    }
}

/// Pieces of the right half profile of tooth 0 in the tooth frame.
struct HalfTooth<'g> {
    fillet: &'g Segment,
    t_split: f64,
    root_arc: Option<&'g Segment>,
    involute: &'g Segment,
    tip_round: Option<&'g Segment>,
    tip_arc: &'g Segment,
}

impl<'g> HalfTooth<'g> {
    fn new(gear: &'g Gear) -> FeResult<Self> {
        let seg = |k| gear.profile.segment(k);
        let fillet = seg(SegmentKind::Fillet).ok_or_else(|| {
            FeError::Mesh("the gear has no root fillet; the mesher needs one".into())
        })?;
        let involute = seg(SegmentKind::Involute).expect("every profile has an involute");
        let tip_arc = seg(SegmentKind::TipArc).expect("every profile has a tip arc");
        // The root split line starts at the crack start point (30-degree tangent).
        let t_split = gear.fillet_tangent_param(CRACK_START_TANGENT_DEG.to_radians())?;
        Ok(Self {
            fillet,
            t_split,
            root_arc: seg(SegmentKind::RootArc),
            involute,
            tip_round: seg(SegmentKind::TipRound),
            tip_arc,
        })
    }

    fn split_point(&self) -> Vec2 {
        self.fillet.point(self.t_split)
    }

    /// Right flank from the split point up to the tip corner.
    fn flank_path(&self, mirror: bool) -> Path<'g> {
        let (f, ts) = (self.fillet, self.t_split);
        let inv = self.involute;
        let m = move |p: Vec2| if mirror { p.mirror_x() } else { p };
        let mut pieces: Vec<Box<dyn Fn(f64) -> Vec2 + 'g>> = vec![
            Box::new(move |t| m(f.point(ts + (1.0 - ts) * t))),
            Box::new(move |t| m(inv.point(t))),
        ];
        if let Some(r) = self.tip_round {
            pieces.push(Box::new(move |t| m(r.point(0.5 * t))));
        }
        Path::new(pieces)
    }

    /// Tip from the left corner to the right corner.
    fn tip_path(&self) -> Path<'g> {
        let arc = self.tip_arc;
        let mut pieces: Vec<Box<dyn Fn(f64) -> Vec2 + 'g>> = Vec::new();
        if let Some(r) = self.tip_round {
            pieces.push(Box::new(move |t| r.point(0.5 + 0.5 * t).mirror_x()));
        }
        pieces.push(Box::new(move |t| arc.point(t).mirror_x()));
        pieces.push(Box::new(move |t| arc.point(1.0 - t)));
        if let Some(r) = self.tip_round {
            pieces.push(Box::new(move |t| r.point(1.0 - 0.5 * t)));
        }
        Path::new(pieces)
    }

    /// From the split point down the fillet and along the root arc to the sector edge.
    fn root_path(&self, mirror: bool) -> Path<'g> {
        let (f, ts) = (self.fillet, self.t_split);
        let m = move |p: Vec2| if mirror { p.mirror_x() } else { p };
        let mut pieces: Vec<Box<dyn Fn(f64) -> Vec2 + 'g>> =
            vec![Box::new(move |t| m(f.point(ts * (1.0 - t))))];
        if let Some(a) = self.root_arc {
            pieces.push(Box::new(move |t| m(a.point(1.0 - t))));
        }
        Path::new(pieces)
    }
}

fn reversed(mut v: Vec<Vec2>) -> Vec<Vec2> {
    v.reverse();
    v
}

/// Concatenates point lists sharing end points.
fn chain(parts: &[&[Vec2]]) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = parts[0].to_vec();
    for p in &parts[1..] {
        out.extend_from_slice(&p[1..]);
    }
    out
}

/// Angle from the centre line (towards +x) of a tooth-frame point.
fn psi(p: Vec2) -> f64 {
    p.x.atan2(p.y)
}

/// The per-tooth blocks, in the tooth frame, before rotation.
struct ToothBlocks {
    tooth: Grid,
    transition: Grid,
    /// Index along the tooth bottom of the crack tip (double resolution), if cracked.
    crack_tip_index: Option<usize>,
    crack_flank: Flank,
}

impl GearMesh {
    pub fn build(gear: &Gear, opts: &GearMeshOptions) -> FeResult<Self> {
        if !(1..=MAX_LEVEL).contains(&opts.level) {
            return Err(invalid(
                "level",
                opts.level as f64,
                format!("must be an integer in [1, {MAX_LEVEL}]"),
            ));
        }
        let z = gear.teeth();
        let internal = gear.internal();
        let m = gear.spec.module;
        let mut detailed = opts.detail.mask(z)?;
        let half = HalfTooth::new(gear)?;
        let f_right = half.split_point();
        let rf = gear.root_radius;
        let rbody = gear.body_radius;
        // +1: radii grow from the root towards the body (internal), -1 shrink.
        let outward = if internal { 1.0 } else { -1.0 };

        let crack = match opts.crack {
            Some(c) => {
                c.validate(gear)?;
                detailed[c.tooth as usize] = true;
                Some((c, c.start_and_direction(gear)?))
            }
            None => None,
        };

        // Transition band depth below the root circle.
        let pin_circle = opts
            .pins
            .as_ref()
            .map(|p| p.circle_radius.unwrap_or(0.5 * (rf + rbody)));
        let body_span = (rbody - rf).abs();
        let mut depth = match opts.transition_depth {
            // A depth given by the caller is used as is, or refused.
            Some(d) if d.is_finite() && d > 0.0 && d < 0.9 * body_span => d,
            Some(d) => {
                return Err(invalid(
                    "transition_depth",
                    d,
                    format!(
                        "must lie in (0, {:.4e}) m (0.9 x the rim/body depth)",
                        0.9 * body_span
                    ),
                ))
            }
            None => (0.8 * m).min(0.45 * body_span),
        };
        if let (Some(p), Some(rc)) = (&opts.pins, pin_circle) {
            if !(p.hole_radius.is_finite() && p.hole_radius > 0.0) {
                return Err(invalid("pins.hole_radius", p.hole_radius, "must be > 0"));
            }
            if !internal {
                return Err(FeError::Mesh(
                    "pin holes are only meshed in internal (ring) gears".into(),
                ));
            }
            let room = (rc - rf) - 1.3 * p.hole_radius;
            if opts.transition_depth.is_none() {
                depth = depth.min(0.8 * room);
            }
            if depth >= room || rc + 1.3 * p.hole_radius >= rbody {
                return Err(FeError::Mesh(format!(
                    "pin holes of radius {:.4e} m (pin_radius) on the circle r = {rc:.4e} m \
                     (pin_circle_radius) do not fit in the rim between the root circle {rf:.4e} m \
                     and the outer circle {rbody:.4e} m",
                    p.hole_radius
                )));
            }
        }
        if let Some((c, (start, dir))) = &crack {
            let tip = *start + *dir * c.length;
            // How far the tip reaches past the root circle into the body.
            let reach = outward * (tip.norm() - rf);
            if opts.transition_depth.is_none() && reach > 0.5 * depth {
                depth = (reach + 0.4 * m).min(0.6 * body_span);
            }
        }
        if depth.is_nan() || depth <= 0.0 {
            return Err(invalid("transition_depth", depth, "must be > 0"));
        }
        let r_band = rf + outward * depth;
        let n_v = 1 + opts.level as usize;

        // Per-tooth blocks for the two kinds of teeth (healthy ones are identical up to
        // a rotation, so they are built once).
        let healthy_fine = tooth_blocks(
            &half,
            f_right,
            r_band,
            n_v,
            divisions(opts.level, true),
            None,
            gear,
        )?;
        let healthy_coarse = tooth_blocks(
            &half,
            f_right,
            r_band,
            n_v,
            divisions(opts.level, false),
            None,
            gear,
        )?;
        let cracked = match &crack {
            Some((c, sd)) => Some(tooth_blocks(
                &half,
                f_right,
                r_band,
                n_v,
                divisions(opts.level, true),
                Some((c, *sd)),
                gear,
            )?),
            None => None,
        };

        let pitch = gear.angular_pitch();
        let mut b = MeshBuilder::new(1e-7 * m);
        let mut tooth_ids = Vec::with_capacity(z as usize);
        let mut band_angles: Vec<f64> = Vec::new();
        let mut crack_info = None;
        for k in 0..z {
            let blocks = match (&cracked, crack.map(|c| c.0.tooth)) {
                (Some(cb), Some(t)) if t == k => cb,
                _ if detailed[k as usize] => &healthy_fine,
                _ => &healthy_coarse,
            };
            let rot = k as f64 * pitch;
            let rotate = |g: &Grid| Grid {
                ni: g.ni,
                nj: g.nj,
                pts: g.pts.iter().map(|p| p.rotated(rot)).collect(),
            };
            let tooth_tag = ElementTag {
                region: Region::Tooth,
                tooth: k,
            };
            let trans_tag = ElementTag {
                region: Region::Transition,
                tooth: k,
            };
            let tg = rotate(&blocks.tooth);
            let (tid, trange) = b.add_grid(&tg, tooth_tag)?;
            b.add_grid(&rotate(&blocks.transition), trans_tag)?;
            // Band angles: this tooth's transition bottom, right to left (counter-
            // clockwise), without the left edge (the next tooth's right edge).
            let bottom = blocks.transition.row(0);
            for p in bottom.iter().rev().take(bottom.len() - 1) {
                band_angles.push(0.5 * PI - psi(*p) + rot);
            }
            if let Some(ti) = blocks.crack_tip_index {
                crack_info = Some((k, ti, blocks.crack_flank, tid.clone(), trange.clone()));
            }
            tooth_ids.push((tid, tg.ni, tg.nj));
        }
        band_angles.push(band_angles[0] + 2.0 * PI);

        // The polar band, one structured grid around the whole gear: layers grow
        // geometrically from the transition's layer thickness but stay within a few
        // times the finest angular spacing, so that elements under the detailed teeth
        // keep a bounded aspect ratio all the way to the support circle.
        let dpsi_min = band_angles
            .windows(3)
            .step_by(2)
            .map(|w| w[2] - w[0])
            .fold(f64::INFINITY, f64::min);
        let radial = band_radii(depth / n_v as f64, body_span - depth, |s| {
            MAX_BAND_ASPECT * dpsi_min * (r_band + outward * s)
        });
        let n_b = (radial.len() - 1) / 2;
        let radius_at = |j: usize| r_band + outward * (body_span - depth) * radial[j];
        let nb_cols = band_angles.len();
        let band = Grid {
            ni: (nb_cols - 1) / 2,
            nj: n_b,
            pts: (0..=2 * n_b)
                .flat_map(|j| {
                    let r = radius_at(j);
                    band_angles.iter().map(move |&a| Vec2::from_angle(a) * r)
                })
                .collect(),
        };
        let pin_cells = match (&opts.pins, pin_circle) {
            (Some(p), Some(rc)) => pin_rectangles(p, rc, &band_angles, &radial, radius_at)?,
            _ => Vec::new(),
        };
        let skip = |ci: usize, cj: usize| pin_cells.iter().any(|r| r.contains(ci, cj, band.ni));
        let body_tag = ElementTag {
            region: Region::Body,
            tooth: u32::MAX,
        };
        let band_ids = add_grid_masked(&mut b, &band, body_tag, &skip)?;
        let support_nodes: Vec<u32> = (0..2 * band.ni)
            .map(|i| band_ids[band.idx(i, 2 * n_b)])
            .collect();

        // Pin holes: O-grids between each removed rectangle and its circle.
        let mut pins = Vec::new();
        if let (Some(p), Some(rc)) = (&opts.pins, pin_circle) {
            for (k, rect) in pin_cells.iter().enumerate() {
                let centre = Vec2::from_angle(0.5 * PI + p.angles[k]) * rc;
                let nodes = add_pin_ogrid(&mut b, &band, rect, centre, p.hole_radius, opts.level)?;
                pins.push(PinHole {
                    center: centre,
                    radius: p.hole_radius,
                    nodes,
                });
            }
        }

        let mut mesh = b.finish();

        // Flank surfaces (ids before the crack seam is opened).
        let mut flanks = Vec::with_capacity(2 * z as usize);
        let mut tips = Vec::with_capacity(z as usize);
        for (k, (ids, ni, nj)) in tooth_ids.iter().enumerate() {
            let mi = 2 * ni + 1;
            tips.push((0..mi).map(|i| ids[i + mi * (2 * nj)]).collect());
            for flank in [Flank::Left, Flank::Right] {
                let i = if flank == Flank::Left { 0 } else { 2 * ni };
                let nodes: Vec<u32> = (0..=2 * nj).map(|j| ids[i + mi * j]).collect();
                let normals = surface_normals(&mesh, &nodes, flank, k as f64 * pitch);
                flanks.push(FlankSurface {
                    tooth: k as u32,
                    flank,
                    nodes,
                    normals,
                });
            }
        }

        let crack_seam = match (crack, crack_info) {
            (Some((spec, (start, dir))), Some((k, ti, flank, tid, trange))) => {
                let rot = k as f64 * pitch;
                // Bottom row of the tooth block, from the mouth to the node before the tip.
                let row: Vec<u32> = (0..=2 * tooth_ids[k as usize].1).map(|i| tid[i]).collect();
                let seam: Vec<u32> = match flank {
                    Flank::Right => row[ti + 1..].iter().rev().copied().collect(),
                    Flank::Left => row[..ti].to_vec(),
                };
                let tip = row[ti];
                let upper: Vec<usize> = trange.collect();
                let pairs = split_seam(&mut mesh, &seam, &upper);
                // The flank surface starts at the mouth: use the tooth side.
                let fl = &mut flanks[2 * k as usize + usize::from(flank == Flank::Right)];
                if let Some(&(_, dup)) = pairs.iter().find(|(o, _)| *o == fl.nodes[0]) {
                    fl.nodes[0] = dup;
                }
                let tip_elements = if opts.quarter_point {
                    quarter_point_rosette(&mut mesh, tip)?
                } else {
                    (0..mesh.elements.len())
                        .filter(|&e| mesh.elements[e].node_ids().contains(&tip))
                        .collect()
                };
                // Normal from the root side to the tooth side: towards the tip of the tooth.
                let mut n = dir.perp();
                let towards_tip = if internal { -1.0 } else { 1.0 };
                if n.y * towards_tip < 0.0 {
                    n = -n;
                }
                Some(CrackSeam {
                    spec,
                    pairs,
                    tip,
                    mouth_xy: start.rotated(rot),
                    tip_xy: (start + dir * spec.length).rotated(rot),
                    normal: n.rotated(rot),
                    tip_elements,
                })
            }
            _ => None,
        };

        validate_elements(&mesh).map_err(|e| match (&crack_seam, e) {
            (Some(_), FeError::BadElement { element, det_j, .. }) => FeError::Crack(format!(
                "the crack distorts element {element} beyond use (det J = {det_j:.2e}): it is too \
                 long or too steep for this tooth; shorten it or change its angle"
            )),
            (_, e) => e,
        })?;

        Ok(Self {
            mesh,
            teeth: z,
            internal,
            level: opts.level,
            detailed,
            support_nodes,
            support_radius: rbody,
            pins,
            flanks,
            tips,
            crack: crack_seam,
            band_radius: r_band,
        })
    }
}

/// Largest band layer thickness over the finest angular element size.
const MAX_BAND_ASPECT: f64 = 6.0;
/// Growth ratio of consecutive band layers.
const BAND_GROWTH: f64 = 1.2;

/// Double-resolution radial fractions of the band layers: the first layer `h0`, each
/// next one BAND_GROWTH times thicker but at most `max_h(s)` at depth s into the band,
/// scaled to span `span` exactly.
fn band_radii(h0: f64, span: f64, max_h: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut sizes = Vec::new();
    let (mut s, mut h) = (0.0, h0.min(max_h(0.0)));
    while s < span * (1.0 - 1e-9) {
        sizes.push(h);
        s += h;
        h = (h * BAND_GROWTH).min(max_h(s));
    }
    if sizes.len() > 1 && s - span > 0.5 * sizes[sizes.len() - 1] {
        // Drop the overshooting layer and stretch the rest instead.
        s -= sizes.pop().unwrap();
    }
    let f = span / s;
    let mut out = vec![0.0];
    let mut acc = 0.0;
    for h in sizes {
        out.push((acc + 0.5 * h * f) / span);
        acc += h * f;
        out.push(acc / span);
    }
    *out.last_mut().unwrap() = 1.0;
    out
}

/// Builds the tooth and transition blocks of one tooth in its own frame.
#[allow(clippy::too_many_arguments)]
fn tooth_blocks(
    half: &HalfTooth,
    f_right: Vec2,
    r_band: f64,
    n_v: usize,
    d: Divisions,
    crack: Option<(&CrackSpec, (Vec2, Vec2))>,
    gear: &Gear,
) -> FeResult<ToothBlocks> {
    let f_left = f_right.mirror_x();
    let fine = d.across > 2;
    let across = if fine {
        Grading::Both(2.5)
    } else {
        Grading::Uniform
    };
    // Flanks: uniform along the arc length (contact can be anywhere on them).
    let right = half
        .flank_path(false)
        .sample(&graded(d.height, Grading::Uniform));
    let left = half
        .flank_path(true)
        .sample(&graded(d.height, Grading::Uniform));
    let top = half.tip_path().sample(&graded(d.across, across));
    let (bottom, crack_tip_index, crack_flank) = match crack {
        None => (
            Path::line(f_left, f_right).sample(&graded(d.across, across)),
            None,
            Flank::Right,
        ),
        Some((c, (start, dir))) => {
            let tip = start + dir * c.length;
            check_crack_path(gear, c, start, dir, f_left, f_right)?;
            let other = if c.flank == Flank::Right {
                f_left
            } else {
                f_right
            };
            let (lc, lo) = (c.length, (other - tip).norm());
            let n_c = ((d.across as f64 * lc / (lc + lo)).round() as usize).clamp(2, d.across - 2);
            let n_o = d.across - n_c;
            // Both legs fine towards the tip.
            let crack_leg = |from: Vec2, to: Vec2, n: usize, g: Grading| {
                Path::line(from, to).sample(&graded(n, g))
            };
            match c.flank {
                Flank::Right => {
                    let a = crack_leg(f_left, tip, n_o, Grading::End(3.0));
                    let b = crack_leg(tip, f_right, n_c, Grading::Start(3.0));
                    (chain(&[&a, &b]), Some(2 * n_o), Flank::Right)
                }
                Flank::Left => {
                    let a = crack_leg(f_left, tip, n_c, Grading::End(3.0));
                    let b = crack_leg(tip, f_right, n_o, Grading::Start(3.0));
                    (chain(&[&a, &b]), Some(2 * n_c), Flank::Left)
                }
            }
        }
    };
    let tooth = Grid::tfi(&bottom, &top, &left, &right);

    // Transition block: root paths fine towards the split points.
    let root_r = half
        .root_path(false)
        .sample(&graded(d.root, Grading::Start(2.0)));
    let root_l = reversed(
        half.root_path(true)
            .sample(&graded(d.root, Grading::Start(2.0))),
    );
    let ttop = chain(&[&root_l, &bottom, &root_r]);
    let s_r = *root_r.last().unwrap();
    let s_l = root_l[0];
    let dir_r = s_r * (1.0 / s_r.norm());
    let dir_l = s_l * (1.0 / s_l.norm());
    let vfr = graded(n_v, Grading::End(2.0));
    let side = |dir: Vec2, s: Vec2| -> Vec<Vec2> {
        vfr.iter()
            .map(|&f| dir * r_band + (s - dir * r_band) * f)
            .collect()
    };
    // Band-side angles: halfway between those of the top nodes and a uniform spread,
    // so the crowding towards the fillets relaxes across the transition.
    let (a0, a1) = (psi(s_l), psi(s_r));
    let m = ttop.len() - 1;
    let tbottom: Vec<Vec2> = ttop
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let a = 0.5 * psi(*p) + 0.5 * (a0 + (a1 - a0) * k as f64 / m as f64);
            Vec2::new(a.sin(), a.cos()) * r_band
        })
        .collect();
    let transition = Grid::tfi(&tbottom, &ttop, &side(dir_l, s_l), &side(dir_r, s_r));
    Ok(ToothBlocks {
        tooth,
        transition,
        crack_tip_index,
        crack_flank,
    })
}

/// A crack must stay in the tooth material and end between the two root split points.
fn check_crack_path(
    gear: &Gear,
    c: &CrackSpec,
    start: Vec2,
    dir: Vec2,
    f_left: Vec2,
    f_right: Vec2,
) -> FeResult<()> {
    let m = gear.spec.module;
    let tip = start + dir * c.length;
    for k in 1..=200 {
        let p = start + dir * (c.length * k as f64 / 200.0);
        let depth = gear.material_depth(p);
        if depth <= 0.0 {
            return Err(FeError::Crack(format!(
                "a crack of length {:.4e} m at {:.2} deg leaves the tooth at {:.3e} m from its \
                 start (crosses the outline)",
                c.length,
                c.angle.to_degrees(),
                c.length * k as f64 / 200.0
            )));
        }
    }
    // The tip must lie strictly between the split points across the tooth, leaving a
    // ligament of at least 0.1 m to the opposite root.
    let other = if c.flank == Flank::Right {
        f_left
    } else {
        f_right
    };
    let ligament = (tip.x - other.x) * c.flank.sign();
    if ligament < 0.1 * m {
        return Err(FeError::Crack(format!(
            "a crack of length {:.4e} m at {:.2} deg reaches the opposite root of the tooth \
             (ligament {ligament:.3e} m); it would split the tooth off",
            c.length,
            c.angle.to_degrees()
        )));
    }
    Ok(())
}

fn surface_normals(mesh: &Mesh, nodes: &[u32], flank: Flank, rot: f64) -> Vec<Vec2> {
    let n = nodes.len();
    (0..n)
        .map(|k| {
            let a = mesh.nodes[nodes[k.saturating_sub(1)] as usize];
            let b = mesh.nodes[nodes[(k + 1).min(n - 1)] as usize];
            // Outward: away from the tooth centre line, in the tooth frame.
            let nrm = (b - a).normalized().perp();
            if nrm.rotated(-rot).x * flank.sign() < 0.0 {
                -nrm
            } else {
                nrm
            }
        })
        .collect()
}

/// A rectangle of band cells (angular range possibly wrapping) removed for a pin.
#[derive(Debug, Clone, Copy)]
struct CellRect {
    ci0: usize, // first angular cell
    nci: usize, // number of angular cells
    cj0: usize,
    ncj: usize,
}

impl CellRect {
    fn contains(&self, ci: usize, cj: usize, ni: usize) -> bool {
        let di = (ci + ni - self.ci0) % ni;
        di < self.nci && cj >= self.cj0 && cj < self.cj0 + self.ncj
    }
}

fn pin_rectangles(
    p: &PinHoles,
    rc: f64,
    band_angles: &[f64],
    radial: &[f64],
    radius_at: impl Fn(usize) -> f64,
) -> FeResult<Vec<CellRect>> {
    let ni = (band_angles.len() - 1) / 2;
    let nj = (radial.len() - 1) / 2;
    let a0 = band_angles[0];
    let mut rects: Vec<CellRect> = Vec::new();
    for &ang in &p.angles {
        if !ang.is_finite() {
            return Err(invalid("pins.angles", ang, "must be finite"));
        }
        let s = 1.6 * p.hole_radius;
        let target = 0.5 * PI + ang;
        // Cells whose angular span meets [target - s/rc, target + s/rc].
        let rel = |a: f64| (a - a0).rem_euclid(2.0 * PI);
        let (lo, hi) = (rel(target - s / rc), rel(target + s / rc));
        let cell_of = |r: f64| -> usize {
            (0..ni)
                .find(|&c| band_angles[2 * c + 2] - a0 >= r)
                .unwrap_or(ni - 1)
        };
        let (c_lo, c_hi) = (cell_of(lo), cell_of(hi));
        let nci = (c_hi + ni - c_lo) % ni + 1;
        let cj_of = |r: f64| -> usize {
            (0..nj)
                .find(|&j| (radius_at(2 * j + 2) - radius_at(0)).abs() >= (r - radius_at(0)).abs())
                .unwrap_or(nj - 1)
        };
        let (j_lo, j_hi) = (cj_of(rc - s), cj_of(rc + s));
        let (j0, j1) = (j_lo.min(j_hi), j_lo.max(j_hi));
        let rect = CellRect {
            ci0: c_lo,
            nci,
            cj0: j0,
            ncj: j1 - j0 + 1,
        };
        if nci < 2 || nci > ni / 2 {
            return Err(FeError::Mesh(format!(
                "pin hole at {:.3} deg: no room in the band for the hole (pin_radius too large \
                 for the pins' spacing)",
                ang.to_degrees()
            )));
        }
        for q in &rects {
            let overlap = (0..rect.nci).any(|d| q.contains((rect.ci0 + d) % ni, rect.cj0, ni))
                || (0..q.nci).any(|d| rect.contains((q.ci0 + d) % ni, q.cj0, ni));
            let rows_meet = rect.cj0 < q.cj0 + q.ncj && q.cj0 < rect.cj0 + rect.ncj;
            if overlap && rows_meet {
                return Err(FeError::Mesh(format!(
                    "pin holes at {:.3} deg and another one are too close to mesh apart (pins: \
                     spread the pin angles further apart or use a smaller pin_radius)",
                    ang.to_degrees()
                )));
            }
        }
        rects.push(rect);
    }
    Ok(rects)
}

/// Like [`MeshBuilder::add_grid`] but leaves out the cells for which `skip` is true.
fn add_grid_masked(
    b: &mut MeshBuilder,
    grid: &Grid,
    tag: ElementTag,
    skip: &dyn Fn(usize, usize) -> bool,
) -> FeResult<Vec<u32>> {
    // Split into maximal runs of kept cells per row so add_grid can be reused.
    let mi = 2 * grid.ni + 1;
    let mut ids = vec![u32::MAX; grid.pts.len()];
    for cj in 0..grid.nj {
        let mut ci = 0;
        while ci < grid.ni {
            if skip(ci, cj) {
                ci += 1;
                continue;
            }
            let start = ci;
            while ci < grid.ni && !skip(ci, cj) {
                ci += 1;
            }
            let sub = Grid {
                ni: ci - start,
                nj: 1,
                pts: (0..3)
                    .flat_map(|dj| (2 * start..=2 * ci).map(move |i| (i, 2 * cj + dj)))
                    .map(|(i, j)| grid.pts[i + mi * j])
                    .collect(),
            };
            let (sid, _) = b.add_grid(&sub, tag)?;
            let smi = 2 * sub.ni + 1;
            for dj in 0..3 {
                for (k, i) in (2 * start..=2 * ci).enumerate() {
                    let v = sid[k + smi * dj];
                    if v != u32::MAX {
                        ids[i + mi * (2 * cj + dj)] = v;
                    }
                }
            }
        }
    }
    // Points of removed cells on the outer circle still need ids (support nodes).
    for i in 0..mi {
        let j = 2 * grid.nj;
        if ids[i + mi * j] == u32::MAX {
            ids[i + mi * j] = b.node(grid.pts[i + mi * j]);
        }
    }
    Ok(ids)
}

/// Meshes the ring between the boundary of a removed cell rectangle and a pin hole
/// circle; returns the hole's nodes.
fn add_pin_ogrid(
    b: &mut MeshBuilder,
    band: &Grid,
    rect: &CellRect,
    centre: Vec2,
    radius: f64,
    level: u32,
) -> FeResult<Vec<u32>> {
    let ni2 = 2 * band.ni;
    let at = |i: usize, j: usize| band.at(i % ni2, j);
    let (i0, i1) = (2 * rect.ci0, 2 * (rect.ci0 + rect.nci));
    let (j0, j1) = (2 * rect.cj0, 2 * (rect.cj0 + rect.ncj));
    // Closed loop around the rectangle, counter-clockwise in (angle, radius) index space.
    let mut lp = Vec::new();
    for i in i0..i1 {
        lp.push(at(i, j0));
    }
    for j in j0..j1 {
        lp.push(at(i1, j));
    }
    for i in (i0 + 1..=i1).rev() {
        lp.push(at(i, j1));
    }
    for j in (j0 + 1..=j1).rev() {
        lp.push(at(i0, j));
    }
    let min_dist = lp
        .iter()
        .map(|p| (*p - centre).norm())
        .fold(f64::INFINITY, f64::min);
    if min_dist < 1.15 * radius {
        return Err(FeError::Mesh(format!(
            "pin hole of radius {radius:.3e} m does not fit in its rim cells (nearest cell node \
             {min_dist:.3e} m from its centre); use a smaller hole or a finer level"
        )));
    }
    let n = lp.len();
    lp.push(lp[0]);
    let circle: Vec<Vec2> = lp
        .iter()
        .map(|p| centre + (*p - centre).normalized() * radius)
        .collect();
    let layers = (1 + level as usize / 2).max(2);
    let fr = graded(layers, Grading::Start(2.0));
    let grid = Grid {
        ni: n / 2,
        nj: layers,
        pts: fr
            .iter()
            .flat_map(|&f| {
                let (c, l) = (&circle, &lp);
                (0..=n).map(move |k| c[k] + (l[k] - c[k]) * f)
            })
            .collect(),
    };
    let tag = ElementTag {
        region: Region::PinHole,
        tooth: u32::MAX,
    };
    let (ids, _) = b.add_grid(&grid, tag)?;
    Ok((0..n).map(|k| ids[k]).collect())
}

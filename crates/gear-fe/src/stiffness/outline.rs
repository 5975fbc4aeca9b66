//! The exact contact side of a tooth: from the 30-degree fillet point (where the FE
//! flank surface starts) up the flank, over the tip round and along the tip land to
//! the centre line, as one continuous parameter u in [0, pieces]. Gaps are measured
//! on these exact curves, never on the FE polygon.

use crate::fe_error::FeResult;
use crate::geometry::profile::{Segment, SegmentKind};
use crate::geometry::{Gear, Vec2};
use crate::mesh::crack::CRACK_START_TANGENT_DEG;
use crate::mesh::Flank;

#[derive(Debug, Clone)]
struct Piece {
    seg: Segment,
    t0: f64,
    t1: f64,
}

/// One flank of tooth 0 in its gear's frame (see the module docs).
#[derive(Debug, Clone)]
pub struct ToothOutline {
    pieces: Vec<Piece>,
    mirror: bool,
    samples: Vec<(f64, Vec2)>,
    /// +1 if the material lies to the left of increasing u (outward = -perp), else -1.
    side: f64,
}

const SAMPLES_PER_PIECE: usize = 48;

impl ToothOutline {
    pub fn new(gear: &Gear, flank: Flank) -> FeResult<Self> {
        let t_split = gear.fillet_tangent_param(CRACK_START_TANGENT_DEG.to_radians())?;
        let mut pieces = Vec::new();
        for seg in &gear.profile.segments {
            let (t0, t1) = match seg.kind {
                SegmentKind::RootArc => continue,
                SegmentKind::Fillet => (t_split, 1.0),
                _ => (0.0, 1.0),
            };
            pieces.push(Piece {
                seg: seg.clone(),
                t0,
                t1,
            });
        }
        let mut o = Self {
            pieces,
            mirror: flank == Flank::Left,
            samples: Vec::new(),
            side: 1.0,
        };
        // Orientation from a point of the involute: the tooth centre line at the same
        // height lies inside the material.
        let ui = (0..o.pieces.len())
            .find(|&i| o.pieces[i].seg.kind == SegmentKind::Involute)
            .map(|i| i as f64 + 0.5)
            .unwrap_or(0.5 * o.len());
        let (p, t) = (o.point(ui), o.derivative(ui));
        o.side = if t.perp().dot(Vec2::new(0.0, p.y) - p) > 0.0 {
            1.0
        } else {
            -1.0
        };
        let n = o.pieces.len() * SAMPLES_PER_PIECE;
        o.samples = (0..=n)
            .map(|k| {
                let u = o.len() * k as f64 / n as f64;
                (u, o.point(u))
            })
            .collect();
        Ok(o)
    }

    /// Parameter range [0, len].
    pub fn len(&self) -> f64 {
        self.pieces.len() as f64
    }

    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    fn piece(&self, u: f64) -> (&Piece, f64) {
        let u = u.clamp(0.0, self.len());
        let i = (u.floor() as usize).min(self.pieces.len() - 1);
        let p = &self.pieces[i];
        (p, p.t0 + (p.t1 - p.t0) * (u - i as f64))
    }

    fn m(&self, p: Vec2) -> Vec2 {
        if self.mirror {
            p.mirror_x()
        } else {
            p
        }
    }

    pub fn point(&self, u: f64) -> Vec2 {
        let (p, t) = self.piece(u);
        self.m(p.seg.point(t))
    }

    pub fn derivative(&self, u: f64) -> Vec2 {
        let (p, t) = self.piece(u);
        self.m(p.seg.derivative(t) * (p.t1 - p.t0))
    }

    /// Outward unit normal (out of the tooth material). From the orientation of the
    /// outline, not from `Segment::outward_normal`, whose angular convention is
    /// ambiguous on arcs about the gear centre (the tip land).
    pub fn normal(&self, u: f64) -> Vec2 {
        -self.derivative(u).perp().normalized() * self.side
    }

    pub fn kind(&self, u: f64) -> SegmentKind {
        self.piece(u).0.seg.kind
    }

    /// Parameter of the point nearest to `p`: Gauss-Newton from every local minimum of
    /// the sampled distance (the 0.1 mm tip round makes single starts unreliable), the
    /// best converged point wins.
    pub fn project(&self, p: Vec2) -> f64 {
        let d: Vec<f64> = self.samples.iter().map(|s| (s.1 - p).norm()).collect();
        let n = d.len();
        let mut starts: Vec<usize> = (0..n)
            .filter(|&i| (i == 0 || d[i] <= d[i - 1]) && (i + 1 == n || d[i] <= d[i + 1]))
            .collect();
        starts.sort_by(|&a, &b| d[a].total_cmp(&d[b]));
        starts.truncate(4);
        let mut best = (f64::INFINITY, 0.0);
        for &i in &starts {
            let lo = if i == 0 { 0.0 } else { self.samples[i - 1].0 };
            let hi = if i + 1 == n {
                self.len()
            } else {
                self.samples[i + 1].0
            };
            let mut u = self.newton_project(p, self.samples[i].0);
            let mut dist = (self.point(u) - p).norm();
            // Gauss-Newton finds stationary points of the distance, maxima included (on
            // the 0.1 mm tip round it can end on the far side of the circle, a tenth of
            // a millimetre off): keep it only if it stays in its start's bracket and does
            // not lose to the sample; otherwise minimise over the bracket directly.
            if u < lo || u > hi || dist > d[i] {
                u = self.golden_project(p, lo, hi);
                dist = (self.point(u) - p).norm();
            }
            if dist < best.0 {
                best = (dist, u);
            }
        }
        best.1
    }

    /// Parameter in [lo, hi] nearest to `p` by golden-section search (the distance is
    /// unimodal over two sample spacings).
    fn golden_project(&self, p: Vec2, mut a: f64, mut b: f64) -> f64 {
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let f = |u: f64| (self.point(u) - p).norm();
        let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..80 {
            if f1 < f2 {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - g * (b - a);
                f1 = f(x1);
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + g * (b - a);
                f2 = f(x2);
            }
        }
        0.5 * (a + b)
    }

    fn newton_project(&self, p: Vec2, mut u: f64) -> f64 {
        for _ in 0..60 {
            let d = self.derivative(u);
            let step = (self.point(u) - p).dot(d) / d.dot(d);
            let next = (u - step).clamp(0.0, self.len());
            let done = (next - u).abs() < 1e-14;
            u = next;
            if done {
                break;
            }
        }
        u
    }

    /// Where the line `origin + lambda dir` crosses the outline nearest (along the
    /// outline) to the point nearest to `origin`: (u, lambda). The crossing is
    /// bracketed by scanning outwards from that point and bisected, which is robust on
    /// the small tip round where Newton jumps between the two crossings of a circle.
    /// `None` if there is no crossing within 1.5 pieces (the tip round is a short piece
    /// between the flank and the tip land), or the line runs
    /// nearly along the outline (|cos| of line and normal < `min_cos`).
    pub fn intersect(&self, origin: Vec2, dir: Vec2, min_cos: f64) -> Option<(f64, f64)> {
        let f = |u: f64| (self.point(u) - origin).cross(dir);
        let u0 = self.project(origin);
        let f0 = f(u0);
        let mut bracket = if f0 == 0.0 { Some((u0, u0)) } else { None };
        let step = 2e-3;
        let mut k = 1;
        while bracket.is_none() && (k as f64) * step <= 1.5 {
            for s in [1.0, -1.0] {
                let (ua, ub) = (u0 + s * (k - 1) as f64 * step, u0 + s * k as f64 * step);
                if !(0.0..=self.len()).contains(&ub) {
                    continue;
                }
                if f(ua).signum() != f(ub).signum() {
                    bracket = Some((ua.min(ub), ua.max(ub)));
                    break;
                }
            }
            k += 1;
        }
        let (mut a, mut b) = bracket?;
        let fa = f(a);
        for _ in 0..100 {
            if b - a < 1e-15 {
                break;
            }
            let m = 0.5 * (a + b);
            if f(m).signum() == fa.signum() {
                a = m;
            } else {
                b = m;
            }
        }
        let u = 0.5 * (a + b);
        if self.normal(u).dot(dir).abs() < min_cos {
            return None;
        }
        let q = self.point(u);
        Some((u, (q - origin).dot(dir)))
    }
}

/// A tooth outline placed in the pair frame: tooth-0 frame point p maps to
/// `center + p rotated by angle`.
#[derive(Debug, Clone, Copy)]
pub struct Placed<'a> {
    pub outline: &'a ToothOutline,
    pub center: Vec2,
    pub angle: f64,
}

impl Placed<'_> {
    pub fn to_pair(&self, p: Vec2) -> Vec2 {
        self.center + p.rotated(self.angle)
    }
    pub fn to_local(&self, p: Vec2) -> Vec2 {
        (p - self.center).rotated(-self.angle)
    }
    pub fn dir_to_local(&self, d: Vec2) -> Vec2 {
        d.rotated(-self.angle)
    }
    pub fn dir_to_pair(&self, d: Vec2) -> Vec2 {
        d.rotated(self.angle)
    }
    pub fn point(&self, u: f64) -> Vec2 {
        self.to_pair(self.outline.point(u))
    }
    pub fn normal(&self, u: f64) -> Vec2 {
        self.dir_to_pair(self.outline.normal(u))
    }
    /// Pair-frame line intersection: (u, lambda).
    pub fn intersect(&self, origin: Vec2, dir: Vec2, min_cos: f64) -> Option<(f64, f64)> {
        self.outline
            .intersect(self.to_local(origin), self.dir_to_local(dir), min_cos)
    }
    /// Parameter of the outline point nearest to the pair-frame point `p`.
    pub fn project(&self, p: Vec2) -> f64 {
        self.outline.project(self.to_local(p))
    }
}

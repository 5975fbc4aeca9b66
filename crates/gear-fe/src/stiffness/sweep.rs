//! The FE contact mesh stiffness of a gear pair: two bodies built once, then any
//! number of positions, torques and centre distances (in parallel over positions).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use crate::fe_error::{FeError, FeResult};
use crate::geometry::{GearPair, Vec2};
use crate::mesh::{CrackSpec, Flank};

use super::body::{BodySpec, BodyStats, GearBody, Support};
use super::position::{solve_position, PositionResult, StripSettings};
use super::zones::{find_zone, Hub, ToothPlacement, Zone};

/// A root crack on one gear of a pair, on the tooth numbered in meshing order (tooth
/// n meshes n cycles after tooth 0) and on the flank that carries the load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairCrack {
    pub length: f64,
    /// Angle to the tooth centre line (rad).
    pub angle: f64,
    pub tooth: u32,
}

/// Preset discretisations: mesh level and strips (see docs/validation.md for the error
/// of each against the finest).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accuracy {
    Fast,
    Default,
    Fine,
}

impl Accuracy {
    pub fn parse(s: &str) -> FeResult<Self> {
        match s {
            "fast" => Ok(Self::Fast),
            "default" => Ok(Self::Default),
            "fine" => Ok(Self::Fine),
            _ => Err(FeError::InvalidParameter {
                param: "accuracy",
                value: f64::NAN,
                valid: format!("{s:?}: must be \"fast\", \"default\" or \"fine\""),
            }),
        }
    }
    pub fn level(self) -> u32 {
        match self {
            Self::Fast => 3,
            Self::Default => 5,
            Self::Fine => 8,
        }
    }
    pub fn strips(self) -> StripSettings {
        let d = StripSettings::default();
        match self {
            Self::Fast => StripSettings {
                coarse: 12,
                fine: 16,
                ..d
            },
            Self::Default => d,
            Self::Fine => StripSettings {
                coarse: 24,
                fine: 32,
                ..d
            },
        }
    }
}

/// Everything that defines the FE model of a pair apart from the operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSpec {
    /// (Young's modulus, Poisson's ratio) of the driver and the driven gear.
    pub materials: [(f64, f64); 2],
    pub cracks: [Option<PairCrack>; 2],
    /// Support of the driven gear (the driver's hub is always a rigid disc whose
    /// rotation is the unknown).
    pub driven_support: Support,
    pub level: u32,
    pub strips: StripSettings,
    /// Driver rotations (rad from the pitch point) the model must be able to compute:
    /// they decide which teeth get loaded surfaces.
    pub angles: Vec<f64>,
}

impl PairSpec {
    pub fn new(materials: [(f64, f64); 2], accuracy: Accuracy, angles: Vec<f64>) -> Self {
        Self {
            materials,
            cracks: [None, None],
            driven_support: Support::RigidHub,
            level: accuracy.level(),
            strips: accuracy.strips(),
            angles,
        }
    }
}

/// One FE mesh-stiffness curve over driver positions. Tables over (position, pair)
/// are row-major with `pair_index.len()` columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FeMeshCurve {
    pub angle: Vec<f64>,
    pub torque: f64,
    /// T / transmission error at the driver hub (N m/rad).
    pub torsional: Vec<f64>,
    /// torsional / r_b1^2 (N/m).
    pub linear: Vec<f64>,
    /// Static transmission error: driver rotation beyond the rigid closing rotation (rad).
    pub transmission_error: Vec<f64>,
    /// Rigid rotation that first closes the gap (rad; the backlash share at Δd != 0).
    pub closing_rotation: Vec<f64>,
    pub pairs_in_contact: Vec<u32>,
    pub pair_index: Vec<i64>,
    pub driver_tooth: Vec<u32>,
    pub driven_tooth: Vec<u32>,
    pub load_sharing: Vec<f64>,
    pub contact_force: Vec<f64>,
    pub contact_point: Vec<[f64; 2]>,
    pub max_pressure: Vec<f64>,
    pub contact_width: Vec<f64>,
    /// 1 where the contact of a pair is on a tip corner (outside both involutes).
    pub corner_contact: Vec<u8>,
    /// Smallest crack-face opening per position (m, NaN without a crack on that gear).
    pub crack_min_opening: [Vec<f64>; 2],
    pub strips: Vec<u32>,
    pub seconds: f64,
}

/// The FE model of one pair: its two bodies.
#[derive(Debug, Clone)]
pub struct PairModel {
    pub driver: GearBody,
    pub driven: GearBody,
    /// Tooth pairs (meshing order) with loaded teeth on both gears.
    pub pairs: Vec<i64>,
    pub strips: StripSettings,
    pub seconds_build: f64,
}

/// Tooth pairs k whose contact can occur at one of `angles` (rad), theoretical path
/// widened by `margin` (m) for contact extended under load.
fn pairs_for(pair: &GearPair, angles: &[f64], margin: f64) -> Vec<i64> {
    let pb = pair.base_pitch();
    let rb = pair.driver.base_radius;
    let [sa, se] = pair.path;
    let (mut lo, mut hi) = (i64::MAX, i64::MIN);
    for &a in angles {
        let s0 = rb * a;
        lo = lo.min(((s0 - se - margin) / pb).ceil() as i64);
        hi = hi.max(((s0 - sa + margin) / pb).floor() as i64);
    }
    (lo..=hi).collect()
}

/// Refuses a curve whose (position, tooth pair) tables would not fit in memory.
fn check_tables(positions: usize, pairs: usize) -> FeResult<()> {
    crate::analytic::mesh::check_tables("the FE stiffness curve", positions, pairs)
        .map_err(|e| FeError::Resource(e.to_string()))
}

/// A (position, tooth pair) table, allocated fallibly.
fn table<T: Clone>(cells: usize, fill: T) -> FeResult<Vec<T>> {
    crate::analytic::mesh::table(cells, fill).map_err(|e| FeError::Resource(e.to_string()))
}

/// Margin (in base pitches) of the theoretical path within which extended contact
/// under load is looked for. Contact beyond it is detected and refused (see
/// [`PairModel::position`]).
const EXTENDED_MARGIN: f64 = 0.2;

/// Which flank of `gear`'s tooth 0 passes through the pitch point at the pitch-point
/// position.
fn flank_at_pitch_point(pair: &GearPair, gear: usize) -> Flank {
    let [(c, a), _] = pair.placement(0.0);
    let (c, a) = if gear == 0 {
        (c, a)
    } else {
        pair.placement(0.0)[1]
    };
    let p = Vec2::new(0.0, pair.operating_pitch_radius[0]);
    let local = (p - c).rotated(-a);
    if local.x < 0.0 {
        Flank::Left
    } else {
        Flank::Right
    }
}

impl PairModel {
    /// Builds both bodies (mesh, factorisation, influence coefficients), the two in
    /// parallel.
    pub fn new(pair: &GearPair, spec: &PairSpec) -> FeResult<Self> {
        let t0 = Instant::now();
        pair.check_rotations("angles", &spec.angles)?;
        let pairs = pairs_for(pair, &spec.angles, EXTENDED_MARGIN * pair.base_pitch());
        check_tables(spec.angles.len(), pairs.len())?;
        let gears = [&pair.driver, &pair.driven];
        let flanks = [flank_at_pitch_point(pair, 0), flank_at_pitch_point(pair, 1)];
        if flanks[0] != Flank::Left {
            return Err(FeError::Contact(
                "internal: the driver's driving flank is not its left flank".into(),
            ));
        }
        let eps = pair.contact_ratio.ceil() as i64 + 2;
        let mut specs = Vec::with_capacity(2);
        for g in 0..2 {
            let z = gears[g].teeth() as i64;
            // Gear-frame teeth in meshing order, without repeats (a window of more than z
            // pairs visits every tooth).
            let mut teeth: Vec<u32> = Vec::new();
            let mut order: Vec<i64> = Vec::new();
            for &k in &pairs {
                let t = pair.frame_tooth(g, k);
                if !teeth.contains(&t) {
                    teeth.push(t);
                    order.push(k);
                }
            }
            let crack = match spec.cracks[g] {
                None => None,
                Some(c) => {
                    let t = pair.frame_tooth(g, c.tooth as i64);
                    if !teeth.contains(&t) {
                        let meshing: Vec<String> =
                            pairs.iter().map(|k| k.rem_euclid(z).to_string()).collect();
                        return Err(FeError::Crack(format!(
                            "tooth = {} on the {} gear never meshes in the positions asked for \
                             (teeth {} do): put the crack on one of them or extend the positions",
                            c.tooth,
                            ["driver", "driven"][g],
                            meshing.join(", ")
                        )));
                    }
                    Some(CrackSpec {
                        length: c.length,
                        angle: c.angle,
                        tooth: t,
                        flank: flanks[g],
                    })
                }
            };
            // Couplings between teeth that can be in contact at the same time.
            let n = teeth.len();
            let couplings = if n as i64 <= eps + 1 {
                None
            } else {
                let mut v = Vec::new();
                for a in 0..n {
                    for b in 0..n {
                        let d = (order[a] - order[b]).rem_euclid(z);
                        if d.min(z - d) <= eps {
                            v.push((a, b));
                        }
                    }
                }
                Some(v)
            };
            specs.push(BodySpec {
                gear: gears[g].clone(),
                youngs_modulus: spec.materials[g].0,
                poisson_ratio: spec.materials[g].1,
                flank: flanks[g],
                teeth,
                crack,
                support: if g == 0 {
                    Support::RigidHub
                } else {
                    spec.driven_support.clone()
                },
                level: spec.level,
                couplings,
                active_limit: Some(
                    pair.contact_radius(g, if g == 0 { pair.path[0] } else { pair.path[1] }),
                ),
            });
        }
        let s1 = specs.pop().unwrap();
        let s0 = specs.pop().unwrap();
        let (b0, b1) = rayon::join(|| GearBody::build(s0), || GearBody::build(s1));
        Ok(Self {
            driver: b0?,
            driven: b1?,
            pairs,
            strips: spec.strips,
            seconds_build: t0.elapsed().as_secs_f64(),
        })
    }

    /// The modelled tooth pairs as "k = lo..=hi" (they are a range).
    fn pair_range(&self) -> String {
        match (self.pairs.first(), self.pairs.last()) {
            (Some(lo), Some(hi)) => format!("k = {lo}..={hi}"),
            _ => "none".into(),
        }
    }

    pub fn stats(&self) -> [BodyStats; 2] {
        [self.driver.stats, self.driven.stats]
    }

    fn check_pair(&self, pair: &GearPair) -> FeResult<()> {
        let same = |a: &crate::geometry::Gear, b: &crate::geometry::Gear| a.spec == b.spec;
        if !same(&pair.driver, &self.driver.spec.gear)
            || !same(&pair.driven, &self.driven.spec.gear)
        {
            return Err(FeError::InvalidParameter {
                param: "pair",
                value: f64::NAN,
                valid: "must have the gears the model was built for (only the centre \
                        distance may change)"
                    .into(),
            });
        }
        Ok(())
    }

    /// Candidate zones of the tooth pairs at driver rotation `theta`: those of the
    /// model (with loaded surfaces) and, geometry only, the neighbouring pairs outside it.
    pub fn zones(&self, pair: &GearPair, theta: f64, hub: Hub) -> (Vec<Zone>, Vec<Zone>) {
        let place = pair.placement(theta);
        let bodies = [&self.driver, &self.driven];
        let (lo, hi) = pair.tooth_pairs_in_contact(theta);
        let (mut inside, mut outside) = (Vec::new(), Vec::new());
        for k in lo - 2..=hi + 2 {
            let mut teeth = [ToothPlacement {
                center: Vec2::default(),
                gear_angle: 0.0,
                tooth: 0,
                surface: usize::MAX,
            }; 2];
            let mut modelled = self.pairs.binary_search(&k).is_ok();
            for g in 0..2 {
                let t = pair.frame_tooth(g, k);
                let surface = bodies[g].surface_of(t);
                modelled &= surface.is_some();
                teeth[g] = ToothPlacement {
                    center: place[g].0,
                    gear_angle: place[g].1,
                    tooth: t,
                    surface: surface.unwrap_or(usize::MAX),
                };
            }
            if let Some(z) = find_zone(k, teeth, bodies, hub) {
                if modelled {
                    inside.push(z);
                } else {
                    outside.push(z);
                }
            }
        }
        (inside, outside)
    }

    /// Approach estimate (m): the torque over a soft single-pair stiffness.
    pub fn approach_estimate(&self, pair: &GearPair, torque: f64, hub: Hub) -> f64 {
        let e = self
            .driver
            .material
            .youngs_modulus
            .min(self.driven.material.youngs_modulus);
        let t = self
            .driver
            .material
            .thickness
            .min(self.driven.material.thickness);
        2.0 * torque / (base_radius(pair, hub) * 0.03 * e * t)
    }

    /// Solves one position with `torque` on the `hub` (the other hub held). A tooth
    /// pair outside the model whose rigid gap the solved rotation would close is an
    /// error (the contact extends further than the model's teeth), never a silent
    /// omission.
    pub fn position(
        &self,
        pair: &GearPair,
        torque: f64,
        theta: f64,
        hub: Hub,
    ) -> FeResult<PositionResult> {
        let (zones, outside) = self.zones(pair, theta, hub);
        let where_ = format!(
            "driver angle {:.4} deg (centre distance {:.6} mm)",
            theta.to_degrees(),
            pair.center_distance * 1e3
        );
        let r = solve_position(
            [&self.driver, &self.driven],
            &zones,
            torque,
            self.approach_estimate(pair, torque, hub),
            &self.strips,
            &where_,
        )?;
        let approach = (r.rotation - r.closing) * base_radius(pair, hub);
        for z in &outside {
            if z.gap - z.lever * r.rotation < 0.05 * approach {
                return Err(FeError::Contact(format!(
                    "{where_}: tooth pair {} (outside the modelled pairs {}) comes within \
                     {:.2e} m of contact under this load (torque = {} N*m deforms the teeth \
                     beyond the modelled window); reduce the torque or build the model with \
                     positions covering that pair",
                    z.k,
                    self.pair_range(),
                    z.gap - z.lever * r.rotation,
                    crate::error::g6(torque)
                )));
            }
        }
        Ok(r)
    }

    /// The curve over `angles` at `torque` on the driver hub (the driven hub held) for
    /// `pair` (the model's gears at any centre distance). `progress(done, total)` is
    /// called after each position.
    pub fn sweep(
        &self,
        pair: &GearPair,
        torque: f64,
        angles: &[f64],
        progress: Option<&(dyn Fn(usize, usize) + Sync)>,
    ) -> FeResult<FeMeshCurve> {
        self.sweep_at(pair, torque, angles, Hub::Driver, progress)
    }

    /// Like [`Self::sweep`], with the torque (counter-clockwise, tending to close the
    /// driving flanks) on `hub` and the other hub held; `torsional` is then the
    /// stiffness at that hub and `linear` is over its base radius.
    pub fn sweep_at(
        &self,
        pair: &GearPair,
        torque: f64,
        angles: &[f64],
        hub: Hub,
        progress: Option<&(dyn Fn(usize, usize) + Sync)>,
    ) -> FeResult<FeMeshCurve> {
        let t0 = Instant::now();
        self.check_pair(pair)?;
        pair.check_rotations("angles", angles)?;
        if !(torque.is_finite() && torque > 0.0) {
            return Err(FeError::InvalidParameter {
                param: "torque",
                value: torque,
                valid: "must be a finite number > 0 (N m)".into(),
            });
        }
        let needed = pairs_for(pair, angles, 0.0);
        check_tables(angles.len(), needed.len())?;
        // `pairs` is sorted (a range of k).
        if let Some(k) = needed.iter().find(|k| self.pairs.binary_search(k).is_err()) {
            return Err(FeError::InvalidParameter {
                param: "angle",
                value: angles.iter().copied().fold(f64::NAN, f64::max),
                valid: format!(
                    "needs tooth pair {k}, which the model was not built for (pairs {}): build \
                     it with these angles",
                    self.pair_range()
                ),
            });
        }
        let done = AtomicUsize::new(0);
        let results: Vec<PositionResult> = angles
            .par_iter()
            .map(|&a| {
                let r = self.position(pair, torque, a, hub);
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(p) = progress {
                    p(d, angles.len());
                }
                r
            })
            .collect::<FeResult<_>>()?;
        self.assemble(
            pair,
            torque,
            angles,
            hub,
            &results,
            t0.elapsed().as_secs_f64(),
        )
    }

    fn assemble(
        &self,
        pair: &GearPair,
        torque: f64,
        angles: &[f64],
        hub: Hub,
        results: &[PositionResult],
        seconds: f64,
    ) -> FeResult<FeMeshCurve> {
        let rb = base_radius(pair, hub);
        let ks: Vec<i64> = {
            let mut v: Vec<i64> = results
                .iter()
                .flat_map(|r| r.zones.iter().map(|z| z.k))
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let nk = ks.len();
        let np = angles.len();
        let z1 = pair.driver.teeth() as i64;
        let z2 = pair.driven.teeth() as i64;
        let mut c = FeMeshCurve {
            angle: angles.to_vec(),
            torque,
            driver_tooth: ks.iter().map(|k| k.rem_euclid(z1) as u32).collect(),
            driven_tooth: ks.iter().map(|k| k.rem_euclid(z2) as u32).collect(),
            pair_index: ks.clone(),
            load_sharing: table(np * nk, 0.0)?,
            contact_force: table(np * nk, 0.0)?,
            contact_point: table(np * nk, [f64::NAN; 2])?,
            max_pressure: table(np * nk, 0.0)?,
            contact_width: table(np * nk, 0.0)?,
            corner_contact: table(np * nk, 0)?,
            crack_min_opening: [vec![f64::NAN; np], vec![f64::NAN; np]],
            seconds,
            ..Default::default()
        };
        for (p, r) in results.iter().enumerate() {
            let te = r.rotation - r.closing;
            let k = torque / te;
            c.torsional.push(k);
            c.linear.push(k / (rb * rb));
            c.transmission_error.push(te);
            c.closing_rotation.push(r.closing);
            c.pairs_in_contact.push(r.zones.len() as u32);
            c.strips.push(r.strips as u32);
            let total: f64 = r.zones.iter().map(|z| z.force).sum();
            for z in &r.zones {
                let col = ks.binary_search(&z.k).expect("listed");
                let i = p * nk + col;
                c.load_sharing[i] = z.force / total;
                c.contact_force[i] = z.force;
                c.contact_point[i] = [z.point.x, z.point.y];
                c.max_pressure[i] = z.max_pressure;
                c.contact_width[i] = z.width;
                c.corner_contact[i] = u8::from(z.corner);
            }
            for b in 0..2 {
                c.crack_min_opening[b][p] = r.crack_min_opening[b];
            }
        }
        Ok(c)
    }
}

fn base_radius(pair: &GearPair, hub: Hub) -> f64 {
    match hub {
        Hub::Driver => pair.driver.base_radius,
        Hub::Driven => pair.driven.base_radius,
    }
}

/// Driver rotations of `positions` equal steps over `cycles` mesh cycles from the
/// pitch point, the end excluded.
pub fn positions(pair: &GearPair, positions: usize, cycles: f64) -> FeResult<Vec<f64>> {
    // The analytic method's positions: the same arithmetic and the same bounds.
    crate::analytic::mesh_angles(pair, positions, cycles).map_err(|e| match e {
        crate::StiffnessError::InvalidParameter {
            param,
            value,
            valid,
        } => FeError::InvalidParameter {
            param,
            value,
            valid,
        },
        other => FeError::InvalidParameter {
            param: "cycles",
            value: cycles,
            valid: other.to_string(),
        },
    })
}

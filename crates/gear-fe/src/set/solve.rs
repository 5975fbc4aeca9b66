//! One position of the whole set: the contact problem of every mesh (sun-planet n,
//! ring-planet n) solved together with the rigid-body unknowns of the set.
//!
//! Each mesh keeps its own pair frame (the frame of its [`PairModel`]: driver centre
//! at the origin); a mesh knows how its pair frame maps into the set (carrier) frame:
//! a rotation by the planet angle, preceded for ring-planet meshes by a mirror image
//! (the pair model drives the planet counter-clockwise, in the set it turns
//! clockwise relative to the carrier when the sun drives counter-clockwise). Gaps and
//! compliances are scalars and need no mapping; only the gap closures of the set's
//! rigid-body unknowns do:
//!
//! ```text
//!   rotation w (set, ccw) of a body about its centre -> det(M) w in the pair frame
//!   translation d (set) of a body                      -> closure (M n) . d (driver)
//!                                                         or -(M n) . d (driven)
//! ```
//!
//! Unknowns: strip forces x >= 0 and rigid q = (input rotation, planet rotations),
//! with `gap = g0 + (C_bodies + A C_t A^T) x - H q`, `H^T x = (T, 0, ..., 0)`. The
//! translation compliances C_t (carrier arm bending, planet and sun bearings) act on
//! the resultant force on a planet (or the sun) and couple the meshes of that member.

use faer::Mat;

use crate::contact::solve_contact;
use crate::fe_error::{FeError, FeResult};
use crate::geometry::Vec2;
use crate::stiffness::zones::{make_strips, usable_points, zone_extent, Matching, Strip, Zone};
use crate::stiffness::{GearBody, StripSettings};

/// Which kind of mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshKind {
    /// Sun (driver) on planet n (driven).
    SunPlanet,
    /// Planet n (driver) on the ring (driven).
    RingPlanet,
}

/// A rigid-body unknown of the set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dof {
    /// Sun rotation (set frame, counter-clockwise).
    Sun,
    /// Rotation of planet n about its pin (set frame, counter-clockwise).
    Planet(usize),
    /// Rotation of planet n in the sense of its ring-planet pair model (clockwise in
    /// the set): the input of the isolated ring-planet sub-system.
    PlanetDriving(usize),
    /// Carrier rotation, clockwise (the sense that loads the same flanks as a
    /// counter-clockwise sun torque).
    CarrierCw,
}

/// One mesh at one position, ready for the contact problem.
pub struct MeshAt<'a> {
    pub kind: MeshKind,
    pub planet: usize,
    pub bodies: [&'a GearBody; 2],
    /// Pair-frame centres of the driver and the driven gear.
    pub centres: [Vec2; 2],
    /// Rotation of the pair frame into the set frame (after the mirror image).
    pub rotation: f64,
    pub mirrored: bool,
    /// Set-frame centre of the mesh's planet.
    pub planet_centre: Vec2,
    /// Candidate zones (modelled teeth) and geometry-only zones outside the model.
    pub zones: Vec<Zone>,
    pub outside: Vec<Zone>,
    /// Approach estimate of this mesh (m).
    pub g_lim: f64,
}

impl MeshAt<'_> {
    fn to_set(&self, v: Vec2) -> Vec2 {
        let w = if self.mirrored { v.mirror_x() } else { v };
        w.rotated(self.rotation)
    }
    fn det(&self) -> f64 {
        if self.mirrored {
            -1.0
        } else {
            1.0
        }
    }
    /// Closure per unit translation of the mesh's planet (set-frame vector).
    fn planet_translation(&self, n: Vec2) -> Vec2 {
        let ns = self.to_set(n);
        match self.kind {
            MeshKind::SunPlanet => ns * -1.0,
            MeshKind::RingPlanet => ns,
        }
    }
    /// Closure per unit translation of the sun (zero for ring meshes).
    fn sun_translation(&self, n: Vec2) -> Vec2 {
        match self.kind {
            MeshKind::SunPlanet => self.to_set(n),
            MeshKind::RingPlanet => Vec2::default(),
        }
    }
    /// Gap closure per unit of `dof` at a strip with driver point p1, normal n and
    /// rigid gap `gap` (pair frame).
    fn closure(&self, dof: Dof, p1: Vec2, n: Vec2, gap: f64) -> f64 {
        let p2 = p1 + n * gap;
        let driver = (p1 - self.centres[0]).cross(n);
        let driven = -(p2 - self.centres[1]).cross(n);
        match (dof, self.kind) {
            (Dof::Sun, MeshKind::SunPlanet) => self.det() * driver,
            (Dof::Sun, MeshKind::RingPlanet) => 0.0,
            (Dof::Planet(i), k) if i == self.planet => match k {
                MeshKind::SunPlanet => self.det() * driven,
                MeshKind::RingPlanet => self.det() * driver,
            },
            (Dof::PlanetDriving(i), MeshKind::RingPlanet) if i == self.planet => driver,
            (Dof::PlanetDriving(_), _) | (Dof::Planet(_), _) => 0.0,
            (Dof::CarrierCw, _) => {
                // The planet pin moves by -(z x c) per unit clockwise carrier rotation.
                let disp = self.planet_centre.perp() * -1.0;
                self.planet_translation(n).dot(disp)
            }
        }
    }
}

/// Translation compliances (m/N, set frame, 2 x 2 row-major) of the planets' pins
/// and of the sun; `None` where the member is held rigidly.
#[derive(Debug, Clone, Default)]
pub struct Translations {
    pub planets: Vec<Option<[f64; 4]>>,
    pub sun: Option<[f64; 4]>,
}

fn quad(c: &[f64; 4], a: Vec2, b: Vec2) -> f64 {
    a.x * (c[0] * b.x + c[1] * b.y) + a.y * (c[2] * b.x + c[3] * b.y)
}

/// A zone of one mesh.
#[derive(Clone)]
struct SZone {
    mesh: usize,
    zone: Zone,
}

/// The contact of one tooth pair of one mesh at the solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetZoneResult {
    pub mesh: usize,
    pub k: i64,
    pub force: f64,
}

/// The solution of one position.
#[derive(Debug, Clone, PartialEq)]
pub struct SetPositionResult {
    /// Rigid unknowns in the order of the `dofs` asked for.
    pub rigid: Vec<f64>,
    pub zones: Vec<SetZoneResult>,
    pub strips: usize,
    pub rounds: usize,
}

struct Grid {
    lo: f64,
    hi: f64,
    n: usize,
    coarse: bool,
    shrinks: u32,
}

fn strip_normal(z: &Zone) -> Vec2 {
    z.normal
}

/// The compliance between strips `obs` and `loads` (flattened over meshes).
fn compliance(
    meshes: &[MeshAt<'_>],
    zones: &[SZone],
    tr: &Translations,
    obs: &[Strip],
    loads: &[Strip],
) -> FeResult<Mat<f64>> {
    let mut c = Mat::<f64>::zeros(obs.len(), loads.len());
    // Bodies: within each mesh only (the meshes of one body are coupled through
    // its rigid-body unknowns and supports, not elastically; see the module docs of
    // `set`).
    for (m, mesh) in meshes.iter().enumerate() {
        let oi: Vec<usize> = (0..obs.len())
            .filter(|&i| zones[obs[i].zone].mesh == m)
            .collect();
        let li: Vec<usize> = (0..loads.len())
            .filter(|&j| zones[loads[j].zone].mesh == m)
            .collect();
        if oi.is_empty() || li.is_empty() {
            continue;
        }
        for (b, body) in mesh.bodies.iter().enumerate() {
            let o: Vec<_> = oi.iter().map(|&i| obs[i].obs[b]).collect();
            let l: Vec<_> = li.iter().map(|&j| loads[j].loads[b]).collect();
            let cb = body.influence.compliance(&o, &l)?;
            for (a, &i) in oi.iter().enumerate() {
                for (bb, &j) in li.iter().enumerate() {
                    c[(i, j)] += cb[(a, bb)];
                }
            }
        }
    }
    // Translations of planet pins and of the sun.
    let vec_of = |s: &Strip, f: &dyn Fn(&MeshAt<'_>, Vec2) -> Vec2| {
        let z = &zones[s.zone];
        f(&meshes[z.mesh], strip_normal(&z.zone))
    };
    for (i, so) in obs.iter().enumerate() {
        let mo = &meshes[zones[so.zone].mesh];
        for (j, sl) in loads.iter().enumerate() {
            let ml = &meshes[zones[sl.zone].mesh];
            if mo.planet == ml.planet {
                if let Some(Some(ct)) = tr.planets.get(mo.planet) {
                    let a = vec_of(so, &|m, n| m.planet_translation(n));
                    let b = vec_of(sl, &|m, n| m.planet_translation(n));
                    c[(i, j)] += quad(ct, a, b);
                }
            }
            if let Some(cs) = &tr.sun {
                let a = vec_of(so, &|m, n| m.sun_translation(n));
                let b = vec_of(sl, &|m, n| m.sun_translation(n));
                c[(i, j)] += quad(cs, a, b);
            }
        }
    }
    Ok(c)
}

fn closures(
    meshes: &[MeshAt<'_>],
    zones: &[SZone],
    dofs: &[Dof],
    strips: &[Strip],
) -> Vec<Vec<f64>> {
    dofs.iter()
        .map(|&d| {
            strips
                .iter()
                .map(|s| {
                    let z = &zones[s.zone];
                    meshes[z.mesh].closure(d, s.point, z.zone.normal, s.gap)
                })
                .collect()
        })
        .collect()
}

/// Solves one position of the set: `dofs` are the rigid unknowns, `loads` their
/// generalised loads (torque on the input, zero on the planets).
pub fn solve_set_position(
    meshes: &[MeshAt<'_>],
    dofs: &[Dof],
    loads: &[f64],
    tr: &Translations,
    settings: &StripSettings,
    where_: &str,
) -> FeResult<SetPositionResult> {
    let matching: Matching = settings.matching;
    // Per-mesh rigid closing (zero for perfect involutes at their conjugate
    // placement) and candidate ranges, as for a pair.
    let mut zones: Vec<SZone> = Vec::new();
    let mut offset: Vec<f64> = Vec::new();
    for (m, mesh) in meshes.iter().enumerate() {
        let closing = mesh
            .zones
            .iter()
            .filter(|z| z.lever > 0.0)
            .map(|z| z.gap / z.lever)
            .fold(f64::INFINITY, f64::min);
        if !closing.is_finite() {
            return Err(FeError::Contact(format!(
                "{where_}: mesh {m} ({:?} of planet {}) has no tooth pair that can carry load",
                mesh.kind,
                mesh.planet + 1
            )));
        }
        for z in &mesh.zones {
            let o = z.gap - z.lever * closing;
            if o < 4.0 * mesh.g_lim {
                zones.push(SZone {
                    mesh: m,
                    zone: z.clone(),
                });
                offset.push(o);
            }
        }
    }
    let bodies_of = |zi: usize| meshes[zones[zi].mesh].bodies;
    let g_of = |zi: usize| meshes[zones[zi].mesh].g_lim;
    let ranges: Vec<(f64, f64)> = (0..zones.len())
        .map(|zi| {
            let m = bodies_of(zi)[0].spec.gear.spec.module;
            let g = g_of(zi);
            zone_extent(
                &zones[zi].zone,
                bodies_of(zi),
                (g - offset[zi]).max(0.25 * g),
                0.6 * m,
            )
        })
        .collect();
    let mut active: Vec<bool> = (0..zones.len()).map(|zi| offset[zi] < g_of(zi)).collect();
    let mut grids: Vec<Grid> = ranges
        .iter()
        .map(|&(lo, hi)| Grid {
            lo,
            hi,
            n: settings.coarse,
            coarse: true,
            shrinks: 0,
        })
        .collect();
    let m0 = meshes[0].bodies[0].spec.gear.spec.module;
    let fine_w_min = 1e-6 * m0;
    for round in 1..=12 {
        let mut strips: Vec<Strip> = Vec::new();
        let mut span = Vec::with_capacity(zones.len());
        for (zi, z) in zones.iter().enumerate() {
            let start = strips.len();
            if active[zi] {
                let g = &grids[zi];
                strips.extend(make_strips(
                    zi,
                    &z.zone,
                    bodies_of(zi),
                    g.lo,
                    g.hi,
                    g.n,
                    matching,
                    false,
                )?);
            }
            span.push(start..strips.len());
        }
        let c = compliance(meshes, &zones, tr, &strips, &strips)?;
        let g0: Vec<f64> = strips.iter().map(|s| s.gap).collect();
        let h = closures(meshes, &zones, dofs, &strips);
        let sol = solve_contact(&c, &g0, &h, loads, settings.tolerance).map_err(|e| {
            FeError::Contact(format!(
                "{where_}: {e} ({} strips over {} meshes); try a different accuracy",
                strips.len(),
                meshes.len()
            ))
        })?;
        let total: f64 = sol.force.iter().sum();
        let loaded = |k: usize| sol.force[k] > 1e-9 * total;

        let mut changed = false;
        for (zi, r) in span.iter().enumerate() {
            if r.is_empty() {
                continue;
            }
            let idx: Vec<usize> = r.clone().filter(|&k| loaded(k)).collect();
            let g = &grids[zi];
            let w = (g.hi - g.lo) / g.n as f64;
            if idx.is_empty() {
                if !g.coarse {
                    grids[zi] = Grid {
                        lo: ranges[zi].0,
                        hi: ranges[zi].1,
                        n: settings.coarse,
                        coarse: true,
                        shrinks: g.shrinks,
                    };
                    changed = true;
                }
                continue;
            }
            let (a, b) = (idx[0], *idx.last().unwrap());
            let (ta, tb) = (strips[a].tau - 0.5 * w, strips[b].tau + 0.5 * w);
            let patch = tb - ta;
            let z = &zones[zi].zone;
            let bz = bodies_of(zi);
            let at_lo = a == r.start && usable_points(z, bz, strips[a].tau - w).is_some();
            let at_hi = b == r.end - 1 && usable_points(z, bz, strips[b].tau + w).is_some();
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
                if hi - lo < settings.fine as f64 * fine_w_min {
                    let cm = 0.5 * (lo + hi);
                    lo = cm - 0.5 * settings.fine as f64 * fine_w_min;
                    hi = cm + 0.5 * settings.fine as f64 * fine_w_min;
                }
                grids[zi] = Grid {
                    lo,
                    hi,
                    n: settings.fine,
                    coarse: false,
                    shrinks: g.shrinks + u32::from(shrink),
                };
                changed = true;
            }
        }
        if changed {
            continue;
        }

        // Rigid closure at the solution: the scale of the approach.
        let rigid_at = |p1: Vec2, n: Vec2, gap: f64, mesh: &MeshAt<'_>| -> f64 {
            dofs.iter()
                .zip(&sol.rigid)
                .map(|(&d, &q)| mesh.closure(d, p1, n, gap) * q)
                .sum()
        };
        let approach = strips
            .iter()
            .map(|s| {
                let z = &zones[s.zone];
                rigid_at(s.point, z.zone.normal, s.gap, &meshes[z.mesh]).abs()
            })
            .fold(0.0, f64::max);

        // Penetration check over the candidate range of every zone.
        let mut checks: Vec<Strip> = Vec::new();
        for (zi, z) in zones.iter().enumerate() {
            let (lo, hi) = ranges[zi];
            for s in make_strips(
                zi,
                &z.zone,
                bodies_of(zi),
                lo,
                hi,
                settings.coarse,
                matching,
                false,
            )? {
                let g = &grids[zi];
                if !active[zi] || s.tau < g.lo || s.tau > g.hi {
                    checks.push(s);
                }
            }
        }
        let mut violated = false;
        if !checks.is_empty() {
            let cc = compliance(meshes, &zones, tr, &checks, &strips)?;
            for (i, s) in checks.iter().enumerate() {
                let z = &zones[s.zone];
                let mut g = s.gap - rigid_at(s.point, z.zone.normal, s.gap, &meshes[z.mesh]);
                for (j, f) in sol.force.iter().enumerate() {
                    g += cc[(i, j)] * f;
                }
                if g < -1e-4 * approach {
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
        // Tooth pairs outside the modelled teeth must stay open.
        for (m, mesh) in meshes.iter().enumerate() {
            for z in &mesh.outside {
                let p1 = z.center - z.normal * (0.5 * z.gap);
                let g = z.gap - rigid_at(p1, z.normal, z.gap, mesh);
                if g < 0.05 * approach {
                    return Err(FeError::Contact(format!(
                        "{where_}: mesh {m} ({:?} of planet {}): tooth pair {} outside the \
                         modelled teeth comes within {g:.2e} m of contact; build the set model \
                         with positions covering it",
                        mesh.kind,
                        mesh.planet + 1,
                        z.k
                    )));
                }
            }
        }
        let mut zres = Vec::new();
        for (zi, r) in span.iter().enumerate() {
            let f: f64 = r.clone().map(|k| sol.force[k]).sum();
            if r.is_empty() || f <= 1e-9 * total {
                continue;
            }
            zres.push(SetZoneResult {
                mesh: zones[zi].mesh,
                k: zones[zi].zone.k,
                force: f,
            });
        }
        return Ok(SetPositionResult {
            rigid: sol.rigid,
            zones: zres,
            strips: strips.len(),
            rounds: round,
        });
    }
    Err(FeError::Contact(format!(
        "{where_}: the contact patches did not settle within 12 regridding rounds; try another \
         accuracy level"
    )))
}

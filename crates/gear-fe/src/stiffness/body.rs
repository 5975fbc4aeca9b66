//! A gear body of the contact model: its FE mesh (the loaded teeth in full detail),
//! supports, one Cholesky factorisation, the loaded surfaces and their influence
//! coefficients. Built once, shared by every position, torque and centre distance.

use std::sync::Arc;
use std::time::Instant;

use crate::assembly::{Constraints, Pilot};
use crate::contact::{BodyInfluence, InfluenceOptions, LoadSurface, LoadedSurface, NodeLoad};
use crate::element::Material;
use crate::fe_error::{FeError, FeResult};
use crate::geometry::{Gear, Vec2};
use crate::mesh::{CrackSeam, CrackSpec, Flank, GearMesh, GearMeshOptions, PinHoles, ToothDetail};
use crate::solve::Model;

use super::outline::ToothOutline;

/// How a body is held.
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// The bore (external gear) or the rim outer circle (internal gear) tied to a rigid
    /// pilot at the centre, held in translation and rotation. For the driver the
    /// rotation of this rigid hub is the rigid unknown of the contact problem, so
    /// holding it here is exact.
    RigidHub,
    /// Every node of the support circle held (the thesis's "fully fixed outer rim").
    FixedRim,
    /// Pin holes through the rim of an internal gear, each tied to a pilot that is held
    /// (`stiffness = None`) or on translational springs Kxx = Kyy (N/m) to ground.
    Pins {
        holes: PinHoles,
        stiffness: Option<f64>,
    },
}

/// Everything that defines one body.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    pub gear: Gear,
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    /// The flank that carries the load (gear frame).
    pub flank: Flank,
    /// Teeth (gear-frame indices) that can come into contact, in meshing order: each
    /// gets full mesh detail and a loaded surface.
    pub teeth: Vec<u32>,
    /// A root crack (gear-frame tooth and flank).
    pub crack: Option<CrackSpec>,
    pub support: Support,
    /// Mesh refinement level (1..=8).
    pub level: u32,
    /// Stored couplings between loaded surfaces (indices into `teeth`): `None` for all.
    pub couplings: Option<Vec<(usize, usize)>>,
    /// The deepest radius a contact can reach on the flank (the start of the active
    /// profile, from the mating tip); flank nodes further from the tip than this, less
    /// a margin, get no unit loads. `None`: the whole flank.
    pub active_limit: Option<f64>,
}

/// Sizes and timings of a built body (for reports and benchmarks).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyStats {
    pub nodes: usize,
    pub dofs: usize,
    pub factor_entries: usize,
    pub unit_load_solves: usize,
    pub stored_coefficients: usize,
    pub seconds_mesh: f64,
    pub seconds_factorize: f64,
    pub seconds_influence: f64,
}

/// A built body (see the module docs).
#[derive(Debug, Clone)]
pub struct GearBody {
    pub spec: BodySpec,
    pub mesh: Arc<GearMesh>,
    pub material: Material,
    pub influence: BodyInfluence,
    pub outline: ToothOutline,
    pub crack: Option<CrackSeam>,
    pub stats: BodyStats,
}

impl GearBody {
    pub fn build(spec: BodySpec) -> FeResult<Self> {
        let t0 = Instant::now();
        if spec.teeth.is_empty() {
            return Err(FeError::Mesh(
                "a contact body needs at least one loaded tooth".into(),
            ));
        }
        let z = spec.gear.teeth();
        if let Some(&t) = spec.teeth.iter().find(|&&t| t >= z) {
            return Err(FeError::Mesh(format!(
                "loaded tooth {t}: the gear has teeth 0..{}",
                z - 1
            )));
        }
        let material = Material::plane_stress(
            spec.youngs_modulus,
            spec.poisson_ratio,
            spec.gear.spec.face_width,
        )?;
        let pins = match &spec.support {
            Support::Pins { holes, stiffness } => {
                if let Some(k) = stiffness {
                    if !(k.is_finite() && *k > 0.0) {
                        return Err(FeError::InvalidParameter {
                            param: "pin_stiffness",
                            value: *k,
                            valid: "must be a finite number > 0 (None: rigid pins)".into(),
                        });
                    }
                }
                Some(holes.clone())
            }
            _ => None,
        };
        let gm = GearMesh::build(
            &spec.gear,
            &GearMeshOptions {
                level: spec.level,
                detail: ToothDetail::List(spec.teeth.clone()),
                crack: spec.crack,
                quarter_point: false,
                pins,
                transition_depth: None,
            },
        )?;
        let mut cons = Constraints::new();
        match &spec.support {
            Support::RigidHub => {
                cons.add_pilot(Pilot::fixed(Vec2::default(), gm.support_nodes.clone()));
            }
            Support::FixedRim => {
                cons.fix_nodes(&gm.support_nodes);
            }
            Support::Pins { stiffness, .. } => {
                for p in &gm.pins {
                    cons.add_pilot(match stiffness {
                        None => Pilot::fixed(p.center, p.nodes.clone()),
                        Some(k) => Pilot::spring(p.center, p.nodes.clone(), *k),
                    });
                }
            }
        }
        let seconds_mesh = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let model = Model::new(Arc::new(gm.mesh.clone()), material, cons)?;
        let fact = model.factorize(&model.assemble()?)?;
        let seconds_factorize = t1.elapsed().as_secs_f64();
        let t2 = Instant::now();
        let surfaces = spec
            .teeth
            .iter()
            .map(|&t| {
                let (nodes, n_flank) = surface_nodes(&gm, t, spec.flank);
                let surface = LoadSurface::new(&gm.mesh, nodes)?;
                let loads = node_loads(&gm, &spec, &surface, n_flank);
                Ok(LoadedSurface { surface, loads })
            })
            .collect::<FeResult<Vec<_>>>()?;
        let extra = match &gm.crack {
            Some(c) => vec![c.pairs.iter().flat_map(|&(a, b)| [a, b]).collect()],
            None => vec![],
        };
        let influence = BodyInfluence::compute(
            &fact,
            surfaces,
            extra,
            &InfluenceOptions {
                couplings: spec.couplings.clone(),
                ..Default::default()
            },
        )?;
        let seconds_influence = t2.elapsed().as_secs_f64();
        let stats = BodyStats {
            nodes: gm.mesh.n_nodes(),
            dofs: model.n_reduced(),
            factor_entries: model.factor_nnz(),
            unit_load_solves: influence.n_solves(),
            stored_coefficients: influence.n_stored(),
            seconds_mesh,
            seconds_factorize,
            seconds_influence,
        };
        Ok(Self {
            outline: ToothOutline::new(&spec.gear, spec.flank)?,
            crack: gm.crack.clone(),
            mesh: Arc::new(gm),
            material,
            influence,
            spec,
            stats,
        })
    }

    /// Surface index of gear-frame tooth `tooth`, if it is loaded.
    pub fn surface_of(&self, tooth: u32) -> Option<usize> {
        self.spec.teeth.iter().position(|&t| t == tooth)
    }

    /// Opening of the crack faces (m, along the crack normal; negative = overlap) under
    /// the given strip loads, one value per seam node pair.
    pub fn crack_openings(
        &self,
        loads: &[crate::contact::StripLoad],
        forces: &[f64],
    ) -> FeResult<Option<Vec<f64>>> {
        let Some(c) = self.crack.as_ref() else {
            return Ok(None);
        };
        let u = self.influence.group_displacements(0, loads, forces)?;
        Ok(Some(
            (0..c.pairs.len())
                .map(|k| (u[2 * k + 1] - u[2 * k]).dot(c.normal))
                .collect(),
        ))
    }
}

/// The loaded surface of `tooth`: the flank from the root split point to the tip
/// corner, then the tip row to about the middle of the tip land (corner contact under
/// load rolls onto the tip round and the edge of the land). Also the number of flank
/// nodes (the first ones).
fn surface_nodes(gm: &GearMesh, tooth: u32, flank: Flank) -> (Vec<u32>, usize) {
    let mut nodes = gm.flank(tooth, flank).nodes.clone();
    let n_flank = nodes.len();
    let tip = &gm.tips[tooth as usize];
    let ni = (tip.len() - 1) / 2;
    let q = ni.div_ceil(2).max(1);
    let take = (2 * q).min(tip.len() - 1);
    match flank {
        Flank::Left => nodes.extend_from_slice(&tip[1..=take]),
        Flank::Right => nodes.extend(tip.iter().rev().skip(1).take(take)),
    }
    (nodes, n_flank)
}

/// Flank edges next to the tip corner that get loads in both directions.
const CORNER_EDGES: usize = 2;

/// Unit loads per surface node: none below the active profile (less a margin of a
/// tenth of a module and two edges), along the normal on the flank, in x and y on the
/// last flank edges and the tip, where corner contact turns the force away from the
/// surface normal.
fn node_loads(gm: &GearMesh, spec: &BodySpec, s: &LoadSurface, n_flank: usize) -> Vec<NodeLoad> {
    let m = spec.gear.spec.module;
    let internal = spec.gear.internal();
    (0..s.nodes.len())
        .map(|k| {
            if k + 1 >= n_flank - 2 * CORNER_EDGES {
                return NodeLoad::Both;
            }
            if let Some(limit) = spec.active_limit {
                let e = (k / 2).min(s.n_edges() - 1);
                let h = (s.point(e, 1.0) - s.point(e, -1.0)).norm();
                let margin = 0.1 * m + 2.0 * h;
                let r = gm.mesh.nodes[s.nodes[k] as usize].norm();
                let beyond = if internal {
                    r > limit + margin
                } else {
                    r < limit - margin
                };
                if beyond {
                    return NodeLoad::None;
                }
            }
            NodeLoad::Normal
        })
        .collect()
}

//! Stresses in the ring for sensor placement (thesis §7.4.2): the ring body of the
//! set's ring-planet model, loaded at each position by the contact strips of every
//! ring-planet mesh (all planets act on the one ring body: their strip loads are in
//! the ring's own frame), solved once per position with the body's own factorisation;
//! von Mises stress (plane stress, nodal average) at the root of each listed tooth and
//! on the rim behind it.

use std::f64::consts::PI;
use std::sync::Arc;

use rayon::prelude::*;

use crate::assembly::{Constraints, Loads, Pilot};
use crate::fe_error::{FeError, FeResult};
use crate::geometry::Vec2;
use crate::solve::post::nodal_von_mises;
use crate::solve::Model;
use crate::stiffness::{GearBody, Support};

use super::{MeshKind, SetModel};

/// Largest von Mises stress (Pa) per position and tooth: at the tooth's root fillets
/// and on the outer rim surface within half a tooth pitch of its centre line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RingStresses {
    pub carrier_angle: Vec<f64>,
    /// Meshing-order numbers of the teeth (tooth n meets planet 1 n cycles after 0).
    pub teeth: Vec<u32>,
    /// (position, tooth), row-major.
    pub root: Vec<f64>,
    pub rim: Vec<f64>,
    pub torsional: Vec<f64>,
}

/// Quadratic edge shape functions at xi.
fn shape(xi: f64) -> [f64; 3] {
    [0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)]
}

fn angle_diff(a: f64, b: f64) -> f64 {
    (a - b + PI).rem_euclid(2.0 * PI) - PI
}

impl SetModel {
    /// Ring stresses at `torque` over the model's positions for the meshing-order
    /// ring teeth `teeth` (the model's ring-planet meshes must take part).
    pub fn ring_stresses(&self, torque: f64, teeth: &[u32]) -> FeResult<RingStresses> {
        if self.rp.is_empty() {
            return Err(FeError::InvalidParameter {
                param: "subsystem",
                value: f64::NAN,
                valid: "ring stresses need the ring-planet meshes (overall, branch or \
                        ring_planet)"
                    .into(),
            });
        }
        let zr = self.set.ring.teeth();
        if let Some(&t) = teeth.iter().find(|&&t| t >= zr) {
            return Err(FeError::InvalidParameter {
                param: "teeth",
                value: t as f64,
                valid: format!("ring teeth are numbered 0..{}", zr - 1),
            });
        }
        // The ring body (index 0: the ring is shared by every planet's model).
        let ring: &GearBody = &self.rp[0].driven;
        let gm = &ring.mesh;
        let mut cons = Constraints::new();
        match &ring.spec.support {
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
        let model = Model::new(Arc::new(gm.mesh.clone()), ring.material, cons)?;
        let fact = model.factorize(&model.assemble()?)?;
        // Sample nodes per tooth: root fillets and outer rim within half a pitch.
        let pitch = 2.0 * PI / zr as f64;
        let g = &ring.spec.gear;
        let (r_root, r_out) = (g.root_radius, gm.support_radius);
        let m = g.spec.module;
        let samples: Vec<(Vec<usize>, Vec<usize>)> = teeth
            .iter()
            .map(|&n| {
                let t = self.set.planet_ring.frame_tooth(1, n as i64) as usize;
                let tip = &gm.tips[t];
                let c = tip
                    .iter()
                    .fold(Vec2::default(), |a, &k| a + gm.mesh.nodes[k as usize]);
                let centre = c.angle();
                let mut root = Vec::new();
                let mut rim = Vec::new();
                for (k, p) in gm.mesh.nodes.iter().enumerate() {
                    let r = p.norm();
                    if angle_diff(p.angle(), centre).abs() > 0.5 * pitch {
                        continue;
                    }
                    if (r - r_root).abs() < 0.35 * m {
                        root.push(k);
                    }
                    if r > r_out - 1e-6 * r_out {
                        rim.push(k);
                    }
                }
                (root, rim)
            })
            .collect();
        if let Some((i, _)) = samples
            .iter()
            .enumerate()
            .find(|(_, (a, b))| a.is_empty() || b.is_empty())
        {
            return Err(FeError::Mesh(format!(
                "no mesh node found at the root or on the rim of ring tooth {}",
                teeth[i]
            )));
        }
        let pos = self.spec.positions.clone();
        let rows: Vec<(f64, Vec<f64>, Vec<f64>)> = pos
            .par_iter()
            .map(|&c| -> FeResult<_> {
                let r = self.position(torque, c)?;
                let mut l = Loads::new();
                for &(kind, load, f) in &r.driven_loads {
                    if kind != MeshKind::RingPlanet {
                        continue;
                    }
                    let s = ring.influence.surface(load.surface);
                    let nodes = s.edge_nodes(load.point.edge);
                    for (k, w) in nodes.iter().zip(shape(load.point.xi)) {
                        l.force(s.nodes[*k], load.direction * (f * w));
                    }
                }
                let sol = fact.solve(&l)?;
                let vm = nodal_von_mises(&gm.mesh, &ring.material, &sol.u)?;
                let max_of = |v: &[usize]| v.iter().map(|&k| vm[k]).fold(0.0, f64::max);
                Ok((
                    torque / r.rigid[0],
                    samples.iter().map(|s| max_of(&s.0)).collect(),
                    samples.iter().map(|s| max_of(&s.1)).collect(),
                ))
            })
            .collect::<FeResult<_>>()?;
        let mut out = RingStresses {
            carrier_angle: pos,
            teeth: teeth.to_vec(),
            ..Default::default()
        };
        for (k, root, rim) in rows {
            out.torsional.push(k);
            out.root.extend(root);
            out.rim.extend(rim);
        }
        Ok(out)
    }
}

//! Influence coefficients of one elastic body, computed once by superposition.
//!
//! A strip load anywhere on a loaded surface is, in the FE model, a combination of unit
//! nodal forces at the nodes of the edge it sits on (consistent loads, exact within the
//! FE space). [`BodyInfluence::compute`] solves the factorised body once for a unit
//! force in x and in y at every node of every loaded surface (all right-hand sides in
//! batches, in parallel) and keeps the displacements of the nodes near the surfaces
//! (the "bands"). Any later contact position then needs no solve at all.
//!
//! The contact half-width (0.05-0.5 mm) is far below the FE flank resolution (m/14 at
//! the finest level), so the surface displacement under a strip is not taken from the
//! FE solution at the surface. Following Vijayakar's matching-surface idea, the normal
//! displacement at surface point i under strip j is
//!
//! ```text
//!   u_i = u_FE(i') + [ u_HP(i) - u_HP(i') ]
//! ```
//!
//! where i' lies at a depth d under i along the inward normal, u_FE is the FE
//! displacement there (accurate at a few element sizes from the load) and u_HP the
//! exact half-plane (Flamant) solution of the strip (see [`super::halfplane`]). The
//! bracket carries the local, singular part of the field that the FE cannot resolve;
//! it decays like (d / distance)^2, so it matters only between strips of the same
//! surface. d must be several element sizes (for the FE part) and small against the
//! radius of curvature and the thickness of the body (for the half-plane part); the
//! result is independent of d in between (tested).

use std::collections::HashMap;
use std::sync::Arc;

use faer::Mat;
use rayon::prelude::*;

use super::halfplane::HalfPlane;
use super::surface::{edge_shape, LoadSurface, SurfacePoint};
use crate::element::{ElementGeometry, ElementKind};
use crate::fe_error::{FeError, FeResult};
use crate::geometry::Vec2;
use crate::mesh::Mesh;
use crate::solve::Factorization;

/// Which unit loads a surface node gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeLoad {
    /// No load: contact strips may not sit on an edge using this node.
    None,
    /// One unit load along the node's outward normal: enough where contact forces are
    /// normal to the surface (a strip's force along n then enters as n . normal; the
    /// dropped tangential part is below 2-3 % of the force at the edge nodes of a strip
    /// on a flank, and opposite at its two ends).
    Normal,
    /// Unit loads in x and y: any direction (tip corners, where the contact normal
    /// turns away from the surface normal).
    Both,
}

/// A loaded surface and the loads of each of its nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedSurface {
    pub surface: LoadSurface,
    pub loads: Vec<NodeLoad>,
}

impl LoadedSurface {
    /// Every node loaded in x and y.
    pub fn full(surface: LoadSurface) -> Self {
        let n = surface.nodes.len();
        Self {
            surface,
            loads: vec![NodeLoad::Both; n],
        }
    }
}

/// How the influence coefficients are computed.
#[derive(Debug, Clone, PartialEq)]
pub struct InfluenceOptions {
    /// Depth of the band of stored nodes below each surface, in units of the surface's
    /// longest edge (must cover the deepest matching point).
    pub band_depth: f64,
    /// Right-hand sides per triangular solve.
    pub batch: usize,
    /// Pairs (observed surface, loaded surface) whose coupling is stored; `None`: all.
    /// Contact strips on surface s observed at surface o need the pair (o, s).
    pub couplings: Option<Vec<(usize, usize)>>,
}

impl Default for InfluenceOptions {
    fn default() -> Self {
        Self {
            band_depth: 4.0,
            batch: 48,
            couplings: None,
        }
    }
}

/// Displacements of a set of observed nodes under the unit loads of every loaded
/// surface (`blocks[s]` is `None` when the coupling to surface s is not stored).
#[derive(Debug, Clone)]
struct ObservedGroup {
    nodes: Vec<u32>,
    row_of: HashMap<u32, usize>,
    /// Elements searched for matching points (band groups only).
    elements: Vec<usize>,
    /// Row-major (2 x nodes) x (load columns of the surface) per loaded surface.
    blocks: Vec<Option<Vec<f64>>>,
}

/// A displacement component to observe: at matching depth `depth` under the surface
/// point `point` of surface `surface`, along the unit vector `direction` (body frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    pub surface: usize,
    pub point: SurfacePoint,
    pub depth: f64,
    pub direction: Vec2,
}

/// A unit force along `direction` spread uniformly over `width` of arc length centred
/// at `point` of surface `surface`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripLoad {
    pub surface: usize,
    pub point: SurfacePoint,
    pub width: f64,
    pub direction: Vec2,
}

/// The precomputed influence coefficients of one factorised body.
#[derive(Debug, Clone)]
pub struct BodyInfluence {
    mesh: Arc<Mesh>,
    thickness: f64,
    halfplane: HalfPlane,
    surfaces: Vec<LoadSurface>,
    /// Per surface and node: (first column, load kind, node normal).
    node_cols: Vec<Vec<(usize, NodeLoad, Vec2)>>,
    /// Per surface: first column and number of columns.
    col_range: Vec<(usize, usize)>,
    n_rhs: usize,
    /// One band group per surface, then the extra groups.
    groups: Vec<ObservedGroup>,
}

/// Natural coordinates of `p` in element `g`, if it lies inside (Newton on the map).
pub fn inverse_map(g: &ElementGeometry, p: Vec2) -> Option<(f64, f64)> {
    let (mut xi, mut eta) = match g.kind {
        ElementKind::Quad8 => (0.0, 0.0),
        ElementKind::Tri6 => (1.0 / 3.0, 1.0 / 3.0),
    };
    let nn = g.kind.n_nodes();
    for _ in 0..40 {
        let (n, dxi, deta) = g.kind.eval(xi, eta);
        let (mut x, mut j00, mut j01, mut j10, mut j11) = (Vec2::default(), 0.0, 0.0, 0.0, 0.0);
        for k in 0..nn {
            let q = g.xy[k];
            x = x + q * n[k];
            j00 += dxi[k] * q.x;
            j01 += deta[k] * q.x;
            j10 += dxi[k] * q.y;
            j11 += deta[k] * q.y;
        }
        let r = x - p;
        let det = j00 * j11 - j01 * j10;
        if !det.is_finite() || det == 0.0 {
            return None;
        }
        let dxi_ = (j11 * r.x - j01 * r.y) / det;
        let deta_ = (-j10 * r.x + j00 * r.y) / det;
        xi -= dxi_;
        eta -= deta_;
        // Far outside: give up early (the map is not invertible there anyway).
        if xi.abs() > 3.0 || eta.abs() > 3.0 {
            return None;
        }
        if dxi_.abs() < 1e-13 && deta_.abs() < 1e-13 {
            break;
        }
    }
    let tol = 1e-9;
    let inside = match g.kind {
        ElementKind::Quad8 => xi.abs() <= 1.0 + tol && eta.abs() <= 1.0 + tol,
        ElementKind::Tri6 => xi >= -tol && eta >= -tol && xi + eta <= 1.0 + tol,
    };
    inside.then_some((xi, eta))
}

impl BodyInfluence {
    /// Solves the factorised body for unit nodal forces on every node of `surfaces` and
    /// stores the displacements of the band nodes of each surface and of the nodes of
    /// each `extra` group (e.g. crack faces).
    pub fn compute(
        factorization: &Factorization,
        loaded: Vec<LoadedSurface>,
        extra: Vec<Vec<u32>>,
        opts: &InfluenceOptions,
    ) -> FeResult<Self> {
        let model = factorization.model();
        let mesh = Arc::new(model.mesh().clone());
        let material = *model.material();
        if loaded.is_empty() {
            return Err(FeError::Load("no loaded surface given".into()));
        }
        if let Some(l) = loaded
            .iter()
            .find(|l| l.loads.len() != l.surface.nodes.len())
        {
            return Err(FeError::Load(format!(
                "{} node loads for a surface of {} nodes",
                l.loads.len(),
                l.surface.nodes.len()
            )));
        }
        if !(opts.band_depth.is_finite() && opts.band_depth > 0.0) || opts.batch == 0 {
            return Err(FeError::InvalidParameter {
                param: "band_depth",
                value: opts.band_depth,
                valid: "must be > 0 (and batch >= 1)".into(),
            });
        }
        let mut node_cols = Vec::with_capacity(loaded.len());
        let mut col_range = Vec::with_capacity(loaded.len());
        // Unit loads: each column is (node, direction).
        let mut load_of_col: Vec<(u32, Vec2)> = Vec::new();
        for l in &loaded {
            let first = load_of_col.len();
            let mut cols = Vec::with_capacity(l.loads.len());
            for (k, (&node, &kind)) in l.surface.nodes.iter().zip(&l.loads).enumerate() {
                let nrm = l.surface.node_normal(k);
                cols.push((load_of_col.len(), kind, nrm));
                match kind {
                    NodeLoad::None => {}
                    NodeLoad::Normal => load_of_col.push((node, nrm)),
                    NodeLoad::Both => {
                        load_of_col.push((node, Vec2::new(1.0, 0.0)));
                        load_of_col.push((node, Vec2::new(0.0, 1.0)));
                    }
                }
            }
            node_cols.push(cols);
            col_range.push((first, load_of_col.len() - first));
        }
        let n_rhs = load_of_col.len();
        let surfaces: Vec<LoadSurface> = loaded.into_iter().map(|l| l.surface).collect();
        let ns = surfaces.len();
        let coupled = |o: usize, s: usize| match &opts.couplings {
            None => true,
            Some(v) => v.contains(&(o, s)),
        };

        // Band groups: elements with a node within the band depth of a surface node.
        let mut groups = Vec::with_capacity(ns + extra.len());
        for (si, s) in surfaces.iter().enumerate() {
            let hmax = (0..s.n_edges()).map(|e| edge_len(s, e)).fold(0.0, f64::max);
            let reach = (opts.band_depth + 1.0) * hmax;
            let pts: Vec<Vec2> = s.nodes.iter().map(|&n| mesh.nodes[n as usize]).collect();
            let (lo, hi) = bbox(&pts, reach);
            let near = |p: Vec2| {
                p.x >= lo.x
                    && p.y >= lo.y
                    && p.x <= hi.x
                    && p.y <= hi.y
                    && pts.iter().any(|q| (*q - p).norm() <= reach)
            };
            let elements: Vec<usize> = (0..mesh.n_elements())
                .filter(|&e| {
                    mesh.elements[e]
                        .node_ids()
                        .iter()
                        .any(|&n| near(mesh.nodes[n as usize]))
                })
                .collect();
            let mut nodes: Vec<u32> = elements
                .iter()
                .flat_map(|&e| mesh.elements[e].node_ids().to_vec())
                .collect();
            nodes.sort_unstable();
            nodes.dedup();
            let blocks = (0..ns).map(|t| coupled(si, t).then(Vec::new)).collect();
            groups.push(ObservedGroup {
                row_of: nodes.iter().enumerate().map(|(i, &n)| (n, i)).collect(),
                nodes,
                elements,
                blocks,
            });
        }
        for g in extra {
            if let Some(&n) = g.iter().find(|&&n| n as usize >= mesh.n_nodes()) {
                return Err(FeError::Load(format!("observed node {n} does not exist")));
            }
            groups.push(ObservedGroup {
                row_of: g.iter().enumerate().map(|(i, &n)| (n, i)).collect(),
                nodes: g,
                elements: Vec::new(),
                blocks: (0..ns).map(|_| Some(Vec::new())).collect(),
            });
        }

        let dofs = model.dofs();
        let nr = dofs.n_reduced;
        // Rows gathered per batch: every observed node of every group, both components.
        let obs_ext: Vec<usize> = groups
            .iter()
            .flat_map(|g| {
                g.nodes
                    .iter()
                    .flat_map(|&n| [2 * n as usize, 2 * n as usize + 1])
            })
            .collect();
        let batches: Vec<(usize, usize)> = (0..n_rhs)
            .step_by(opts.batch)
            .map(|c0| (c0, (c0 + opts.batch).min(n_rhs)))
            .collect();
        let gathered: Vec<Vec<f64>> = batches
            .par_iter()
            .map(|&(c0, c1)| {
                let m = c1 - c0;
                let mut x = Mat::<f64>::zeros(nr, m);
                for j in 0..m {
                    let (n, dir) = load_of_col[c0 + j];
                    for (c, v) in [(0, dir.x), (1, dir.y)] {
                        for (g, coef) in dofs.terms[2 * n as usize + c].iter() {
                            if (g as usize) < nr {
                                x[(g as usize, j)] += coef * v;
                            }
                        }
                    }
                }
                factorization.solve_reduced_in_place(x.as_mut());
                // Row-major (observed row) x (batch column).
                let mut out = vec![0.0; obs_ext.len() * m];
                for (r, &e) in obs_ext.iter().enumerate() {
                    for (g, coef) in dofs.terms[e].iter() {
                        if (g as usize) < nr {
                            for j in 0..m {
                                out[r * m + j] += coef * x[(g as usize, j)];
                            }
                        }
                    }
                }
                out
            })
            .collect();

        // Scatter into the stored blocks.
        let mut row0 = 0;
        for g in groups.iter_mut() {
            let rows = 2 * g.nodes.len();
            for (t, block) in g.blocks.iter_mut().enumerate() {
                let Some(block) = block else { continue };
                let (c0, nc) = col_range[t];
                block.resize(rows * nc, 0.0);
                for (b, &(b0, b1)) in batches.iter().enumerate() {
                    let m = b1 - b0;
                    let (lo, hi) = (c0.max(b0), (c0 + nc).min(b1));
                    for c in lo..hi {
                        for r in 0..rows {
                            block[r * nc + (c - c0)] = gathered[b][(row0 + r) * m + (c - b0)];
                        }
                    }
                }
            }
            row0 += rows;
        }
        Ok(Self {
            mesh,
            thickness: material.thickness,
            halfplane: HalfPlane::new(&material),
            surfaces,
            node_cols,
            col_range,
            n_rhs,
            groups,
        })
    }

    pub fn surfaces(&self) -> &[LoadSurface] {
        &self.surfaces
    }
    pub fn surface(&self, s: usize) -> &LoadSurface {
        &self.surfaces[s]
    }
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    pub fn halfplane(&self) -> &HalfPlane {
        &self.halfplane
    }
    pub fn thickness(&self) -> f64 {
        self.thickness
    }
    /// Number of unit-load solves that were made.
    pub fn n_solves(&self) -> usize {
        self.n_rhs
    }
    /// Number of stored coefficients (memory / 8 bytes).
    pub fn n_stored(&self) -> usize {
        self.groups
            .iter()
            .flat_map(|g| g.blocks.iter().flatten().map(|b| b.len()))
            .sum()
    }

    /// Interpolation of observed group rows at the matching point of `o`:
    /// (row, weight) pairs for the x and y components.
    fn matching_weights(&self, o: &Observation) -> FeResult<Vec<(usize, f64)>> {
        let g = &self.groups[o.surface];
        let target = o.point.position - o.point.normal * o.depth;
        for &e in &g.elements {
            let geom = self.mesh.geometry(e);
            let (lo, hi) = bbox(&geom.xy[..geom.kind.n_nodes()], 1e-9);
            if target.x < lo.x || target.y < lo.y || target.x > hi.x || target.y > hi.y {
                continue;
            }
            if let Some((xi, eta)) = inverse_map(&geom, target) {
                let (n, _, _) = geom.kind.eval(xi, eta);
                let ids = self.mesh.elements[e].node_ids();
                let mut w = Vec::with_capacity(2 * ids.len());
                for (k, &node) in ids.iter().enumerate() {
                    let row = *g.row_of.get(&node).ok_or_else(|| {
                        FeError::Load(format!("node {node} of band element {e} is not stored"))
                    })?;
                    w.push((2 * row, n[k] * o.direction.x));
                    w.push((2 * row + 1, n[k] * o.direction.y));
                }
                return Ok(w);
            }
        }
        Err(FeError::Load(format!(
            "the matching point {:.3} mm under surface {} at arc length {:.3} mm lies outside \
             the stored band (depth {:.3} mm): reduce the matching depth or widen the band",
            o.depth * 1e3,
            o.surface,
            o.point.sigma * 1e3,
            o.depth * 1e3
        )))
    }

    /// True if every node of the edge under `point` of surface `s` carries unit loads
    /// (a contact strip may sit there).
    pub fn is_loaded(&self, s: usize, point: &SurfacePoint) -> bool {
        self.surfaces[s]
            .edge_nodes(point.edge)
            .iter()
            .all(|&ln| self.node_cols[s][ln].1 != NodeLoad::None)
    }

    /// Load columns and weights of a unit force along `dir` at `point` of surface `s`.
    fn strip_columns(
        &self,
        s: usize,
        point: &SurfacePoint,
        dir: Vec2,
    ) -> FeResult<Vec<(usize, f64)>> {
        let sh = edge_shape(point.xi);
        let nodes = self.surfaces[s].edge_nodes(point.edge);
        let mut w = Vec::with_capacity(6);
        for (k, &ln) in nodes.iter().enumerate() {
            let (col, kind, nrm) = self.node_cols[s][ln];
            match kind {
                NodeLoad::None => {
                    return Err(FeError::Load(format!(
                        "a contact strip at arc length {:.3} mm of surface {s} sits on an \
                         unloaded part of it (node {}): the contact reaches beyond the active \
                         profile the body was prepared for",
                        point.sigma * 1e3,
                        self.surfaces[s].nodes[ln]
                    )))
                }
                NodeLoad::Normal => w.push((col, sh[k] * dir.dot(nrm))),
                NodeLoad::Both => {
                    w.push((col, sh[k] * dir.x));
                    w.push((col + 1, sh[k] * dir.y));
                }
            }
        }
        Ok(w)
    }

    /// Compliance matrix (m/N): entry (i, j) is the displacement component of
    /// observation i under the unit strip load j, FE far field at the matching point plus
    /// the half-plane near-field correction between strips of the same surface.
    pub fn compliance(&self, obs: &[Observation], loads: &[StripLoad]) -> FeResult<Mat<f64>> {
        let mut c = Mat::<f64>::zeros(obs.len(), loads.len());
        // Nodal-load weights of every strip: (column, weight).
        let strip_cols: Vec<(usize, Vec<(usize, f64)>)> = loads
            .iter()
            .map(|l| {
                Ok((
                    l.surface,
                    self.strip_columns(l.surface, &l.point, l.direction)?,
                ))
            })
            .collect::<FeResult<_>>()?;
        // Sequential: callers parallelise over positions.
        let rows: Vec<Vec<f64>> = obs
            .iter()
            .map(|o| -> FeResult<Vec<f64>> {
                let wts = self.matching_weights(o)?;
                let g = &self.groups[o.surface];
                // G[col] for every loaded surface whose coupling is stored.
                let mut gcol = vec![f64::NAN; self.n_rhs];
                for (t, block) in g.blocks.iter().enumerate() {
                    let Some(block) = block else { continue };
                    let (c0, nc) = self.col_range[t];
                    let dst = &mut gcol[c0..c0 + nc];
                    dst.fill(0.0);
                    for &(r, w) in &wts {
                        let src = &block[r * nc..(r + 1) * nc];
                        for (d, s) in dst.iter_mut().zip(src) {
                            *d += w * s;
                        }
                    }
                }
                let mut row = vec![0.0; loads.len()];
                for (j, (s, w)) in strip_cols.iter().enumerate() {
                    let mut v = 0.0;
                    for &(col, wt) in w {
                        v += wt * gcol[col];
                    }
                    if v.is_nan() {
                        return Err(FeError::Load(format!(
                            "the coupling of loaded surface {s} observed at surface {} was not \
                             computed (InfluenceOptions::couplings)",
                            o.surface
                        )));
                    }
                    let l = &loads[j];
                    if l.surface == o.surface {
                        let x = o.point.sigma - l.point.sigma;
                        let nf = o.direction.dot(o.point.normal) * l.direction.dot(l.point.normal);
                        v += nf
                            * self
                                .halfplane
                                .strip_surface_minus_depth(x, o.depth, l.width)
                            / self.thickness;
                    }
                    row[j] = v;
                }
                Ok(row)
            })
            .collect::<FeResult<_>>()?;
        for (i, r) in rows.iter().enumerate() {
            for (j, v) in r.iter().enumerate() {
                c[(i, j)] = *v;
            }
        }
        Ok(c)
    }

    /// Displacements (x, y per node, m) of extra observed group `group` (0 = the first
    /// extra group) under the strip loads with forces `forces` (N).
    pub fn group_displacements(
        &self,
        group: usize,
        loads: &[StripLoad],
        forces: &[f64],
    ) -> FeResult<Vec<Vec2>> {
        let g = &self.groups[self.surfaces.len() + group];
        let mut u = vec![Vec2::default(); g.nodes.len()];
        for (l, &f) in loads.iter().zip(forces) {
            if f == 0.0 {
                continue;
            }
            let Some(block) = &g.blocks[l.surface] else {
                continue;
            };
            let (c0, nc) = self.col_range[l.surface];
            let cols = self.strip_columns(l.surface, &l.point, l.direction)?;
            for (r, ur) in u.iter_mut().enumerate() {
                let mut d = [0.0; 2];
                for (comp, dv) in d.iter_mut().enumerate() {
                    let row = &block[(2 * r + comp) * nc..(2 * r + comp + 1) * nc];
                    for &(col, w) in &cols {
                        *dv += w * row[col - c0];
                    }
                }
                *ur = *ur + Vec2::new(d[0], d[1]) * f;
            }
        }
        Ok(u)
    }

    /// Nodes of extra observed group `group`.
    pub fn group_nodes(&self, group: usize) -> &[u32] {
        &self.groups[self.surfaces.len() + group].nodes
    }
}

fn edge_len(s: &LoadSurface, e: usize) -> f64 {
    let p = s.point(e, -1.0);
    let q = s.point(e, 1.0);
    (q - p).norm()
}

fn bbox(pts: &[Vec2], pad: f64) -> (Vec2, Vec2) {
    let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in pts {
        lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo - Vec2::new(pad, pad), hi + Vec2::new(pad, pad))
}

//! Static solution: the model (DOF map, pattern and symbolic Cholesky analysis, built
//! once), its numeric factorisation and solves with one or many right-hand sides.
//!
//! ```text
//! Model::new (validate, dof map, pattern, ordering + symbolic)   once per mesh + BCs
//!   -> Model::assemble -> Stiffness                               per material
//!   -> Model::factorize -> Factorization                          once per body
//!   -> Factorization::{solve, solve_many, compliance}             many right-hand sides
//! ```

pub mod memory;
pub mod post;

use std::sync::Arc;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, Mat, MatMut, Par, Side};

use crate::assembly::rigid::check_rigid_body_modes;
use crate::assembly::{Constraints, DofMap, Loads, Pattern};
use crate::element::Material;
use crate::fe_error::{FeError, FeResult};
use crate::geometry::Vec2;
use crate::mesh::quality::validate_elements;
use crate::mesh::Mesh;

struct ModelData {
    mesh: Arc<Mesh>,
    material: Material,
    constraints: Constraints,
    dofs: DofMap,
    pattern: Pattern,
    symbolic: SymbolicCholesky<u32>,
}

/// A mesh with its material and boundary conditions, analysed for factorisation.
/// Cheap to clone (shared data).
#[derive(Clone)]
pub struct Model {
    data: Arc<ModelData>,
    par: Par,
    /// None: [`memory::memory_limit`] at factorisation time.
    memory_limit: Option<usize>,
}

/// Assembled reduced stiffness values (pattern of the model) and the right-hand side
/// of the prescribed displacements.
#[derive(Debug, Clone)]
pub struct Stiffness {
    pub values: Vec<f64>,
    pub prescribed_rhs: Vec<f64>,
}

/// The numeric Cholesky factor of a model's stiffness.
#[derive(Clone)]
pub struct Factorization {
    model: Model,
    l_values: Arc<Vec<f64>>,
    prescribed_rhs: Arc<Vec<f64>>,
}

/// Displacements of one load case.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Node displacements, interleaved (x, y) per node (m).
    pub u: Vec<f64>,
    /// (ux, uy, rotz) of every pilot.
    pub pilots: Vec<[f64; 3]>,
}

impl Solution {
    pub fn at(&self, node: u32) -> Vec2 {
        Vec2::new(self.u[2 * node as usize], self.u[2 * node as usize + 1])
    }
}

impl Model {
    /// Validates the mesh and the constraints, builds the DOF map, the pattern and the
    /// symbolic factorisation (AMD on the node graph, see [`node_amd_order`]).
    pub fn new(mesh: Arc<Mesh>, material: Material, constraints: Constraints) -> FeResult<Self> {
        validate_elements(&mesh)?;
        let dofs = DofMap::new(&mesh, &constraints)?;
        check_rigid_body_modes(&mesh, &constraints)?;
        let pattern = Pattern::new(&mesh, &dofs)?;
        let n = pattern.n;
        let sym =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let (fwd, inv) = node_amd_order(&dofs, &pattern)?;
        let symbolic = factorize_symbolic_cholesky(
            sym,
            Side::Lower,
            SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n)),
            Default::default(),
        )
        .map_err(|e| FeError::LinearAlgebra(format!("symbolic factorisation: {e:?}")))?;
        Ok(Self {
            data: Arc::new(ModelData {
                mesh,
                material,
                constraints,
                dofs,
                pattern,
                symbolic,
            }),
            // Sequential factorisation and solves by default: the callers (mesh-position
            // sweeps) parallelise the outer loop with rayon, and on the shared 2-core
            // machines measured here faer's parallel supernodal factorisation was 1.6x
            // slower than sequential (docs/performance.md). Opt in with
            // `with_parallelism`.
            par: Par::Seq,
            memory_limit: None,
        })
    }

    /// Memory limit of the factorisation in bytes (default [`memory::memory_limit`]).
    pub fn with_memory_limit(mut self, bytes: usize) -> Self {
        self.memory_limit = Some(bytes);
        self
    }

    /// Parallelism of the factorisation and the solves (default `Par::Seq`).
    pub fn with_parallelism(mut self, par: Par) -> Self {
        self.par = par;
        self
    }

    pub fn mesh(&self) -> &Mesh {
        &self.data.mesh
    }
    pub fn material(&self) -> &Material {
        &self.data.material
    }
    pub fn constraints(&self) -> &Constraints {
        &self.data.constraints
    }
    pub fn dofs(&self) -> &DofMap {
        &self.data.dofs
    }
    pub fn pattern(&self) -> &Pattern {
        &self.data.pattern
    }
    pub fn n_reduced(&self) -> usize {
        self.data.pattern.n
    }
    /// Number of entries of the Cholesky factor.
    pub fn factor_nnz(&self) -> usize {
        self.data.symbolic.len_val()
    }

    pub fn assemble(&self) -> FeResult<Stiffness> {
        let d = &self.data;
        let (values, prescribed_rhs) =
            d.pattern
                .assemble(&d.mesh, &d.dofs, &d.constraints, &d.material)?;
        Ok(Stiffness {
            values,
            prescribed_rhs,
        })
    }

    /// Lower-triangle CSC view of assembled values.
    pub fn matrix<'a>(&'a self, k: &'a Stiffness) -> SparseColMatRef<'a, u32, f64> {
        let p = &self.data.pattern;
        SparseColMatRef::new(
            SymbolicSparseColMatRef::new_checked(p.n, p.n, &p.col_ptr, None, &p.row_idx),
            &k.values,
        )
    }

    /// Bytes the numeric factorisation needs: the factor and faer's workspace.
    pub fn factorization_bytes(&self) -> usize {
        let sym = &self.data.symbolic;
        let scratch = sym.factorize_numeric_llt_scratch::<f64>(self.par, Default::default());
        sym.len_val() * std::mem::size_of::<f64>() + scratch.size_bytes()
    }

    /// Refused up front (before the numeric factorisation) when the factor would not
    /// fit in [`memory::memory_limit`].
    pub fn factorize(&self, k: &Stiffness) -> FeResult<Factorization> {
        memory::check(
            &format!(
                "the Cholesky factorisation of this model ({} nodes, {} unknowns)",
                self.data.mesh.nodes.len(),
                self.data.pattern.n
            ),
            self.factorization_bytes(),
            match self.memory_limit {
                Some(bytes) => bytes,
                None => memory::memory_limit()?,
            },
        )?;
        let sym = &self.data.symbolic;
        let mut l = Vec::new();
        l.try_reserve_exact(sym.len_val())
            .map_err(|_| FeError::LinearAlgebra("out of memory for the Cholesky factor".into()))?;
        l.resize(sym.len_val(), 0.0);
        let mut mem = MemBuffer::try_new(
            sym.factorize_numeric_llt_scratch::<f64>(self.par, Default::default()),
        )
        .map_err(|_| {
            FeError::LinearAlgebra("out of memory for the factorisation workspace".into())
        })?;
        sym.factorize_numeric_llt(
            &mut l,
            self.matrix(k),
            Side::Lower,
            LltRegularization::default(),
            self.par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(
            |LltError::NonPositivePivot { index }| FeError::NotPositiveDefinite { pivot: index },
        )?;
        Ok(Factorization {
            model: self.clone(),
            l_values: Arc::new(l),
            prescribed_rhs: Arc::new(k.prescribed_rhs.clone()),
        })
    }

    /// Assembles, factorises and solves one load case.
    pub fn solve(&self, loads: &Loads) -> FeResult<Solution> {
        self.factorize(&self.assemble()?)?.solve(loads)
    }
}

/// Fill-reducing order of the reduced unknowns: approximate minimum degree on the
/// graph of nodes (both DOFs of a node together) and pilots, a quarter of the DOF
/// graph's size, so the ordering is several times faster for the same fill. (A
/// geometric nested dissection we tried gave 2-2.5x more fill than AMD on gear meshes,
/// whose thin rims suit minimum degree.)
fn node_amd_order(dofs: &DofMap, pattern: &Pattern) -> FeResult<(Vec<u32>, Vec<u32>)> {
    let n = pattern.n;
    // Group of each reduced unknown: its node, or its own group for a pilot DOF.
    let mut group_id = vec![u32::MAX; dofs.n_extended()];
    let mut group = vec![0u32; n];
    let mut n_groups = 0u32;
    for (r, &e) in dofs.reduced_owner.iter().enumerate() {
        let e = e as usize;
        let key = if e < 2 * dofs.n_nodes { e & !1 } else { e };
        if group_id[key] == u32::MAX {
            group_id[key] = n_groups;
            n_groups += 1;
        }
        group[r] = group_id[key];
    }
    let ng = n_groups as usize;
    let mut members_ptr = vec![0usize; ng + 1];
    for &g in &group {
        members_ptr[g as usize + 1] += 1;
    }
    for k in 0..ng {
        members_ptr[k + 1] += members_ptr[k];
    }
    let mut fill = members_ptr.clone();
    let mut members = vec![0u32; n];
    for (r, &g) in group.iter().enumerate() {
        members[fill[g as usize]] = r as u32;
        fill[g as usize] += 1;
    }
    // Lower pattern of the group graph.
    let mut col_ptr = Vec::with_capacity(ng + 1);
    col_ptr.push(0u32);
    let mut row_idx = Vec::with_capacity(pattern.nnz() / 3);
    let mut mark = vec![u32::MAX; ng];
    for gj in 0..ng {
        let start = row_idx.len();
        for &j in &members[members_ptr[gj]..members_ptr[gj + 1]] {
            let j = j as usize;
            for &i in &pattern.row_idx[pattern.col_ptr[j] as usize..pattern.col_ptr[j + 1] as usize]
            {
                let gi = group[i as usize];
                if gi as usize >= gj && mark[gi as usize] != gj as u32 {
                    mark[gi as usize] = gj as u32;
                    row_idx.push(gi);
                }
            }
        }
        row_idx[start..].sort_unstable();
        col_ptr.push(row_idx.len() as u32);
    }
    let sym = SymbolicSparseColMatRef::new_checked(ng, ng, &col_ptr, None, &row_idx);
    let (mut gperm, mut ginv) = (vec![0u32; ng], vec![0u32; ng]);
    let mut mem = MemBuffer::try_new(amd::order_scratch::<u32>(ng, row_idx.len()))
        .map_err(|_| FeError::LinearAlgebra("out of memory for the ordering".into()))?;
    amd::order(
        &mut gperm,
        &mut ginv,
        sym,
        Default::default(),
        MemStack::new(&mut mem),
    )
    .map_err(|e| FeError::LinearAlgebra(format!("ordering: {e:?}")))?;
    let mut fwd = Vec::with_capacity(n);
    for &g in &gperm {
        fwd.extend_from_slice(&members[members_ptr[g as usize]..members_ptr[g as usize + 1]]);
    }
    let mut inv = vec![0u32; n];
    for (k, &r) in fwd.iter().enumerate() {
        inv[r as usize] = k as u32;
    }
    Ok((fwd, inv))
}

impl Factorization {
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Solves K_r X = B in place for the columns of `rhs` (reduced unknowns).
    pub fn solve_reduced_in_place(&self, rhs: MatMut<'_, f64>) {
        let sym = &self.model.data.symbolic;
        let par = self.model.par;
        let mut mem = MemBuffer::new(sym.solve_in_place_scratch::<f64>(rhs.ncols(), par));
        LltRef::new(sym, &self.l_values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            par,
            MemStack::new(&mut mem),
        );
    }

    fn expand(&self, q: &[f64], scale: f64) -> Solution {
        let d = &self.model.data.dofs;
        let ext = d.expand(q, scale);
        let nn = d.n_nodes;
        Solution {
            u: ext[..2 * nn].to_vec(),
            pilots: (0..d.n_pilots)
                .map(|p| {
                    [
                        ext[2 * nn + 3 * p],
                        ext[2 * nn + 3 * p + 1],
                        ext[2 * nn + 3 * p + 2],
                    ]
                })
                .collect(),
        }
    }

    pub fn solve(&self, loads: &Loads) -> FeResult<Solution> {
        Ok(self.solve_many(std::slice::from_ref(loads))?.remove(0))
    }

    /// All load cases in one multi-column triangular solve.
    pub fn solve_many(&self, cases: &[Loads]) -> FeResult<Vec<Solution>> {
        let d = &self.model.data.dofs;
        let nr = d.n_reduced;
        let mut rhs = Mat::<f64>::zeros(nr, cases.len());
        let mut col = vec![0.0; nr];
        for (j, lc) in cases.iter().enumerate() {
            if !lc.prescribed_scale.is_finite() {
                return Err(FeError::Load("prescribed_scale must be finite".into()));
            }
            lc.reduced_rhs(d, &mut col)?;
            for i in 0..nr {
                rhs[(i, j)] = col[i] + lc.prescribed_scale * self.prescribed_rhs[i];
            }
        }
        self.solve_reduced_in_place(rhs.as_mut());
        Ok((0..cases.len())
            .map(|j| {
                let q: Vec<f64> = (0..nr).map(|i| rhs[(i, j)]).collect();
                self.expand(&q, cases[j].prescribed_scale)
            })
            .collect())
    }

    /// Compliance matrix of point loads: entry (i, j) is the displacement of node i
    /// along direction i under a unit force at node j along direction j, with the
    /// prescribed displacements held at zero. Symmetric by Maxwell-Betti. One solve
    /// per column, all in one multi-column call: the building block of the contact
    /// problem on candidate points.
    pub fn compliance(&self, points: &[(u32, Vec2)]) -> FeResult<Mat<f64>> {
        let d = &self.model.data.dofs;
        let nr = d.n_reduced;
        let m = points.len();
        // Column j of B (the reduced load of unit force j) has at most six entries (two
        // components, each through at most three reduced unknowns): keep them sparse,
        // solve with B densified in place, and gather C = B^T X without a dense product.
        let mut cols: Vec<Vec<(usize, f64)>> = Vec::with_capacity(m);
        for (j, &(node, dir)) in points.iter().enumerate() {
            if node as usize >= d.n_nodes || !(dir.x.is_finite() && dir.y.is_finite()) {
                return Err(FeError::Load(format!(
                    "compliance point {j}: node {node} with direction {dir:?}"
                )));
            }
            let mut col = Vec::with_capacity(6);
            for (c, v) in [(0, dir.x), (1, dir.y)] {
                for (g, coef) in d.terms[2 * node as usize + c].iter() {
                    if (g as usize) < nr {
                        col.push((g as usize, coef * v));
                    }
                }
            }
            cols.push(col);
        }
        let mut x = Mat::<f64>::zeros(nr, m);
        for (j, col) in cols.iter().enumerate() {
            for &(g, v) in col {
                x[(g, j)] += v;
            }
        }
        self.solve_reduced_in_place(x.as_mut());
        Ok(Mat::from_fn(m, m, |i, j| {
            cols[i].iter().map(|&(g, v)| v * x[(g, j)]).sum()
        }))
    }
}

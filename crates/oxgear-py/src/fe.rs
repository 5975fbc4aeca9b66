//! Bindings of the FE core: gear meshes, a simple static load case, the assembled
//! matrix (for benchmarks) and VTU output. The stiffness API comes with issue 4.

use std::sync::Arc;
use std::time::Instant;

use gear_fe::assembly::{Constraints, Loads, Pilot};
use gear_fe::element::von_mises;
use gear_fe::element::{Material, PlaneKind};
use gear_fe::geometry::Vec2;
use gear_fe::io::{write_vtu, PointField};
use gear_fe::mesh::{CrackSpec, Flank, GearMesh, GearMeshOptions, PinHoles, ToothDetail};
use gear_fe::solve::post::nodal_stress;
use gear_fe::solve::Model;
use gear_fe::FeError;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{detached, oxgear_err, IntoPyErrWith, PyResultExt};
use crate::geometry::PyGear;

impl IntoPyErrWith for FeError {
    fn into_py_err(self, py: Python<'_>) -> PyErr {
        let class = match &self {
            FeError::Geometry(g) => return g.clone().into_py_err(py),
            FeError::Crack(_) => "CrackError",
            FeError::InvalidParameter { .. }
            | FeError::Load(_)
            | FeError::Constraint(_)
            | FeError::RigidBodyMotion { .. } => "InputError",
            FeError::BadElement { .. } | FeError::Mesh(_) => "MeshError",
            FeError::NotPositiveDefinite { .. } | FeError::LinearAlgebra(_) => "NumericalError",
            FeError::Io(_) => "InputError",
            FeError::MemoryLimit { .. } => "ResourceError",
            FeError::Contact(_) => "ConvergenceError",
            FeError::Resource(_) => "ResourceError",
        };
        oxgear_err(py, class, self.to_string())
    }
}

fn flank_of(py: Python<'_>, s: &str) -> PyResult<Flank> {
    match s {
        "left" => Ok(Flank::Left),
        "right" => Ok(Flank::Right),
        _ => Err(oxgear_err(
            py,
            "InputError",
            format!("flank = {s:?}: must be 'left' or 'right'"),
        )),
    }
}

fn vec2s<'py>(
    py: Python<'py>,
    pts: impl ExactSizeIterator<Item = Vec2>,
) -> Bound<'py, PyArray2<f64>> {
    let n = pts.len();
    let flat: Vec<f64> = pts.flat_map(|p| [p.x, p.y]).collect();
    Array2::from_shape_vec((n, 2), flat)
        .expect("n x 2")
        .into_pyarray(py)
}

fn ids<'py>(py: Python<'py>, v: &[u32]) -> Bound<'py, PyArray1<i64>> {
    Array1::from_iter(v.iter().map(|&x| x as i64)).into_pyarray(py)
}

type NodesAndNormals<'py> = (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray2<f64>>);
type PinTuple<'py> = ((f64, f64), f64, Bound<'py, PyArray1<i64>>);

/// A meshed gear body (engine object; use `oxgear.fe.GearMesh`).
#[pyclass(name = "GearMesh", module = "oxgear._oxgear", frozen)]
pub struct PyGearMesh {
    pub inner: Arc<GearMesh>,
}

#[pymethods]
impl PyGearMesh {
    /// `detail`: None = window of 5 teeth around tooth 0, [] or a list of teeth, or
    /// "all" via `all_teeth`. `crack`: (length, angle_deg, tooth, flank). `pins`:
    /// (angles_deg, hole_radius, circle_radius or None).
    #[new]
    #[pyo3(signature = (gear, level, all_teeth, detail_teeth, crack, quarter_point, pins, transition_depth))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        gear: &PyGear,
        level: i64,
        all_teeth: bool,
        detail_teeth: Option<Vec<i64>>,
        crack: Option<(f64, f64, i64, String)>,
        quarter_point: bool,
        pins: Option<(Vec<f64>, f64, Option<f64>)>,
        transition_depth: Option<f64>,
    ) -> PyResult<Self> {
        if !(1..=64).contains(&level) {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("level = {level}: must be an integer in [1, 8]"),
            ));
        }
        let z = gear.inner.teeth() as i64;
        let tooth_index = |t: i64, what: &str| -> PyResult<u32> {
            if (0..z).contains(&t) {
                Ok(t as u32)
            } else {
                Err(oxgear_err(
                    py,
                    "InputError",
                    format!("{what} = {t}: must be a tooth index in [0, {}]", z - 1),
                ))
            }
        };
        let detail = if all_teeth {
            ToothDetail::All
        } else if let Some(v) = detail_teeth {
            ToothDetail::List(
                v.iter()
                    .map(|&t| tooth_index(t, "detail tooth"))
                    .collect::<PyResult<_>>()?,
            )
        } else {
            ToothDetail::default_window()
        };
        let crack = match crack {
            Some((length, angle_deg, tooth, flank)) => Some(CrackSpec {
                length,
                angle: angle_deg.to_radians(),
                tooth: if tooth < 0 || tooth >= z {
                    return Err(oxgear_err(
                        py,
                        "CrackError",
                        format!("tooth = {tooth}: the gear has teeth 0..{}", z - 1),
                    ));
                } else {
                    tooth as u32
                },
                flank: flank_of(py, &flank)?,
            }),
            None => None,
        };
        let pins = pins.map(|(angles, hole_radius, circle_radius)| PinHoles {
            angles: angles.iter().map(|a| a.to_radians()).collect(),
            hole_radius,
            circle_radius,
        });
        let opts = GearMeshOptions {
            level: level as u32,
            detail,
            crack,
            quarter_point,
            pins,
            transition_depth,
        };
        let g = gear.inner.clone();
        let gm = detached(py, move || GearMesh::build(&g, &opts))?.py_err(py)?;
        Ok(Self {
            inner: Arc::new(gm),
        })
    }

    #[getter]
    fn n_nodes(&self) -> usize {
        self.inner.mesh.n_nodes()
    }
    #[getter]
    fn n_elements(&self) -> usize {
        self.inner.mesh.n_elements()
    }
    #[getter]
    fn n_dofs(&self) -> usize {
        self.inner.mesh.n_dofs()
    }
    #[getter]
    fn level(&self) -> u32 {
        self.inner.level
    }
    /// Node coordinates (n, 2), gear frame (m).
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec2s(py, self.inner.mesh.nodes.iter().copied())
    }
    /// Connectivity (e, 8); T6 rows end with two -1.
    #[getter]
    fn elements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let m = &self.inner.mesh;
        let flat: Vec<i64> = m
            .elements
            .iter()
            .flat_map(|e| {
                (0..8).map(move |k| {
                    if k < e.kind.n_nodes() {
                        e.nodes[k] as i64
                    } else {
                        -1
                    }
                })
            })
            .collect();
        Array2::from_shape_vec((m.n_elements(), 8), flat)
            .expect("e x 8")
            .into_pyarray(py)
    }
    /// Number of nodes of each element (8 or 6).
    #[getter]
    fn element_nodes_count<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        Array1::from_iter(
            self.inner
                .mesh
                .elements
                .iter()
                .map(|e| e.kind.n_nodes() as i64),
        )
        .into_pyarray(py)
    }
    /// Region code per element: 0 tooth, 1 transition, 2 body, 3 pin ring.
    #[getter]
    fn regions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        Array1::from_iter(self.inner.mesh.tags.iter().map(|t| t.region.code() as i64))
            .into_pyarray(py)
    }
    /// Tooth index per element (-1 in the body).
    #[getter]
    fn element_teeth<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        Array1::from_iter(self.inner.mesh.tags.iter().map(|t| {
            if t.tooth == u32::MAX {
                -1
            } else {
                t.tooth as i64
            }
        }))
        .into_pyarray(py)
    }
    #[getter]
    fn detailed_teeth(&self) -> Vec<usize> {
        (0..self.inner.detailed.len())
            .filter(|&k| self.inner.detailed[k])
            .collect()
    }
    #[getter]
    fn support_nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        ids(py, &self.inner.support_nodes)
    }
    #[getter]
    fn quarter_point_elements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        Array1::from_iter(self.inner.mesh.elements.iter().map(|e| e.quarter_point)).into_pyarray(py)
    }
    /// (node ids from the root split point to the tip corner, outward normals (m, 2)).
    fn flank<'py>(
        &self,
        py: Python<'py>,
        tooth: i64,
        side: &str,
    ) -> PyResult<NodesAndNormals<'py>> {
        if !(0..self.inner.teeth as i64).contains(&tooth) {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("tooth = {tooth}: out of range"),
            ));
        }
        let f = self.inner.flank(tooth as u32, flank_of(py, side)?);
        Ok((ids(py, &f.nodes), vec2s(py, f.normals.iter().copied())))
    }
    /// [(centre (x, y), radius, node ids)] of the pin holes.
    fn pins<'py>(&self, py: Python<'py>) -> Vec<PinTuple<'py>> {
        self.inner
            .pins
            .iter()
            .map(|p| ((p.center.x, p.center.y), p.radius, ids(py, &p.nodes)))
            .collect()
    }
    /// The crack seam as a dict, or None.
    fn crack<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(c) = &self.inner.crack else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        let pairs: Vec<i64> = c
            .pairs
            .iter()
            .flat_map(|&(a, b)| [a as i64, b as i64])
            .collect();
        d.set_item(
            "pairs",
            Array2::from_shape_vec((c.pairs.len(), 2), pairs)
                .expect("k x 2")
                .into_pyarray(py),
        )?;
        d.set_item("tip", c.tip)?;
        d.set_item("mouth", (c.mouth_xy.x, c.mouth_xy.y))?;
        d.set_item("tip_xy", (c.tip_xy.x, c.tip_xy.y))?;
        d.set_item("normal", (c.normal.x, c.normal.y))?;
        Ok(Some(d))
    }
    /// Element quality summary and per-element arrays.
    fn quality<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let q = self.inner.quality();
        let d = PyDict::new(py);
        d.set_item("n_nodes", q.n_nodes)?;
        d.set_item("n_elements", q.n_elements)?;
        d.set_item("n_quad8", q.n_quad8)?;
        d.set_item("n_tri6", q.n_tri6)?;
        d.set_item("n_quarter_point", q.n_quarter_point)?;
        d.set_item("n_dofs", q.n_dofs)?;
        d.set_item("min_jacobian_ratio", q.min_jacobian_ratio)?;
        d.set_item("max_aspect_ratio", q.max_aspect_ratio)?;
        d.set_item("min_corner_angle_deg", q.min_corner_angle_deg)?;
        d.set_item("max_corner_angle_deg", q.max_corner_angle_deg)?;
        d.set_item("jacobian_ratio", PyArray1::from_vec(py, q.jacobian_ratio))?;
        d.set_item("aspect_ratio", PyArray1::from_vec(py, q.aspect_ratio))?;
        Ok(d)
    }
}

fn support_constraints(
    py: Python<'_>,
    gm: &GearMesh,
    support: &str,
    pin_stiffness: Option<f64>,
) -> PyResult<Constraints> {
    let mut c = Constraints::new();
    match support {
        "clamped" => {
            c.fix_nodes(&gm.support_nodes);
        }
        "rigid_hub" => {
            c.add_pilot(Pilot::fixed(Vec2::default(), gm.support_nodes.clone()));
        }
        "pins" => {
            if gm.pins.is_empty() {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    "support = 'pins' but the mesh has no pin holes".into(),
                ));
            }
            for p in &gm.pins {
                match pin_stiffness {
                    None => c.add_pilot(Pilot::fixed(p.center, p.nodes.clone())),
                    Some(k) => c.add_pilot(Pilot::spring(p.center, p.nodes.clone(), k)),
                };
            }
        }
        _ => {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("support = {support:?}: must be 'clamped', 'rigid_hub' or 'pins'"),
            ))
        }
    }
    Ok(c)
}

fn material(py: Python<'_>, e: f64, nu: f64, t: f64, plane_strain: bool) -> PyResult<Material> {
    let plane = if plane_strain {
        PlaneKind::Strain
    } else {
        PlaneKind::Stress
    };
    Material::new(e, nu, t, plane).py_err(py)
}

/// Static solution of nodal `forces` (k, 3: node, fx, fy) on a gear mesh; returns a
/// dict with displacement (n, 2), stress (n, 3: xx, yy, xy), von_mises (n,), pilots
/// (p, 3), crack-face openings
/// and the timings of each phase (s).
#[pyfunction]
#[pyo3(signature = (mesh, forces, youngs_modulus, poisson_ratio, thickness, plane_strain, support, pin_stiffness=None))]
#[allow(clippy::too_many_arguments)]
pub fn solve_static<'py>(
    py: Python<'py>,
    mesh: &PyGearMesh,
    forces: PyReadonlyArray2<'py, f64>,
    youngs_modulus: f64,
    poisson_ratio: f64,
    thickness: f64,
    plane_strain: bool,
    support: &str,
    pin_stiffness: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let f = forces.as_array();
    if f.ncols() != 3 {
        return Err(oxgear_err(
            py,
            "InputError",
            format!("forces must have shape (k, 3), got (k, {})", f.ncols()),
        ));
    }
    let nn = mesh.inner.mesh.n_nodes();
    let mut loads = Loads::new();
    for r in f.rows() {
        let n = r[0];
        if !(n >= 0.0 && n.fract() == 0.0 && (n as usize) < nn) {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("forces: force node {n}: must be a node index in [0, {nn})"),
            ));
        }
        loads.force(n as u32, Vec2::new(r[1], r[2]));
    }
    let mat = material(py, youngs_modulus, poisson_ratio, thickness, plane_strain)?;
    let cons = support_constraints(py, &mesh.inner, support, pin_stiffness)?;
    let gm = mesh.inner.clone();
    let out = detached(py, move || -> Result<_, FeError> {
        let t0 = Instant::now();
        let model = Model::new(Arc::new(gm.mesh.clone()), mat, cons)?;
        let t1 = Instant::now();
        let k = model.assemble()?;
        let t2 = Instant::now();
        let fact = model.factorize(&k)?;
        let t3 = Instant::now();
        let sol = fact.solve(&loads)?;
        let t4 = Instant::now();
        let stress = nodal_stress(&gm.mesh, &mat, &sol.u)?;
        let crack = gm.crack.as_ref().map(|c| c.check_faces(&sol.u, 1e-6));
        let times = [
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64(),
            (t3 - t2).as_secs_f64(),
            (t4 - t3).as_secs_f64(),
        ];
        Ok((
            sol,
            stress,
            crack,
            times,
            model.n_reduced(),
            model.factor_nnz(),
        ))
    })?
    .py_err(py)?;
    let (sol, stress, crack, times, nr, lnnz) = out;
    let vm: Vec<f64> = stress
        .iter()
        .map(|s| von_mises(*s, mat.szz(s.xx, s.yy)))
        .collect();
    let flat: Vec<f64> = stress.iter().flat_map(|s| [s.xx, s.yy, s.xy]).collect();
    let d = PyDict::new(py);
    d.set_item(
        "displacement",
        Array2::from_shape_vec((nn, 2), sol.u)
            .expect("n x 2")
            .into_pyarray(py),
    )?;
    d.set_item("von_mises", PyArray1::from_vec(py, vm))?;
    d.set_item(
        "stress",
        Array2::from_shape_vec((nn, 3), flat)
            .expect("n x 3")
            .into_pyarray(py),
    )?;
    let pil: Vec<f64> = sol.pilots.iter().flatten().copied().collect();
    d.set_item(
        "pilots",
        Array2::from_shape_vec((sol.pilots.len(), 3), pil)
            .expect("p x 3")
            .into_pyarray(py),
    )?;
    if let Some(c) = crack {
        d.set_item("crack_openings", PyArray1::from_vec(py, c.openings))?;
        d.set_item("crack_interpenetrating", c.interpenetrating.len())?;
    }
    let t = PyDict::new(py);
    for (k, v) in ["analyse", "assemble", "factorise", "solve"]
        .iter()
        .zip(times)
    {
        t.set_item(*k, v)?;
    }
    d.set_item("timings", t)?;
    d.set_item("n_reduced_dofs", nr)?;
    d.set_item("factor_nnz", lnnz)?;
    Ok(d)
}

/// The assembled reduced stiffness (lower triangle, CSC: indptr, indices, data) of a
/// gear mesh with the given support, the extended DOF of every reduced unknown
/// (2 node + component for node DOFs) and the assembly time (s).
#[pyfunction]
#[pyo3(signature = (mesh, youngs_modulus, poisson_ratio, thickness, plane_strain, support))]
#[allow(clippy::type_complexity)]
pub fn stiffness_matrix<'py>(
    py: Python<'py>,
    mesh: &PyGearMesh,
    youngs_modulus: f64,
    poisson_ratio: f64,
    thickness: f64,
    plane_strain: bool,
    support: &str,
) -> PyResult<(
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<i64>>,
    f64,
)> {
    let mat = material(py, youngs_modulus, poisson_ratio, thickness, plane_strain)?;
    let cons = support_constraints(py, &mesh.inner, support, None)?;
    let gm = mesh.inner.clone();
    let (model, k, t) = detached(py, move || -> Result<_, FeError> {
        let model = Model::new(Arc::new(gm.mesh.clone()), mat, cons)?;
        let t0 = Instant::now();
        let k = model.assemble()?;
        Ok((model, k, t0.elapsed().as_secs_f64()))
    })?
    .py_err(py)?;
    let p = model.pattern();
    let indptr = Array1::from_iter(p.col_ptr.iter().map(|&x| x as i64)).into_pyarray(py);
    let indices = Array1::from_iter(p.row_idx.iter().map(|&x| x as i64)).into_pyarray(py);
    let owner =
        Array1::from_iter(model.dofs().reduced_owner.iter().map(|&x| x as i64)).into_pyarray(py);
    Ok((indptr, indices, PyArray1::from_vec(py, k.values), owner, t))
}

/// Writes the mesh with optional displacement (n, 2) and von Mises (n,) fields.
#[pyfunction]
#[pyo3(signature = (mesh, path, displacement=None, von_mises=None))]
pub fn write_mesh_vtu(
    py: Python<'_>,
    mesh: &PyGearMesh,
    path: std::path::PathBuf,
    displacement: Option<PyReadonlyArray2<'_, f64>>,
    von_mises: Option<PyReadonlyArray1<'_, f64>>,
) -> PyResult<()> {
    let u: Option<Vec<f64>> = displacement.map(|a| a.as_array().iter().copied().collect());
    let vm: Option<Vec<f64>> = von_mises.map(|a| a.as_array().to_vec());
    let gm = mesh.inner.clone();
    detached(py, move || {
        let mut fields = Vec::new();
        if let Some(u) = &u {
            fields.push(PointField {
                name: "displacement",
                components: 2,
                values: u,
            });
        }
        if let Some(v) = &vm {
            fields.push(PointField {
                name: "von_mises",
                components: 1,
                values: v,
            });
        }
        write_vtu(&path, &gm.mesh, &fields)
    })?
    .py_err(py)
}

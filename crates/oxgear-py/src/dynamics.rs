//! Bindings of gear-dyn: stiffness tables, the geometric stand-in stiffness and the
//! 6-DOF spur model. Validation with readable messages happens in
//! `python/oxgear/dynamics`; the engine checks again and its errors map onto
//! `oxgear.errors` here.

use std::collections::HashMap;
use std::sync::Arc;

use gear_dyn::integrate::{Scheme, Settings};
use gear_dyn::spur::{
    CenterDistanceModel, CenterDistanceStart, CrackWindow, Equilibrium, MeshDamping, MeshStiffness,
    SpurGeometry, SpurOptions, SpurParams, SpurResponse, SpurSystem, StandIn, Start,
};
use gear_dyn::table::{AngleInterpolation, Extrapolation, StiffnessTable};
use gear_dyn::DynError;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{detached, oxgear_err, IntoPyErrWith, PyResultExt};

impl IntoPyErrWith for DynError {
    fn into_py_err(self, py: Python<'_>) -> PyErr {
        let class = match self.root() {
            DynError::InvalidParameter { .. } | DynError::Table(_) | DynError::Lumped(_) => {
                "InputError"
            }
            DynError::OutOfRange { .. } => "RangeError",
            DynError::Convergence { .. } => "ConvergenceError",
            DynError::Numerical(_) | DynError::AtStep { .. } => "NumericalError",
        };
        oxgear_err(py, class, self.to_string())
    }
}

fn vec1(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

fn extrapolation(py: Python<'_>, name: &str) -> PyResult<Extrapolation> {
    match name {
        "error" => Ok(Extrapolation::Error),
        "linear" => Ok(Extrapolation::Linear),
        _ => Err(oxgear_err(
            py,
            "InputError",
            format!("extrapolate = {name:?}: must be 'error' or 'linear'"),
        )),
    }
}

fn interpolation(py: Python<'_>, name: &str) -> PyResult<AngleInterpolation> {
    match name {
        "spline" => Ok(AngleInterpolation::Spline),
        "pchip" => Ok(AngleInterpolation::Pchip),
        _ => Err(oxgear_err(
            py,
            "InputError",
            format!("interpolation = {name:?}: must be 'spline' or 'pchip'"),
        )),
    }
}

fn extrapolation_name(e: Extrapolation) -> &'static str {
    match e {
        Extrapolation::Error => "error",
        Extrapolation::Linear => "linear",
    }
}

/// A stiffness table periodic in angle over one or more centre-distance offsets
/// (engine object; use `oxgear.dynamics.StiffnessTable`).
#[pyclass(name = "StiffnessTable", module = "oxgear._oxgear", frozen)]
pub struct PyStiffnessTable {
    pub inner: Arc<StiffnessTable>,
}

#[pymethods]
impl PyStiffnessTable {
    /// `values` has shape (offsets, angles).
    #[new]
    fn new(
        py: Python<'_>,
        angles: PyReadonlyArray1<'_, f64>,
        period: f64,
        offsets: PyReadonlyArray1<'_, f64>,
        values: PyReadonlyArray2<'_, f64>,
        extrapolate: &str,
        interpolate: &str,
    ) -> PyResult<Self> {
        let ext = extrapolation(py, extrapolate)?;
        let interp = interpolation(py, interpolate)?;
        let (a, d) = (vec1(&angles), vec1(&offsets));
        let v = values.as_array();
        if v.nrows() != d.len() || v.ncols() != a.len() {
            return Err(oxgear_err(
                py,
                "InputError",
                format!(
                    "torsional has shape {:?}; (offsets, angles) = ({}, {}) expected",
                    v.shape(),
                    d.len(),
                    a.len()
                ),
            ));
        }
        let vals: Vec<f64> = v.iter().copied().collect(); // row-major: offset-major
        let t = detached(py, move || {
            StiffnessTable::with_interpolation(&a, period, &d, &vals, ext, interp)
        })?
        .py_err(py)?;
        Ok(Self { inner: Arc::new(t) })
    }

    #[getter]
    fn angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.angles())
    }
    #[getter]
    fn offsets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.offsets())
    }
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let nd = self.inner.offsets().len();
        let na = self.inner.values().len() / nd;
        Array2::from_shape_vec((nd, na), self.inner.values().to_vec())
            .expect("offset-major table")
            .into_pyarray(py)
    }
    #[getter]
    fn period(&self) -> f64 {
        self.inner.period()
    }
    #[getter]
    fn extrapolate(&self) -> &'static str {
        extrapolation_name(self.inner.extrapolation())
    }
    #[getter]
    fn interpolate(&self) -> &'static str {
        match self.inner.interpolation() {
            AngleInterpolation::Spline => "spline",
            AngleInterpolation::Pchip => "pchip",
        }
    }

    /// Interpolated values at paired (angle, offset) points (equal lengths).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        angle: PyReadonlyArray1<'py, f64>,
        offset: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (a, d) = (angle.as_array(), offset.as_array());
        if a.len() != d.len() {
            return Err(oxgear_err(
                py,
                "InputError",
                format!(
                    "angle ({}) and offset ({}) differ in length",
                    a.len(),
                    d.len()
                ),
            ));
        }
        let out: Result<Vec<f64>, DynError> = a
            .iter()
            .zip(d.iter())
            .map(|(&x, &y)| self.inner.eval(x, y))
            .collect();
        Ok(PyArray1::from_vec(py, out.py_err(py)?))
    }

    /// Mean over one period at `offset`.
    fn mean(&self, py: Python<'_>, offset: f64) -> PyResult<f64> {
        self.inner.mean(offset).py_err(py)
    }
}

/// Plain-number geometry of an external pair (pinion first).
type GeometryArgs = ((u32, u32), f64, f64, (f64, f64), (f64, f64), (f64, f64));

fn geometry(py: Python<'_>, g: GeometryArgs) -> PyResult<SpurGeometry> {
    let (teeth, module, alpha, rb, ra, rf) = g;
    SpurGeometry::new(
        [teeth.0, teeth.1],
        module,
        alpha,
        [rb.0, rb.1],
        [ra.0, ra.1],
        [rf.0, rf.1],
    )
    .py_err(py)
}

/// The geometric stand-in mesh stiffness K(θ, Δd) of gear_dyn::spur::standin.
#[pyfunction]
#[pyo3(signature = (geometry_args, offsets, samples_per_cycle, level, bending_ratio, ramp,
    crack_tooth, crack_factor, extrapolate))]
#[allow(clippy::too_many_arguments)]
pub fn standin_table(
    py: Python<'_>,
    geometry_args: GeometryArgs,
    offsets: PyReadonlyArray1<'_, f64>,
    samples_per_cycle: usize,
    level: f64,
    bending_ratio: f64,
    ramp: f64,
    crack_tooth: Option<u32>,
    crack_factor: f64,
    extrapolate: &str,
) -> PyResult<PyStiffnessTable> {
    let geom = geometry(py, geometry_args)?;
    let ext = extrapolation(py, extrapolate)?;
    let offsets = vec1(&offsets);
    let s = StandIn {
        level,
        bending_ratio,
        ramp,
        crack: crack_tooth.map(|tooth| CrackWindow {
            tooth,
            factor: crack_factor,
        }),
    };
    let t = detached(py, move || s.table(&geom, &offsets, samples_per_cycle, ext))?.py_err(py)?;
    Ok(PyStiffnessTable { inner: Arc::new(t) })
}

/// Names of the physical parameters, as `SpurParams` fields.
const PARAMS: [&str; 19] = [
    "motor_inertia",
    "pinion_mass",
    "pinion_inertia",
    "gear_mass",
    "gear_inertia",
    "load_inertia",
    "input_shaft_stiffness",
    "output_shaft_stiffness",
    "input_shaft_damping",
    "output_shaft_damping",
    "pinion_bearing_stiffness",
    "gear_bearing_stiffness",
    "pinion_bearing_damping",
    "gear_bearing_damping",
    "pinion_torsional_damping",
    "gear_torsional_damping",
    "mesh_damping_ratio",
    "input_torque",
    "load_coef",
];

fn params(
    py: Python<'_>,
    values: &HashMap<String, f64>,
    mesh_damping: &str,
) -> PyResult<SpurParams> {
    if let Some(k) = values.keys().find(|k| !PARAMS.contains(&k.as_str())) {
        return Err(oxgear_err(
            py,
            "InputError",
            format!("unknown parameter {k:?}"),
        ));
    }
    let mut p = SpurParams::default();
    let get = |name: &str, default: f64| values.get(name).copied().unwrap_or(default);
    p.motor_inertia = get("motor_inertia", p.motor_inertia);
    p.pinion_mass = get("pinion_mass", p.pinion_mass);
    p.pinion_inertia = get("pinion_inertia", p.pinion_inertia);
    p.gear_mass = get("gear_mass", p.gear_mass);
    p.gear_inertia = get("gear_inertia", p.gear_inertia);
    p.load_inertia = get("load_inertia", p.load_inertia);
    p.input_shaft_stiffness = get("input_shaft_stiffness", p.input_shaft_stiffness);
    p.output_shaft_stiffness = get("output_shaft_stiffness", p.output_shaft_stiffness);
    p.input_shaft_damping = get("input_shaft_damping", p.input_shaft_damping);
    p.output_shaft_damping = get("output_shaft_damping", p.output_shaft_damping);
    p.pinion_bearing_stiffness = get("pinion_bearing_stiffness", p.pinion_bearing_stiffness);
    p.gear_bearing_stiffness = get("gear_bearing_stiffness", p.gear_bearing_stiffness);
    p.pinion_bearing_damping = get("pinion_bearing_damping", p.pinion_bearing_damping);
    p.gear_bearing_damping = get("gear_bearing_damping", p.gear_bearing_damping);
    p.pinion_torsional_damping = get("pinion_torsional_damping", p.pinion_torsional_damping);
    p.gear_torsional_damping = get("gear_torsional_damping", p.gear_torsional_damping);
    p.mesh_damping_ratio = get("mesh_damping_ratio", p.mesh_damping_ratio);
    p.input_torque = get("input_torque", p.input_torque);
    p.load_coef = get("load_coef", p.load_coef);
    p.mesh_damping = match mesh_damping {
        "standard" => MeshDamping::Standard,
        "thesis_code" => MeshDamping::ThesisCode,
        _ => {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("mesh_damping = {mesh_damping:?}: must be 'standard' or 'thesis_code'"),
            ))
        }
    };
    p.validate().py_err(py)?;
    Ok(p)
}

pub(crate) fn scheme(py: Python<'_>, name: &str, value: f64) -> PyResult<Scheme> {
    match name {
        "newmark" => Ok(Scheme::AverageAcceleration),
        "hht" => Ok(Scheme::Hht { alpha: value }),
        "generalized_alpha" => Ok(Scheme::GeneralizedAlpha { rho_inf: value }),
        _ => Err(oxgear_err(
            py,
            "InputError",
            format!("scheme = {name:?}: must be 'newmark', 'hht' or 'generalized_alpha'"),
        )),
    }
}

pub(crate) fn rows<'py>(py: Python<'py>, flat: Vec<f64>, cols: usize) -> Bound<'py, PyArray2<f64>> {
    let n = flat.len() / cols;
    Array2::from_shape_vec((n, cols), flat)
        .expect("row-major samples")
        .into_pyarray(py)
}

fn response_dict<'py>(py: Python<'py>, r: SpurResponse) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_vec(py, r.t))?;
    d.set_item("displacement", rows(py, r.displacement, 6))?;
    d.set_item("velocity", rows(py, r.velocity, 6))?;
    d.set_item("acceleration", rows(py, r.acceleration, 6))?;
    for (k, v) in [
        ("mesh_stiffness", r.mesh_stiffness),
        ("mesh_force", r.mesh_force),
        ("mesh_deflection", r.mesh_deflection),
        ("center_distance", r.center_distance),
        ("pressure_angle", r.pressure_angle),
        ("contact_ratio", r.contact_ratio),
        ("contact_ratio_thesis_code", r.contact_ratio_thesis_code),
        ("transmission_error", r.transmission_error),
        (
            "center_distance_change_before",
            r.center_distance_change_before,
        ),
        (
            "center_distance_change_after",
            r.center_distance_change_after,
        ),
    ] {
        d.set_item(k, PyArray1::from_vec(py, v))?;
    }
    d.set_item("in_contact", PyArray1::from_vec(py, r.in_contact))?;
    d.set_item("iterations", PyArray1::from_vec(py, r.iterations))?;
    d.set_item("total_solves", r.total_solves)?;
    d.set_item("steady_speed", r.steady_speed)?;
    Ok(d)
}

fn equilibrium_dict<'py>(py: Python<'py>, e: Equilibrium) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("displacement", PyArray1::from_slice(py, e.u.as_slice()))?;
    d.set_item("velocity", PyArray1::from_slice(py, e.v.as_slice()))?;
    d.set_item("speed", e.speed)?;
    d.set_item("iterations", e.iterations)?;
    Ok(d)
}

/// The 6-DOF spur model (engine object; use `oxgear.dynamics.SpurPair`).
#[pyclass(name = "SpurModel", module = "oxgear._oxgear", frozen)]
pub struct PySpurModel {
    system: SpurSystem,
}

#[pymethods]
impl PySpurModel {
    #[new]
    #[pyo3(signature = (geometry_args, params, mesh_damping, constant_stiffness, table,
        iterate_center_distance, center_distance_start, center_distance_tol, angle_tol,
        tooth_separation))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        geometry_args: GeometryArgs,
        params: HashMap<String, f64>,
        mesh_damping: &str,
        constant_stiffness: Option<f64>,
        table: Option<PyRef<'_, PyStiffnessTable>>,
        iterate_center_distance: bool,
        center_distance_start: &str,
        center_distance_tol: f64,
        angle_tol: f64,
        tooth_separation: bool,
    ) -> PyResult<Self> {
        let geom = geometry(py, geometry_args)?;
        let p = self::params(py, &params, mesh_damping)?;
        let stiffness = match (constant_stiffness, table) {
            (Some(k), None) => MeshStiffness::Constant(k),
            (None, Some(t)) => MeshStiffness::Table(t.inner.clone()),
            _ => {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    "give exactly one of a constant stiffness and a table".into(),
                ))
            }
        };
        let start = match center_distance_start {
            "previous" => CenterDistanceStart::PreviousStep,
            "predicted" => CenterDistanceStart::Predicted,
            _ => {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    format!(
                        "center_distance_start = {center_distance_start:?}: must be 'previous' \
                         or 'predicted'"
                    ),
                ))
            }
        };
        let options = SpurOptions {
            model: if iterate_center_distance {
                CenterDistanceModel::Iterated
            } else {
                CenterDistanceModel::Fixed
            },
            center_distance_tol,
            center_distance_start: start,
            angle_tol,
            tooth_separation,
        };
        let system = SpurSystem::new(geom, p, stiffness, options).py_err(py)?;
        Ok(Self { system })
    }

    /// Pinion speed (rad/s) that balances input torque, ground damping and load.
    fn steady_speed(&self, py: Python<'_>) -> PyResult<f64> {
        self.system.steady_speed().py_err(py)
    }

    fn steady_state<'py>(&self, py: Python<'py>, angle: f64) -> PyResult<Bound<'py, PyDict>> {
        let mut sys = self.system.clone();
        let e = detached(py, move || sys.steady_state(angle))?.py_err(py)?;
        equilibrium_dict(py, e)
    }

    fn static_equilibrium<'py>(
        &self,
        py: Python<'py>,
        angle: f64,
        torque: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut sys = self.system.clone();
        let e = detached(py, move || sys.static_equilibrium(angle, torque))?.py_err(py)?;
        equilibrium_dict(py, e)
    }

    /// (α' rad, contact ratio, thesis-code contact ratio, path start, path end) at
    /// centre distance `center_distance` (m).
    fn operating(
        &self,
        py: Python<'_>,
        center_distance: f64,
    ) -> PyResult<(f64, f64, f64, f64, f64)> {
        let op = self.system.geometry.operating(center_distance).py_err(py)?;
        Ok((
            op.pressure_angle,
            op.contact_ratio,
            op.contact_ratio_thesis_code,
            op.path[0],
            op.path[1],
        ))
    }

    #[getter]
    fn design_center_distance(&self) -> f64 {
        self.system.design_center_distance()
    }

    /// Integrates `n_steps` steps of `dt`; `start` is "steady", "rest" or "state"
    /// (with `u0`, `v0`). Runs without the GIL.
    #[pyo3(signature = (n_steps, dt, scheme_name, scheme_value, max_iterations, output_every,
        start, angle, u0=None, v0=None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        n_steps: usize,
        dt: f64,
        scheme_name: &str,
        scheme_value: f64,
        max_iterations: usize,
        output_every: usize,
        start: &str,
        angle: f64,
        u0: Option<[f64; 6]>,
        v0: Option<[f64; 6]>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let start = match (start, u0, v0) {
            ("steady", _, _) => Start::Steady { angle },
            ("rest", _, _) => Start::Rest { angle },
            ("state", Some(u), Some(v)) => Start::State { u, v },
            _ => {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    format!("start = {start:?}: must be 'steady', 'rest' or 'state' (with u0, v0)"),
                ))
            }
        };
        let mut settings = Settings::new(scheme(py, scheme_name, scheme_value)?, dt);
        settings.max_iterations = max_iterations;
        let mut sys = self.system.clone();
        let r = detached(py, move || {
            sys.simulate(settings, n_steps, output_every, start)
        })?
        .py_err(py)?;
        response_dict(py, r)
    }
}

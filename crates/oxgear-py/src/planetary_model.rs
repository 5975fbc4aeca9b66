//! Binding of the planetary drive line (`gear_dyn::planetary::PlanetarySystem`):
//! conversions and GIL release only. Validation with readable messages happens in
//! `python/oxgear/dynamics/planetary_model.py`; the engine checks again.

use std::sync::{Arc, Mutex};

use gear_dyn::integrate::Settings;
use gear_dyn::planetary::{
    Body, CarrierFrame, DriveLine, Equilibrium, LoadLaw, MeshCurves, PlanetaryDynamicsParams,
    PlanetaryOptions, PlanetaryParams, PlanetaryResponse, PlanetarySystem, Start, SupportDamping,
};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::dynamics::{rows, scheme, PyStiffnessTable};
use crate::errors::{detached, oxgear_err, PyResultExt};

fn body(v: [f64; 4]) -> Body<f64> {
    Body {
        sun: v[0],
        ring: v[1],
        carrier: v[2],
        planet: v[3],
    }
}

fn central(v: [f64; 3]) -> Body<f64> {
    body([v[0], v[1], v[2], 0.0])
}

fn matrix<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

fn load_law(
    py: Python<'_>,
    kind: &str,
    value: f64,
    table: Option<(Vec<f64>, Vec<f64>)>,
) -> PyResult<LoadLaw> {
    Ok(match (kind, table) {
        ("quadratic", _) => LoadLaw::Quadratic { coef: value },
        ("constant", _) => LoadLaw::Constant { torque: value },
        ("table", Some((speed, torque))) => LoadLaw::Table { speed, torque },
        _ => {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("load = {kind:?}: must be 'quadratic', 'constant' or 'table' (with data)"),
            ))
        }
    })
}

fn equilibrium_dict<'py>(py: Python<'py>, e: Equilibrium) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("displacement", PyArray1::from_slice(py, e.u.as_slice()))?;
    d.set_item("velocity", PyArray1::from_slice(py, e.v.as_slice()))?;
    d.set_item("carrier_speed", e.carrier_speed)?;
    d.set_item("mesh_force", PyArray1::from_vec(py, e.mesh_force))?;
    d.set_item("passes", e.passes)?;
    Ok(d)
}

fn response_dict<'py>(py: Python<'py>, r: PlanetaryResponse) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let meshes = 2 * r.n_planets;
    d.set_item("t", PyArray1::from_vec(py, r.t))?;
    d.set_item("displacement", rows(py, r.displacement, r.dim))?;
    d.set_item("velocity", rows(py, r.velocity, r.dim))?;
    d.set_item("acceleration", rows(py, r.acceleration, r.dim))?;
    d.set_item("frame_angle", PyArray1::from_vec(py, r.frame_angle))?;
    for (k, v) in [
        ("mesh_torsional", r.mesh_torsional),
        ("mesh_stiffness", r.mesh_stiffness),
        ("mesh_deflection", r.mesh_deflection),
        ("mesh_force", r.mesh_force),
    ] {
        d.set_item(k, rows(py, v, meshes))?;
    }
    let n = r.in_contact.len() / meshes.max(1);
    let contact = Array2::from_shape_vec((n, meshes), r.in_contact).expect("row-major samples");
    d.set_item("in_contact", contact.into_pyarray(py))?;
    d.set_item("iterations", PyArray1::from_vec(py, r.iterations))?;
    d.set_item("total_solves", r.total_solves)?;
    d.set_item("steady_speed", r.steady_speed)?;
    Ok(d)
}

/// The planetary drive line (engine object; use `oxgear.dynamics.PlanetaryModel`).
/// Per-body arrays are [sun, ring, carrier, planet], central ones [sun, ring,
/// carrier], mesh ones [sun-planet, ring-planet]; `drive` is [motor inertia, load
/// inertia, input shaft stiffness, input shaft damping, output shaft stiffness,
/// output shaft damping].
#[pyclass(name = "PlanetaryModel", module = "oxgear._oxgear", frozen)]
pub struct PyPlanetaryModel {
    system: PlanetarySystem,
    /// A working copy for `operators` (which updates the mesh state it evaluates).
    scratch: Mutex<PlanetarySystem>,
}

#[pymethods]
impl PyPlanetaryModel {
    #[new]
    #[pyo3(signature = (planet_angles, mass, inertia_over_r2, base_radius, bearing_stiffness,
        torsional_stiffness, pressure_angle, teeth, ring_sun_phase, drive, bearing_damping,
        torsional_damping, mesh_damping_ratio, input_torque, load_kind, load_value, load_table,
        sun_curves, ring_curves, frame, frame_speed, tooth_separation, angle_tol,
        max_frame_deviation, dense_solver))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        planet_angles: Vec<f64>,
        mass: [f64; 4],
        inertia_over_r2: [f64; 4],
        base_radius: [f64; 4],
        bearing_stiffness: [f64; 4],
        torsional_stiffness: [f64; 3],
        pressure_angle: [f64; 2],
        teeth: [u32; 3],
        ring_sun_phase: f64,
        drive: [f64; 6],
        bearing_damping: [f64; 4],
        torsional_damping: [f64; 3],
        mesh_damping_ratio: f64,
        input_torque: f64,
        load_kind: &str,
        load_value: f64,
        load_table: Option<(Vec<f64>, Vec<f64>)>,
        sun_curves: Vec<PyRef<'_, PyStiffnessTable>>,
        ring_curves: Vec<PyRef<'_, PyStiffnessTable>>,
        frame: &str,
        frame_speed: Option<f64>,
        tooth_separation: bool,
        angle_tol: f64,
        max_frame_deviation: f64,
        dense_solver: bool,
    ) -> PyResult<Self> {
        let frame = match frame {
            "carrier" => CarrierFrame::Solution,
            "nominal" => CarrierFrame::Nominal { speed: frame_speed },
            _ => {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    format!("frame = {frame:?}: must be 'carrier' or 'nominal'"),
                ))
            }
        };
        let params = PlanetaryDynamicsParams {
            lumped: PlanetaryParams {
                planet_angles,
                mass: body(mass),
                inertia_over_r2: body(inertia_over_r2),
                base_radius: body(base_radius),
                bearing_stiffness: body(bearing_stiffness),
                torsional_stiffness: central(torsional_stiffness),
                mesh_stiffness: Body::default(),
                pressure_angle: body([pressure_angle[0], pressure_angle[1], 0.0, 0.0]),
            },
            teeth,
            ring_sun_phase,
            drive: DriveLine {
                motor_inertia: drive[0],
                load_inertia: drive[1],
                input_shaft_stiffness: drive[2],
                input_shaft_damping: drive[3],
                output_shaft_stiffness: drive[4],
                output_shaft_damping: drive[5],
            },
            damping: SupportDamping {
                bearing: body(bearing_damping),
                torsional: central(torsional_damping),
            },
            mesh_damping_ratio,
            input_torque,
            load: load_law(py, load_kind, load_value, load_table)?,
        };
        let curves = MeshCurves {
            sun: sun_curves.iter().map(|t| Arc::clone(&t.inner)).collect(),
            ring: ring_curves.iter().map(|t| Arc::clone(&t.inner)).collect(),
        };
        let options = PlanetaryOptions {
            frame,
            tooth_separation,
            angle_tol,
            max_frame_deviation,
            dense_solver,
        };
        let system = PlanetarySystem::new(params, curves, options).py_err(py)?;
        Ok(Self {
            scratch: Mutex::new(system.clone()),
            system,
        })
    }

    #[getter]
    fn dof_labels(&self) -> Vec<String> {
        self.system.dof_labels()
    }

    #[getter]
    fn rigid_rotation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.system.rigid_rotation().as_slice())
    }

    /// Carrier speed (rad/s) at which the load balances the input.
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
        let sys = &self.system;
        let e = detached(py, move || sys.static_equilibrium(angle, torque))?.py_err(py)?;
        equilibrium_dict(py, e)
    }

    /// {"mass" (diagonal), "stiffness" (mean mesh stiffness), "gyroscopic",
    /// "centripetal", "geometric"} of the whole drive line.
    fn modal_matrices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = self.system.modal_matrices().py_err(py)?;
        let d = PyDict::new(py);
        d.set_item("mass", PyArray1::from_slice(py, m.mass.as_slice()))?;
        d.set_item("stiffness", matrix(py, &m.stiffness))?;
        d.set_item("gyroscopic", matrix(py, &m.gyroscopic))?;
        d.set_item("centripetal", matrix(py, &m.centripetal))?;
        d.set_item("geometric", matrix(py, &m.geometric))?;
        Ok(d)
    }

    /// M of the equations M q̈ + C q̇ + K q = F.
    fn mass_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, self.system.mass_matrix())
    }

    /// (K, C, F) of the equations at time `t` and state (u, v), exactly as the
    /// integrator evaluates them (for independent integrators and checks).
    #[allow(clippy::type_complexity)]
    fn operators<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        u: PyReadonlyArray1<'py, f64>,
        v: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let n = self.system.rigid_rotation().len();
        let (u, v) = (u.as_array(), v.as_array());
        if u.len() != n || v.len() != n {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("u and v must hold {n} values (dof_labels)"),
            ));
        }
        let u = nalgebra::DVector::from_iterator(n, u.iter().copied());
        let v = nalgebra::DVector::from_iterator(n, v.iter().copied());
        let mut sys = self.scratch.lock().expect("not poisoned");
        let ops = sys.operators(t, &u, &v).py_err(py)?;
        Ok((
            matrix(py, &ops.k),
            matrix(py, &ops.c),
            PyArray1::from_slice(py, ops.f.as_slice()),
        ))
    }

    /// Torsional stiffness of every mesh (sun-planet, then ring-planet) at each carrier
    /// angle relative to the ring: (angles, 2N).
    fn mesh_stiffness_at<'py>(
        &self,
        py: Python<'py>,
        theta: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let meshes = self.system.meshes.len();
        let mut flat = Vec::with_capacity(theta.len() * meshes);
        for &t in &theta {
            flat.extend(self.system.mesh_stiffness_at(t).py_err(py)?);
        }
        Ok(rows(py, flat, meshes))
    }

    /// Integrates `n_steps` steps of `dt`; `start` is "steady", "rest" or "state" (with
    /// `u0`, `v0`). Runs without the GIL.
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
        u0: Option<Vec<f64>>,
        v0: Option<Vec<f64>>,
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

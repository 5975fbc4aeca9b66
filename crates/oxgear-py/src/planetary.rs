//! Bindings of the lumped planetary model's matrices.

use gear_dyn::planetary::{Body, LumpedPlanetary, PlanetaryParams};
use gear_dyn::ModelError;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::errors::{oxgear_err, IntoPyErrWith, PyResultExt};

impl IntoPyErrWith for ModelError {
    fn into_py_err(self, py: Python<'_>) -> PyErr {
        let class = match &self {
            ModelError::InvalidParameter { .. } => "InputError",
        };
        oxgear_err(py, class, self.to_string())
    }
}

fn body(v: [f64; 4]) -> Body<f64> {
    Body {
        sun: v[0],
        ring: v[1],
        carrier: v[2],
        planet: v[3],
    }
}

pub(crate) fn matrix<'py>(
    py: Python<'py>,
    m: &nalgebra::DMatrix<f64>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// The planar lumped planetary model (engine object; use
/// `oxgear.dynamics.LumpedPlanetary`). Per-body arrays are [sun, ring, carrier,
/// planet]; mesh stiffness and pressure angle are [sun-planet, ring-planet].
#[pyclass(name = "LumpedPlanetary", module = "oxgear._oxgear", frozen)]
pub struct PyLumpedPlanetary {
    pub inner: LumpedPlanetary,
}

#[pymethods]
impl PyLumpedPlanetary {
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        planet_angles: Vec<f64>,
        mass: [f64; 4],
        inertia_over_r2: [f64; 4],
        base_radius: [f64; 4],
        bearing_stiffness: [f64; 4],
        torsional_stiffness: [f64; 3],
        mesh_stiffness: [f64; 2],
        pressure_angle: [f64; 2],
    ) -> PyResult<Self> {
        let t = torsional_stiffness;
        let params = PlanetaryParams {
            planet_angles,
            mass: body(mass),
            inertia_over_r2: body(inertia_over_r2),
            base_radius: body(base_radius),
            bearing_stiffness: body(bearing_stiffness),
            torsional_stiffness: body([t[0], t[1], t[2], 0.0]),
            mesh_stiffness: body([mesh_stiffness[0], mesh_stiffness[1], 0.0, 0.0]),
            pressure_angle: body([pressure_angle[0], pressure_angle[1], 0.0, 0.0]),
        };
        Ok(Self {
            inner: LumpedPlanetary::new(params).py_err(py)?,
        })
    }

    #[getter]
    fn dof_labels(&self) -> Vec<String> {
        self.inner.dof_labels()
    }

    fn mass_diagonal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.mass_diagonal.as_slice())
    }

    /// K_b + K_m for the given per-planet mesh stiffnesses (default: the means).
    #[pyo3(signature = (k_sun=None, k_ring=None))]
    fn stiffness_matrix<'py>(
        &self,
        py: Python<'py>,
        k_sun: Option<Vec<f64>>,
        k_ring: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.inner.n_planets();
        let p = &self.inner.params.mesh_stiffness;
        let ks = k_sun.unwrap_or_else(|| vec![p.sun; n]);
        let kr = k_ring.unwrap_or_else(|| vec![p.ring; n]);
        if ks.len() != n || kr.len() != n {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("k_sun and k_ring must hold n_planets = {n} values each"),
            ));
        }
        Ok(matrix(py, &self.inner.stiffness_matrix(&ks, &kr)))
    }

    fn gyroscopic_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.gyroscopic_matrix)
    }

    fn centripetal_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.inner.centripetal_matrix)
    }

    /// Mesh projection vectors, (N, dof) each: (sun-planet, ring-planet).
    fn mesh_vectors<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>) {
        let stack = |v: &[nalgebra::DVector<f64>]| {
            let (n, d) = (v.len(), self.inner.dof());
            Array2::from_shape_fn((n, d), |(i, j)| v[i][j]).into_pyarray(py)
        };
        (stack(&self.inner.sun_mesh), stack(&self.inner.ring_mesh))
    }
}

//! Python bindings of the oxgear engine: conversions, error mapping and GIL release
//! only. The numerics live in gear-fe and gear-dyn.

mod contact;
mod dynamics;
mod errors;
mod fe;
mod geometry;
mod planetary;
mod planetary_model;
mod ring;
mod set;
mod stiffness;

use pyo3::prelude::*;

/// The compiled core of oxgear. Use the `oxgear` package, not this module.
#[pymodule]
mod _oxgear {
    #[pymodule_export]
    use super::geometry::{PyGear, PyGearPair, PyPlanetarySet};
    #[pymodule_export]
    use super::stiffness::{
        analytic_mesh_stiffness, analytic_tooth_compliance, iso6336_stiffness, kiekbusch_stiffness,
    };

    #[pymodule_export]
    use super::planetary::PyLumpedPlanetary;

    #[pymodule_export]
    use super::dynamics::{standin_table, PySpurModel, PyStiffnessTable};

    #[pymodule_export]
    use super::fe::{solve_static, stiffness_matrix, write_mesh_vtu, PyGearMesh};

    #[pymodule_export]
    use super::contact::PyFePairModel;

    #[pymodule_export]
    use super::planetary_model::PyPlanetaryModel;

    #[pymodule_export]
    use super::set::PyFeSetModel;

    #[pymodule_export]
    use super::ring::{rayleigh_from_ratios, PyRingModel};

    /// Version of the engine crate.
    #[allow(non_upper_case_globals)]
    #[pymodule_export]
    const __version__: &str = env!("CARGO_PKG_VERSION");
}

//! Bindings of the FE contact mesh stiffness (issue 4): a pair model (two factorised
//! bodies with their influence coefficients) reusable over torques, positions and
//! centre distances.

use std::sync::Arc;

use gear_fe::mesh::PinHoles;
use gear_fe::stiffness::{
    Accuracy, FeMeshCurve, PairCrack, PairModel, PairSpec, StripSettings, Support,
};
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{detached, oxgear_err, PyResultExt};
use crate::geometry::PyGearPair;

/// (length m, angle deg, tooth).
pub(crate) type CrackArg = (f64, f64, u32);
/// (angles_deg, hole_radius, circle_radius, stiffness) of pin holes through a ring rim.
pub(crate) type PinsArg = (Vec<f64>, f64, Option<f64>, Option<f64>);

pub(crate) fn crack(c: Option<CrackArg>) -> Option<PairCrack> {
    c.map(|(length, angle_deg, tooth)| PairCrack {
        length,
        angle: angle_deg.to_radians(),
        tooth,
    })
}

/// The FE model of a gear pair (engine object; used by `oxgear.stiffness`).
#[pyclass(name = "FePairModel", module = "oxgear._oxgear", frozen)]
pub struct PyFePairModel {
    inner: Arc<PairModel>,
}

#[pymethods]
impl PyFePairModel {
    #[new]
    #[pyo3(signature = (pair, materials, angles, accuracy="default", level=None, strips=None,
        matching=None, driver_crack=None, driven_crack=None, support="hub", pins=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        pair: &PyGearPair,
        materials: [(f64, f64); 2],
        angles: PyReadonlyArray1<'_, f64>,
        accuracy: &str,
        level: Option<u32>,
        strips: Option<(usize, usize)>,
        matching: Option<(f64, f64)>,
        driver_crack: Option<CrackArg>,
        driven_crack: Option<CrackArg>,
        support: &str,
        pins: Option<PinsArg>,
    ) -> PyResult<Self> {
        let acc = Accuracy::parse(accuracy).py_err(py)?;
        let mut spec = PairSpec::new(materials, acc, angles.as_slice()?.to_vec());
        if let Some(l) = level {
            if !(1..=8).contains(&l) {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    format!("level = {l}: must be an integer in [1, 8]"),
                ));
            }
            spec.level = l;
        }
        if let Some((coarse, fine)) = strips {
            if coarse < 4 || fine < 4 {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    format!("strips = ({coarse}, {fine}): both must be >= 4"),
                ));
            }
            spec.strips = StripSettings {
                coarse,
                fine,
                ..spec.strips
            };
        }
        if let Some((depth_factor, thickness_factor)) = matching {
            if !(depth_factor > 0.0 && thickness_factor > 0.0) {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    format!("matching = ({depth_factor}, {thickness_factor}): both must be > 0"),
                ));
            }
            spec.strips.matching.depth_factor = depth_factor;
            spec.strips.matching.thickness_factor = thickness_factor;
        }
        spec.cracks = [crack(driver_crack), crack(driven_crack)];
        spec.driven_support = match (support, pins) {
            ("hub", None) => Support::RigidHub,
            ("rim", None) => Support::FixedRim,
            ("pins", Some((angles_deg, hole_radius, circle_radius, stiffness))) => Support::Pins {
                holes: PinHoles {
                    angles: angles_deg.iter().map(|a| a.to_radians()).collect(),
                    hole_radius,
                    circle_radius,
                },
                stiffness,
            },
            (s, _) => {
                return Err(oxgear_err(
                    py,
                    "InputError",
                    format!(
                        "support = {s:?}: must be \"hub\", \"rim\" or \"pins\" (with the pin holes)"
                    ),
                ))
            }
        };
        let p = pair.inner.clone();
        let model = detached(py, move || PairModel::new(&p, &spec))?.py_err(py)?;
        Ok(Self {
            inner: Arc::new(model),
        })
    }

    /// Sizes and timings of the two bodies.
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, s) in ["driver", "driven"].iter().zip(self.inner.stats()) {
            let b = PyDict::new(py);
            b.set_item("nodes", s.nodes)?;
            b.set_item("dofs", s.dofs)?;
            b.set_item("factor_entries", s.factor_entries)?;
            b.set_item("unit_load_solves", s.unit_load_solves)?;
            b.set_item("stored_coefficients", s.stored_coefficients)?;
            b.set_item("seconds_mesh", s.seconds_mesh)?;
            b.set_item("seconds_factorize", s.seconds_factorize)?;
            b.set_item("seconds_influence", s.seconds_influence)?;
            d.set_item(*name, b)?;
        }
        d.set_item("seconds_build", self.inner.seconds_build)?;
        d.set_item("level", self.inner.driver.spec.level)?;
        d.set_item("pairs", self.inner.pairs.clone())?;
        d.set_item("strips", (self.inner.strips.coarse, self.inner.strips.fine))?;
        d.set_item(
            "matching",
            (
                self.inner.strips.matching.depth_factor,
                self.inner.strips.matching.thickness_factor,
            ),
        )?;
        Ok(d)
    }

    /// The curve at `angles` (rad) and `torque` (N m) for `pair` (the model's gears,
    /// any centre distance). `progress(done, total)` is called from worker threads.
    #[pyo3(signature = (pair, torque, angles, progress=None))]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        pair: &PyGearPair,
        torque: f64,
        angles: PyReadonlyArray1<'_, f64>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let angles = angles.as_slice()?.to_vec();
        let model = self.inner.clone();
        let p = pair.inner.clone();
        let curve = detached(py, move || {
            let cb = progress.as_ref().map(|f| {
                move |done: usize, total: usize| {
                    Python::attach(|py| {
                        // A failing progress callback must not break the computation.
                        let _ = f.call1(py, (done, total));
                    })
                }
            });
            model.sweep(
                &p,
                torque,
                &angles,
                cb.as_ref().map(|c| c as &(dyn Fn(usize, usize) + Sync)),
            )
        })?
        .py_err(py)?;
        curve_dict(py, curve)
    }
}

fn curve_dict(py: Python<'_>, c: FeMeshCurve) -> PyResult<Bound<'_, PyDict>> {
    let n = c.angle.len();
    let k = c.pair_index.len();
    let table = |v: Vec<f64>| Array2::from_shape_vec((n, k), v).expect("P x pairs");
    let points: Vec<f64> = c.contact_point.iter().flatten().copied().collect();
    let d = PyDict::new(py);
    d.set_item("angle", c.angle.into_pyarray(py))?;
    d.set_item("torsional", c.torsional.into_pyarray(py))?;
    d.set_item("linear", c.linear.into_pyarray(py))?;
    d.set_item("transmission_error", c.transmission_error.into_pyarray(py))?;
    d.set_item("closing_rotation", c.closing_rotation.into_pyarray(py))?;
    d.set_item("pairs_in_contact", c.pairs_in_contact.into_pyarray(py))?;
    d.set_item("pair_index", c.pair_index.into_pyarray(py))?;
    d.set_item("driver_tooth", c.driver_tooth.into_pyarray(py))?;
    d.set_item("driven_tooth", c.driven_tooth.into_pyarray(py))?;
    d.set_item("load_sharing", table(c.load_sharing).into_pyarray(py))?;
    d.set_item("contact_force", table(c.contact_force).into_pyarray(py))?;
    d.set_item("max_pressure", table(c.max_pressure).into_pyarray(py))?;
    d.set_item("contact_width", table(c.contact_width).into_pyarray(py))?;
    d.set_item(
        "corner_contact",
        Array2::from_shape_vec((n, k), c.corner_contact)
            .expect("P x pairs")
            .into_pyarray(py),
    )?;
    d.set_item(
        "contact_point",
        Array3::from_shape_vec((n, k, 2), points)
            .expect("P x pairs x 2")
            .into_pyarray(py),
    )?;
    let [o1, o2] = c.crack_min_opening;
    d.set_item("driver_crack_min_opening", o1.into_pyarray(py))?;
    d.set_item("driven_crack_min_opening", o2.into_pyarray(py))?;
    d.set_item("strips", c.strips.into_pyarray(py))?;
    d.set_item("seconds", c.seconds)?;
    Ok(d)
}

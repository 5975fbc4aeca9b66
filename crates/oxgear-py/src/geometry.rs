//! Bindings of gear geometry, pair kinematics and planetary sets.

use gear_fe::geometry::planetary::Member;
use gear_fe::geometry::{Gear, GearPair, GearSpec, PlanetarySet, TipRelief, Vec2};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{detached, guarded, oxgear_err, PyResultExt};

fn points_to_array<'py>(py: Python<'py>, pts: &[Vec2]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y]).collect();
    Array2::from_shape_vec((pts.len(), 2), flat)
        .expect("n x 2")
        .into_pyarray(py)
}

/// A segment kind with its sampled points.
type NamedPoints<'py> = (&'static str, Bound<'py, PyArray2<f64>>);

/// An exact spur gear (engine object; use `oxgear.Gear`).
#[pyclass(name = "Gear", module = "oxgear._oxgear", frozen)]
pub struct PyGear {
    pub inner: Gear,
}

#[pymethods]
impl PyGear {
    #[new]
    #[pyo3(signature = (teeth, module, pressure_angle_deg, face_width, internal, addendum_coef,
        dedendum_coef, cutter_tip_radius_coef, profile_shift_coef, hub_radius, rim_outer_radius,
        tip_round_radius, tip_relief))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        teeth: i64,
        module: f64,
        pressure_angle_deg: f64,
        face_width: f64,
        internal: bool,
        addendum_coef: f64,
        dedendum_coef: f64,
        cutter_tip_radius_coef: f64,
        profile_shift_coef: f64,
        hub_radius: Option<f64>,
        rim_outer_radius: Option<f64>,
        tip_round_radius: f64,
        tip_relief: Option<(f64, f64)>,
    ) -> PyResult<Self> {
        if !(1..=100_000).contains(&teeth) {
            return Err(oxgear_err(
                py,
                "GeometryError",
                format!("teeth = {teeth}: must be an integer in [1, 100000]"),
            ));
        }
        let spec = GearSpec {
            teeth: teeth as u32,
            module,
            pressure_angle: pressure_angle_deg.to_radians(),
            face_width,
            internal,
            addendum_coef,
            dedendum_coef,
            cutter_tip_radius_coef,
            profile_shift_coef,
            hub_radius,
            rim_outer_radius,
            tip_round_radius,
            tip_relief: tip_relief.map(|(amount, length)| TipRelief { amount, length }),
        };
        let gear = detached(py, move || Gear::new(spec))?.py_err(py)?;
        Ok(Self { inner: gear })
    }

    #[getter]
    fn pitch_radius(&self) -> f64 {
        self.inner.pitch_radius
    }
    #[getter]
    fn base_radius(&self) -> f64 {
        self.inner.base_radius
    }
    #[getter]
    fn tip_radius(&self) -> f64 {
        self.inner.tip_radius
    }
    #[getter]
    fn root_radius(&self) -> f64 {
        self.inner.root_radius
    }
    #[getter]
    fn form_radius(&self) -> f64 {
        self.inner.form_radius
    }
    #[getter]
    fn body_radius(&self) -> f64 {
        self.inner.body_radius
    }
    #[getter]
    fn base_pitch(&self) -> f64 {
        self.inner.base_pitch()
    }
    #[getter]
    fn reference_thickness(&self) -> f64 {
        self.inner.reference_thickness()
    }

    fn tooth_thickness_at(&self, radius: f64) -> f64 {
        self.inner.tooth_thickness_at(radius)
    }

    /// Closed outline of all teeth, (n, 2), counter-clockwise.
    fn outline<'py>(&self, py: Python<'py>, spacing: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pts = detached(py, || self.inner.outline(spacing))?;
        Ok(points_to_array(py, &pts))
    }

    /// The right half of tooth 0 as a list of (segment kind, (n, 2) points).
    fn half_profile<'py>(
        &self,
        py: Python<'py>,
        points_per_segment: usize,
    ) -> PyResult<Vec<NamedPoints<'py>>> {
        let n = points_per_segment.max(2);
        guarded(py, || {
            Ok(self
                .inner
                .profile
                .segments
                .iter()
                .map(|s| {
                    let pts: Vec<Vec2> =
                        (0..n).map(|k| s.point(k as f64 / (n - 1) as f64)).collect();
                    (s.kind.name(), points_to_array(py, &pts))
                })
                .collect())
        })
    }

    /// Signed depth (m) of gear-frame points inside the tooth material.
    fn material_depth<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let a = points.as_array();
        if a.ncols() != 2 {
            return Err(oxgear_err(
                py,
                "InputError",
                format!("points must have shape (n, 2), got (n, {})", a.ncols()),
            ));
        }
        let pts: Vec<Vec2> = a
            .rows()
            .into_iter()
            .map(|r| Vec2::new(r[0], r[1]))
            .collect();
        let d: Vec<f64> = detached(py, || {
            pts.iter().map(|&p| self.inner.material_depth(p)).collect()
        })?;
        Ok(PyArray1::from_vec(py, d))
    }

    /// Point on the right-flank fillet of tooth 0 where a tangent at `angle_deg` to
    /// the centre line touches it.
    fn fillet_tangent_point(&self, py: Python<'_>, angle_deg: f64) -> PyResult<(f64, f64)> {
        let p = guarded(py, || {
            self.inner
                .fillet_tangent_point(angle_deg.to_radians())
                .py_err(py)
        })?;
        Ok((p.x, p.y))
    }
}

/// A meshing pair (engine object; use `oxgear.GearPair`).
#[pyclass(name = "GearPair", module = "oxgear._oxgear", frozen)]
pub struct PyGearPair {
    pub inner: GearPair,
}

#[pymethods]
impl PyGearPair {
    #[new]
    #[pyo3(signature = (driver, driven, center_distance=None))]
    fn new(
        py: Python<'_>,
        driver: &PyGear,
        driven: &PyGear,
        center_distance: Option<f64>,
    ) -> PyResult<Self> {
        let (g1, g2) = (driver.inner.clone(), driven.inner.clone());
        let pair = detached(py, move || GearPair::new(g1, g2, center_distance))?.py_err(py)?;
        Ok(Self { inner: pair })
    }

    #[getter]
    fn center_distance(&self) -> f64 {
        self.inner.center_distance
    }
    #[getter]
    fn standard_center_distance(&self) -> f64 {
        self.inner.standard_center_distance
    }
    #[getter]
    fn zero_backlash_center_distance(&self) -> f64 {
        self.inner.zero_backlash_center_distance
    }
    #[getter]
    fn operating_pressure_angle(&self) -> f64 {
        self.inner.operating_pressure_angle
    }
    #[getter]
    fn operating_pitch_radius(&self) -> (f64, f64) {
        let [a, b] = self.inner.operating_pitch_radius;
        (a, b)
    }
    #[getter]
    fn contact_ratio(&self) -> f64 {
        self.inner.contact_ratio
    }
    #[getter]
    fn contact_ratio_thesis_code(&self) -> f64 {
        self.inner.contact_ratio_thesis_code()
    }
    #[getter]
    fn backlash(&self) -> f64 {
        self.inner.backlash()
    }
    #[getter]
    fn internal(&self) -> bool {
        self.inner.internal
    }
    #[getter]
    fn path_of_contact(&self) -> (f64, f64) {
        let [a, b] = self.inner.path;
        (a, b)
    }
    #[getter]
    fn tangent_points(&self) -> (f64, f64) {
        let [a, b] = self.inner.tangent_point;
        (a, b)
    }
    #[getter]
    fn mesh_cycle(&self) -> f64 {
        self.inner.mesh_cycle()
    }
    #[getter]
    fn contact_roll_limits(&self) -> (f64, f64) {
        let [a, b] = self.inner.contact_roll_limits();
        (a, b)
    }
    #[getter]
    fn single_contact_zone(&self) -> Option<(f64, f64)> {
        self.inner.single_contact_zone().map(|[a, b]| (a, b))
    }
    #[getter]
    fn line_of_action_direction(&self) -> (f64, f64) {
        let d = self.inner.line_of_action_direction();
        (d.x, d.y)
    }
    fn pairs_in_contact(&self, theta: f64) -> usize {
        self.inner.pairs_in_contact(theta)
    }
    fn backlash_at(&self, center_distance: f64) -> f64 {
        self.inner.backlash_at(center_distance)
    }
    fn contact_radius(&self, gear: usize, s: f64) -> f64 {
        self.inner.contact_radius(gear.min(1), s)
    }
    /// ((x, y, orientation) of the driver, (x, y, orientation) of the driven gear).
    fn placement(&self, theta: f64) -> ((f64, f64, f64), (f64, f64, f64)) {
        let [(c1, o1), (c2, o2)] = self.inner.placement(theta);
        ((c1.x, c1.y, o1), (c2.x, c2.y, o2))
    }
}

/// A planetary set (engine object; use `oxgear.PlanetarySet`).
#[pyclass(name = "PlanetarySet", module = "oxgear._oxgear", frozen)]
pub struct PyPlanetarySet {
    pub inner: PlanetarySet,
}

fn member(py: Python<'_>, name: &str, param: &str) -> PyResult<Member> {
    match name {
        "sun" => Ok(Member::Sun),
        "ring" => Ok(Member::Ring),
        "carrier" => Ok(Member::Carrier),
        _ => Err(oxgear_err(
            py,
            "InputError",
            format!("{param} = {name:?}: must be one of 'sun', 'ring', 'carrier'"),
        )),
    }
}

#[pymethods]
impl PyPlanetarySet {
    #[new]
    #[pyo3(signature = (sun, planet, ring, n_planets, planet_angles_deg=None))]
    fn new(
        py: Python<'_>,
        sun: &PyGear,
        planet: &PyGear,
        ring: &PyGear,
        n_planets: i64,
        planet_angles_deg: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        if !(1..=64).contains(&n_planets) {
            return Err(oxgear_err(
                py,
                "AssemblyError",
                format!("n_planets = {n_planets}: must be an integer in [1, 64]"),
            ));
        }
        let (s, p, r) = (sun.inner.clone(), planet.inner.clone(), ring.inner.clone());
        let angles = planet_angles_deg.map(|v| v.iter().map(|a| a.to_radians()).collect());
        let set = detached(py, move || {
            PlanetarySet::new(s, p, r, n_planets as usize, angles)
        })?
        .py_err(py)?;
        Ok(Self { inner: set })
    }

    #[getter]
    fn carrier_radius(&self) -> f64 {
        self.inner.carrier_radius
    }
    #[getter]
    fn planet_angles(&self) -> Vec<f64> {
        self.inner.planet_angles.clone()
    }
    #[getter]
    fn sun_planet(&self) -> PyGearPair {
        PyGearPair {
            inner: self.inner.sun_planet.clone(),
        }
    }
    #[getter]
    fn planet_ring(&self) -> PyGearPair {
        PyGearPair {
            inner: self.inner.planet_ring.clone(),
        }
    }
    /// (gamma_s (N,), gamma_r (N,), gamma_rs).
    fn mesh_phases(&self) -> (Vec<f64>, Vec<f64>, f64) {
        let p = self.inner.mesh_phases();
        (p.sun, p.ring, p.ring_sun)
    }
    /// Characteristic orders per carrier revolution (ring held) as a dict.
    fn orders<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.inner.orders().named() {
            d.set_item(k, v)?;
        }
        Ok(d)
    }
    /// {"sun": orientation, "ring": orientation, "planets": [(x, y, orientation)]} in
    /// the carrier frame after a sun rotation `sun_rotation` (rad) relative to it.
    fn placement<'py>(&self, py: Python<'py>, sun_rotation: f64) -> PyResult<Bound<'py, PyDict>> {
        let pl = guarded(py, || Ok(self.inner.placement(sun_rotation)))?;
        let d = PyDict::new(py);
        d.set_item("sun", pl.sun)?;
        d.set_item("ring", pl.ring)?;
        let planets: Vec<(f64, f64, f64)> =
            pl.planets.iter().map(|(c, o)| (c.x, c.y, *o)).collect();
        d.set_item("planets", planets)?;
        Ok(d)
    }

    fn speed_ratio(&self, py: Python<'_>, input: &str, output: &str) -> PyResult<f64> {
        let (i, o) = (member(py, input, "input")?, member(py, output, "output")?);
        self.inner.speed_ratio(i, o).py_err(py)
    }
}

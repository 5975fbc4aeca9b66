"""Geometry and kinematics through the Python API: thesis numbers, invariants,
property tests and bad input."""

import math
import pickle

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import oxgear as ox
from oxgear import thesis


# ------------------------------------------------------------------ thesis numbers
def test_contact_ratios_of_the_thesis_pairs():
    assert thesis.spur_pair_type1().contact_ratio == pytest.approx(1.5916, abs=5e-5)
    assert thesis.sun_planet_pair().contact_ratio == pytest.approx(1.6388, abs=5e-5)


def test_type1_pair_at_1_07_mm_centre_distance_increase():
    p = thesis.spur_pair_type1(center_distance=0.138 + 1.07e-3)
    assert p.operating_pressure_angle_deg == pytest.approx(21.18, abs=5e-3)
    assert p.contact_ratio_thesis_code == pytest.approx(1.43, abs=5e-3)
    assert p.contact_ratio < p.contact_ratio_thesis_code  # standard formula: 1.4198


def test_mesh_phases_of_the_thesis_sets():
    ph = thesis.planetary_set().mesh_phases()
    np.testing.assert_allclose(ph.sun, 0.0, atol=1e-12)
    np.testing.assert_allclose(ph.ring, 0.0, atol=1e-12)
    assert ph.ring_sun == pytest.approx(0.0, abs=1e-12)
    ph = thesis.planetary_set_type2().mesh_phases()
    np.testing.assert_allclose(ph.sun, [0, 1 / 3, 2 / 3], atol=1e-12)
    np.testing.assert_allclose(ph.ring, [0, 1 / 3, 2 / 3], atol=1e-12)
    assert abs(ph.ring_sun) == pytest.approx(0.5, abs=1e-3)  # thesis 0.4994


def test_carrier_order_table_at_27_6_rad_s():
    # Thesis eqs. 7.1-7.6 (values in the digest, derived from the tooth numbers).
    f = thesis.planetary_set().frequencies(27.6)
    assert f.unit == "Hz"
    expected = {
        "carrier": 4.393,
        "sun_absolute": 25.10,
        "planet_absolute": 6.758,
        "sun_relative": 20.71,
        "planet_relative": 11.15,
        "mesh": 434.9,
        "planet_pass": 13.18,
        "sun_fault": 62.12,
        "planet_fault": 11.15,
        "ring_fault": 13.18,
    }
    for k, val in expected.items():
        assert getattr(f, k) == pytest.approx(val, rel=1e-3), k
    o = thesis.planetary_set().orders()
    assert o.mesh == 99 and o.sun_fault == pytest.approx(3 * 99 / 21)
    assert 27.6 * o.sun_absolute == pytest.approx(157.7, abs=0.05)


def test_speed_ratios():
    ps = thesis.planetary_set()
    assert ps.speed_ratio("sun", "carrier") == pytest.approx(1 + 99 / 21)
    assert ps.speed_ratio("carrier", "sun") == pytest.approx(21 / 120)
    assert ps.speed_ratio("sun", "ring") == pytest.approx(-99 / 21)
    with pytest.raises(ox.InputError, match="output"):
        ps.speed_ratio("sun", "planet")


# ------------------------------------------------------------------ invariants
def test_tooth_thickness_on_the_pitch_circle():
    for x in (-0.2, 0.0, 0.35):
        g = ox.Gear(30, 4e-3, profile_shift_coef=x)
        assert g.tooth_thickness_at(g.pitch_radius) == pytest.approx(
            math.pi * 4e-3 / 2 + 2 * x * 4e-3 * math.tan(math.radians(20)), rel=1e-12
        )
        assert g.reference_thickness == pytest.approx(g.tooth_thickness_at(g.pitch_radius))


def test_outline_closed_and_scales_with_module():
    g1 = ox.Gear(21, 10e-3)
    g2 = ox.Gear(21, 25e-3)
    o1, o2 = g1.outline(1e-3), g2.outline(2.5e-3)
    assert np.array_equal(o1[0], o1[-1])
    np.testing.assert_allclose(o2, 2.5 * o1, rtol=0, atol=1e-12)
    r = np.hypot(*o1.T)
    assert r.min() == pytest.approx(g1.root_radius) and r.max() == pytest.approx(g1.tip_radius)


def test_half_profile_segments_in_order():
    kinds = [k for k, _ in thesis.sun().half_profile()]
    assert kinds == ["root_arc", "fillet", "involute", "tip_round", "tip_arc"]
    kinds = [k for k, _ in thesis.ring().half_profile()]
    assert kinds == ["root_arc", "fillet", "involute", "tip_round", "tip_arc"]


def test_thirty_degree_tangent_point():
    g = thesis.sun()
    p = g.fillet_tangent_point()
    assert g.root_radius < np.hypot(*p) < g.form_radius
    assert abs(g.material_depth(p[None, :])[0]) < 1e-9


def test_pickle_round_trip():
    ps = thesis.planetary_set()
    ps2 = pickle.loads(pickle.dumps(ps))
    assert ps2.sun == ps.sun and ps2.ring == ps.ring
    assert ps2.mesh_phases().ring_sun == ps.mesh_phases().ring_sun


# ------------------------------------------------------------------ property tests
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    teeth=st.integers(3, 200),
    module=st.floats(1e-4, 0.05),
    alpha=st.floats(14.0, 30.0),
    ha=st.floats(0.5, 1.4),
    hf=st.floats(0.9, 1.6),
    rho=st.floats(0.0, 0.5),
    x=st.floats(-0.6, 0.9),
    internal=st.booleans(),
    tip_round=st.floats(0.0, 0.05),
)
def test_gear_builds_or_raises_a_geometry_error(
    teeth, module, alpha, ha, hf, rho, x, internal, tip_round
):
    try:
        g = ox.Gear(
            teeth,
            module,
            pressure_angle_deg=alpha,
            internal=internal,
            addendum_coef=ha,
            dedendum_coef=hf,
            cutter_tip_radius_coef=rho,
            profile_shift_coef=x,
            tip_round_radius=tip_round * module,
        )
    except ox.GeometryError as e:
        assert str(e)
        return
    pts = g.outline()
    assert np.all(np.isfinite(pts))
    for r in (g.pitch_radius, g.base_radius, g.tip_radius, g.root_radius, g.form_radius):
        assert math.isfinite(r) and r > 0
    if internal:
        assert g.tip_radius < g.root_radius
    else:
        assert g.root_radius < g.tip_radius


@settings(max_examples=60, deadline=None)
@given(z1=st.integers(12, 60), z2=st.integers(12, 120), dd=st.floats(0.0, 0.4))
def test_pair_builds_or_raises_and_contact_ratio_is_consistent(z1, z2, dd):
    m = 5e-3
    try:
        g1, g2 = ox.Gear(z1, m), ox.Gear(z2, m)
        p = ox.GearPair(g1, g2, center_distance=(z1 + z2) * m / 2 + dd * m)
    except ox.GeometryError:
        return
    assert p.contact_ratio >= 1.0
    assert p.backlash >= -1e-12
    s0, s1 = p.path_of_contact
    assert s1 - s0 == pytest.approx(p.contact_ratio * g1.base_pitch)


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    ("kwargs", "exc", "name"),
    [
        (dict(teeth=21.5, module=0.01), ox.InputError, "teeth"),
        (dict(teeth=21, module=-0.01), ox.InputError, "module"),
        (dict(teeth=21, module=float("nan")), ox.InputError, "module"),
        (dict(teeth=21, module=0.01, face_width=0.0), ox.InputError, "face_width"),
        (dict(teeth=21, module=0.01, hub_radius=0.2), ox.GeometryError, "hub_radius"),
        (
            dict(teeth=99, module=0.01, internal=True, rim_outer_radius=0.4),
            ox.GeometryError,
            "rim_outer_radius",
        ),
        (dict(teeth=12, module=0.005), ox.UndercutError, "profile_shift_coef"),
        (
            dict(teeth=10, module=0.005, profile_shift_coef=0.8),
            ox.PointedToothError,
            "addendum_coef",
        ),
        (
            dict(teeth=21, module=0.01, cutter_tip_radius_coef=0.6),
            ox.GeometryError,
            "cutter_tip_radius_coef",
        ),
        (
            dict(teeth=21, module=0.01, pressure_angle_deg=60.0),
            ox.GeometryError,
            "pressure_angle_deg",
        ),
        (
            dict(teeth=30, module=0.01, internal=True, addendum_coef=1.4),
            ox.GeometryError,
            "addendum_coef",
        ),
    ],
)
def test_bad_gear_parameters(kwargs, exc, name):
    with pytest.raises(exc, match=name) as info:
        ox.Gear(**kwargs)
    assert isinstance(info.value, ValueError)


def test_bad_pairs():
    m = 0.01
    with pytest.raises(ox.GeometryError, match="ring gear must have more teeth"):
        ox.GearPair(ox.Gear(40, m), ox.Gear(39, m, internal=True, addendum_coef=0.849))
    with pytest.raises(ox.InterferenceError):
        ox.GearPair(ox.Gear(39, m), ox.Gear(45, m, internal=True))
    with pytest.raises(ox.ContactRatioError, match="center_distance"):
        ox.GearPair(ox.Gear(23, 0.006), ox.Gear(23, 0.006), center_distance=0.146)
    with pytest.raises(ox.InterferenceError, match="center_distance"):
        ox.GearPair(ox.Gear(23, 0.006), ox.Gear(23, 0.006), center_distance=0.1375)
    with pytest.raises(ox.GeometryError, match="module"):
        ox.GearPair(ox.Gear(23, 0.006), ox.Gear(23, 0.005))
    with pytest.raises(ox.GeometryError, match="internal"):
        ox.GearPair(ox.Gear(83, m, internal=True), ox.Gear(99, m, internal=True))


def test_bad_planetary_sets():
    s, p, r = thesis.sun(), thesis.planet(), thesis.ring()
    with pytest.raises(ox.AssemblyError, match="n_planets"):
        ox.PlanetarySet(s, p, r, n_planets=7)
    with pytest.raises(ox.AssemblyError, match="collide"):
        ox.PlanetarySet(s, p, r, n_planets=6)
    with pytest.raises(ox.AssemblyError, match="planet 2"):
        ox.PlanetarySet(s, p, r, n_planets=2, planet_angles_deg=[0.0, 100.0])
    with pytest.raises(ox.AssemblyError, match="coaxial"):
        ox.PlanetarySet(s, p, thesis.ring(teeth=98), n_planets=2)
    with pytest.raises(ox.GeometryError, match="internal"):
        ox.PlanetarySet(s, p, p)
    with pytest.raises(ox.InputError, match="n_planets"):
        ox.PlanetarySet(s, p, r, n_planets=0)


def test_bad_crack_and_material():
    with pytest.raises(ox.InputError, match="length"):
        ox.Crack(length=0.0)
    with pytest.raises(ox.InputError, match="angle_deg"):
        ox.Crack(angle_deg=120.0)
    with pytest.raises(ox.InputError, match="poisson_ratio"):
        ox.Material(poisson_ratio=0.5)


# ------------------------------------------------------------------ plots and report
def test_pair_plot_writes_a_png(tmp_path):
    import matplotlib.pyplot as plt

    ax = thesis.sun_planet_pair().plot()
    assert ax.get_xlabel() == "x (mm)" and ax.get_ylabel() == "y (mm)"
    path = tmp_path / "pair.png"
    ax.figure.savefig(path)
    plt.close(ax.figure)
    assert path.stat().st_size > 10_000


def test_demo_writes_report_with_kinematics(tmp_path):
    from oxgear.cli import main

    assert main(["demo", "--out", str(tmp_path), "--quiet"]) == 0
    md = (tmp_path / "report.md").read_text()
    # 434.9 Hz: the mesh frequency at the steady state of the torque balance (27.60 rad/s).
    assert "1.5916" in md and "1.6388" in md and "434.9" in md
    for name in ("pairs_in_mesh", "planetary_sets"):
        assert (tmp_path / "figures" / f"{name}.png").stat().st_size > 20_000
    assert "<img" in (tmp_path / "report.html").read_text()

"""Analytical mesh stiffness through the Python API: the MeshStiffness result, the
method dispatch, physics checks, ISO 6336 by hand and bad input."""

import math

import numpy as np
import pytest

import oxgear as ox
from oxgear import thesis
from oxgear.stiffness import kiekbusch_stiffness, tooth_compliance


@pytest.fixture(scope="module")
def sun_planet():
    return thesis.sun_planet_pair()


def _analytic(pair, **kw):
    return ox.mesh_stiffness(pair, method="analytic", **kw)


# ------------------------------------------------------------------ the result object
def test_result_follows_the_contract(sun_planet):
    r = _analytic(sun_planet, torque=100.0, positions=72, cycles=2)
    assert r.angle.shape == r.torsional.shape == r.linear.shape == (72,)
    np.testing.assert_allclose(r.angle, 2 * sun_planet.mesh_cycle * np.arange(72) / 72)
    rb = sun_planet.driver.base_radius
    np.testing.assert_allclose(r.linear, r.torsional / rb**2, rtol=1e-12)
    np.testing.assert_allclose(r.load_sharing.sum(axis=1), 1.0, atol=1e-12)
    assert r.load_sharing.shape == (72, r.pair_index.size)
    np.testing.assert_allclose(r.transmission_error, 100.0 / r.torsional, rtol=1e-12)
    # The contact forces balance the torque along the line of action.
    np.testing.assert_allclose(r.contact_force.sum(axis=1) * rb, 100.0, rtol=1e-12)
    assert r.pairs_in_contact.dtype.kind == "i"
    assert set(np.unique(r.pairs_in_contact)) == {1, 2}
    assert r.method == "analytic" and r.meta["linear_in_torque"]


def test_save_load_round_trip_and_xarray(sun_planet, tmp_path):
    r = _analytic(sun_planet, driver_crack=thesis.CRACK_5MM, positions=30)
    r2 = ox.MeshStiffness.load(r.save(tmp_path / "k"))
    assert r2 == r
    assert r2.torsional.tobytes() == r.torsional.tobytes()
    assert r2.cracks["driver"]["length"] == 5e-3
    ds = r.to_xarray()
    assert ds["torsional"].attrs["units"] == "N*m/rad"
    assert ds["load_sharing"].dims == ("position", "pair")


def test_optional_arrays_may_be_absent(tmp_path):
    r = ox.MeshStiffness(
        angle=np.zeros(3),
        torsional=np.ones(3),
        linear=np.ones(3),
        pairs_in_contact=np.ones(3, dtype=int),
        load_sharing=np.ones((3, 1)),
        transmission_error=np.ones(3),
        pair_index=np.zeros(1, dtype=int),
        driver_tooth=np.zeros(1, dtype=int),
        driven_tooth=np.zeros(1, dtype=int),
        method="fe",
    )
    r2 = ox.MeshStiffness.load(r.save(tmp_path / "fe"))
    assert r2 == r and r2.contact_point is None
    assert "contact_point" not in r.to_xarray()


def test_plots_have_units(sun_planet):
    import matplotlib.pyplot as plt

    r = _analytic(sun_planet)
    for q in ("torsional", "linear", "load_sharing", "transmission_error"):
        ax = r.plot(quantity=q)
        assert "(" in ax.get_ylabel() and "deg" in ax.get_xlabel()
        plt.close(ax.figure)


# ------------------------------------------------------------------ physics
def test_torque_only_scales_the_transmission_error(sun_planet):
    a = _analytic(sun_planet, torque=10.0)
    b = _analytic(sun_planet, torque=300.0)
    np.testing.assert_array_equal(a.torsional, b.torsional)
    np.testing.assert_allclose(b.transmission_error, 30.0 * a.transmission_error, rtol=1e-12)


def test_identical_gears_are_symmetric_about_the_pitch_point():
    p = thesis.spur_pair_type1()
    n = 60
    r = _analytic(p, positions=n, cycles=1)
    # angle_i and angle_{n-i} = -angle_i + one mesh cycle
    np.testing.assert_allclose(r.torsional[1:], r.torsional[1:][::-1], rtol=1e-9)


@pytest.mark.filterwarnings("ignore:.*Sainsot")
def test_contact_zones_match_the_contact_ratio():
    for p in (thesis.spur_pair_type1(), thesis.sun_planet_pair(), thesis.planet_ring_pair()):
        r = _analytic(p, positions=2001, cycles=1)
        frac = np.mean(r.pairs_in_contact == 2)
        assert frac == pytest.approx(p.contact_ratio - 1.0, abs=1e-3)
        assert (
            r.torsional[r.pairs_in_contact == 2].min() > r.torsional[r.pairs_in_contact == 1].max()
        )


def test_stiffness_scales_with_youngs_modulus_and_face_width():
    base = _analytic(thesis.sun_planet_pair(), positions=20)
    stiff = ox.Material(youngs_modulus=2 * 206e9, poisson_ratio=0.3)
    e2 = _analytic(thesis.sun_planet_pair(material=stiff), positions=20)
    w2 = _analytic(thesis.sun_planet_pair(face_width=34e-3), positions=20)
    np.testing.assert_allclose(e2.torsional, 2 * base.torsional, rtol=1e-12)
    np.testing.assert_allclose(w2.torsional, 2 * base.torsional, rtol=1e-12)


def test_linear_stiffness_per_width_is_scale_invariant():
    def per_width(m):
        g = ox.Gear(21, m, face_width=0.01), ox.Gear(39, m, face_width=0.01)
        return _analytic(ox.GearPair(*g), positions=25, cycles=1).linear

    np.testing.assert_allclose(per_width(2e-3), per_width(10e-3), rtol=1e-6)


def test_cracks_reduce_stiffness_monotonically(sun_planet):
    healthy = _analytic(sun_planet, positions=90, cycles=3)
    prev = healthy.torsional
    for length in (1e-3, 3e-3, 5e-3, 7e-3, 9e-3):
        r = _analytic(sun_planet, positions=90, cycles=3, driver_crack=ox.Crack(length, 60.0))
        assert np.all(r.torsional <= prev * (1 + 1e-12))
        assert r.torsional[0] < prev[0]  # the cracked tooth 0 alone at the pitch point
        prev = r.torsional
    # The healthy teeth alone (cracked tooth out of mesh) are unchanged.
    k0 = list(r.pair_index).index(0)
    out = r.load_sharing[:, k0] == 0
    assert out.any()
    np.testing.assert_array_equal(r.torsional[out], healthy.torsional[out])


@pytest.mark.filterwarnings("ignore:.*Sainsot")
def test_thesis_crack_reductions_are_close_to_the_fe():
    # Thesis Ch. 3 FE: 89.8 % / 80 % of the sun-planet stiffness left for 5 / 9 mm
    # sun cracks, 95.8 % / 91.4 % of the ring-planet one for ring cracks.
    # The cracked tooth is the one of pair k = 1, whose whole engagement lies in the
    # window from the pitch point (tooth 0 is past its approach at angle 0).
    for pair, role, tooth, fe in (
        (thesis.sun_planet_pair(), "driver", 1, (0.898, 0.80)),
        (thesis.planet_ring_pair(), "driven", 1, (0.958, 0.914)),
    ):
        healthy = _analytic(pair, positions=200, cycles=3)
        for length, expected in zip((5e-3, 9e-3), fe, strict=True):
            crack = ox.Crack(length, 60.0, tooth)
            r = _analytic(pair, positions=200, cycles=3, **{f"{role}_crack": crack})
            left = (r.torsional / healthy.torsional).min()
            assert left == pytest.approx(expected, abs=0.04), (role, crack.length, left)


def test_internal_pair_and_foundation_warning():
    with pytest.warns(UserWarning, match="Sainsot"):
        r = _analytic(thesis.planet_ring_pair(), positions=40)
    assert r.meta["warnings"]
    assert np.all(np.isfinite(r.torsional)) and np.all(r.torsional > 0)


def test_tooth_compliance_parts(sun_planet):
    c = tooth_compliance(sun_planet, s=0.0)
    k = 1.0 / (c["hertz"] + sum(sum(c[g].values()) for g in ("driver", "driven")))
    r = _analytic(sun_planet, positions=1)
    assert k == pytest.approx(r.linear[0], rel=1e-12)
    assert c["hertz"] == pytest.approx(4 * (1 - 0.3**2) / (math.pi * 206e9 * 17e-3), rel=1e-12)


# ------------------------------------------------------------------ ISO 6336 and Kiekbusch
def test_iso6336_by_hand():
    # 21/39: q' = 0.04723 + 0.15551/21 + 0.25791/39 = 0.0612483 mm um/N,
    # c' = 0.8 * 0.975 / q' = 12.7350 N/(mm um), c_ga = c' (0.75 * 1.63883 + 0.25) = 18.8367.
    p = thesis.sun_planet_pair()
    assert ox.iso6336.single_stiffness(p) == pytest.approx(12.7350e9, rel=1e-5)
    assert ox.iso6336.mesh_stiffness(p) == pytest.approx(18.8367e9, rel=1e-5)
    # 23/23 aluminium: q' = 0.04723 + 0.41342/23 = 0.0652048; c' = 0.78/q' * 69/206.
    p = thesis.spur_pair_type1()
    assert ox.iso6336.single_stiffness(p) == pytest.approx(0.78 / 0.0652048 * 69 / 206 * 1e9)
    # 100 N m on the 21-tooth sun (r = 105 mm, b = 17 mm) is 56.0 N/mm < 100 N/mm.
    p = thesis.sun_planet_pair()
    low = ox.iso6336.details(p, torque=100.0)
    assert low["load_factor"] == pytest.approx((100 / 0.105 / 17e-3 / 100e3) ** 0.25)


def test_kiekbusch_fit():
    p = thesis.sun_planet_pair()
    k = kiekbusch_stiffness(p, torque=100.0)
    assert k["torsional"] > 0 and len(k["body"]) == 2
    with pytest.raises(ox.InputError, match="internal"):
        kiekbusch_stiffness(thesis.planet_ring_pair())


# ------------------------------------------------------------------ bad input
def test_analytic_method_refuses_fe_options(sun_planet):
    with pytest.raises(ox.InputError, match="accuracy"):
        ox.mesh_stiffness(sun_planet, method="analytic", accuracy="fast")


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"torque": 0.0}, "torque"),
        ({"torque": -5.0}, "torque"),
        ({"torque": float("nan")}, "torque"),
        ({"positions": 0}, "positions"),
        ({"positions": 2.5}, "positions"),
        ({"cycles": 0.0}, "cycles"),
        ({"cycles": float("nan")}, "cycles"),
        ({"method": "magic"}, "method"),
        ({"driver_crack": "5mm"}, "driver_crack"),
    ],
)
def test_bad_input_names_the_parameter(sun_planet, kw, match):
    with pytest.raises(ox.InputError, match=match):
        ox.mesh_stiffness(sun_planet, **({"method": "analytic"} | kw))


def test_crack_past_the_centre_line_is_refused():
    # 9 mm at 60 deg crosses the centre line of the m = 6 mm tooth (limit 6.9 mm).
    with pytest.raises(ox.CrackError, match="centre line"):
        _analytic(thesis.spur_pair_type1(), driver_crack=thesis.CRACK_9MM)
    with pytest.raises(ox.CrackError, match="tooth"):
        _analytic(thesis.spur_pair_type1(), driven_crack=ox.Crack(1e-3, 60.0, tooth=23))


def test_tip_relief_is_outside_the_analytic_method():
    g = ox.Gear(21, 10e-3, tip_relief=(2e-5, 3e-3))
    with pytest.raises(ox.InputError, match="tip relief"):
        _analytic(ox.GearPair(g, ox.Gear(39, 10e-3)))


# ------------------------------------------------------------------ docs/validation.md
def _per_width(pair, **kw):
    r = _analytic(pair, positions=600, cycles=3, **kw)
    return r, r.linear / min(pair.driver.face_width, pair.driven.face_width) / 1e9


@pytest.mark.filterwarnings("ignore:.*Sainsot")
@pytest.mark.parametrize(
    ("name", "single_max", "double_max", "mean", "iso_single", "iso_mesh", "cracks"),
    [
        ("23/23", 4.708, 8.174, 6.687, 4.007, 5.785, {("driver", 1): (0.789, None)}),
        ("21/39", 14.136, 24.746, 20.605, 12.735, 18.837, {("driver", 1): (0.907, 0.760)}),
        ("39/99", 15.619, 28.034, 24.671, 15.229, 23.902, {("driven", 1): (0.968, 0.897)}),
    ],
)
def test_validation_table(name, single_max, double_max, mean, iso_single, iso_mesh, cracks):
    pair = {
        "23/23": thesis.spur_pair_type1,
        "21/39": thesis.sun_planet_pair,
        "39/99": thesis.planet_ring_pair,
    }[name]()
    healthy, k = _per_width(pair)
    assert k[healthy.pairs_in_contact == 1].max() == pytest.approx(single_max, abs=2e-3)
    assert k.max() == pytest.approx(double_max, abs=2e-3)
    assert k.mean() == pytest.approx(mean, abs=2e-3)
    assert ox.iso6336.single_stiffness(pair) / 1e9 == pytest.approx(iso_single, abs=1e-3)
    assert ox.iso6336.mesh_stiffness(pair) / 1e9 == pytest.approx(iso_mesh, abs=1e-3)
    # Cracks on the tooth of pair k = 1, which passes the whole path in the window.
    for (role, tooth), left in cracks.items():
        for length, expected in zip((5e-3, 9e-3), left, strict=True):
            crack = ox.Crack(length, 60.0, tooth)
            if expected is None:
                with pytest.raises(ox.CrackError):
                    _per_width(pair, **{f"{role}_crack": crack})
                continue
            r, _ = _per_width(pair, **{f"{role}_crack": crack})
            assert (r.torsional / healthy.torsional).min() == pytest.approx(expected, abs=1e-3)


def test_kiekbusch_reproduces_the_thesis_fe_at_unit_width():
    # The thesis's 2-D FE (1 mm, 210 GPa, 100 N m): 89 kN m/rad single, 134 double.
    p = thesis.sun_planet_pair(face_width=1e-3, material=ox.Material(210e9, 0.3))
    assert kiekbusch_stiffness(p, 100.0)["torsional"] == pytest.approx(134.4e3, rel=1e-3)
    r = _analytic(p, positions=600, cycles=1)
    assert r.torsional[r.pairs_in_contact == 1].max() == pytest.approx(140.3e3, rel=1e-3)
    assert r.torsional.max() == pytest.approx(245.6e3, rel=1e-3)

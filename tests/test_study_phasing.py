"""Per-planet mesh stiffness against carrier angle: the planets' mesh phases, the
passages of a cracked tooth (thesis §6.2.2, Figs. 6.5-6.12) and the crack window."""

import math
import warnings

import numpy as np
import pytest

import oxgear as ox
from oxgear import thesis
from oxgear.study.phasing import crack_window, mesh_lags, phased_mesh_stiffness

P = 36  # positions per mesh cycle (divisible by 3: the 19/32/83 phases fall on samples)


CRACK = ox.Crack(5e-3, 60.0, 0)


def _curves(ps, case=None, crack=CRACK):
    pairs = {"sun_planet": ps.sun_planet, "planet_ring": ps.planet_ring}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        healthy = {
            m: ox.mesh_stiffness(p, positions=P, cycles=1, method="analytic")
            for m, p in pairs.items()
        }
        if case is None:
            return healthy, None, 1
        mesh, role = {
            "sun": ("sun_planet", "driver"),
            "planet_sun_side": ("sun_planet", "driven"),
            "planet_ring_side": ("planet_ring", "driver"),
            "ring": ("planet_ring", "driven"),
        }[case]
        pair = pairs[mesh]
        j, w = crack_window(pair.contact_roll_limits, pair.mesh_cycle)
        c = ox.Crack(crack.length, crack.angle_deg, j)
        cracked = ox.mesh_stiffness(
            pair, positions=P * w, cycles=w, method="analytic", **{f"{role}_crack": c}
        )
    return healthy, cracked, j


def test_lags_are_the_mesh_phases_of_a_sequentially_phased_set():
    ps = thesis.planetary_set_type2()  # 19/32/83: γ = {0, 1/3, 2/3}
    lag_s, lag_r = mesh_lags(ps)
    np.testing.assert_allclose(lag_s, [0, 19 / 3, 38 / 3])
    np.testing.assert_allclose(np.mod(lag_r - 0.5, 1), [0, 1 / 3, 2 / 3], atol=1e-12)
    healthy, _, _ = _curves(ps)
    t = phased_mesh_stiffness(ps, healthy)
    # Planet 2's sun mesh is planet 1's delayed by 19/3 cycles = 6 1/3 cycles.
    shift = round(P * 19 / 3)
    np.testing.assert_array_equal(t.sun_planet[shift:, 1], t.sun_planet[:-shift, 0])


def test_in_phase_set_gives_identical_planets():
    ps = thesis.planetary_set()
    t = phased_mesh_stiffness(ps, _curves(ps)[0])
    assert t.sun_planet.shape == (99 * P, 3)
    for m in (t.sun_planet, t.planet_ring):
        np.testing.assert_array_equal(m[:, 1], m[:, 0])
        np.testing.assert_array_equal(m[:, 2], m[:, 0])


def test_cracked_curve_equals_healthy_outside_the_cracked_tooth():
    ps = thesis.planetary_set()
    healthy, cracked, j = _curves(ps, "sun")
    pair = ps.sun_planet
    cycle = np.arange(cracked.positions) / P
    lo, hi = (np.array(pair.contact_roll_limits) / pair.mesh_cycle) + j
    outside = (cycle < lo - 1e-9) | (cycle > hi + 1e-9)
    base = np.tile(healthy["sun_planet"].linear, cracked.positions // P)
    np.testing.assert_allclose(cracked.linear[outside], base[outside], rtol=1e-12)
    assert np.all(cracked.linear[~outside] < base[~outside])


@pytest.mark.parametrize(
    ("case", "mesh", "expected_deg"),
    [
        (
            "sun",
            "sun_planet",
            [
                [0.0, 76.36, 152.73, 229.09, 305.45],
                [25.45, 101.82, 178.18, 254.55, 330.91],
                [50.91, 127.27, 203.64, 280.0, 356.36],
            ],
        ),
        ("planet_sun_side", "sun_planet", [[0.0, 141.82, 283.64], [], []]),
        ("planet_ring_side", "planet_ring", [[0.0, 141.82, 283.64], [], []]),
        ("ring", "planet_ring", [[0.0], [240.0], [120.0]]),
    ],
)
def test_crack_passages_follow_the_kinematics(case, mesh, expected_deg):
    ps = thesis.planetary_set()
    healthy, cracked, j = _curves(ps, case)
    t = phased_mesh_stiffness(ps, healthy, case=case, cracked=cracked, window_tooth=j)
    got = t.crack_passages_deg()[mesh]
    for g, e in zip(got, expected_deg, strict=True):
        np.testing.assert_allclose(g, e, atol=0.01)
    other = "planet_ring" if mesh == "sun_planet" else "sun_planet"
    np.testing.assert_array_equal(
        getattr(t, other), phased_mesh_stiffness(ps, healthy).__dict__[other]
    )
    # The lowest stiffness is the pair's cracked minimum, on the cracked planet(s) only.
    k = getattr(t, mesh)
    assert k.min() == pytest.approx(cracked.linear.min(), rel=1e-12)
    cracked_planets = [n for n in range(3) if expected_deg[n]]
    assert set(np.flatnonzero(k.min(axis=0) < healthy[mesh].linear.min())) == set(cracked_planets)


def test_two_revolutions_and_a_later_tooth():
    ps = thesis.planetary_set()
    healthy, cracked, j = _curves(ps, "sun")
    t = phased_mesh_stiffness(
        ps, healthy, case="sun", cracked=cracked, window_tooth=j, tooth=3, revolutions=2
    )
    first = t.crack_passages_deg()["sun_planet"][0]
    assert first[0] == pytest.approx(360 * 3 / 99)
    assert len(first) == math.ceil((2 * 99 - 3) / 21)
    assert t.carrier_angle[-1] < 4 * math.pi

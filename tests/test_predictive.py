"""The predictive model and crack sensitivity (thesis §3.4-3.5) against the thesis's
printed numbers, and its invariants."""

import math

import numpy as np
import pytest

import oxgear as ox
from oxgear import predictive as pr
from oxgear import thesis

R = pr.Ratios(21, 39, 99)
KSP = (89e3, 134e3)  # single, double zone, N·m/rad at the sun hub (thesis §3.5)
KRP = (370e3, 560e3)  # at the planet hub
KC = 2.16e6  # carrier arm, N·m/rad


def test_carrier_arm_is_the_thesis_cantilever():
    # 3EI/l with the thesis's 60 mm square, 300 mm arm: 2.16e6 N·m/rad at E = 200 GPa.
    assert pr.carrier_arm_stiffness(200e9) == pytest.approx(2.16e6, rel=1e-12)
    assert pr.carrier_arm_stiffness(210e9) == pytest.approx(2.268e6, rel=1e-12)


def test_sun_planet_crack_sensitivity_matches_the_thesis():
    # Thesis Fig. 3.46: zeta_sp = 24.64 % (single) and 23.34 % (double) at C = 0.1.
    z = pr.square_wave_sensitivity(KSP, KRP, KC, R, crack_coefficient=0.1)
    assert 100 * z["single"] == pytest.approx(24.64, abs=0.005)
    assert 100 * z["double"] == pytest.approx(23.34, abs=0.005)
    # Overall healthy stiffness (not printed; follows from the same model).
    assert z["overall_single"] / 1e3 == pytest.approx(84.09, abs=0.01)
    assert z["overall_double"] / 1e3 == pytest.approx(104.39, abs=0.01)


def test_ring_planet_cracks_are_less_detectable():
    z = pr.square_wave_sensitivity(
        KSP, KRP, KC, R, crack_coefficient=0.1, cracked_mesh="ring_planet"
    )
    assert 100 * z["single"] == pytest.approx(23.39, abs=0.005)
    assert 100 * z["double"] == pytest.approx(21.95, abs=0.005)
    s = pr.square_wave_sensitivity(KSP, KRP, KC, R, crack_coefficient=0.1)
    assert s["single"] > z["single"] and s["double"] > z["double"]


def test_carrier_view_equals_sun_view():
    # Fig. 3.47: "identical" from the carrier hub.
    for mesh in pr.MESHES:
        a = pr.square_wave_sensitivity(KSP, KRP, KC, R, cracked_mesh=mesh, view="sun")
        b = pr.square_wave_sensitivity(KSP, KRP, KC, R, cracked_mesh=mesh, view="carrier")
        assert a["single"] == pytest.approx(b["single"], rel=1e-12)
        assert b["overall_single"] == pytest.approx(R.u_sc**2 * a["overall_single"], rel=1e-12)


def test_stiffer_carrier_makes_cracks_more_detectable():
    # Fig. 3.48: about 2 % at 2.16e4 N·m/rad, 24.6 % at 2.16e6, little gain beyond.
    zs = [
        100 * pr.square_wave_sensitivity(KSP, KRP, kc, R)["single"]
        for kc in (2.16e4, 2.16e5, 2.16e6, 2.16e7, 2.16e8, 2.16e9)
    ]
    np.testing.assert_allclose(zs, [2.06, 12.35, 24.64, 27.36, 27.67, 27.70], atol=0.01)
    assert np.all(np.diff(zs) > 0)


def test_sensitivity_is_monotone_in_the_crack_coefficient():
    out = pr.crack_sensitivity(
        np.linspace(0.1, 1.0, 10), k_sun_planet=KSP, k_ring_planet=KRP, k_carrier=KC, ratios=R
    )
    assert out["single"][-1] == pytest.approx(0.0, abs=1e-15)
    assert np.all(np.diff(out["single"]) < 0) and np.all(np.diff(out["double"]) < 0)


def test_overall_stiffness_of_phased_curves():
    # Square-wave curves over a mesh cycle: with all meshes in phase (21/39/99) the
    # overall curve is N x one branch; for 19/32/83 it is the phase-shifted sum.
    def square(ps, z, single, double, cycle_double):
        period = 2 * math.pi / z
        a = np.linspace(0.0, period, 400, endpoint=False)
        k = np.where(np.mod(a / period, 1.0) < cycle_double, double, single)
        return a, k

    ps = thesis.planetary_set()
    sp = square(ps, 21, *KSP, 0.64)
    rp = square(ps, 39, *KRP, 0.76)
    theta, k = pr.overall_stiffness(ps, sp, rp, KC)
    one = pr.branch_stiffness(
        np.interp(np.mod(theta * 99 / 21, 2 * math.pi / 21), *sp),
        np.interp(np.mod(theta * 99 / 39, 2 * math.pi / 39), *rp),
        KC,
        R,
    )
    np.testing.assert_allclose(k, 3 * one, rtol=1e-12)
    # 19/32/83: the branches are phased by gamma_s = {0, 1/3, 2/3} and gamma_rs = 1/2
    # (eq. 3.36), written out here independently of PlanetarySet.mesh_phases.
    ps2 = thesis.planetary_set_type2()
    r2 = pr.Ratios(19, 32, 83)
    sp2 = square(ps2, 19, *KSP, 0.64)
    rp2 = square(ps2, 32, *KRP, 0.76)
    theta, k2 = pr.overall_stiffness(ps2, sp2, rp2, KC)
    cycles = theta / r2.mesh_angle
    expected = sum(
        pr.branch_stiffness(
            np.interp((cycles - g) * 2 * math.pi / 19, *sp2, period=2 * math.pi / 19),
            np.interp((cycles - g - 0.5) * 2 * math.pi / 32, *rp2, period=2 * math.pi / 32),
            KC,
            r2,
        )
        for g in (0.0, 1 / 3, 2 / 3)
    )
    np.testing.assert_allclose(k2, expected, rtol=1e-12)
    # Phasing smooths the sum: less ripple than three in-phase branches.
    in_phase = 3 * pr.branch_stiffness(np.array(KSP), np.array(KRP), KC, r2)
    assert np.ptp(k2) < np.ptp(in_phase)


def test_overall_from_analytic_curves_and_multiplier_shift():
    ps = thesis.planetary_set()
    sp = ox.mesh_stiffness(ps.sun_planet, positions=60, cycles=1, method="analytic")
    rp = ox.mesh_stiffness(ps.planet_ring, positions=60, cycles=1, method="analytic")
    theta, ks = pr.overall_stiffness(ps, sp, rp, KC)
    _, kc = pr.overall_stiffness(
        ps, sp, rp, KC, carrier_angle=theta + 0.5 * R.mesh_angle, view="carrier"
    )
    np.testing.assert_allclose(kc, R.u_sc**2 * ks, rtol=1e-12)
    _, cracked = pr.overall_stiffness(ps, sp, rp, KC, crack_coefficient=0.5)
    assert np.all(cracked < ks)


def test_bad_input():
    with pytest.raises(ox.InputError, match="crack_coefficient"):
        pr.square_wave_sensitivity(KSP, KRP, KC, R, crack_coefficient=0.0)
    with pytest.raises(ox.InputError, match="k_carrier"):
        pr.branch_stiffness(1e5, 1e5, -1.0, R)
    with pytest.raises(ox.InputError, match="k_ring_planet"):
        pr.branch_stiffness(1e5, np.array([1e5, 0.0]), 1e6, R)
    ps = thesis.planetary_set()
    short = (np.linspace(0, 0.1, 10), np.full(10, 1e5))
    with pytest.raises(ox.InputError, match="mesh cycle"):
        pr.overall_stiffness(ps, short, short, KC)
    with pytest.raises(ox.InputError, match="view"):
        pr.branch_stiffness(1e5, 1e5, 1e6, R, view="ring")

"""The whole planetary set in FE (thesis Chapters 3 and 5): invariants against things
that cannot be tuned (equal load sharing for equal phases, N branches in parallel,
the isolated sub-systems against the pair FE, the predictive model, phasing) and the
bad-input errors. Unit (1 mm) face width and the "fast" accuracy keep it quick."""

import math

import numpy as np
import pytest

import oxgear as ox
from oxgear import predictive as pr
from oxgear import thesis


@pytest.fixture(scope="module")
def ps():
    return thesis.planetary_set(face_width=1e-3)


def run(ps, **kw):
    kw = {"positions": 2, "cycles": 1, "accuracy": "fast"} | kw
    return ox.planetary_stiffness(ps, **kw)


def test_equal_phases_share_equally_and_branches_add(ps):
    overall = run(ps, torque=300.0, carrier="rigid")
    branch = run(ps, torque=100.0, subsystem="branch", carrier="rigid")
    # 21/39/99: all mesh phases are zero, the three branches are identical and each
    # carries a third of the torque; the sun's rotation is shared.
    np.testing.assert_allclose(overall.load_sharing, 1 / 3, rtol=1e-9)
    np.testing.assert_allclose(overall.torsional, 3 * branch.torsional, rtol=1e-9)
    # Planets turn by the same angle on their pins (clockwise: the sun drives ccw).
    pr_ = overall.planet_rotation
    assert np.all(pr_ < 0)
    np.testing.assert_allclose(pr_, np.repeat(pr_[:, :1], 3, axis=1), rtol=1e-9)


def test_isolated_sun_planet_is_the_pair_fe(ps):
    sub = run(ps, torque=100.0, subsystem="sun_planet")
    pair = ox.mesh_stiffness(ps.sun_planet, torque=100.0, positions=2, cycles=1, accuracy="fast")
    # Same positions (planet 1 has phase 0): the pair model of the set covers more
    # teeth (its neighbours carry unit loads), the stiffness is the same.
    np.testing.assert_allclose(sub.mesh_angle[:, 0], pair.angle, atol=1e-12)
    np.testing.assert_allclose(sub.torsional, pair.torsional, rtol=2e-4)


def test_fe_set_agrees_with_the_predictive_model(ps):
    # Thesis Table 3.2: the predictive model (eqs. 3.39-3.40) from the FE sub-system
    # curves within 4 % of the FE of the whole set (reducer, flexible arms).
    kw = {"positions": 4, "cycles": 1}
    sp = run(ps, torque=100.0, subsystem="sun_planet", **kw)
    rp = run(ps, torque=100.0 * 39 / 21, subsystem="ring_planet", **kw)
    overall = run(ps, torque=300.0, **kw)
    kc = overall.meta["carrier"]["arm_stiffness"]
    _, pred = pr.overall_stiffness(
        ps,
        (sp.mesh_angle[:, 0], sp.torsional),
        (rp.mesh_angle[:, 0], rp.torsional),
        kc,
        carrier_angle=overall.angle,
    )
    err = np.abs(pred / overall.torsional - 1)
    print("FE", overall.torsional, "predictive", pred, "error", err)
    assert err.max() < 0.04


def test_carrier_input_sees_u_sc_squared(ps):
    s = run(ps, torque=100.0, subsystem="branch")
    u = 1 + 99 / 21
    c = run(ps, torque=100.0 * u, subsystem="branch", input="carrier")
    # Same loaded flanks, same deformation: K_c = u_sc^2 K_s (eq. 3.38) up to the
    # normals off the line of action across the Hertz patches (see the Rust test).
    np.testing.assert_allclose(c.torsional, u**2 * s.torsional, rtol=5e-3)


def test_result_round_trip_and_plot(ps, tmp_path):
    r = run(ps, torque=300.0, positions=1)
    path = r.save(tmp_path / "set.nc")
    back = ox.PlanetaryStiffness.load(path)
    assert back == r
    ds = r.to_xarray()
    assert ds["torsional"].attrs["units"] == "N*m/rad"
    assert list(r.meshes) == [f"{k}-planet {p}" for k in ("sun", "ring") for p in (1, 2, 3)]
    import matplotlib

    matplotlib.use("Agg")
    for q in ("torsional", "load_sharing", "mesh_force"):
        assert r.plot(quantity=q) is not None


def test_bad_input_is_refused_clearly(ps):
    with pytest.raises(ValueError, match="torque"):
        run(ps, torque=-1.0)
    with pytest.raises(ox.InputError, match="arm_stiffness"):
        run(ps, carrier={"arm_stiffness": 0.0})
    with pytest.raises(ox.InputError, match="planet_bearing"):
        run(ps, carrier={"planet_bearing": -5.0})
    with pytest.raises(ox.InputError, match="stiffness"):
        run(ps, ring_support={"pins": 11, "stiffness": 0.0})
    with pytest.raises(ox.InputError, match="subsystem"):
        run(ps, subsystem="everything")
    with pytest.raises(ox.InputError, match="input"):
        run(ps, subsystem="sun_planet", input="carrier")
    with pytest.raises(ox.InputError, match="planet 4"):
        run(ps, subsystem="branch", planets=[4])
    # Pins that do not fit in the rim.
    with pytest.raises(ox.MeshError):
        run(ps, ring_support={"pins": 11, "radius": 0.2})
    # Planets that collide; an assembly condition that fails.
    with pytest.raises(ox.AssemblyError, match="collide"):
        thesis.planetary_set(n_planets=5, face_width=1e-3)
    with pytest.raises(ox.AssemblyError, match="integer"):
        thesis.planetary_set(n_planets=7, face_width=1e-3)
    with pytest.raises(ox.CrackError):
        run(ps, cracks={"sun": ox.Crack(length=5e-3, angle_deg=60.0, tooth=5)})


@pytest.mark.slow
def test_sequential_phasing_overall_is_the_phase_shifted_sum_of_branches():
    # 19/32/83 (type 2): gamma_s = gamma_r = (0, 1/3, 2/3). With the carrier held the
    # branches act in parallel on the sun: K(theta) = sum_n K_1(theta - gamma_n theta_m)
    # (thesis eq. 3.40) up to the load dependence of contact stiffness (each branch
    # carries its own share, not T/3).
    ps2 = thesis.planetary_set_type2(face_width=1e-3)
    ph = ps2.mesh_phases()
    np.testing.assert_allclose(ph.sun, ph.ring, atol=1e-12)
    n = 6
    overall = ox.planetary_stiffness(
        ps2, torque=300.0, positions=n, cycles=1, accuracy="fast", carrier="rigid"
    )
    branch = ox.planetary_stiffness(
        ps2,
        torque=100.0,
        positions=n,
        cycles=1,
        accuracy="fast",
        subsystem="branch",
        carrier="rigid",
    )
    k1 = branch.torsional
    shifted = sum(np.roll(k1, round(g * n)) for g in ph.sun)
    err = np.abs(overall.torsional / shifted - 1)
    print("overall", overall.torsional, "sum of shifted branches", shifted, err)
    assert err.max() < 0.01
    # Unequal phases: the planets do not share equally at every position.
    assert np.ptp(overall.load_sharing) > 0.01
    assert math.isclose(float(np.mean(overall.load_sharing)), 1 / 3, rel_tol=1e-12)


@pytest.mark.slow
def test_ring_root_stress_follows_the_planet_and_the_crack_raises_it():
    from oxgear.planetary_stiffness import ring_stresses

    ps = ox.PlanetarySet(
        thesis.sun(face_width=1e-3),
        thesis.planet(face_width=1e-3),
        thesis.ring(rim_outer_radius=0.533, face_width=1e-3),
        3,
    )
    kw = {
        "torque": 100.0,
        "positions": 9,
        "cycles": 9,
        "ring_support": {"pins": 11},
        "subsystem": "branch",
        # "fast" fails on this thin rim (a matching point leaves the stored band of the
        # level-3 ring: a limitation of the pair contact model at that level).
        "accuracy": "default",
    }
    healthy = ring_stresses(ps, **kw)
    # A tooth's root is most stressed while it is in mesh: tooth n meets the planet
    # n mesh cycles after tooth 0 (one position per cycle; a passage lasts 1.76 cycles).
    # Teeth next to the pins (0, 1, 9) also see the rim bending over the pins.
    for n in range(2, 9):
        assert abs(int(np.argmax(healthy.root[:, n])) - n) <= 1, n
    cracked = ring_stresses(
        ps, cracks={"ring": ox.Crack(length=5e-3, angle_deg=60.0, tooth=4)}, **kw
    )
    assert cracked.root[:, 4].max() > healthy.root[:, 4].max()
    # Far from the crack the stresses hardly change.
    np.testing.assert_allclose(cracked.root[:, 8], healthy.root[:, 8], rtol=0.05)
    with pytest.raises(ox.InputError, match="teeth"):
        ring_stresses(ps, teeth=[120], **kw)
    with pytest.raises(ox.InputError, match="ring"):
        ring_stresses(ps, torque=100.0, subsystem="sun_planet")


@pytest.mark.slow
def test_ring_supports_order_as_the_physics_says():
    # Thesis Chapter 5 directions (ring-planet sub-system, one position mid-bay of 11
    # pins): the thin rim is stiffer than the thick one under a fixed rim (by ~1.1);
    # stiffer pins give a stiffer mesh, approaching the rigid pins from below.
    def k(rim, support=None):
        ps = ox.PlanetarySet(
            thesis.sun(face_width=1e-3),
            thesis.planet(face_width=1e-3),
            thesis.ring(rim_outer_radius=rim, face_width=1e-3),
            3,
        )
        r = ox.planetary_stiffness(
            ps,
            torque=100.0 * 39 / 21,
            positions=1,
            cycles=1,
            subsystem="ring_planet",
            ring_support=support,
            accuracy="fast",
        )
        return float(r.torsional[0])

    ratio = k(0.533) / k(0.609)
    assert 1.05 < ratio < 1.15, ratio
    pins = [k(0.609, {"pins": 11, "stiffness": s}) for s in (1e7, 1e8, 1e9)]
    rigid = k(0.609, {"pins": 11})
    assert pins[0] < pins[1] < pins[2] < rigid

"""FE contact mesh stiffness through the Python API (``method="fe"``): the result
object, physics that could fail, supports, tables and bad input. The thesis
comparisons are in test_fe_thesis.py."""

import numpy as np
import pytest

import oxgear as ox
from oxgear import thesis
from oxgear.dynamics import StiffnessTable, mesh_stiffness_table
from oxgear.stiffness import fe_model


@pytest.fixture(scope="module")
def sp_curve():
    p = thesis.sun_planet_pair()
    return p, ox.mesh_stiffness(p, torque=100.0, positions=12, cycles=1, accuracy="fast")


def test_result_is_consistent(sp_curve):
    p, r = sp_curve
    assert r.method == "fe" and r.positions == 12 and r.meta["level"] == 3
    np.testing.assert_allclose(r.load_sharing.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(r.linear, r.torsional / p.driver.base_radius**2, rtol=1e-12)
    np.testing.assert_allclose(r.transmission_error, r.torque / r.torsional, rtol=1e-12)
    assert set(np.unique(r.pairs_in_contact)) == {1, 2}
    # Double contact is stiffer than single contact everywhere.
    assert (
        r.torsional[r.pairs_in_contact == 2].min()
        > 1.3 * r.torsional[r.pairs_in_contact == 1].max()
    )
    # The contact forces balance the torque about the driver centre.
    f = np.nansum(r.contact_force, axis=1)
    assert np.all(f > 0.99 * r.torque / p.driver.base_radius)
    # Involute contacts lie on the line of action (tip-corner contacts leave it): the
    # material points that meet (reported on the undeformed driver) are off the rigid
    # line only by the tangential surface displacements, less than the elastic approach.
    d = np.asarray(p._core.line_of_action_direction)
    pp = np.array([0.0, p._core.operating_pitch_radius[0]])
    on = (r.load_sharing > 0) & (r.corner_contact == 0)
    off = np.abs(
        (r.contact_point[..., 0] - pp[0]) * d[1] - (r.contact_point[..., 1] - pp[1]) * d[0]
    )
    approach = np.broadcast_to((r.transmission_error * p.driver.base_radius)[:, None], off.shape)
    assert np.all(off[on] < approach[on])
    # Hertz: the patch of a single pair at the pitch point, b = sqrt(4 P R / (pi E*)).
    e_star = 206e9 / 2.0  # plane stress, two equal bodies
    r1, r2 = (g.base_radius * np.tan(p.operating_pressure_angle) for g in (p.driver, p.driven))
    rr = r1 * r2 / (r1 + r2)
    load = r.torque / p.driver.base_radius / p.driver.face_width
    b = np.sqrt(4 * load * rr / (np.pi * e_star))
    assert r.contact_width[0, list(r.pair_index).index(0)] == pytest.approx(2 * b, rel=0.1)
    assert r.max_pressure[0].max() == pytest.approx(2 * load / (np.pi * b), rel=0.05)


def test_save_load_xarray_and_plots(sp_curve, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    _, r = sp_curve
    path = r.save(tmp_path / "fe.npz")
    back = ox.MeshStiffness.load(path)
    assert back == r and back.corner_contact is not None
    ds = r.to_xarray()
    assert ds["max_pressure"].attrs["units"] == "Pa"
    for q in ("torsional", "linear", "load_sharing", "transmission_error"):
        assert r.plot(quantity=q) is not None


def test_progress_is_reported():
    calls = []
    p = thesis.sun_planet_pair()
    ox.mesh_stiffness(
        p, positions=4, cycles=1, accuracy="fast", progress=lambda d, t: calls.append((d, t))
    )
    assert sorted(calls)[-1] == (4, 4) and len(calls) == 4


def test_stiffness_rises_with_torque():
    # Hertzian contact and extended contact under load (unit face width, thesis style).
    p = thesis.sun_planet_pair(face_width=1e-3)
    lo = ox.mesh_stiffness(p, torque=5.0, positions=6, cycles=1, accuracy="fast")
    hi = ox.mesh_stiffness(p, torque=200.0, positions=6, cycles=1, accuracy="fast")
    assert np.all(hi.torsional > lo.torsional)
    assert hi.meta["linear_in_torque"] is False


@pytest.mark.slow
def test_ring_supports():
    p = thesis.planet_ring_pair()
    a = dict(torque=185.7, positions=2, cycles=0.5, accuracy="fast")
    rim = ox.mesh_stiffness(p, **a)
    assert rim.meta["support"] == "rim"
    pins = ox.mesh_stiffness(p, support={"pins": 11, "radius": 5e-3}, **a)
    soft = ox.mesh_stiffness(p, support={"pins": 11, "radius": 5e-3, "stiffness": 1e7}, **a)
    # Held pins leave the rim free to bend between them: softer than a fixed rim; pins on
    # soft springs much softer still.
    assert np.all(pins.torsional < rim.torsional)
    assert np.all(soft.torsional < 0.5 * pins.torsional)
    with pytest.raises(ox.InputError, match="pins"):
        ox.mesh_stiffness(thesis.sun_planet_pair(), support={"pins": 3}, **a)


def test_crack_lowers_the_stiffness_while_the_tooth_meshes():
    p = thesis.sun_planet_pair()
    a = dict(torque=100.0, positions=18, cycles=3, accuracy="fast")
    healthy = ox.mesh_stiffness(p, **a)
    cracked = ox.mesh_stiffness(p, driver_crack=ox.Crack(5e-3, 60.0, tooth=1), **a)
    ratio = cracked.torsional / healthy.torsional
    assert ratio.min() < 0.95
    assert np.all(ratio < 1.0 + 1e-9)
    # The crack is on the loaded flank's fillet (tension side): its faces open while
    # the cracked tooth carries load.
    k = list(cracked.driver_tooth).index(1)
    loaded = cracked.load_sharing[:, k] > 0
    assert loaded.sum() >= 4
    assert np.all(np.asarray(cracked.cracks["driver"]["face_opening"])[loaded] > 0)
    # While the cracked tooth is far from the mesh (the third cycle), only the
    # body around it is softer: a small effect.
    assert ratio[-3:].min() > 0.99


def test_fe_table_over_centre_distance(tmp_path):
    p = thesis.spur_pair_type1()
    t = mesh_stiffness_table(
        p, offsets=[0.0, 0.75e-3, 1.5e-3], method="fe", positions_per_cycle=8, accuracy="fast"
    )
    assert t.torsional.shape == (3, 8)
    # Wider centre distance: shorter path of contact, softer mesh on average.
    assert np.all(np.diff(t.torsional.mean(axis=1)) < 0)
    back = StiffnessTable.load(t.save(tmp_path / "table.npz"))
    assert back == t and back.meta["fe"]["level"] == 3
    # The reloaded table drives the spur dynamics (thesis Model II: K(theta, d(t))).
    np.testing.assert_allclose(back.evaluate(back.angle, 0.75e-3), t.torsional[1], rtol=1e-12)
    out = ox.dynamics.SpurPair(p, mesh_stiffness=back).simulate(duration=0.005, dt=1e-5)
    assert np.all(np.isfinite(out.center_distance)) and out.iterations.max() >= 1


def test_model_reuse_for_centre_distances():
    p = thesis.spur_pair_type1()
    angles = np.linspace(0.0, p.mesh_cycle, 4, endpoint=False)
    m = fe_model(p, angles, accuracy="fast")
    a = m.sweep(p._core, 100.0, angles)
    wide = ox.GearPair(p.driver, p.driven, center_distance=p.center_distance + 0.5e-3)
    b = m.sweep(wide._core, 100.0, angles)
    # The placement at any centre distance puts the driving flanks in contact (the
    # backlash opened by the offset, 2 dd tan(alpha') in all, goes to the back flanks):
    # nothing is left for the closing rotation, and the stiffness is T over the elastic
    # rotation only, as in the thesis (backlash closed by rotating the pinion first).
    assert np.all(np.abs(a["closing_rotation"]) < 1e-12)
    assert np.all(np.abs(b["closing_rotation"]) < 1e-12)
    assert np.all(b["torsional"] < a["torsional"] * 1.001)


@pytest.mark.parametrize(
    ("kw", "error", "match"),
    [
        ({"torque": 0.0}, ox.InputError, "torque"),
        ({"torque": -1.0}, ox.InputError, "torque"),
        ({"positions": 0}, ox.InputError, "positions"),
        ({"accuracy": "best"}, ox.InputError, "accuracy"),
        ({"level": 9}, ox.InputError, "level"),
        ({"support": "pins"}, ox.InputError, "support"),
        ({"driver_crack": ox.Crack(5e-3, 60.0, tooth=9)}, ox.CrackError, "never meshes"),
    ],
)
def test_bad_input(kw, error, match):
    args = dict(torque=100.0, positions=4, cycles=1, accuracy="fast") | kw
    with pytest.raises(error, match=match):
        ox.mesh_stiffness(thesis.sun_planet_pair(), **args)


def test_pairs_that_do_not_mesh_are_refused():
    s, pl = thesis.sun(), thesis.planet()
    with pytest.raises(ox.InterferenceError):
        ox.GearPair(s, pl, center_distance=0.295)
    with pytest.raises(ox.ContactRatioError):
        ox.GearPair(s, pl, center_distance=0.312)
    other = ox.Gear(teeth=39, module=8e-3)
    with pytest.raises(ox.GeometryError, match="module"):
        ox.GearPair(s, other)

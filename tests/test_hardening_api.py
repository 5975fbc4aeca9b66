"""Public-API defects found by tests/fuzz_api.py (raw exceptions, non-finite results,
errors that did not name the parameter the caller got wrong): each is now an oxgear
error whose message names that parameter, or a finite value."""

import json
import math

import numpy as np
import pytest

import oxgear as ox
from oxgear import diagnostics as dx
from oxgear import fe, predictive
from oxgear.errors import AssemblyError, InputError, MeshError, UndercutError


@pytest.fixture(scope="module")
def sun_planet():
    return ox.thesis.sun_planet_pair()


@pytest.fixture(scope="module")
def pset():
    return ox.thesis.planetary_set()


@pytest.fixture(scope="module")
def curve(sun_planet):
    return ox.mesh_stiffness(sun_planet, positions=8, cycles=1, method="analytic")


def _rewrite_header(src, dst, edit):
    with np.load(src, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    header = json.loads(str(arrays["__header__"]))
    edit(header["fields"])
    arrays["__header__"] = np.array(json.dumps(header))
    np.savez(dst, **arrays)


# -- results.Result.load --------------------------------------------------------------
@pytest.mark.parametrize("path", [None, math.nan, -1, 2**63, True, {}, ["a"], np.array([])])
def test_load_refuses_a_path_that_is_not_a_path(path):
    with pytest.raises(InputError, match="path"):
        ox.MeshStiffness.load(path)


def test_load_refuses_a_nan_header_field(curve, tmp_path):
    src = curve.save(tmp_path / "ok.npz")
    bad = tmp_path / "bad.npz"
    _rewrite_header(src, bad, lambda f: f.__setitem__("torque", math.nan))
    with pytest.raises(InputError, match=r"path.*'torque'.*non-finite"):
        ox.MeshStiffness.load(bad)
    assert ox.MeshStiffness.load(src) == curve


def test_load_refuses_a_nan_string_field(tmp_path):
    tf = dx.stft(np.sin(np.arange(256.0)), 256.0, nperseg=32)
    src = tf.save(tmp_path / "tf.npz")
    bad = tmp_path / "bad.npz"
    _rewrite_header(src, bad, lambda f: f.__setitem__("domain", math.nan))
    with pytest.raises(InputError, match="'domain'"):
        dx.TimeFrequency.load(bad)


# -- geometry ---------------------------------------------------------------------------
@pytest.mark.parametrize("module", [1e300, 10.0**30, 1e-7])
@pytest.mark.parametrize("internal", [False, True])
def test_gear_module_out_of_range_names_module(module, internal):
    with pytest.raises(InputError, match=r"^module = .*must be"):
        ox.Gear(100, module, internal=internal)


def test_undercut_names_the_cutter_tip_radius():
    with pytest.raises(UndercutError, match="cutter_tip_radius_coef = 0"):
        ox.Gear(21, 2e-3, cutter_tip_radius_coef=0.0)


@pytest.mark.parametrize("radius", [1e300, 1e-3])
def test_tooth_thickness_outside_the_flank_is_refused(sun_planet, radius):
    g = sun_planet.driver
    with pytest.raises(InputError, match=r"radius = .*must lie on the involute flank"):
        g.tooth_thickness_at(radius)
    assert math.isfinite(g.tooth_thickness_at(g.pitch_radius))


@pytest.mark.parametrize("cd", [1e300, 1e-3])
def test_backlash_at_outside_the_range_is_refused(sun_planet, cd):
    with pytest.raises(InputError, match=r"center_distance = .*must be in"):
        sun_planet.backlash_at(cd)
    assert math.isfinite(sun_planet.backlash_at(sun_planet.center_distance * 1.001))


@pytest.mark.parametrize("bad", [1, None, np.array(["sun"]), True])
@pytest.mark.parametrize("which", ["input", "output"])
def test_speed_ratio_refuses_non_strings(pset, bad, which):
    with pytest.raises(InputError, match=which):
        pset.speed_ratio(**{which: bad})


@pytest.mark.parametrize("scale", [1e300, 5e-324])
def test_planet_angles_that_cannot_be_assembled_name_the_angles(pset, scale):
    angles = pset.planet_angles_deg * scale
    with pytest.raises(InputError, match="planet_angles_deg"):
        ox.PlanetarySet(pset.sun, pset.planet, pset.ring, pset.n_planets, [1.0])
    with pytest.raises(AssemblyError, match="planet_angles_deg"):
        ox.PlanetarySet(pset.sun, pset.planet, pset.ring, pset.n_planets, angles)


# -- fe -----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def gear_mesh(sun_planet):
    return fe.GearMesh(sun_planet.driver, level=1)


@pytest.mark.parametrize("detail", [3, 2.5, True])
def test_gear_mesh_detail_must_be_iterable(sun_planet, detail):
    with pytest.raises(InputError, match="detail"):
        fe.GearMesh(sun_planet.driver, level=1, detail=detail)


@pytest.mark.parametrize("qp", [np.array([True, False]), "yes", 1])
def test_gear_mesh_quarter_point_must_be_a_bool(sun_planet, qp):
    with pytest.raises(InputError, match="quarter_point"):
        fe.GearMesh(sun_planet.driver, level=1, quarter_point=qp)


def test_pin_holes_that_do_not_fit_name_the_pin_parameters():
    ring = ox.thesis.planet_ring_pair().driven
    with pytest.raises(MeshError, match="pin_radius"):
        fe.GearMesh(ring, level=1, pins=3, pin_radius=1e30)
    with pytest.raises(MeshError, match="pin_circle_radius"):
        fe.GearMesh(ring, level=1, pins=3, pin_circle_radius=1e30)


def _forces(mesh):
    nodes, normals = mesh.flank(0, "left")
    n = nodes[len(nodes) // 2]
    return np.array([[n, *(-1000.0 * normals[len(nodes) // 2])]])


@pytest.mark.parametrize("scale", [-1.0, 1e300, 5e-324])
def test_solve_force_rows_with_a_bad_node_name_forces(gear_mesh, scale):
    f = _forces(gear_mesh)
    with pytest.raises(InputError, match=r"forces\[0, 0\]"):
        gear_mesh.solve(f * scale)


def test_solve_refuses_bad_material_plane_strain_and_thickness(gear_mesh):
    f = _forces(gear_mesh)
    with pytest.raises(InputError, match="material"):
        gear_mesh.solve(f, material="steel")
    with pytest.raises(InputError, match="plane_strain"):
        gear_mesh.solve(f, plane_strain=np.array([True, True]))
    with pytest.raises(InputError, match="thickness"):
        gear_mesh.solve(f, thickness=1e300)


# -- predictive ----------------------------------------------------------------------------
def test_carrier_arm_stiffness_side_out_of_range():
    with pytest.raises(InputError, match="side"):
        predictive.carrier_arm_stiffness(side=1e300)


@pytest.fixture(scope="module")
def ratios(pset):
    return predictive.Ratios.of(pset)


def test_branch_stiffness_refuses_bad_ratios_and_empty_arrays(ratios):
    with pytest.raises(InputError, match="ratios"):
        predictive.branch_stiffness(1e8, 1e8, 2e6, ratios=(1, 2, 3))
    with pytest.raises(InputError, match="k_sun_planet"):
        predictive.branch_stiffness(np.array([]), 1e8, 2e6, ratios)
    with pytest.raises(InputError, match="k_ring_planet"):
        predictive.branch_stiffness(np.ones(3), np.ones(2), 2e6, ratios)


_SW = dict(k_sun_planet=(4e8, 6e8), k_ring_planet=(5e8, 7e8), k_carrier=2e6)


@pytest.mark.parametrize("bad", [1e8, None, np.array([]), np.ones((2, 2)), np.ones(3)])
@pytest.mark.parametrize("slot", ["k_sun_planet", "k_ring_planet"])
def test_square_wave_stiffness_must_be_a_pair(ratios, slot, bad):
    with pytest.raises(InputError, match=slot):
        predictive.crack_sensitivity([0.5, 1.0], **{**_SW, slot: bad}, ratios=ratios)


@pytest.mark.parametrize("slot", ["k_sun_planet", "k_ring_planet"])
def test_subnormal_stiffness_is_refused_not_nan(ratios, slot):
    kw = {**_SW, slot: np.array(_SW[slot]) * 5e-324}
    with pytest.raises(InputError, match=slot):
        predictive.crack_sensitivity([0.5], **kw, ratios=ratios)
    out = predictive.crack_sensitivity([0.5, 1.0], **_SW, ratios=ratios)
    assert np.all(np.isfinite(out["single"])) and np.all(np.isfinite(out["double"]))


@pytest.mark.parametrize("cs", [[0.0], [1.5], [-0.1, 0.5]])
def test_crack_coefficients_outside_range_name_coefficients(ratios, cs):
    with pytest.raises(InputError, match=r"^coefficients"):
        predictive.crack_sensitivity(cs, **_SW, ratios=ratios)


# -- diagnostics ------------------------------------------------------------------------------
def _ta(n=256, mesh=23):
    th = 2 * np.pi * np.arange(n) / n
    rng = np.random.default_rng(0)
    return np.sin(mesh * th) + 0.3 * np.sin(22 * th) + 0.01 * rng.standard_normal(n)


def test_gear_condition_metrics_names_mesh_order_above_nyquist():
    with pytest.raises(InputError, match=r"^mesh_order"):
        dx.gear_condition_metrics(_ta(), mesh_order=10**30)


def test_sideband_level_factor_refuses_a_bool_mesh_order():
    with pytest.raises(InputError, match=r"^mesh_order"):
        dx.sideband_level_factor(_ta(), mesh_order=True)


def test_statistics_table_names_the_bad_signal():
    with pytest.raises(InputError, match=r"signals\['fuzz'\]"):
        dx.statistics_table({"ok": _ta(), "fuzz": 1})


@pytest.mark.parametrize("scale", [-1.0, 5e-324])
def test_tacho_threshold_outside_range_names_tacho(scale):
    fs = 1000.0
    t = np.arange(2000) / fs
    tacho = (np.sin(2 * np.pi * 5 * t) > 0).astype(float) * scale
    with pytest.raises(InputError, match=r"threshold.*tacho"):
        dx.tacho_pulses(tacho, fs, threshold=0.5)


def _timesig(revs=4, fs=1024.0):
    t = np.arange(int(revs * fs) + 1) / fs
    return np.sin(2 * np.pi * 17 * t), fs, np.arange(revs + 1.0)


@pytest.mark.filterwarnings("ignore:.*pulse\\(s\\) outside the signal")
@pytest.mark.parametrize("method", ["linear", "fft"])
@pytest.mark.parametrize("n", [1, 3])
def test_tsa_too_short_a_signal_names_x(method, n):
    x, fs, pulses = _timesig()
    with pytest.raises(InputError, match=r"\bx\b"):
        dx.tsa(x[:n], fs, pulses, method=method)


@pytest.mark.filterwarnings("ignore:.*pulse\\(s\\) outside the signal")
def test_tsa_huge_fs_names_fs():
    x, _, pulses = _timesig()
    with pytest.raises(InputError, match=r"\bfs\b"):
        dx.tsa(x, 1e300, pulses)


def test_resample_to_angle_short_x_names_x():
    x, fs, pulses = _timesig()
    with pytest.raises(InputError, match=r"\bx\b"):
        dx.resample_to_angle(x[:3], fs, pulses[:3], samples_per_rotation=64)


def test_speed_pulses_huge_speed_names_speed():
    w = np.full(1001, 2 * np.pi * 10.0) * 1e300
    with pytest.raises(MemoryError, match="speed"):
        dx.speed_pulses(w, 1000.0)

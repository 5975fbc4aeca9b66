"""The planetary drive line (thesis Chapter 6, issue 8) against physics that could
fail: load sharing and the centred sun, the torque balance and the thesis's speeds,
Parker's phasing rules for 21/39/99 and 19/32/83, the crack impact counts from the
kinematics and their signature in the response, the pin-modulated ring, the drive-line
modes, the fixed-frame transformation, and bad input."""

import math
import warnings

import numpy as np
import pytest

import oxgear as ox
from oxgear.dynamics import PlanetaryModel, PlanetaryResponse, StiffnessTable

CRACK = ox.Crack(length=5e-3, angle_deg=60.0, tooth=5)


@pytest.fixture(autouse=True)
def _quiet_sainsot():
    # The ring body's Sainsot coefficients are extrapolated (docs/validation.md).
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*Sainsot.*")
        yield


@pytest.fixture(scope="module")
def thesis():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*Sainsot.*")
        return PlanetaryModel.from_set(ox.thesis.planetary_set())


@pytest.fixture(scope="module")
def healthy_run(thesis):
    return thesis.simulate(duration=0.47, dt=1e-5)


# -- operating point and statics -----------------------------------------------------------


def test_torque_balance_gives_the_thesis_speeds(thesis, healthy_run):
    # Tout = (1 + Zr/Zs) Tin = 0.75 ω²: 27.60 rad/s carrier, 157.7 rad/s sun.
    assert thesis.steady_speed == pytest.approx(27.60, abs=0.005)
    assert thesis.steady_speed * thesis.ratio == pytest.approx(157.7, abs=0.05)
    out = healthy_run
    assert out.carrier_speed.mean() == pytest.approx(thesis.steady_speed, rel=1e-6)
    assert out.sun_speed.mean() == pytest.approx(thesis.steady_speed * thesis.ratio, rel=1e-6)
    # The output shaft carries (1 + Zr/Zs) Tin on average, the input shaft Tin.
    p = thesis.parameters
    th_c, th_s = out.carrier_angle, out.sun_angle
    lab = out.dof_labels
    t_out = p["output_shaft_stiffness"] * (th_c - out.displacement[:, lab.index("load")])
    t_in = p["input_shaft_stiffness"] * (out.displacement[:, lab.index("motor")] - th_s)
    assert t_out.mean() == pytest.approx(thesis.ratio * 100.0, rel=1e-5)
    assert t_in.mean() == pytest.approx(100.0, rel=1e-5)
    # Thesis Table 7.1: STD of the carrier speed 0.0043 rad/s (its FE stiffness).
    assert 0.001 < out.carrier_speed.std() < 0.02


@pytest.mark.parametrize("n", [3, 4])
def test_phased_planets_share_the_sun_torque_and_the_sun_stays_centred(n):
    ps = ox.thesis.planetary_set(n_planets=n)
    pm = PlanetaryModel.from_set(ps)
    rs = ps.sun.base_radius
    share = 100.0 / (n * rs)
    mesh_cycle = 2 * math.pi / ps.ring.teeth
    forces = []
    for angle in np.linspace(0.0, mesh_cycle, 12, endpoint=False):
        e = pm.static_equilibrium(angle, 100.0)
        f = e["sun_mesh_force"]
        # The sun's torque is carried by the planets together, each planet's ring mesh
        # carries what its sun mesh does (planet moment balance).
        assert f.sum() == pytest.approx(100.0 / rs, rel=1e-9)
        np.testing.assert_allclose(e["ring_mesh_force"], f, rtol=1e-6)
        if n == 3:
            # 21/3 whole: the meshes are in phase, every planet carries Tin/(N r_s) and
            # the floating sun does not move.
            np.testing.assert_allclose(f, share, rtol=1e-9)
            assert np.hypot(*e["sun_center"]) < 1e-15
        forces.append(f)
    # N = 4: sequential phases (21/4 not whole); the shares differ at an instant but
    # each planet carries Tin/(N r_s) on average over a mesh cycle.
    np.testing.assert_allclose(np.mean(forces, axis=0), share, rtol=5e-3)
    if n == 4:
        assert np.ptp(forces) > 1e-3 * share


def test_steady_running_starts_from_the_static_shares(thesis):
    st = thesis.steady_state()
    share = 100.0 / (3 * thesis.parameters["base_radius"]["sun"])
    np.testing.assert_allclose(st["sun_mesh_force"], share, rtol=1e-9)
    assert st["carrier_speed"] == pytest.approx(thesis.steady_speed)


# -- Parker's phasing rules -------------------------------------------------------------------


def _harmonics(ps, duration=0.5):
    """Amplitudes of the sun's translation (x, rotating frame) and rotation (the
    torsional transmission error on the base radius) at mesh harmonics 1..6 over the
    last carrier revolution, sampled finely: the analytic curves' handover jumps alias
    into the low harmonics of a coarse resampling."""
    out = PlanetaryModel.from_set(ps).simulate(duration, 1e-5)
    z = ps.ring.teeth
    ad = out.to_angle_domain(["sun_x", "transmission_error"], samples_per_revolution=z * 128)
    n = ad.samples_per_revolution
    last = slice((ad.revolutions - 1) * n, ad.revolutions * n)
    spec = {
        name: np.abs(np.fft.rfft(ad[name][last])) * 2 / n
        for name in ("sun_x", "transmission_error")
    }
    bins = np.arange(1, 7) * z
    return spec["sun_x"][bins], spec["transmission_error"][bins] * ps.sun.base_radius


def test_in_phase_meshes_excite_only_rotation():
    # 21/39/99, N = 3: l·Zs/N = 7 l is whole for every mesh harmonic l (Parker): the
    # mesh forces cancel on the sun at every harmonic, only rotation responds.
    trans, rot = _harmonics(ox.thesis.planetary_set())
    assert np.all(rot > 1e-8)
    assert np.all(trans < 1e-9 * rot), (trans, rot)


def test_sequential_meshes_split_harmonics_between_translation_and_rotation():
    # 19/32/83, N = 3: l·19/3 whole for l = 3, 6 (rotational); (l·19 ± 1)/3 whole for
    # l = 1, 2, 4, 5 (translational).
    trans, rot = _harmonics(ox.thesis.planetary_set_type2())
    for k, harmonic in enumerate(range(1, 7)):
        if harmonic % 3 == 0:
            assert trans[k] < 1e-2 * rot[k], (harmonic, trans[k], rot[k])
        else:
            assert rot[k] < 1e-2 * trans[k], (harmonic, trans[k], rot[k])


# -- crack cases ------------------------------------------------------------------------------


def _windows(model, healthy, mesh, theta):
    """Per mesh, the carrier angles (rad) where the cracked tooth is engaged: the
    model's curve lies below the healthy one. `theta` spans whole periods, so windows
    are counted cyclically."""
    k = model.mesh_stiffness_at(theta)[mesh] / healthy.mesh_stiffness_at(theta)[mesh]
    below = k < 1 - 1e-9
    starts = below & ~np.roll(below, 1, axis=0)
    return [theta[starts[:, j]] for j in range(below.shape[1])], below.any(axis=1)


@pytest.mark.parametrize(
    ("location", "mesh", "revolutions", "events", "per_mesh"),
    [
        # sun crack: every sun-planet mesh in turn, N Zr/Zs = 14.14 per revolution
        # (99 in 7 revolutions), once per sun revolution relative to the carrier each.
        ("sun", "sun", 7, 99, [33, 33, 33]),
        # planet crack: its own mesh only, Zr/Zp = 2.54 per revolution (33 in 13).
        ("planet_sun_side", "sun", 13, 33, [33, 0, 0]),
        ("planet_ring_side", "ring", 13, 33, [33, 0, 0]),
        # ring crack: every ring-planet mesh once per revolution, N per revolution.
        ("ring", "ring", 1, 3, [1, 1, 1]),
    ],
)
def test_crack_impact_counts_follow_the_kinematics(
    thesis, location, mesh, revolutions, events, per_mesh
):
    ps = ox.thesis.planetary_set()
    pm = PlanetaryModel.from_set(ps, crack=CRACK, crack_location=location)
    theta = np.arange(revolutions * 99 * 60) * (2 * math.pi / (99 * 60))
    starts, _ = _windows(pm, thesis, mesh, theta)
    assert [len(s) for s in starts] == per_mesh
    assert sum(per_mesh) == events
    zs, zp, zr = 21, 39, 99
    spacing = {"sun": zs / zr, "planet_sun_side": zp / zr, "planet_ring_side": zp / zr}
    if location in spacing:
        # Successive engagements of one mesh: a sun (planet) revolution relative to
        # the carrier, 2π Zs/Zr (2π Zp/Zr) of carrier angle.
        np.testing.assert_allclose(np.diff(starts[0]), 2 * math.pi * spacing[location], atol=2e-3)
    if location == "sun":
        # The tooth reaches planet 2 (at +120°) a sun rotation of 120° later.
        lag = (starts[1][0] - starts[0][0]) % (2 * math.pi * zs / zr)
        assert lag == pytest.approx(math.radians(120) * zs / zr, abs=2e-3)
    if location == "ring":
        # The ring turns backwards under the carrier: planet 3 (at 240°) meets the
        # tooth 120° of carrier after planet 1, planet 2 240° after.
        d = [(s[0] - starts[0][0]) % (2 * math.pi) for s in starts]
        np.testing.assert_allclose(np.degrees(d), [0, 240, 120], atol=0.2)


@pytest.mark.parametrize("location", ["sun", "planet_sun_side", "planet_ring_side", "ring"])
def test_cracks_disturb_the_torsional_response_while_engaged(thesis, healthy_run, location):
    ps = ox.thesis.planetary_set()
    pm = PlanetaryModel.from_set(ps, crack=CRACK, crack_location=location)
    out = pm.simulate(duration=0.47, dt=1e-5)
    spr = 99 * 64
    q = ["transmission_error"]
    a = out.to_angle_domain(q, samples_per_revolution=spr, method="linear")
    b = healthy_run.to_angle_domain(q, samples_per_revolution=spr, method="linear")
    m = min(a.values.shape[0], b.values.shape[0])
    mesh = "sun" if location in ("sun", "planet_sun_side") else "ring"
    _, engaged = _windows(pm, thesis, mesh, a.angle[:m])
    d = np.abs(a["transmission_error"][:m] - b["transmission_error"][:m])
    assert d[engaged].mean() > 5 * d[~engaged].mean()


def test_pin_modulated_ring_adds_the_planet_pass_times_pin_orders():
    # Thesis §7.3.1: 11 pins and 3 planets give components at order 33 and its
    # harmonics in the torsional vibration (here with the stand-in modulation).
    ps = ox.thesis.planetary_set()
    pin = PlanetaryModel.from_set(ps, ring_modulation=ox.dynamics.pin_modulation(11, 0.2))
    plain = PlanetaryModel.from_set(ps)
    theta = np.linspace(0, 2 * math.pi, 99 * 40, endpoint=False)
    k = pin.mesh_stiffness_at(theta)["ring"] / plain.mesh_stiffness_at(theta)["ring"]
    # Each planet sees 11 bays per revolution: 1 over a pin, 0.8 midway.
    spec = np.abs(np.fft.rfft(k[:, 0] - k[:, 0].mean()))
    assert np.argmax(spec) == 11
    assert k.min() == pytest.approx(0.8, abs=1e-3) and k.max() == pytest.approx(1.0, abs=1e-6)
    amp = {}
    for name, model in (("pin", pin), ("plain", plain)):
        out = model.simulate(duration=0.47, dt=1e-5)
        ad = out.to_angle_domain(["transmission_error", "sun_x"], samples_per_revolution=99 * 32)
        n = ad.samples_per_revolution
        amp[name] = {
            q: np.abs(np.fft.rfft(ad[q][n : 2 * n] - ad[q][n : 2 * n].mean())) * 2 / n
            for q in ad.names
        }
    te_pin, te_plain = amp["pin"]["transmission_error"], amp["plain"]["transmission_error"]
    # Torsion: the three planets' order-11 and 22 modulations cancel (phases 11·120°
    # apart), their order-33 harmonics add.
    assert te_pin[33] > 100 * te_plain[33] and te_pin[66] > 100 * te_plain[66]
    assert te_pin[11] < 2 * te_plain[11] and te_pin[22] < 2 * te_plain[22]
    # Translation: order 11 is a translational pattern (11·3 ± 1 ... (11 + 1)/3 whole),
    # so the floating sun orbits at it; with no pins it does not move.
    assert amp["pin"]["sun_x"][11] > 1e-9 > 1e6 * amp["plain"]["sun_x"][11]


# -- modes of the drive line ------------------------------------------------------------------


@pytest.mark.parametrize("n", [3, 4])
def test_drive_line_modes_keep_the_lin_parker_structure(n):
    pm = PlanetaryModel.from_set(ox.thesis.planetary_set(n_planets=n))
    m = pm.modes()
    assert len(m.kinds) == 3 * (n + 3) + 2
    assert m.count("mixed") == 0
    # Motor and load add two rotational modes; the free drive line turns rigidly once.
    assert m.count("rotational") == 8
    assert m.count("translational") == 12
    assert m.count("planet") == 3 * (n - 3)
    zero = np.flatnonzero(m.frequencies_hz < 1e-6 * m.frequencies_hz.max())
    assert len(zero) == 1 and m.kinds[zero[0]] == "rotational"
    # The set alone (no drive line) is the existing LumpedPlanetary.
    lp = pm.lumped.modes()
    assert len(lp.kinds) == 3 * (n + 3)


def test_drive_line_modes_at_speed_need_the_load_held(thesis):
    with pytest.raises(ox.InputError, match="rigid-body rotation"):
        thesis.modes(carrier_speed=27.6)
    m0 = thesis.modes(hold_load=True)
    m = thesis.modes(carrier_speed=27.6, hold_load=True)
    assert m0.count("translational") == m.count("translational") == 12
    assert max(m.multiplicity[np.array(m.kinds) == "translational"]) == 1
    assert max(m0.multiplicity[np.array(m0.kinds) == "translational"]) == 2


# -- results ------------------------------------------------------------------------------------


def test_fixed_frame_rates_are_the_derivatives_of_the_fixed_frame_motion(healthy_run):
    # Thesis eqs. 6.7-6.9: the transformed velocity and acceleration must be the time
    # derivatives of the transformed displacement (checked on the carrier, whose
    # translation in the rotating frame is large enough to see).
    out = healthy_run
    ff = out.fixed_frame("carrier")
    t = out.t
    i = slice(1000, 20000)
    for pos, vel in (("x", "vx"), ("y", "vy"), ("vx", "ax"), ("vy", "ay")):
        num = np.gradient(ff[pos], t)
        scale = np.abs(ff[vel][i]).max()
        assert scale > 0
        assert np.abs(num[i] - ff[vel][i]).max() < 2e-2 * scale, (pos, vel)
    with pytest.raises(ox.InputError, match="planet1"):
        out.fixed_frame("planet7")


def test_response_round_trips_and_names_the_ring_model_inputs(healthy_run, tmp_path):
    out = healthy_run
    assert out.ring_mesh_force.shape == (out.t.size, 3)
    assert out.sun_mesh_force.shape == (out.t.size, 3)
    np.testing.assert_allclose(out.planet_position[:, 1] - out.carrier_angle, 2 * math.pi / 3)
    path = out.save(tmp_path / "planetary.npz")
    back = PlanetaryResponse.load(path)
    assert back == out
    ds = out.to_xarray()
    assert ds["ring_mesh_force"].attrs["units"] == "N"
    assert list(ds["planet"].values) == [1, 2, 3]
    ad = out.to_angle_domain(["carrier_speed", "ring_mesh_force"], samples_per_revolution=210)
    assert ad.names == ["carrier_speed", *(f"ring_mesh_force[{k}]" for k in range(3))]
    assert ad.revolutions == 2 and ad["ring_mesh_force[1]"].size == 420
    with pytest.raises(ox.InputError, match="not a series"):
        out.to_angle_domain(["nonsense"])
    axes = out.plot()
    assert len(axes) == 3


def test_load_laws_agree(thesis):
    ps = ox.thesis.planetary_set()
    w = np.linspace(20.0, 35.0, 301)
    table = PlanetaryModel.from_set(ps, load=(w, 0.75 * w**2))
    fn = PlanetaryModel.from_set(ps, load=(lambda x: 0.75 * x * x, w))
    assert table.steady_speed == pytest.approx(thesis.steady_speed, rel=1e-5)
    assert fn.steady_speed == pytest.approx(thesis.steady_speed, rel=1e-5)
    a = thesis.simulate(0.02, 1e-5)
    b = table.simulate(0.02, 1e-5)
    np.testing.assert_allclose(b.carrier_speed, a.carrier_speed, rtol=1e-6)
    # A constant load balances only one torque: no steady start, but a given state runs.
    const = PlanetaryModel.from_set(ps, load=100.0 * thesis.ratio)
    with pytest.raises(ox.InputError, match="constant load"):
        const.simulate(0.01, 1e-5)
    st = thesis.steady_state()
    out = const.simulate(
        0.01, 1e-5, start="state", initial_state=(st["displacement"], st["velocity"])
    )
    assert out.carrier_speed.mean() == pytest.approx(thesis.steady_speed, rel=1e-3)
    with pytest.raises(ox.RangeError, match="output speed"):
        PlanetaryModel.from_set(ps, load=(np.array([0.0, 10.0]), np.array([0.0, 75.0]))).simulate(
            0.01, 1e-5, start="state", initial_state=(st["displacement"], st["velocity"])
        )


def test_run_up_from_rest_in_the_carrier_frame():
    # With Chapter 4's 500 N·m/rad shafts the gearbox (≈ 10 kg·m² at the carrier)
    # swings on the output shaft at ≈ 1 Hz, so the run-up takes seconds to settle;
    # stiffer shafts and a heavier load make it short.
    ps = ox.thesis.planetary_set()
    pm = PlanetaryModel.from_set(
        ps, load_coef=75.0, input_shaft_stiffness=5e4, output_shaft_stiffness=5e4
    )
    out = pm.simulate(duration=1.0, dt=1e-4, start="rest", output_every=10)
    assert out.carrier_speed[0] == 0.0
    assert out.carrier_speed[-1] == pytest.approx(pm.steady_speed, rel=1e-3)
    assert out.sun_speed[-1] == pytest.approx(pm.steady_speed * pm.ratio, rel=1e-3)
    nominal = PlanetaryModel.from_set(ps, frame="nominal")
    with pytest.raises(ox.InputError, match="from rest"):
        nominal.simulate(0.01, 1e-5, start="rest")


# -- bad input ----------------------------------------------------------------------------------


def test_bad_input_is_refused_with_the_parameter_named(thesis):
    ps = ox.thesis.planetary_set()
    with pytest.raises(ox.InputError, match=r"mass\['planet'\]"):
        PlanetaryModel.from_set(ps, mass={"planet": -1.0})
    with pytest.raises(ox.InputError, match="unknown key"):
        PlanetaryModel.from_set(ps, mass={"moon": 1.0})
    with pytest.raises(ox.InputError, match="output_shaft_stiffness"):
        PlanetaryModel.from_set(ps, output_shaft_stiffness=0.0)
    with pytest.raises(ox.InputError, match=r"bearing_stiffness\['sun'\]"):
        PlanetaryModel.from_set(ps, bearing_stiffness={"sun": -1e8})
    # Overlapping planets (the constructor takes any angles; the set refuses them too).
    kw = {
        key: thesis.parameters[key]
        for key in (
            "mass",
            "inertia_over_r2",
            "base_radius",
            "pressure_angle_deg",
            "bearing_stiffness",
            "torsional_stiffness",
            "bearing_damping",
            "torsional_damping",
        )
    }
    curves = {"sun_curves": thesis.sun_curves, "ring_curves": thesis.ring_curves}
    with pytest.raises(ox.InputError, match="overlap"):
        PlanetaryModel(teeth=thesis.teeth, planet_angles_deg=[0, 30, 180], **kw, **curves)
    # A curve of the wrong period: a 23-tooth pair's mesh cycle as the sun's.
    a = np.arange(64) * (2 * math.pi / 23 / 64)
    wrong = StiffnessTable(a, [0.0], np.full((1, 64), 3e6), 2 * math.pi / 23)
    with pytest.raises(ox.InputError, match="whole number"):
        PlanetaryModel.from_set(ps, mesh_stiffness={"sun": wrong, "ring": thesis.ring_curves[0]})
    with pytest.raises(ox.InputError, match="3 planets"):
        PlanetaryModel.from_set(
            ps, mesh_stiffness={"sun": [thesis.sun_curves[0]] * 2, "ring": thesis.ring_curves[0]}
        )
    with pytest.raises(ox.InputError, match="crack_location"):
        PlanetaryModel.from_set(ps, crack=CRACK, crack_location="carrier")
    with pytest.raises(ox.InputError, match="cracked_planet"):
        PlanetaryModel.from_set(ps, crack=CRACK, crack_location="planet_sun_side", cracked_planet=4)
    with pytest.raises(ox.InputError, match="carrier_speed"):
        PlanetaryModel.from_set(ps, carrier_speed=20.0)
    with pytest.raises(ox.InputError, match="whole number of steps"):
        thesis.simulate(duration=1e-4, dt=3e-5)
    with pytest.raises(ox.InputError, match="ring_modulation"):
        PlanetaryModel.from_set(ps, ring_modulation=lambda th: -np.ones_like(th))


def test_user_curves_are_accepted_per_mesh(thesis):
    # Any MeshStiffness (analytic now, FE later) per mesh type, in the sub-system
    # convention; the model then equals the default one.
    ps = ox.thesis.planetary_set()
    ms = ox.mesh_stiffness(ps.sun_planet, torque=33.3, positions=360, cycles=1, method="analytic")
    mr = ox.mesh_stiffness(ps.planet_ring, torque=62.0, positions=360, cycles=1, method="analytic")
    sun = StiffnessTable.from_curve(ms, ps.sun_planet, interpolation="pchip")
    ring = StiffnessTable.from_curve(mr, ps.planet_ring, interpolation="pchip")
    pm = PlanetaryModel.from_set(ps, mesh_stiffness={"sun": sun, "ring": ring})
    theta = np.linspace(0, 0.2, 50)
    for key in ("sun", "ring"):
        np.testing.assert_allclose(
            pm.mesh_stiffness_at(theta)[key], thesis.mesh_stiffness_at(theta)[key], rtol=1e-12
        )

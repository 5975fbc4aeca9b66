"""Regression tests of the dynamics layer's input hardening (defects found by
tests/fuzz_api.py): each hostile value gets an oxgear error naming the parameter,
never a raw exception, a hang or a non-finite result."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

import oxgear as ox
import oxgear.dynamics as dyn
from oxgear.errors import InputError, OxgearError, ResourceError


@pytest.fixture(scope="module")
def pair():
    return ox.thesis.spur_pair_type1()


@pytest.fixture(scope="module")
def pset():
    return ox.thesis.planetary_set()


@pytest.fixture(scope="module")
def pmodel(pset):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return dyn.PlanetaryModel.from_set(pset, positions_per_cycle=16)


@pytest.fixture(scope="module")
def spur(pair):
    return dyn.SpurPair(pair)


@pytest.fixture(scope="module")
def table():
    period = 2 * math.pi / 23
    angle = np.linspace(0.0, period, 16, endpoint=False)
    tors = 2.5e5 + 2e4 * np.cos(23 * angle)[None, :] + np.array([[0.0], [-5e3]])
    return dyn.StiffnessTable(angle, np.array([0.0, 1e-4]), tors, period)


@pytest.fixture(scope="module")
def curve(pair):
    return ox.mesh_stiffness(pair, positions=32, cycles=1, method="analytic")


def _raises(cls, name, fn, *args, **kw):
    with pytest.raises(cls) as e:
        fn(*args, **kw)
    assert name in str(e.value), str(e.value)
    return e.value


# -- standin_stiffness: a huge ramp used to hang; empty offsets ------------------------
@pytest.mark.parametrize("ramp", [1e300, 10**30, 2**63, 90.0])
def test_standin_ramp_bounded(pair, ramp):
    _raises(InputError, "ramp_deg", dyn.standin_stiffness, pair, ramp_deg=ramp)


@pytest.mark.parametrize("offsets", [np.array([]), [1e-3, 0.0], [0.0, 5.0]])
def test_standin_offsets_named(pair, offsets):
    _raises(InputError, "offsets", dyn.standin_stiffness, pair, offsets=offsets)


# -- mesh_stiffness_table -----------------------------------------------------------------
def test_mesh_table_crack_must_be_crack(pair):
    _raises(
        InputError,
        "driver_crack",
        dyn.mesh_stiffness_table,
        pair,
        [0.0, 1e-4],
        driver_crack=np.ones(3),
    )


def test_mesh_table_geometry_error_names_offsets(pair):
    # A negative offset makes the teeth interfere: the error names the offset.
    _raises(
        ox.GeometryError,
        "offsets[0]",
        dyn.mesh_stiffness_table,
        pair,
        [-2e-4, 0.0],
        positions_per_cycle=16,
    )


# -- StiffnessTable -----------------------------------------------------------------------
@pytest.mark.parametrize("bad", ["fuzz", ["a", "b"], {"x": 1}, np.array([np.nan])])
def test_evaluate_non_numeric(table, bad):
    _raises(InputError, "angle", table.evaluate, bad)
    _raises(InputError, "offset", table.evaluate, 0.1, bad)
    _raises(InputError, "offset", table.with_extrapolation("linear").evaluate, 0.1, bad)


def test_evaluate_shapes_and_huge_angle(table):
    _raises(InputError, "offset", table.evaluate, np.linspace(0, 1, 9), np.ones((2, 3)))
    _raises(InputError, "angle", table.evaluate, 1e300)
    assert np.isfinite(table.evaluate(np.linspace(-1, 1, 9), 5e-5)).all()


def test_table_constructor_names_angle(table):
    a, o, t, p = table.angle, table.offset, table.torsional, table.period
    _raises(InputError, "angle", dyn.StiffnessTable, a * 1e300, o, t, p)
    _raises(InputError, "angle", dyn.StiffnessTable, a[:3], o, t, p)
    _raises(InputError, "offset", dyn.StiffnessTable, a, np.array([]), t, p)


@pytest.mark.parametrize("period", ["fuzz", [1.0], {"a": 1}, np.ones(2), -1.0])
def test_from_curve_period_checked(curve, pair, period):
    _raises(InputError, "period", dyn.StiffnessTable.from_curve, curve, pair, period)
    _raises(InputError, "period", dyn.StiffnessTable.from_curves, [curve], [0.0], pair, period)


@pytest.mark.parametrize("bad_pair", [1, "fuzz", np.ones(3)])
def test_from_curve_pair_checked(curve, bad_pair):
    _raises(InputError, "pair", dyn.StiffnessTable.from_curve, curve, bad_pair)


@pytest.mark.parametrize("curves", [None, 3.0, np.ones((2, 3)), ["fuzz", "zz"]])
def test_from_curves_curves_checked(curves, pair):
    _raises(InputError, "curves", dyn.StiffnessTable.from_curves, curves, [0.0, 1e-4], pair)


# -- planetary set helpers ----------------------------------------------------------------
@pytest.mark.parametrize("ps", [None, 1.0, "fuzz", {"sun": 1}])
def test_default_properties_ps_checked(ps):
    _raises(InputError, "ps", dyn.default_properties, ps)


def test_default_properties_arm_bounded(pset):
    _raises(InputError, "carrier_arm", dyn.default_properties, pset, 1e300)
    props = dyn.default_properties(pset)
    assert all(math.isfinite(x) for x in props["mass"].values())


@pytest.mark.parametrize(
    "theta", ["fuzz", ["a"], {"a": 1}, math.nan, math.inf, None, np.array([0.0, np.inf]), 1e300]
)
def test_pin_modulation_theta_checked(theta):
    _raises(InputError, "theta", dyn.pin_modulation(), theta)


def test_pin_modulation_values_finite():
    f = dyn.pin_modulation(11, 0.2)(np.linspace(0.0, 6.0, 13))
    assert np.isfinite(f).all() and (f > 0).all()


# -- PlanetaryModel -----------------------------------------------------------------------
def test_from_set_load_coef(pset):
    _raises(
        InputError,
        "load_coef",
        dyn.PlanetaryModel.from_set,
        pset,
        load_coef=5e-324,
        positions_per_cycle=8,
    )
    pm = dyn.PlanetaryModel.from_set(pset, load_coef=0.0, positions_per_cycle=8)
    with pytest.raises(InputError) as e:
        pm.steady_speed  # noqa: B018
    assert "load_coef" in str(e.value)


def test_from_set_carrier_arm(pset):
    _raises(
        InputError,
        "carrier_arm",
        dyn.PlanetaryModel.from_set,
        pset,
        carrier_arm=1e300,
        positions_per_cycle=8,
    )


@pytest.mark.parametrize("hold", [np.ones(3), np.array([]), "yes", {"a": 1}, None, 1])
def test_modes_hold_load_bool(pmodel, hold):
    _raises(InputError, "hold_load", pmodel.modes, 10.0, hold)


def test_modes_free_line_names_hold_load(pmodel):
    _raises(InputError, "hold_load", pmodel.modes, 10.0, False)


def test_operators_huge_velocity(pmodel):
    n = len(pmodel.dof_labels)
    _raises(InputError, "velocity", pmodel.operators, 0.0, np.zeros(n), np.full(n, 1e297))


@pytest.mark.parametrize("angle", [1e300, -1e300, 10**30, 2**63, 2**70])
def test_planetary_angles_bounded(pmodel, angle):
    _raises(InputError, "initial_angle", pmodel.simulate, 1e-4, 1e-5, initial_angle=angle)
    _raises(InputError, "angle", pmodel.static_equilibrium, angle)


@pytest.mark.parametrize("torque", [1e300, -1e300, 2**63])
def test_planetary_torque_bounded(pmodel, torque):
    _raises(InputError, "torque", pmodel.static_equilibrium, 0.1, torque)


# -- SpurPair -----------------------------------------------------------------------------
@pytest.mark.parametrize("angle", [1e300, 10**30, 2**70])
def test_spur_angles_bounded(spur, angle):
    _raises(InputError, "initial_angle", spur.simulate, 1e-4, 1e-5, initial_angle=angle)
    _raises(InputError, "initial_angle", spur.steady_state, angle)
    _raises(InputError, "angle", spur.static_equilibrium, angle)


def test_spur_static_torque(spur):
    _raises(InputError, "torque", spur.static_equilibrium, 0.1, 1e300)
    # A negative torque moves the centres out of the table: the message names it.
    _raises(OxgearError, "torque", spur.static_equilibrium, 0.1, -1.0)


def test_spur_state_velocity_bounded(spur):
    v = np.array([114.0, 0.0, 114.0, 0.0, 114.0, 114.0]) * 1e300
    _raises(
        InputError,
        "initial_state",
        spur.simulate,
        1e-4,
        1e-5,
        start="state",
        initial_state=(np.zeros(6), v),
    )


def _constant(pair, **kw):
    p = dict(mesh_stiffness=2.5e5, input_torque=100.0, load_coef=0.0075, pinion_inertia=0.0025)
    p.update(kw)
    return dyn.SpurPair(pair, **p)


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("input_torque", 5e-324),
        ("input_torque", 1e300),
        ("load_coef", 0.0),
        ("load_coef", 5e-324),
        ("load_coef", 1e300),
        ("pinion_inertia", 1e300),
        ("mesh_stiffness", 1e300),
    ],
)
def test_spur_constant_stiffness_simulate(pair, name, value):
    try:
        r = _constant(pair, **{name: value}).simulate(duration=2e-4, dt=1e-5)
    except OxgearError as e:
        assert name in str(e), str(e)
    else:
        assert np.isfinite(r.displacement).all()


# -- results ------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def spur_run(spur):
    return spur.simulate(duration=1e-3, dt=1e-5)


@pytest.fixture(scope="module")
def planetary_run(pmodel):
    return pmodel.simulate(duration=1e-4, dt=1e-5)


@pytest.mark.parametrize("q", [None, 3.0, np.ones((2, 3)), np.arange(3.0), []])
def test_to_angle_domain_quantities(spur_run, planetary_run, q):
    _raises(InputError, "quantities", spur_run.to_angle_domain, q)
    _raises(InputError, "quantities", planetary_run.to_angle_domain, q)


@pytest.mark.parametrize("body", [None, 1.0, np.array(["sun"]), ["sun"]])
def test_fixed_frame_body(planetary_run, body):
    _raises(InputError, "body", planetary_run.fixed_frame, body)


def test_planetary_response_load_checks_fields(planetary_run, tmp_path):
    path = planetary_run.save(tmp_path / "r.npz")
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    header = json.loads(str(arrays["__header__"]))
    header["fields"] = {}
    arrays["__header__"] = np.array(json.dumps(header))
    bad = tmp_path / "bad.npz"
    with open(bad, "wb") as f:
        np.savez(f, **arrays)
    _raises(InputError, "path", dyn.PlanetaryResponse.load, bad)
    assert dyn.PlanetaryResponse.load(path) == planetary_run


# -- ring ---------------------------------------------------------------------------------
@pytest.mark.parametrize("duration", [1e300, 10**30, 2**63])
def test_ring_loads_duration(duration):
    _raises(ResourceError, "duration", dyn.RingLoads.synthetic, 27.6, duration, 1e-4, 1e4)


@pytest.mark.parametrize("k", [1e30, 1e300])
def test_ring_support_stiffness_bounded(k):
    _raises(InputError, "tangential", dyn.Foundation, 1e9, k)
    _raises(InputError, "stiffness", dyn.Pins, 4, k)


def test_ring_pin_angle_bounded():
    _raises(InputError, "first_angle_deg", dyn.Pins, 4, 1e9, first_angle_deg=1e300)


# -- the documented angle ranges hold -----------------------------------------------------
@pytest.mark.parametrize("angle", [5e4, 1e5, -1e5, 1e6])
def test_planetary_equilibrium_far_from_zero(pmodel, angle):
    # The residual and look-up-angle checks allow for the round-off of the absolute
    # rotations (gear_dyn::planetary::simulate).
    for torque in (1.0, 100.0):
        r = pmodel.static_equilibrium(angle, torque)
        assert np.isfinite(r["displacement"]).all()
    _raises(InputError, "initial_angle", pmodel.simulate, 1e-4, 1e-5, initial_angle=2e6)


def test_planetary_small_torque_equilibrium(pmodel):
    assert np.isfinite(pmodel.static_equilibrium(1.0, 1e-3)["displacement"]).all()


def test_spur_load_step_limit(pair):
    # The explicit load term c·ω|ω| needs dt·2c|ω|/J_load <= 2.
    _raises(InputError, "load_coef", _constant(pair, load_coef=1e9).simulate, 2e-4, 1e-5)


def test_unused_parameters_type_checked(spur, pset, curve, pair):
    _raises(InputError, "alpha", spur.simulate, 1e-4, 1e-5, alpha="fuzz")
    _raises(InputError, "rho_inf", spur.simulate, 1e-4, 1e-5, rho_inf={"a": 1})
    _raises(
        InputError,
        "cracked_planet",
        dyn.PlanetaryModel.from_set,
        pset,
        cracked_planet="x",
        positions_per_cycle=8,
    )
    _raises(InputError, "pair", dyn.StiffnessTable.from_curves, [curve], [0.0], "fuzz", 0.27)

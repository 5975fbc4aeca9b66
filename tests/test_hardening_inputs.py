"""Inputs that once crashed the interpreter, raised a raw Python exception or printed
an unreadable message: each is now a named oxgear error (docs/reliability.md).

The cases that aborted the process run in a subprocess, so that a regression fails
this test instead of killing pytest."""

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import oxgear as ox


def _in_subprocess(code: str, env: dict | None = None) -> dict:
    """Runs ``code`` (which prints one JSON line) in a fresh interpreter under a 6 GiB
    address-space limit; returns the decoded line. A crash fails the test with the
    process's exit status and stderr."""
    prelude = "import resource; resource.setrlimit(resource.RLIMIT_AS, (6 << 30, 6 << 30))\n"
    p = subprocess.run(
        [sys.executable, "-c", prelude + textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=300,
        env=os.environ | {"RAYON_NUM_THREADS": "1"} | (env or {}),
    )
    assert p.returncode == 0, f"exit {p.returncode}: {p.stderr[-2000:]}"
    return json.loads(p.stdout.strip().splitlines()[-1])


_OUTCOME = """
import json, oxgear as ox
def outcome(call):
    try:
        call()
        return {"ok": True}
    except Exception as e:
        return {"type": type(e).__name__, "oxgear": isinstance(e, ox.OxgearError),
                "msg": str(e)}
"""


@pytest.mark.parametrize("method", ["analytic", "fe"])
@pytest.mark.parametrize("cycles", [1e12, 1e300])
def test_a_huge_cycle_count_is_refused_not_an_abort(method, cycles):
    out = _in_subprocess(
        _OUTCOME
        + f"""
pair = ox.GearPair(ox.Gear(21, 10e-3), ox.Gear(39, 10e-3))
opts = {{"accuracy": "fast"}} if {method!r} == "fe" else {{}}
print(json.dumps(outcome(lambda: ox.mesh_stiffness(pair, positions=72, cycles={cycles!r},
                                                   method={method!r}, **opts))))
"""
    )
    assert out.get("oxgear") and isinstance(out["msg"], str), out
    assert out["type"] in ("InputError", "GeometryError"), out
    assert "cycles" in out["msg"] and "1e6" in out["msg"], out


@pytest.mark.parametrize("method", ["analytic", "fe"])
def test_tables_larger_than_memory_are_refused_with_the_estimate(method):
    # 2000 positions over 1e6 mesh cycles: about 1e6 tooth-pair columns, 119 GiB.
    out = _in_subprocess(
        _OUTCOME
        + f"""
pair = ox.GearPair(ox.Gear(21, 10e-3), ox.Gear(39, 10e-3))
opts = {{"accuracy": "fast"}} if {method!r} == "fe" else {{}}
print(json.dumps(outcome(lambda: ox.mesh_stiffness(pair, positions=2000, cycles=1e6,
                                                   method={method!r}, **opts))))
""",
        env={"OXGEAR_MAX_MEMORY": "2G"},
    )
    assert out["type"] == "ResourceError", out
    assert "GiB" in out["msg"] and "2.00 GiB" in out["msg"], out
    assert "positions" in out["msg"] and "cycles" in out["msg"], out


def test_the_cli_refuses_a_huge_cycle_count():
    p = subprocess.run(
        [sys.executable, "-m", "oxgear", "stiffness", "--cycles", "1e12"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode != 0 and p.returncode > 0, p  # an error exit, not a signal
    assert "cycles" in p.stderr and "Traceback" not in p.stderr, p.stderr


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: ox.Gear(2**63, 2e-3), "teeth"),
        (lambda: ox.Gear(10**6, 2e-3), "teeth"),
        (lambda: ox.Crack(1e-3, 45.0, tooth=2**63 - 1), "tooth"),
        (lambda: ox.GearPair(ox.Gear(21, 2e-3), ox.Gear(39, 2e-3), 5e-324), "center_distance"),
        (lambda: ox.thesis.planetary_set().frequencies(1e308), "carrier_speed"),
        (
            lambda: ox.dynamics.PlanetaryModel.from_set(ox.thesis.planetary_set(), bogus_key=0.5),
            "bogus_key",
        ),
        (
            lambda: ox.mesh_stiffness(
                ox.thesis.spur_pair_type1(), method=np.array(["fe", "analytic"])
            ),
            "method",
        ),
    ],
)
def test_bad_values_give_a_named_input_error(call, name):
    with pytest.raises(ox.InputError) as e:
        call()
    assert name in str(e.value)
    assert len(str(e.value)) < 1000  # a value is quoted short, never digit by digit


def test_a_subnormal_mass_is_refused_at_the_boundary():
    with pytest.raises(ox.InputError, match="pinion_mass"):
        ox.dynamics.SpurPair(ox.thesis.spur_pair_type1(), pinion_mass=5e-324)


def test_a_huge_output_stride_is_a_named_error():
    model = ox.dynamics.SpurPair(
        ox.thesis.spur_pair_type1(),
        mesh_stiffness=ox.mesh_stiffness(ox.thesis.spur_pair_type1(), method="analytic"),
    )
    with pytest.raises(ox.InputError, match="output_every"):
        model.simulate(duration=0.01, dt=1e-5, output_every=2**70)


def test_an_engine_message_prints_a_subnormal_in_six_digits():
    # The rack undercuts a 12-tooth pinion whatever the (subnormal) shift: the message
    # quotes the shift, as %.6g does, not as 520 decimal digits.
    with pytest.raises(ox.UndercutError) as e:
        ox.Gear(12, 2e-3, profile_shift_coef=5e-324)
    assert "profile_shift_coef = 4.94066e-324" in str(e.value)
    assert len(str(e.value)) < 400


def test_a_load_that_cannot_balance_names_the_input_torque():
    m = ox.dynamics.PlanetaryModel.from_set(ox.thesis.planetary_set(), input_torque=-1.0)
    with pytest.raises(ox.InputError, match=r"^input_torque = -1: no speed balances"):
        m.simulate(duration=0.01, dt=1e-5)


def test_a_carrier_speed_whose_terms_overflow_is_refused():
    from test_planetary_modes import model

    lumped = model(3)
    assert np.all(np.isfinite(lumped.modes(carrier_speed=100.0).frequencies_hz))
    with pytest.raises(ox.InputError, match=r"carrier_speed = 1e\+300: .* overflow"):
        lumped.modes(carrier_speed=1e300)


@pytest.mark.parametrize(
    "call",
    [
        lambda t: ox.mesh_stiffness(ox.thesis.spur_pair_type1(), torque=t, method="analytic"),
        lambda t: ox.planetary_stiffness(ox.thesis.planetary_set(), torque=t, positions=1),
        lambda t: ox.iso6336.mesh_stiffness(ox.thesis.spur_pair_type1(), torque=t),
    ],
)
def test_a_torque_beyond_any_gear_drive_is_refused_up_front(call):
    # 2**63 N·m once reached the FE contact solver, which reported a non-settling
    # patch instead of naming the torque.
    with pytest.raises(ox.InputError, match=r"^torque = .*must be <= 1000000000"):
        call(2.0**63)

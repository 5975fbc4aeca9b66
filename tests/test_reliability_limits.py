"""Resource limits (issue 12): an FE factorisation that would not fit in memory is
refused up front with its estimate and what to change, not after minutes of swapping.
(The Wigner–Ville and wavelet estimates are tested in test_diag_timefreq.py.)"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap
import warnings

import pytest

import oxgear as ox


def _run(code: str, **env) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        env={**os.environ, **env},
        capture_output=True,
        text=True,
        timeout=300,
    )


_SOLVE_RING = """
    import oxgear as ox
    from oxgear import fe
    mesh = fe.GearMesh(ox.thesis.ring(), level=3, detail="all")
    node, normal = mesh.nearest_flank_node(0, "left", ox.thesis.ring().pitch_radius)
    try:
        mesh.solve([[node, 100.0 * normal[0], 100.0 * normal[1]]])
    except ox.ResourceError as e:
        assert isinstance(e, MemoryError)
        print("REFUSED", e)
    except ox.InputError as e:
        print("INPUT", e)
    else:
        print("SOLVED")
"""


def test_a_factorisation_over_the_memory_limit_is_refused_up_front_with_the_estimate():
    out = _run(_SOLVE_RING, OXGEAR_MAX_MEMORY="16M")
    assert out.returncode == 0, out.stderr
    msg = out.stdout
    assert msg.startswith("REFUSED"), msg
    # The message names the request, the estimate, the limit and what to change.
    assert "Cholesky factorisation" in msg and "nodes" in msg
    assert "MiB" in msg and "16.00 MiB" in msg and "OXGEAR_MAX_MEMORY" in msg
    assert "coarser refinement level" in msg
    # Refused from the symbolic analysis, before any numeric work (a level-3 ring of
    # 134,640 nodes): the message comes from the memory check, which runs first.


def test_the_same_solve_runs_under_a_sufficient_limit():
    out = _run(_SOLVE_RING, OXGEAR_MAX_MEMORY="4G")
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("SOLVED"), out.stdout


def test_a_malformed_memory_limit_is_an_input_error_naming_the_variable():
    out = _run(_SOLVE_RING, OXGEAR_MAX_MEMORY="lots")
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("INPUT"), out.stdout
    assert "OXGEAR_MAX_MEMORY" in out.stdout and "'lots'" in out.stdout.replace('"', "'")


# A step too coarse for the mesh period: implicit integrators stay stable at any step,
# so without this check the response would be smooth and silently wrong.
def test_a_step_too_coarse_for_the_mesh_period_is_refused_with_the_largest_valid_step():
    sp = ox.dynamics.SpurPair(ox.thesis.spur_pair_type1())
    f_mesh = sp.steady_speed * sp.pair.driver.teeth / (2 * math.pi)
    dt_max = 1 / (10 * f_mesh)
    with pytest.raises(ox.InputError, match=r"dt = .*mesh period.*use dt <= ") as info:
        sp.simulate(duration=100 * 1.5 * dt_max, dt=1.5 * dt_max)
    assert f"{dt_max:.3g}" in str(info.value)
    sp.simulate(duration=100 * 0.9 * dt_max, dt=0.9 * dt_max)  # just fine enough runs

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*Sainsot.*")
        pm = ox.dynamics.PlanetaryModel.from_set(ox.thesis.planetary_set())
    f_ring = pm.steady_speed * pm.teeth["ring"] / (2 * math.pi)
    with pytest.raises(ox.InputError, match=r"dt = .*steady mesh frequency .* Hz"):
        pm.simulate(duration=40 / (5 * f_ring), dt=1 / (5 * f_ring))

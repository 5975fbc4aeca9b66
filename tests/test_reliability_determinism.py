"""Determinism: the same inputs give bit-identical numbers on every run and for 1 or
2 worker threads (each thread count in its own process: rayon's pool is global)."""

import hashlib
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import oxgear as ox

#: Each snippet prints one SHA-256 of the result arrays it computes.
SNIPPETS = {
    "analytic_stiffness": """
        r = ox.mesh_stiffness(ox.thesis.sun_planet_pair(), positions=144, cycles=4,
                              driver_crack=ox.Crack(5e-3, 60.0, 1), method="analytic")
        arrays = [r.torsional, r.load_sharing, r.transmission_error]
    """,
    "fe_static_solve": """
        from oxgear import fe
        m = fe.GearMesh(ox.thesis.sun(), level=2, crack=ox.thesis.CRACK_5MM)
        node, normal = m.nearest_flank_node(0, "left", m.gear.pitch_radius)
        s = m.solve([(node, *(-1000.0 * normal))])
        arrays = [s.displacement, s.von_mises]
    """,
    "fe_mesh_stiffness": """
        r = ox.mesh_stiffness(ox.thesis.sun_planet_pair(), torque=100.0, positions=8,
                              cycles=1, driver_crack=ox.Crack(5e-3, 60.0, 0),
                              method="fe", accuracy="fast")
        arrays = [r.torsional, r.load_sharing, r.transmission_error]
    """,
    "fe_planetary_set": """
        r = ox.planetary_stiffness(ox.thesis.planetary_set(), torque=300.0, positions=4,
                                   cycles=1, accuracy="fast")
        arrays = [r.torsional, r.load_sharing]
    """,
    "spur_dynamics": """
        sp = ox.dynamics.SpurPair(ox.thesis.spur_pair_type1())
        out = sp.simulate(duration=0.01, dt=1e-5)
        arrays = [out.pinion_speed, out.center_distance, out.transmission_error]
    """,
    "planetary_modes": """
        import math
        c = math.cos(math.radians(20))
        m = ox.dynamics.LumpedPlanetary(
            n_planets=4, mass=dict(sun=0.4, ring=2.35, carrier=5.43, planet=0.66),
            inertia_over_r2=dict(sun=0.39, ring=3.0, carrier=6.29, planet=0.61),
            base_radius=dict(sun=0.1 * c, ring=0.26 * c, carrier=0.18, planet=0.08 * c),
            bearing_stiffness=dict(sun=1e8, ring=1e8, carrier=1e8, planet=1e8),
            torsional_stiffness=dict(sun=0.0, ring=1e9, carrier=1e9),
            mesh_stiffness=dict(sun=5e8, ring=5e8), pressure_angle_deg=dict(sun=20.0, ring=20.0))
        arrays = [m.modes().frequencies_hz]
    """,
}

_WRAP = """
import hashlib, numpy as np, oxgear as ox
{body}
h = hashlib.sha256()
for a in arrays:
    h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
print(h.hexdigest())
"""


def _digest(name: str, threads: int) -> str:
    code = _WRAP.format(body=textwrap.dedent(SNIPPETS[name]))
    env = dict(
        os.environ,
        RAYON_NUM_THREADS=str(threads),
        OMP_NUM_THREADS=str(threads),
        OPENBLAS_NUM_THREADS=str(threads),
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        check=False,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout.strip().splitlines()[-1]


@pytest.mark.parametrize("name", sorted(SNIPPETS))
def test_bit_identical_across_runs_and_thread_counts(name):
    one = _digest(name, 1)
    two = _digest(name, 2)
    again = _digest(name, 2)
    assert one == two == again


def test_save_load_round_trips_are_exact(tmp_path):
    r = ox.mesh_stiffness(ox.thesis.planet_ring_pair(), positions=50, method="analytic")
    r2 = ox.MeshStiffness.load(r.save(tmp_path / "k.npz"))
    assert r2 == r
    h = [hashlib.sha256(np.asarray(x).tobytes()).hexdigest() for x in (r.torsional, r2.torsional)]
    assert h[0] == h[1]

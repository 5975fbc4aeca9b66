"""FE contact mesh stiffness benchmark (issue 4): ``ox.mesh_stiffness(method="fe")``
of the thesis sun-planet pair (21/39, m 10 mm, 17 mm, 100 N m) and planet-ring pair
(39/99 internal, fixed rim, 185.7 N m on the planet) over 72 positions (two mesh
cycles) at the default accuracy, end to end (meshing, factorisation, influence
coefficients, every contact problem), and in the same run the independent scikit-fem +
SciPy FE of benchmarks/fe_contact_peer.py (a new graded mesh, factorisation and
node-to-segment contact problem per position) at a few of the same positions.

Reports the time per position, the ratio to the thesis's ANSYS runs (3 min per
position sun-planet, 6 min ring-planet, thesis §3.3) and to the peer, and the
agreement of the stiffness values. Target: <= 10 s for the 72 sun-planet positions on
2 cores.

Usage: python benchmarks/bench_mesh_stiffness.py [--peer-positions 2] [--no-peer]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

import oxgear as ox
from oxgear import thesis

THESIS_S_PER_POSITION = {"sun-planet": 180.0, "planet-ring": 360.0}


def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--positions", type=int, default=72)
    ap.add_argument("--peer-positions", type=int, default=2)
    ap.add_argument("--no-peer", action="store_true")
    ap.add_argument(
        "--peer-h-far",
        type=float,
        default=4.0,
        help="peer element size away from the contacts, as module / this",
    )
    args = ap.parse_args()
    print(
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {cpu_name()}; "
        f"{os.cpu_count()} logical CPUs; RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS')}"
    )
    results = {}
    for name, pair, torque in (
        ("sun-planet", thesis.sun_planet_pair(), 100.0),
        ("planet-ring", thesis.planet_ring_pair(), 185.7),
    ):
        t0 = time.perf_counter()
        r = ox.mesh_stiffness(pair, torque=torque, positions=args.positions, cycles=2)
        t = time.perf_counter() - t0
        per = t / args.positions
        results[name] = (pair, torque, r, per)
        print(
            f"oxgear {name}: {args.positions} positions in {t:.2f} s end to end (build "
            f"{r.meta['seconds_build']:.2f} s, sweep {r.meta['seconds_sweep']:.2f} s; level "
            f"{r.meta['level']}); {per:.3f} s/position; thesis ANSYS "
            f"{THESIS_S_PER_POSITION[name]:.0f} s/position: "
            f"{THESIS_S_PER_POSITION[name] / per:.0f}x"
            f"; mean K {r.mean():.5e} N m/rad"
        )
    if args.no_peer:
        return
    from fe_contact_peer import peer_stiffness

    pair, torque, r, per = results["sun-planet"]
    # The peer at positions of oxgear's sweep: the pitch point (single contact) and the
    # middle of the double-contact zone, then further ones if asked.
    idx = [0, args.positions // 4][: args.peer_positions]
    idx += [
        int(i) for i in np.linspace(1, args.positions // 2 - 1, max(0, args.peer_positions - 2))
    ]
    t_peer = []
    for i in idx:
        p = peer_stiffness(
            pair, float(r.angle[i]), torque, h_far=pair.driver.module / args.peer_h_far
        )
        t_peer.append(p["seconds"])
        print(
            f"peer sun-planet at {np.degrees(r.angle[i]):.3f} deg: K {p['torsional']:.5e} "
            "vs oxgear "
            f"{r.torsional[i]:.5e} ({100 * (r.torsional[i] / p['torsional'] - 1):+.2f} %), "
            f"{p['seconds']:.1f} s ({p['nodes'][0]} + {p['nodes'][1]} nodes, "
            f"{p['candidates']} candidate nodes)"
        )
    peer_per = float(np.mean(t_peer))
    print(
        f"peer: {peer_per:.1f} s/position (every position independent: "
        f"{72 * peer_per:.0f} s for 72); oxgear {per:.3f} s/position: {peer_per / per:.0f}x faster"
    )


if __name__ == "__main__":
    main()

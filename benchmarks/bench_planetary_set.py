"""Benchmark: the whole three-planet set in FE, end to end (models built, 72 positions
over two mesh cycles at the default accuracy), against the thesis's ANSYS model (30
minutes per position, 202,722 nodes; 36 h for 72 positions). Also how the cost grows
with the number of planets and with the mesh level.

Run: python benchmarks/bench_planetary_set.py [--quick]"""

from __future__ import annotations

import json
import os
import platform
import resource
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

import oxgear as ox
from oxgear import thesis

THESIS_SECONDS_PER_POSITION = 30 * 60.0
quick = "--quick" in sys.argv


def peak_rss_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024**2


def run(n_planets=3, positions=72, accuracy="default", level=None):
    ps = thesis.planetary_set(n_planets=n_planets, face_width=1e-3)
    t = time.perf_counter()
    r = ox.planetary_stiffness(
        ps, torque=100.0 * n_planets, positions=positions, cycles=2, accuracy=accuracy, level=level
    )
    total = time.perf_counter() - t
    nodes = sum(b["nodes"] for b in r.meta["bodies"].values())
    return {
        "n_planets": n_planets,
        "positions": positions,
        "accuracy": accuracy,
        "level": r.meta["level"],
        "seconds_total": total,
        "seconds_build": r.meta["seconds_build"],
        "seconds_sweep": r.meta["seconds_sweep"],
        "seconds_per_position": total / positions,
        "sweep_seconds_per_position": r.meta["seconds_sweep"] / positions,
        "nodes": nodes,
        "mean_stiffness": r.mean(),
    }


rows = []
main = run(positions=8 if quick else 72)
main["peak_rss_gb"] = peak_rss_gb()
main["ratio_to_thesis"] = THESIS_SECONDS_PER_POSITION / main["seconds_per_position"]
print(
    f"three planets, {main['positions']} positions, default accuracy: "
    f"{main['seconds_total']:.1f} s end to end (build {main['seconds_build']:.1f} s, sweep "
    f"{main['seconds_sweep']:.1f} s), {main['seconds_per_position']:.2f} s/position, "
    f"{main['ratio_to_thesis']:.0f}x faster than ANSYS's 30 min/position; "
    f"peak RSS {main['peak_rss_gb']:.2f} GB; {main['nodes']} nodes in the bodies"
)
if not quick:
    for n in (1, 2, 4):
        rows.append(run(n_planets=n, positions=8))
    rows.append(run(positions=8))
    for acc in ("fast", "fine"):
        rows.append(run(positions=8, accuracy=acc))
    print("| planets | accuracy (level) | build (s) | sweep per position (s) | nodes |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['n_planets']} | {r['accuracy']} ({r['level']}) | {r['seconds_build']:.1f} | "
            f"{r['sweep_seconds_per_position']:.3f} | {r['nodes']} |"
        )
info = {
    "date": datetime.now(UTC).isoformat(timespec="seconds"),
    "machine": f"{platform.machine()} {platform.processor() or ''} {os.cpu_count()} CPUs",
    "threads": os.environ.get("RAYON_NUM_THREADS", "all"),
    "main": main,
    "scaling": rows,
}
out = Path(__file__).resolve().parents[1] / "docs" / "figures" / "bench_planetary_set.json"
if not quick:
    out.write_text(json.dumps(info, indent=1))
print(json.dumps(info["main"]))

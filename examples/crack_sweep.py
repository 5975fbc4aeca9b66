"""A sweep of the sun crack length: one study per length, run here or on any
concurrent.futures.Executor (``--workers N``: a local process pool; a Dask cluster
works the same through ``distributed.Client(address).get_executor()``). The healthy
curves are computed once and shared through the stage cache.

Run: ``python examples/crack_sweep.py [output folder] [--workers N]``
"""

from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import oxgear as ox
from oxgear.study import StudyConfig

LENGTHS = [1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 7e-3, 8e-3]


def main(out=".", workers=0):
    out = Path(out)
    cfg = StudyConfig.default().with_values(
        {
            "cracks.cases": ["healthy", "sun", "planet_sun_side"],
            "spur_pair.enabled": False,
            # Stiffness only: the sweep reads the stiffness losses.
            "dynamics.enabled": False,
        }
    )
    ex = ProcessPoolExecutor(workers) if workers > 1 else None
    try:
        res = ox.sweep(cfg, "cracks.length", LENGTHS, executor=ex, out=out)
    finally:
        if ex is not None:
            ex.shutdown()
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    for key, label in (
        ("stiffness.sun_planet.sun.max_loss", "sun tooth"),
        ("stiffness.sun_planet.planet_sun_side.max_loss", "planet tooth"),
    ):
        ax.plot([x * 1e3 for x in LENGTHS], [100 * v for v in res.column(key)], "o-", label=label)
    ax.set_xlabel("crack length (mm)")
    ax.set_ylabel("largest sun-planet stiffness loss (%)")
    ax.legend()
    fig.savefig(out / "crack_sweep.png", dpi=100)
    plt.close(fig)
    for length, loss in zip(LENGTHS, res.column("stiffness.sun_planet.sun.max_loss"), strict=True):
        print(f"{length * 1e3:.0f} mm: {loss:.2%}")
    return res


if __name__ == "__main__":
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", nargs="?", default=".")
    p.add_argument("--workers", type=int, default=0)
    a = p.parse_args()
    main(a.out, a.workers)

"""Per-planet mesh stiffness over a carrier revolution for a sun crack: the stiffness
tables a planetary dynamics model reads (thesis Figs. 6.5-6.6), from the study
pipeline's ``stiffness`` and ``phasing`` stages (cached: a second run is instant).

Run: ``python examples/planet_mesh_tables.py [output folder]``
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import oxgear.study as st
from oxgear.study.stages import PHASING, STIFFNESS


def main(out="."):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cfg = st.StudyConfig.default().with_values(
        {"cracks.cases": ["healthy", "sun"], "spur_pair.enabled": False}
    )
    result = st.run(cfg, None, pipeline=st.Pipeline([STIFFNESS, PHASING]))
    healthy = result.outputs("phasing", "healthy")["tables"]
    sun = result.outputs("phasing", "sun")["tables"]
    deg = np.degrees(sun.carrier_angle)
    fig, ax = plt.subplots(figsize=(9, 4), layout="constrained")
    for n in range(sun.n_planets):
        ax.plot(
            deg,
            100 * (sun.sun_planet[:, n] / healthy.sun_planet[:, n] - 1),
            label=f"planet {n + 1}",
        )
    ax.set_xlabel("carrier angle (deg)")
    ax.set_ylabel("sun-planet stiffness change (%)")
    ax.legend()
    fig.savefig(out / "planet_mesh_tables.png", dpi=100)
    plt.close(fig)
    passages = sun.crack_passages_deg()["sun_planet"]
    for n, p in enumerate(passages):
        print(f"planet {n + 1}: cracked sun tooth in mesh at " + ", ".join(f"{x:.1f}°" for x in p))
    print(f"largest loss {result['stiffness.sun_planet.sun.max_loss']:.1%}")
    return {"tables": sun, "passages": passages}


if __name__ == "__main__":
    main(*sys.argv[1:])

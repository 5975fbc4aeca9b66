"""Geometry and kinematics of a planetary set from a study definition: the set drawn
from its mesh phases, contact ratios, and the characteristic orders and frequencies
at the operating point (thesis eqs. 7.1-7.6).

Run: ``python examples/study_geometry.py [output folder]``
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from oxgear.study import StudyConfig


def main(out="."):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # The thesis set with four planets instead of three: (21 + 99) / 4 is an integer.
    cfg = StudyConfig.default().with_value("gear_set.n_planets", 4)
    ps = cfg.planetary_set()
    speed = cfg.carrier_speed()
    print(f"{ps!r}: carrier {speed:.4g} rad/s from the torque balance")
    print(
        f"contact ratios: sun-planet {ps.sun_planet.contact_ratio:.4f}, "
        f"planet-ring {ps.planet_ring.contact_ratio:.4f}"
    )
    print("mesh phases:", ps.mesh_phases())
    orders, freqs = ps.orders().as_dict(), ps.frequencies(speed).as_dict()
    for k in ("mesh", "sun_fault", "planet_fault", "ring_fault", "planet_pass"):
        print(f"  {k:<13} order {orders[k]:8.4f}   {freqs[k]:8.3f} Hz")
    ax = ps.plot()
    ax.set_title("21/39/99 with 4 planets")
    ax.figure.savefig(out / "study_geometry.png", dpi=100)
    plt.close(ax.figure)
    return {"set": ps, "orders": orders}


if __name__ == "__main__":
    main(*sys.argv[1:])

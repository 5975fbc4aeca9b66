"""Thesis Fig. 4.18-4.19: a 5 mm pinion crack passing through the mesh of the
flexibly supported 23/23 pair (Model II) disturbs the centre distance, the pressure
angle and the contact ratio, and the per-step centre-distance iteration works harder
at the handovers and at the crack.

Stiffness: the geometric stand-in ``ox.dynamics.standin_stiffness`` (not FE).

    python examples/spur_crack_centre_distance.py [--out fig.png] [--duration 0.1]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

import oxgear as ox
from oxgear.dynamics import SpurPair, standin_stiffness


def run(duration: float = 0.1):
    pair = ox.thesis.spur_pair_type1()
    sp = SpurPair(pair, standin_stiffness(pair, crack=ox.thesis.CRACK_5MM))
    # the cracked tooth reaches the path of contact at t ≈ 0.049 s, as in the thesis
    angle0 = pair.contact_roll_limits[0] - 0.049 * sp.steady_speed
    return sp.simulate(duration=duration, initial_angle=angle0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out_dir", nargs="?", default=".", help="folder for the figure")
    ap.add_argument("--duration", type=float, default=0.1)
    args = ap.parse_args(argv)
    args.out = Path(args.out_dir) / "spur_crack_centre_distance.png"
    matplotlib.use("Agg")
    out = run(args.duration)
    axes = out.plot(
        (
            "center_distance_change",
            "pressure_angle_deg",
            "contact_ratio_thesis_code",
            "center_distance_change_before",
            "iterations",
        )
    )
    axes[0].figure.suptitle("5 mm crack, flexible bearings (stand-in stiffness)", fontsize=9)
    axes[0].figure.savefig(args.out, dpi=120)
    print(
        f"{args.out}: Δd {1e3 * out.center_distance_change.mean():.4f} mm, "
        f"α' {out.pressure_angle_deg.mean():.3f}°, ε {out.contact_ratio_thesis_code.mean():.4f}, "
        f"{int((out.iterations > 1).sum())} iterated steps"
    )
    return out


if __name__ == "__main__":
    main()

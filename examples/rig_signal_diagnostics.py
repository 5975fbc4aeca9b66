"""Diagnostics as on a test rig: a synthetic vibration signal (NOT a gearbox model:
mesh harmonics plus a local modulation where a planet crack would mesh) is measured
with noise, a 2 % speed fluctuation and an 8-pulse carrier encoder
(oxgear.study.signals), then order-tracked and analysed like thesis Ch. 7
(oxgear.study.analysis): statistics, fault-order levels, residual FM4.

Run: ``python examples/rig_signal_diagnostics.py [output folder]``
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from oxgear import diagnostics as dx
from oxgear import thesis
from oxgear.study.analysis import AnalysisSettings, analyze
from oxgear.study.signals import RigOptions, SensorSignal, measure

W = 27.6  # mean carrier speed, rad/s


def synthetic(crack: bool, revs=6, per_rev=20_000) -> SensorSignal:
    theta = 2 * np.pi * np.arange(revs * per_rev) / per_rev
    # A planet tooth meets the sun every 39 mesh cycles: 99/39 times per revolution.
    phase = np.mod(theta * 99 / 39, 2 * np.pi)
    local = np.exp(-0.5 * ((phase - np.pi) / 0.04) ** 2) if crack else 0.0
    mesh = sum(a * np.cos(h * 99 * theta) for h, a in ((1, 1.0), (2, 1.5), (3, 0.4)))
    x = mesh * (1 - 0.5 * local)
    return SensorSignal(time=theta / W, x=x, carrier_angle=theta, name="vibration", unit="m/s^2")


def main(out="."):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    o = thesis.planetary_set().orders()
    settings = AnalysisSettings(
        mesh_order=99,
        n_planets=3,
        fault_orders={m: getattr(o, f"{m}_fault") for m in ("sun", "planet", "ring")},
        samples_per_rev=4096,
        average_revolutions=1,
    )
    rig = RigOptions(
        sample_rate=20e3,
        noise=0.05,
        speed_fluctuation=0.02,
        speed_fluctuation_hz=0.5,
        tacho_pulses_per_rev=8,
    )
    results = {}
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), layout="constrained")
    for name, crack in (("healthy", False), ("planet crack", True)):
        m = measure(synthetic(crack), rig)
        r = analyze(m, settings)
        results[name] = r
        dx.plot_order_spectrum(r["angle_record"], ax=axes[0], max_order=300, label=name, lw=0.7)
        axes[1].plot(np.linspace(0, 360, r["am"].size, endpoint=False), r["am"], label=name)
    axes[0].set_ylabel("RMS (dB re 1 m/s²)")
    axes[0].legend()
    axes[1].set_xlabel("carrier angle (deg)")
    axes[1].set_ylabel("AM about order 198 (m/s²)")
    axes[1].legend()
    fig.savefig(out / "rig_signal_diagnostics.png", dpi=100)
    plt.close(fig)
    for name, r in results.items():
        lv = max(x["db"] for x in r["levels"]["faults"]["planet"])
        print(
            f"{name:>12}: residual FM4 {r['statistics']['residual']['kurtosis']:.2f}, "
            f"planet fault orders up to {lv:.1f} dB"
        )
    return results


if __name__ == "__main__":
    main(*sys.argv[1:])

"""Planetary drive line of thesis Chapter 6 (21/39/99, three planets, analytic mesh
curves): the healthy response, the four crack cases of §6.2.2 with their impact counts
per carrier revolution, the pin-modulated ring, Parker's phasing rules for 21/39/99
and 19/32/83, and Table 7.1/7.2-like statistics of the carrier speed.

Writes the figures of docs/dynamics.md and docs/validation.md::

    python examples/planetary_dynamics.py [output folder, default docs/figures]
"""

from __future__ import annotations

import math
import sys
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import oxgear as ox
from oxgear import diagnostics as dx
from oxgear.dynamics import PlanetaryModel

warnings.filterwarnings("ignore", message=".*Sainsot.*")

CRACK = ox.Crack(length=5e-3, angle_deg=60.0, tooth=5)
CASES = {
    "sun": ("sun tooth", "sun", "N·Zr/Zs"),
    "planet_sun_side": ("planet 1 tooth, sun side", "sun", "Zr/Zp"),
    "planet_ring_side": ("planet 1 tooth, ring side", "ring", "Zr/Zp"),
    "ring": ("ring tooth", "ring", "N"),
}
SPR = 99 * 64  # samples per carrier revolution


def engaged(model, healthy, mesh, theta):
    """Per mesh, where the cracked tooth is engaged (its curve below the healthy one)."""
    k = model.mesh_stiffness_at(theta)[mesh] / healthy.mesh_stiffness_at(theta)[mesh]
    return k < 1 - 1e-9, k


def counts(model, healthy, mesh, revolutions):
    """Engagements per carrier revolution over `revolutions` (whole periods)."""
    theta = np.arange(revolutions * SPR) * (2 * math.pi / SPR)
    below, _ = engaged(model, healthy, mesh, theta)
    starts = below & ~np.roll(below, 1, axis=0)
    return starts.sum() / revolutions


def torsional(out):
    """Carrier speed and torsional TE (µrad) over the second carrier revolution."""
    ad = out.to_angle_domain(
        ["carrier_speed", "transmission_error"], samples_per_revolution=SPR, method="linear"
    )
    second = slice(SPR, 2 * SPR)
    return (
        ad.angle[second] - 2 * math.pi,
        ad["carrier_speed"][second],
        ad["transmission_error"][second] * 1e6,
    )


def main(outdir: Path | str = Path(__file__).parents[1] / "docs" / "figures") -> dict:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    ps = ox.thesis.planetary_set()
    o = ps.orders()
    healthy = PlanetaryModel.from_set(ps)
    dur = 0.47  # two carrier revolutions at 27.6 rad/s
    h = healthy.simulate(dur, 1e-5)
    th, w_h, te_h = torsional(h)
    result = {"speed": {"carrier": h.carrier_speed.mean(), "sun": h.sun_speed.mean()}}

    # -- healthy response (Fig. 6.15-like) ------------------------------------------------
    per_rev = 99 * 32
    ad = h.to_angle_domain(["ring_mesh_force", "sun_mesh_force"], samples_per_revolution=per_rev)
    window = slice(per_rev, per_rev + per_rev // 6)  # 60° of the second revolution
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7.5, 4.6), layout="constrained")
    deg = np.degrees(ad.angle[window] - 2 * math.pi)
    for k in range(3):
        axes[0].plot(deg, ad[f"ring_mesh_force[{k}]"][window], lw=0.8, label=f"planet {k + 1}")
        axes[1].plot(deg, ad[f"sun_mesh_force[{k}]"][window], lw=0.8)
    axes[0].set_ylabel("ring-planet\nmesh force (N)")
    axes[1].set_ylabel("sun-planet\nmesh force (N)")
    axes[1].set_xlabel("carrier angle (°); the three planets' in-phase forces coincide")
    axes[0].legend(fontsize=8, ncol=3)
    axes[0].set_title(
        f"Healthy 21/39/99: carrier {h.carrier_speed.mean():.2f} rad/s, sun "
        f"{h.sun_speed.mean():.1f} rad/s (analytic mesh stiffness)",
        fontsize=9,
    )
    fig.savefig(outdir / "planetary_healthy.png", dpi=120)
    plt.close(fig)

    # -- crack cases ----------------------------------------------------------------------
    fig, axes = plt.subplots(4, 2, figsize=(11, 9), layout="constrained", sharex=True)
    stats, residuals = {"healthy": w_h}, {}
    result["counts"] = {}
    theta = th + 2 * math.pi
    for row, (loc, (label, mesh, formula)) in enumerate(CASES.items()):
        model = PlanetaryModel.from_set(ps, crack=CRACK, crack_location=loc)
        out = model.simulate(dur, 1e-5)
        _, w, te = torsional(out)
        stats[label] = w
        below, k = engaged(model, healthy, mesh, theta)
        revs = {"sun": 7, "ring": 1}.get(loc, 13)
        rate = counts(model, healthy, mesh, revs)
        expected = {"sun": o.sun_fault, "ring": o.ring_fault}.get(loc, o.planet_fault)
        result["counts"][loc] = (rate, expected)
        ax = axes[row, 0]
        for j in range(3):
            ax.plot(np.degrees(th), k[:, j], lw=0.8, label=f"{mesh}-planet {j + 1}")
        ax.set_ylabel(f"{label}\nk / k healthy", fontsize=8)
        ax.set_title(
            f"{label}: {rate:.2f} engagements per revolution ({formula} = {expected:.2f})",
            fontsize=9,
        )
        if row == 0:
            ax.legend(fontsize=7, ncol=3)
        ax = axes[row, 1]
        ax.plot(np.degrees(th), te - te_h, lw=0.7, color="k")
        ymin, ymax = ax.get_ylim()
        ax.fill_between(
            np.degrees(th), ymin, ymax, where=below.any(axis=1), color="C3", alpha=0.15, lw=0
        )
        ax.set_ylim(ymin, ymax)
        ax.set_ylabel("TE, cracked − healthy\n(µrad)", fontsize=8)
        ax.set_title("torsional response (red: cracked tooth in mesh)", fontsize=9)
        ad = out.to_angle_domain(["carrier_speed"], samples_per_revolution=SPR)
        residuals[label] = dx.tsa_residual(ad["carrier_speed"][SPR : 2 * SPR], [99])
    residuals["healthy"] = dx.tsa_residual(
        h.to_angle_domain(["carrier_speed"], samples_per_revolution=SPR)["carrier_speed"][
            SPR : 2 * SPR
        ],
        [99],
    )
    for ax in axes[-1]:
        ax.set_xlabel("carrier angle (°), second revolution")
    fig.savefig(outdir / "planetary_cracks.png", dpi=120)
    plt.close(fig)
    order = ["healthy", *(c[0] for c in CASES.values())]
    result["table_7_1"] = dx.statistics_table({k: stats[k] for k in order})
    result["table_7_2"] = dx.statistics_table(
        {k: residuals[k] for k in order}, rows=["std", "skewness", "kurtosis", "crest_factor"]
    )

    # -- pin-modulated ring ---------------------------------------------------------------
    pin = PlanetaryModel.from_set(ps, ring_modulation=ox.dynamics.pin_modulation(11, 0.2))
    p_out = pin.simulate(dur, 1e-5)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4), layout="constrained")
    kk = pin.mesh_stiffness_at(theta)["ring"] / healthy.mesh_stiffness_at(theta)["ring"]
    for j in range(3):
        axes[0].plot(np.degrees(th), kk[:, j], lw=0.8, label=f"planet {j + 1}")
    axes[0].set_xlabel("carrier angle (°)")
    axes[0].set_ylabel("ring-planet stiffness factor")
    axes[0].legend(fontsize=7)
    axes[0].set_title("stand-in 11-pin modulation (bay beam, depth 0.2)", fontsize=9)
    for name, out, c in (("pins", p_out, "C3"), ("uniform", h, "C0")):
        _, _, te = torsional(out)
        spec = np.abs(np.fft.rfft(te - te.mean())) * 2 / te.size
        axes[1].semilogy(np.arange(spec.size), spec, color=c, lw=0.8, label=name)
    axes[1].set_xlim(0, 210)
    axes[1].set_xlabel("carrier order")
    axes[1].set_ylabel("torsional TE amplitude (µrad)")
    axes[1].legend(fontsize=8)
    axes[1].set_title("orders 33, 66, ... (3 planets × 11 pins) appear", fontsize=9)
    fig.savefig(outdir / "planetary_pins.png", dpi=120)
    plt.close(fig)

    # -- Parker's phasing rules -----------------------------------------------------------
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4), layout="constrained")
    result["phasing"] = {}
    for ax, s in zip(axes, (ps, ox.thesis.planetary_set_type2()), strict=True):
        out = PlanetaryModel.from_set(s).simulate(0.5, 1e-5)
        z = s.ring.teeth
        ad = out.to_angle_domain(["sun_x", "transmission_error"], samples_per_revolution=z * 128)
        n = ad.samples_per_revolution
        last = slice((ad.revolutions - 1) * n, ad.revolutions * n)
        bins = np.arange(1, 7) * z
        tr = np.abs(np.fft.rfft(ad["sun_x"][last]))[bins] * 2 / n
        ro = np.abs(np.fft.rfft(ad["transmission_error"][last]))[bins] * 2 / n
        ro = ro * s.sun.base_radius
        result["phasing"][str(s)] = (tr, ro)
        x = np.arange(1, 7)
        ax.bar(x - 0.2, np.maximum(tr, 1e-18), 0.4, label="sun translation x (m)")
        ax.bar(x + 0.2, np.maximum(ro, 1e-18), 0.4, label="sun rotation r_s·TE (m)")
        ax.set_yscale("log")
        ax.set_ylim(1e-18, 1e-5)
        ax.set_xlabel("mesh harmonic l")
        zs, zp = s.sun.teeth, s.planet.teeth
        ax.set_title(f"{zs}/{zp}/{z}, N = 3 (carrier frame)", fontsize=9)
        ax.legend(fontsize=8)
    fig.savefig(outdir / "planetary_phasing.png", dpi=120)
    plt.close(fig)
    return result


if __name__ == "__main__":
    res = main(*(sys.argv[1:2] or []))
    print("speeds", res["speed"])
    for loc, (rate, expected) in res["counts"].items():
        print(f"{loc}: {rate:.4f} per revolution (kinematics {expected:.4f})")
    print("Table 7.1-like (raw carrier speed):")
    print(res["table_7_1"].to_markdown(digits=4))
    print("Table 7.2-like (residual of the carrier speed, mesh harmonics removed):")
    print(res["table_7_2"].to_markdown(digits=4))
    for s, (tr, ro) in res["phasing"].items():
        print(s, "translation", np.array2string(tr, precision=2))
        print(" " * len(s), "rotation", np.array2string(ro, precision=2))

"""Thesis Chapter 5 with the FE ring-planet sub-system of the set: rim thickness under
full constraint, 11 and 22 pins, pin flexibility and the crack-location signatures of
the 9 teeth between two pins. Writes docs/figures/ring_supports_*.png and
docs/figures/ring_supports.json.

Run: python benchmarks/validation_ring_supports.py [accuracy] [parts]
parts: any of rim,pins,flex,revolution,cracks (default all)."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import oxgear as ox
from oxgear import thesis

ACC = sys.argv[1] if len(sys.argv) > 1 else "fast"
PARTS = (
    sys.argv[2].split(",") if len(sys.argv) > 2 else ["rim", "pins", "flex", "revolution", "cracks"]
)
FIG = Path(__file__).resolve().parents[1] / "docs" / "figures"
OUT = FIG / "ring_supports.json"
data = json.loads(OUT.read_text()) if OUT.exists() else {}
# Table 5.1: 17 mm face width; the planet torque of Chapter 3 per unit width
# (100 N·m at the sun x 39/21, per mm) -- Chapter 5 does not state its torque.
T_RP = 100.0 * 39 / 21 * 17
THIN, THICK = 0.533, 0.609


def ring_set(rim):
    return ox.PlanetarySet(thesis.sun(), thesis.planet(), thesis.ring(rim_outer_radius=rim), 3)


def rp(ps, positions, cycles, **kw):
    t = time.perf_counter()
    r = ox.planetary_stiffness(
        ps,
        torque=T_RP,
        positions=positions,
        cycles=cycles,
        subsystem="ring_planet",
        accuracy=ACC,
        **kw,
    )
    print(f"  {kw} {positions} positions: {time.perf_counter() - t:.1f} s", flush=True)
    return r


def save():
    OUT.write_text(json.dumps(data, indent=1))


if "rim" in PARTS:
    print("rim thickness, outer rim fixed")
    k = {name: rp(ring_set(rim), 8, 1) for name, rim in (("thick", THICK), ("thin", THIN))}
    ratio = k["thin"].torsional / k["thick"].torsional
    data["rim"] = {
        "angle_deg": np.degrees(k["thin"].angle).tolist(),
        "thick": k["thick"].torsional.tolist(),
        "thin": k["thin"].torsional.tolist(),
        "ratio_mean": float(ratio.mean()),
        "ratio_min": float(ratio.min()),
        "ratio_max": float(ratio.max()),
    }
    print(f"  thin / thick: mean {ratio.mean():.4f}, range {ratio.min():.4f}-{ratio.max():.4f}")
    save()

BAY = 9  # mesh cycles between two of 11 pins (99 / 11)
NB = 4 * BAY  # four positions per mesh cycle
if "pins" in PARTS:
    print("pins (thin rim, rigid pins), one bay of 9 teeth")
    ps = ring_set(THIN)
    runs = {
        "rim": rp(ps, NB, BAY),
        "11 pins": rp(ps, NB, BAY, ring_support={"pins": 11}),
        "22 pins": rp(ps, NB, BAY, ring_support={"pins": 22}),
        "11 pins, thick rim": rp(ring_set(THICK), NB, BAY, ring_support={"pins": 11}),
    }
    data["pins"] = {k: v.torsional.tolist() for k, v in runs.items()}
    data["pins"]["angle_deg"] = np.degrees(runs["rim"].angle).tolist()
    fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
    for k, v in runs.items():
        ax.plot(np.degrees(v.angle), v.torsional / 1e6, label=k)
    ax.set_xlabel("carrier angle (deg)")
    ax.set_ylabel("ring-planet stiffness at the planet hub (MN·m/rad)")
    ax.legend(fontsize="small")
    fig.savefig(FIG / "ring_supports_pins.png", dpi=110)
    save()

if "flex" in PARTS:
    print("pin flexibility (thin rim, 11 pins)")
    ps = ring_set(THIN)
    runs = {
        f"{k:.0e} N/m": rp(ps, NB, BAY, ring_support={"pins": 11, "stiffness": k})
        for k in (1e7, 1e8, 1e9)
    }
    runs["rigid"] = rp(ps, NB, BAY, ring_support={"pins": 11})
    data["flex"] = {k: v.torsional.tolist() for k, v in runs.items()}
    fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
    for k, v in runs.items():
        ax.plot(np.degrees(v.angle), v.torsional / 1e6, label=k)
        print(
            f"  {k}: mean {v.torsional.mean():.4e}, peak-to-peak {np.ptp(v.torsional):.4e}, "
            f"ptp/mean {np.ptp(v.torsional) / v.torsional.mean():.3f}"
        )
    ax.set_xlabel("carrier angle (deg)")
    ax.set_ylabel("ring-planet stiffness (MN·m/rad)")
    ax.legend(fontsize="small", title="pin stiffness")
    fig.savefig(FIG / "ring_supports_flexibility.png", dpi=110)
    save()

if "revolution" in PARTS:
    # One carrier revolution on 11 pins (thin rim). A full revolution would load all 99
    # ring teeth (more than 10 GB of influence coefficients at the default level), so
    # two bays are computed, the 11-fold symmetry of the pinned ring (99 = 11 x 9 teeth)
    # is checked on the second bay, and the revolution is the first bay repeated.
    print("one carrier revolution, 11 pins (thin rim), from two bays")
    ps = ring_set(THIN)
    r = rp(ps, 2 * NB, 2 * BAY, ring_support={"pins": 11})
    k2 = r.torsional
    bay1, bay2 = k2[:NB], k2[NB:]
    sym = float(np.max(np.abs(bay2 / bay1 - 1)))
    k = np.tile(bay1, 11)
    angle = np.arange(k.size) * 2 * np.pi / k.size
    spec = np.abs(np.fft.rfft(k - k.mean())) / k.size * 2
    order = np.arange(spec.size)  # per carrier revolution
    # Peaks of the pin modulation: the mean over each mesh cycle (4 samples) removes
    # the single/double-contact ripple; count its local maxima over the revolution.
    cyc = k.reshape(-1, 4).mean(axis=1)
    peaks = int(np.sum((cyc > np.roll(cyc, 1)) & (cyc >= np.roll(cyc, -1))))
    top = order[np.argsort(spec)[::-1][:6]].tolist()
    data["revolution"] = {
        "bay_symmetry": sym,
        "two_bays": k2.tolist(),
        "spectrum": spec.tolist(),
        "peaks_per_revolution": peaks,
        "top_orders": top,
        "amplitude": {str(o): float(spec[o]) for o in (11, 22, 33, 99)},
    }
    print(
        f"  bay 2 vs bay 1: {sym:.2e}; cycle-mean peaks per revolution: {peaks}; "
        f"largest spectral lines at orders {top}; amplitudes 11/22/33/99: "
        f"{[round(spec[o] / 1e6, 3) for o in (11, 22, 33, 99)]} MN·m/rad"
    )
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), layout="constrained")
    a1.plot(np.degrees(angle), k / 1e6, lw=0.8)
    a1.set_xlabel("carrier angle (deg)")
    a1.set_ylabel("MN·m/rad")
    a1.set_title(
        "ring-planet stiffness over one carrier revolution, 11 rigid pins", fontsize="small"
    )
    a2.stem(order[1:120], spec[1:120] / 1e6)
    a2.set_xlabel("order per carrier revolution")
    a2.set_ylabel("amplitude (MN·m/rad)")
    fig.savefig(FIG / "ring_supports_revolution.png", dpi=110)
    save()

if "cracks" in PARTS:
    print("crack location: 5 mm ring crack on each of the 9 teeth between two pins")
    ps = ring_set(THIN)
    healthy = rp(ps, NB, BAY, ring_support={"pins": 11})
    out = {"healthy": healthy.torsional.tolist(), "angle_deg": np.degrees(healthy.angle).tolist()}
    fig, axes = plt.subplots(3, 3, figsize=(11, 8), layout="constrained", sharex=True, sharey=True)
    for tooth, ax in zip(range(9), axes.flat, strict=True):
        c = ox.Crack(length=5e-3, angle_deg=60.0, tooth=tooth)
        r = rp(ps, NB, BAY, ring_support={"pins": 11}, cracks={"ring": c})
        out[f"tooth {tooth + 1}"] = r.torsional.tolist()
        drop = healthy.torsional - r.torsional
        print(
            f"  tooth {tooth + 1}: largest drop {drop.max():.4e} N·m/rad "
            f"({100 * (drop / healthy.torsional).max():.2f} %) at "
            f"{np.degrees(r.angle[np.argmax(drop)]):.2f} deg"
        )
        ax.plot(np.degrees(healthy.angle), healthy.torsional / 1e6, "k-", lw=0.8, label="healthy")
        ax.plot(np.degrees(r.angle), r.torsional / 1e6, "r-", lw=1.0, label="cracked")
        ax.set_title(f"crack on tooth {tooth + 1}", fontsize="small")
    axes[0, 0].legend(fontsize="small")
    for ax in axes[-1]:
        ax.set_xlabel("carrier angle (deg)")
    for ax in axes[:, 0]:
        ax.set_ylabel("MN·m/rad")
    fig.savefig(FIG / "ring_supports_cracks.png", dpi=110)
    data["cracks"] = out
    save()

if "signatures" in PARTS and "cracks" in data:
    # Healthy minus cracked: the signature of each crack location (thesis Figs. 5.17-5.22).
    c = data["cracks"]
    deg = np.array(c["angle_deg"])
    healthy = np.array(c["healthy"])
    fig, ax = plt.subplots(figsize=(9, 4.5), layout="constrained")
    for tooth in range(1, 10):
        drop = healthy - np.array(c[f"tooth {tooth}"])
        ax.plot(deg, drop / 1e3, label=f"tooth {tooth}", color=plt.cm.viridis(tooth / 10))
    ax.set_xlabel("carrier angle (deg); pins at 0 and 32.7 deg")
    ax.set_ylabel("stiffness loss, healthy - cracked (kN·m/rad)")
    ax.legend(fontsize="small", ncol=3, title="5 mm crack on ring tooth")
    fig.savefig(FIG / "ring_supports_crack_signatures.png", dpi=110)

if "stresses" in PARTS:
    # Thesis §7.4.2: von Mises stress at the root of each tooth between two of 11 pins
    # and on the rim behind it while planet 1 passes, healthy and with a 5 mm crack on
    # tooth 4 (the whole three-planet set, thin rim, rigid pins).
    from oxgear.planetary_stiffness import ring_stresses

    ps = ring_set(THIN)
    kw = {
        "torque": 300.0 * 17,
        "positions": NB,
        "cycles": BAY,
        "ring_support": {"pins": 11},
        "accuracy": ACC,
    }
    t = time.perf_counter()
    healthy = ring_stresses(ps, **kw)
    crack = ox.Crack(length=5e-3, angle_deg=60.0, tooth=4)
    cracked = ring_stresses(ps, cracks={"ring": crack}, **kw)
    print(f"  stresses: {time.perf_counter() - t:.1f} s")
    out = {"angle_deg": np.degrees(healthy.angle).tolist(), "teeth": healthy.teeth.tolist()}
    for name, r in (("healthy", healthy), ("cracked tooth 4", cracked)):
        out[name] = {"root": r.root.tolist(), "rim": r.rim.tolist()}
    data["stresses"] = out
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), layout="constrained", sharex=True)
    for col, (name, r) in enumerate((("healthy", healthy), ("crack on tooth 4", cracked))):
        r.plot(axes[0, col], "root")
        r.plot(axes[1, col], "rim")
        axes[0, col].set_title(f"{name}: tooth roots", fontsize="small")
        axes[1, col].set_title(f"{name}: rim behind each tooth", fontsize="small")
    fig.savefig(FIG / "ring_stresses.png", dpi=110)
    j = list(healthy.teeth).index(4)
    for where in ("root", "rim"):
        h = getattr(healthy, where).max(axis=0)
        c = getattr(cracked, where).max(axis=0)
        print(f"  {where} peak per tooth (MPa), healthy: {np.round(h / 1e6, 1).tolist()}")
        print(f"  {where} peak per tooth (MPa), cracked: {np.round(c / 1e6, 1).tolist()}")
        print(f"  {where}: cracked tooth 4 peak x{c[j] / h[j]:.2f}")
    save()

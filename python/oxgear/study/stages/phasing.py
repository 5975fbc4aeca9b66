"""Stage ``phasing``: every planet's sun–planet and ring–planet mesh stiffness over
carrier revolutions, per crack case (:mod:`oxgear.study.phasing`): the input tables
of the planetary dynamics (thesis Figs. 6.5–6.12).

Units: one per crack case (``healthy``, ``sun``, ...), each reading the healthy
curves and its cracked curve from the ``stiffness`` stage. Output ``tables``: a
:class:`~oxgear.study.phasing.PhasedMeshStiffness`.
"""

from __future__ import annotations

import numpy as np

from .. import model
from ..phasing import phased_mesh_stiffness
from ..records import window_tooth
from ..stage import Stage, StageData, Unit


def plan(cfg, upstream) -> list[Unit]:
    kin = {
        "set": cfg.subset("gear_set", "material"),
        "revolutions": cfg["stiffness.carrier_revolutions"],
    }
    units = []
    for case in cfg["cracks.cases"]:
        needs = {
            "sun_planet": ("stiffness", "sun_planet/healthy"),
            "planet_ring": ("stiffness", "planet_ring/healthy"),
        }
        params = dict(kin, case=case)
        if case != "healthy":
            site = model.CRACK_SITES[case]
            needs["cracked"] = ("stiffness", f"{site.mesh}/{case}")
            own = cfg[f"cracks.{case}"]
            params |= {"tooth": own["tooth"], "planet": own.get("planet", 1)}
        units.append(Unit(case, params, needs=needs, labels={"case": case}))
    return units


def compute(unit: Unit, inputs) -> dict:
    p = unit.params
    ps = model.planetary_set(p["set"])
    cracked = inputs.get("cracked")
    tables = phased_mesh_stiffness(
        ps,
        {m: inputs[m]["curve"] for m in ("sun_planet", "planet_ring")},
        case=p["case"],
        cracked=None if cracked is None else cracked["curve"],
        window_tooth=1 if cracked is None else window_tooth(cracked["curve"]),
        tooth=p.get("tooth", 0),
        planet=p.get("planet", 1),
        revolutions=p["revolutions"],
    )
    return {"tables": tables}


def summarize(cfg, data: StageData) -> dict:
    """Per case: crack passages per carrier revolution on each mesh of each planet, and
    the lowest stiffness against the healthy minimum."""
    out = {}
    healthy = data.units[0].outputs["tables"] if data.units else None
    for ud in data.units:
        t = ud.outputs["tables"]
        case = ud.unit.id
        for mesh, passages in t.crack_passages_deg().items():
            counts = [len(p) / t.revolutions for p in passages]
            out[f"{case}.{mesh}.passages_per_rev"] = counts
            out[f"{case}.{mesh}.first_passage_deg"] = [p[0] if p else None for p in passages]
        if healthy is not None and case != "healthy":
            for mesh in ("sun_planet", "planet_ring"):
                out[f"{case}.{mesh}.min_over_healthy_min"] = float(
                    np.min(getattr(t, mesh)) / np.min(getattr(healthy, mesh))
                )
    return out


def findings(cfg, data: StageData, numbers: dict) -> list[str]:
    out = []
    for ud in data.units:
        t = ud.outputs["tables"]
        for mesh, passages in t.crack_passages_deg().items():
            hit = [(n + 1, p) for n, p in enumerate(passages) if p]
            if not hit:
                continue
            spacing = 360.0 * t.crack["period_cycles"] / t.mesh_cycles_per_rev
            where = ", ".join(f"planet {n} first at {p[0]:.1f}°" for n, p in hit)
            out.append(
                f"The {ud.unit.id} crack meets the {mesh.replace('_', '–')} mesh of "
                f"{'every planet' if len(hit) > 1 else f'planet {hit[0][0]} only'} "
                f"{len(hit[0][1]) / t.revolutions:g} time(s) per carrier revolution, every "
                f"{spacing:.1f}° ({where})."
            )
    return out


def _healthy_figure(rep, t) -> None:
    """The healthy tables over the first three mesh cycles: the phasing of the planets."""
    import matplotlib.pyplot as plt

    n_show = 3 * t.positions_per_cycle
    deg = np.degrees(t.carrier_angle[:n_show])
    fig, axes = plt.subplots(1, 2, figsize=(13, 3.4), layout="constrained")
    for ax, mesh in zip(axes, ("sun_planet", "planet_ring"), strict=True):
        k = getattr(t, mesh)[:n_show] / 1e8
        for n in range(t.n_planets):
            ax.plot(deg, k[:, n], lw=2.2 - 0.6 * n, label=f"planet {n + 1}")
        ax.set_title(f"healthy {mesh.replace('_', '–')} meshes", fontsize=9)
        ax.set_xlabel("carrier angle (deg)")
        ax.set_ylabel("mesh stiffness (10⁸ N/m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="x-small")
    rep.figure(
        fig,
        "stiffness_per_planet_healthy",
        "Healthy mesh stiffness of each planet over the first three mesh cycles of the "
        "carrier revolution (coinciding lines: meshes in phase)",
    )


def render(rep, cfg, data: StageData, numbers: dict) -> None:
    import matplotlib.pyplot as plt

    rep.heading("Mesh stiffness of each planet over the carrier revolution")
    rep.paragraph(
        "Each planet's sun–planet and ring–planet stiffness against carrier angle, phased "
        "by the set's kinematics (thesis eq. 3.35): a sun crack meets the planets in turn "
        "every Zs mesh cycles, a planet crack only its own planet's mesh every Zp cycles, "
        "a ring crack the ring meshes every Zr cycles (once per carrier revolution, "
        "planets in reverse order). These are the tables the planetary dynamics read."
    )
    units = data.units
    healthy = next((u.outputs["tables"] for u in units if u.unit.id == "healthy"), None)
    cracked = [u for u in units if u.unit.id != "healthy"]
    rows = []
    if healthy is not None:
        _healthy_figure(rep, healthy)
    if healthy is not None and cracked:
        fig, axes = plt.subplots(
            len(cracked),
            2,
            figsize=(13, 2.4 * len(cracked) + 0.8),
            layout="constrained",
            squeeze=False,
            sharex=True,
        )
        for row, ud in zip(axes, cracked, strict=True):
            t = ud.outputs["tables"]
            deg = np.degrees(t.carrier_angle)
            for ax, mesh in zip(row, ("sun_planet", "planet_ring"), strict=True):
                change = 100.0 * (getattr(t, mesh) / getattr(healthy, mesh) - 1.0)
                for n in range(t.n_planets):
                    ax.plot(deg, change[:, n], lw=0.9, label=f"planet {n + 1}")
                ax.set_title(f"{ud.unit.id} crack: {mesh.replace('_', '–')} meshes", fontsize=9)
                ax.set_ylabel("change vs healthy (%)")
                ax.grid(alpha=0.3)
                ax.legend(fontsize="x-small", ncols=3, loc="lower right")
            for mesh, passages in t.crack_passages_deg().items():
                for n, p in enumerate(passages):
                    if p:
                        rows.append(
                            [ud.unit.id, mesh, n + 1, len(p), ", ".join(f"{x:.1f}" for x in p)]
                        )
        for ax in axes[-1]:
            ax.set_xlabel("carrier angle (deg)")
        rep.figure(
            fig,
            "stiffness_per_planet",
            "Change of each planet's mesh stiffness against the healthy set over the "
            "carrier revolution, per crack case: the dips are the passages of the "
            "cracked tooth",
        )
    if rows:
        rep.table(
            ["case", "mesh", "planet", "passages", "carrier angle of each (deg)"],
            rows,
            caption="Where the cracked tooth meets each planet during the tabulated "
            "revolutions (thesis: sun crack 76.4° apart, planet crack 141.8° apart)",
        )


PHASING = Stage(
    name="phasing",
    title="Per-planet mesh stiffness",
    version="1",
    code=("oxgear.study.phasing", "oxgear.study.stages.phasing"),
    plan=plan,
    compute=compute,
    summarize=summarize,
    findings=findings,
    render=render,
    description="phases the pair curves onto every planet over carrier revolutions",
)

__all__ = ["PHASING"]

"""Stage ``diagnostics``: measures every simulated sensor signal as on a rig
(:mod:`oxgear.study.signals`) and runs the thesis's diagnostics on it
(:mod:`oxgear.study.analysis`).

Units: one per signal that an upstream unit declares in ``Unit.signals`` (id
``<stage>/<unit id>/<signal>``, labels inherited plus ``sensor``). With no
signal-producing stage in the pipeline it plans nothing, and the report says so.
"""

from __future__ import annotations

import numpy as np

from ..analysis import AnalysisSettings, analyze
from ..signals import RigOptions, measure
from ..stage import Stage, StageData, Unit

SIGNAL_STAGES_NOTE = (
    "No stage in this build simulates a signal: the torsional (carrier speed) and ring "
    "transducer signals come from the planetary dynamics and flexible-ring stages. When "
    "they are part of the pipeline, this section shows, per support and sensor, the "
    "statistics of Tables 7.1/7.2, the fault-order levels of §7.2.1, spectra in carrier "
    "orders, envelope, AM/PM and Wigner–Ville maps for every crack case."
)


def plan(cfg, upstream) -> list[Unit]:
    ps = cfg.planetary_set()
    settings = AnalysisSettings.from_config(cfg["diagnostics"], ps).__dict__
    settings["residual_extra_orders"] = list(settings["residual_extra_orders"])
    rig = RigOptions.from_config(cfg["sensors"]).__dict__
    units = []
    for stage_name, stage_units in upstream.items():
        for u in stage_units:
            for sig in u.signals:
                units.append(
                    Unit(
                        f"{stage_name}/{u.id}/{sig}",
                        {"signal": sig, "rig": rig, "analysis": settings},
                        needs={"source": (stage_name, u.id)},
                        labels=dict(u.labels) | {"sensor": sig, "source": stage_name},
                    )
                )
    return units


def compute(unit: Unit, inputs) -> dict:
    p = unit.params
    a = dict(p["analysis"])
    a["residual_extra_orders"] = tuple(a["residual_extra_orders"])
    m = measure(inputs["source"][p["signal"]], RigOptions(**p["rig"]))
    return {"measurement": m} | analyze(m, AnalysisSettings(**a))


def _groups(data: StageData) -> dict[tuple, list]:
    groups: dict[tuple, list] = {}
    for ud in data.units:
        lab = ud.unit.labels
        groups.setdefault((lab["source"], lab.get("support", "-"), lab["sensor"]), []).append(ud)
    return groups


def summarize(cfg, data: StageData) -> dict:
    out = {}
    for ud in data.units:
        st = ud.outputs["statistics"]
        name = ud.unit.id.replace("/", ".")
        for sig in ("raw", "residual"):
            for k in ("std", "kurtosis", "crest_factor"):
                out[f"{name}.{sig}.{k}"] = st[sig][k]
        for h, db in ud.outputs["levels"]["mesh"].items():
            out[f"{name}.mesh_harmonic_{h}_db"] = db
    return out


def _case(ud) -> str:
    return ud.unit.labels.get("case", ud.unit.id)


def _member(case: str) -> str | None:
    return {
        "sun": "sun",
        "planet_sun_side": "planet",
        "planet_ring_side": "planet",
        "ring": "ring",
    }.get(case)


def findings(cfg, data: StageData, numbers: dict) -> list[str]:
    if not data.units:
        return [
            "No signal was simulated in this build, so no crack could be looked for in a "
            "signal yet (see Not in this build)."
        ]
    out = []
    for (_source, support, sensor), units in _groups(data).items():
        cols = {_case(u): u for u in units}
        h = cols.get("healthy")
        if h is None:
            continue
        bits = []
        for case, u in cols.items():
            member = _member(case)
            if member is None:
                continue
            std = (
                u.outputs["statistics"]["residual"]["std"]
                / h.outputs["statistics"]["residual"]["std"]
            )
            rise = max(
                a["db"] - b["db"]
                for a, b in zip(
                    u.outputs["levels"]["faults"][member],
                    h.outputs["levels"]["faults"][member],
                    strict=True,
                )
            )
            fm4 = u.outputs["statistics"]["residual"]["kurtosis"]
            bits.append(
                f"{case}: residual STD ×{std:.2f}, FM4 {fm4:.2f}, fault orders {rise:+.1f} dB"
            )
        if bits:
            fm4_h = h.outputs["statistics"]["residual"]["kurtosis"]
            out.append(
                f"{sensor} signal, {support} support, against healthy (FM4 {fm4_h:.2f}): "
                + "; ".join(bits)
                + "."
            )
    return out


def _render_group(rep, key, units, cfg) -> None:
    import matplotlib.pyplot as plt

    source, support, sensor = key
    unit = units[0].outputs["measurement"].unit
    rep.heading(f"{sensor} signal, {support} support ({source} stage)", level=3)
    cols = {_case(u): u for u in units}
    for sig, caption in (
        ("raw", "Raw record (cf. thesis Table 7.1)"),
        ("residual", "Residual, mesh harmonics removed (cf. Table 7.2; FM4 = kurtosis)"),
    ):
        rows = [
            [stat] + [c.outputs["statistics"][sig][stat] for c in cols.values()]
            for stat in ("mean", "std", "skewness", "kurtosis", "crest_factor")
        ]
        rep.table(["statistic", *cols], rows, caption=caption)
    healthy = cols.get("healthy")
    rows = []
    for case, u in cols.items():
        member = _member(case)
        if member is None:
            continue
        for lv in u.outputs["levels"]["faults"][member]:
            ref = (
                "-"
                if healthy is None
                else next(
                    x["db"]
                    for x in healthy.outputs["levels"]["faults"][member]
                    if x["bin_order"] == lv["bin_order"]
                )
            )
            rows.append([case, f"{lv['order']:.2f}", lv["bin_order"], lv["db"], ref])
    if rows:
        rep.table(
            ["case", "fault order", "bin", "level (dB)", "healthy (dB)"],
            rows,
            caption="RMS spectrum at the fault orders m·fm ± n·f_fault (thesis §7.2.1)",
        )
    n = len(cols)
    fig, axes = plt.subplots(n, 3, figsize=(16, 2.4 * n + 0.8), layout="constrained", squeeze=False)
    zr = units[0].unit.params["analysis"]["mesh_order"]
    for row, (case, u) in zip(axes, cols.items(), strict=True):
        o = u.outputs
        deg = 360.0 * np.arange(o["angle_record"].size) / o["angle_record"].size
        row[0].plot(deg, o["angle_record"], lw=0.6, label="record")
        row[0].plot(
            deg,
            o["residual"] + np.mean(o["angle_record"]) - np.mean(o["residual"]),
            lw=0.6,
            label="residual (+ mean)",
        )
        row[0].set_ylabel(f"{case} ({unit})")
        row[0].legend(fontsize="x-small")
        orders = np.arange(o["spectrum_db"].size)
        keep = orders <= 3.5 * zr
        row[1].plot(orders[keep], o["spectrum_db"][keep], lw=0.6, label="RMS spectrum")
        member = _member(case)
        if member:
            fo = [x["order"] for x in o["levels"]["faults"][member]]
            row[1].plot(
                fo,
                [o["spectrum_db"][round(x)] for x in fo],
                "rv",
                ms=4,
                label=f"{member} fault orders",
            )
        row[1].set_ylabel(f"dB re 1 {unit}")
        row[1].legend(fontsize="x-small")
        row[2].plot(deg, o["am"] / np.mean(o["am"]), lw=0.7, label="AM / mean")
        row[2].plot(deg, 1.0 + o["pm"], lw=0.7, label="1 + PM (rad)")
        row[2].set_ylabel("modulation (1)")
        row[2].legend(fontsize="x-small")
    for ax, xl in zip(
        axes[-1], ("carrier angle (deg)", "carrier order", "carrier angle (deg)"), strict=True
    ):
        ax.set_xlabel(xl)
    slug = f"diagnostics_{source}_{support}_{sensor}".replace("/", "_")
    rep.figure(
        fig,
        slug,
        f"{sensor}, {support} support: record and residual, RMS order spectrum "
        "with the fault orders, AM/PM about the demodulated mesh harmonic, per case",
    )
    if all("wigner_ville" in u.outputs for u in cols.values()):
        fig, axes = plt.subplots(
            1, n, figsize=(4 * n + 1, 3.6), layout="constrained", squeeze=False
        )
        maps = {c: np.abs(np.asarray(u.outputs["wigner_ville"].values)) for c, u in cols.items()}
        top = 10 * np.log10(max(float(m.max()) for m in maps.values()) or 1.0)
        for ax, (case, u) in zip(axes[0], cols.items(), strict=True):
            tf = u.outputs["wigner_ville"]
            with np.errstate(divide="ignore"):
                db = 10 * np.log10(maps[case])
            mesh = ax.pcolormesh(
                360 * tf.time, tf.frequency, db, shading="auto", vmin=top - 60, vmax=top
            )
            ax.set_ylim(0, 3 * zr)
            ax.set_title(case, fontsize=9)
            ax.set_xlabel("carrier angle (deg)")
        fig.colorbar(mesh, ax=axes[0].tolist(), label=f"|W| (dB re 1 {unit}²)")
        axes[0][0].set_ylabel("carrier order")
        rep.figure(
            fig,
            slug + "_wvd",
            "Pseudo Wigner–Ville distribution of the residual, "
            "per case (colour: |energy density| in dB, 60 dB range, common scale)",
        )


def render(rep, cfg, data: StageData, numbers: dict) -> None:
    rep.heading("Diagnostics")
    if not data.units:
        rep.paragraph(SIGNAL_STAGES_NOTE)
        return
    s = cfg["sensors"]
    rep.paragraph(
        f"Each signal is measured at {s['sample_rate']:g} Hz with noise {s['noise']:g} × its "
        f"STD, speed fluctuation {s['speed_fluctuation']:g} at {s['speed_fluctuation_hz']:g} Hz "
        f"and a {s['tacho_pulses_per_rev']}-pulse carrier tachometer; the tachometer gives the "
        f"carrier angle, {cfg['diagnostics.average_revolutions']} revolution(s) are resampled "
        f"to {cfg['diagnostics.samples_per_rev']} points and analysed."
    )
    for key, units in _groups(data).items():
        _render_group(rep, key, units, cfg)


DIAGNOSTICS = Stage(
    name="diagnostics",
    title="Diagnostics",
    version="1",
    code=(
        "oxgear.diagnostics",
        "oxgear.study.signals",
        "oxgear.study.analysis",
        "oxgear.study.stages.diagnostics",
    ),
    plan=plan,
    compute=compute,
    summarize=summarize,
    findings=findings,
    render=render,
    description="measures every simulated signal and runs the thesis's diagnostics on it",
)

__all__ = ["DIAGNOSTICS"]

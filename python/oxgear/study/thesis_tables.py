"""The thesis's diagnostic tables rebuilt from the study's analysed signals, next to
the thesis's values (:mod:`oxgear.study.thesis_values`): Tables 4.4/4.5 (spur pair,
Model I vs II), 7.1/7.2 (carrier speed statistics and FM4), the fault-order levels
of §7.2.1, the pin support's orders (§7.3) and the ring transducer's sidebands.

Every function takes ``units``: a list of ``(labels, outputs)`` of diagnostics units
(labels as the diagnostics stage gives them: source, group, sensor, case, support,
model, bearings) and returns JSON rows; a table whose units are not in the study
comes back empty.
"""

from __future__ import annotations

from . import thesis_values as tv

__all__ = [
    "fault_levels",
    "pin_orders",
    "ring_sidebands",
    "table_4_4",
    "table_4_5",
    "table_7_1",
    "table_7_2",
]

STATS = ("mean", "std", "skewness", "kurtosis", "crest_factor")


def _pick(units, **labels) -> dict:
    """Outputs by case of the units whose labels match."""
    return {
        lab["case"]: out for lab, out in units if all(lab.get(k) == v for k, v in labels.items())
    }


def _spur(units) -> dict:
    """(sensor, model) → outputs of the cracked pinion on the softest bearings."""
    spur = [(lab, out) for lab, out in units if lab.get("source") == "spur_dynamics"]
    if not spur:
        return {}
    soft = min(float(lab["bearings"]) for lab, _ in spur)
    return {
        (lab["sensor"], lab["model"]): out
        for lab, out in spur
        if float(lab["bearings"]) == soft and lab["case"] == "cracked"
    }


def table_4_4(units) -> list[dict]:
    """Raw statistics of the spur signals' TSA, per signal and model."""
    rows = []
    for (sensor, m), out in sorted(_spur(units).items()):
        thesis = tv.TABLE_4_4.get((sensor, m), {})
        for stat in STATS:
            rows.append(
                {
                    "signal": sensor,
                    "model": m,
                    "statistic": stat,
                    "ours": out["statistics"]["raw"][stat],
                    "thesis": thesis.get(stat),
                }
            )
    return rows


def table_4_5(units) -> list[dict]:
    """Kurtosis of the spur signals' envelope, AM, PM and residual."""
    rows = []
    for (sensor, m), out in sorted(_spur(units).items()):
        thesis = tv.TABLE_4_5.get((sensor, m), {})
        for kind in ("envelope", "am", "pm", "residual"):
            rows.append(
                {
                    "signal": sensor,
                    "model": m,
                    "kurtosis_of": kind,
                    "ours": out["statistics"][kind]["kurtosis"],
                    "thesis": thesis.get(kind),
                }
            )
    return rows


def _planetary_table(units, which: str, thesis: dict) -> list[dict]:
    cases = _pick(units, source="dynamics", support="uniform", sensor="torsional")
    rows = []
    for stat, values in thesis.items():
        for case, t in zip(tv.CASES, values, strict=True):
            if case in cases:
                rows.append(
                    {
                        "statistic": stat,
                        "case": case,
                        "ours": cases[case]["statistics"][which][stat],
                        "thesis": t,
                    }
                )
    return rows


def table_7_1(units) -> list[dict]:
    """Raw carrier speed statistics, uniform support, per case."""
    return _planetary_table(units, "raw", tv.TABLE_7_1)


def table_7_2(units) -> list[dict]:
    """Residual carrier speed statistics (FM4 = kurtosis), uniform support."""
    return _planetary_table(units, "residual", tv.TABLE_7_2)


def _level(out, order: float) -> float:
    return float(out["spectrum_db"][round(order)])


def fault_levels(units) -> list[dict]:
    """The carrier speed's RMS level at the thesis's fault orders (§7.2.1, uniform;
    §7.3.1, pins), faulty and healthy, ours and the thesis's, and the mesh harmonic
    the thesis lists with them. A one-revolution record has whole orders only: the
    level is read at the bin the thesis prints (e.g. 201 for 198 + 99/39)."""
    rows = []
    for support, thesis, mesh_h, mesh_thesis in (
        ("uniform", tv.FAULT_LEVELS, 2, dict(zip(tv.CASES, tv.MESH_2_DB, strict=True))),
        ("pins", tv.PINS_FAULT_LEVELS, 1, tv.PINS_MESH_1_DB),
    ):
        cases = _pick(units, source="dynamics", support=support, sensor="torsional")
        healthy = cases.get("healthy")
        if healthy is None:
            continue
        for case, out in cases.items():
            mesh_order = 99.0 * mesh_h
            rows.append(
                {
                    "support": support,
                    "case": case,
                    "order": f"{mesh_order:g} (mesh × {mesh_h})",
                    "ours": _level(out, mesh_order),
                    "ours_healthy": _level(healthy, mesh_order),
                    "thesis": mesh_thesis.get(case),
                    "thesis_healthy": mesh_thesis.get("healthy"),
                }
            )
            for printed, exact, faulty, base in thesis.get(case, []):
                rows.append(
                    {
                        "support": support,
                        "case": case,
                        "order": f"{printed} ({exact:.2f})",
                        "ours": _level(out, printed),
                        "ours_healthy": _level(healthy, printed),
                        "thesis": faulty,
                        "thesis_healthy": base,
                    }
                )
    return rows


def pin_orders(units, orders, mesh_order: float) -> list[dict]:
    """Levels at the pin orders relative to the mesh order's, healthy set, per signal
    and support (thesis §7.3.1: order 33 nearly as strong as the mesh with pins;
    §7.3.2: order 11 and its harmonics, especially 55, at the ring transducer)."""
    rows = []
    for lab, out in units:
        if lab.get("case") != "healthy" or lab.get("source") not in ("dynamics", "ring"):
            continue
        mesh = _level(out, mesh_order)
        rows.append(
            {
                "signal": lab["sensor"],
                "support": lab.get("support"),
                "mesh_db": mesh,
                "relative_db": {f"{o:g}": _level(out, o) - mesh for o in orders},
            }
        )
    return rows


def ring_sidebands(units) -> list[dict]:
    """The ring transducers' planet-pass sidebands fm ± N·fc (healthy): levels and the
    asymmetry upper − lower (thesis: symmetric on the uniform support and on a pin,
    102 above 96 at the 3rd tooth and mid-bay)."""
    rows = []
    for lab, out in units:
        if lab.get("source") != "ring" or lab.get("case") != "healthy":
            continue
        sb = out["levels"].get("planet_pass_sidebands")
        if sb:
            rows.append(
                {
                    "signal": lab["sensor"],
                    "support": lab.get("support"),
                    "lower_db": sb["lower"],
                    "mesh_db": sb["mesh"],
                    "upper_db": sb["upper"],
                    "asymmetry_db": sb["upper"] - sb["lower"],
                }
            )
    return rows

"""Which crack each signal shows, and by which method: every cracked unit's
indicators against the healthy unit of the same signal, support and model, decided
by documented thresholds (the study's ``[detectability]`` table):

================  ============================================================
method            seen when
================  ============================================================
fault orders      the largest level at the member's fault orders rises by more
                  than ``fault_order_rise_db`` over healthy
residual          the residual's STD exceeds ``residual_std_ratio`` × healthy
FM4               the residual's kurtosis differs from healthy by more than
                  ``kurtosis_change`` (either way: the thesis's sun crack lowers it)
envelope, AM, PM  the kurtosis of the narrowband envelope, the amplitude or the
                  phase modulation differs by more than ``kurtosis_change``
================  ============================================================

The verdict is "yes" with the methods that see it, or "no".
"""

from __future__ import annotations

__all__ = ["METHODS", "indicators", "seen_by"]

METHODS = ("fault orders", "residual", "FM4", "envelope", "AM", "PM")


def _kurt(out, kind: str) -> float:
    return float(out["statistics"][kind]["kurtosis"])


def indicators(out: dict, ref: dict, member: str) -> dict:
    """The indicator changes of ``out`` against ``ref`` (analysis outputs with
    ``statistics`` and ``levels``)."""
    rise = float("nan")
    if member in out.get("levels", {}).get("faults", {}):
        rise = max(
            a["db"] - b["db"]
            for a, b in zip(
                out["levels"]["faults"][member], ref["levels"]["faults"][member], strict=True
            )
        )
    std = out["statistics"]["residual"]["std"] / ref["statistics"]["residual"]["std"]
    return {
        "fault_order_rise_db": rise,
        "residual_std_ratio": float(std),
        "fm4_change": _kurt(out, "residual") - _kurt(ref, "residual"),
        "envelope_kurtosis_change": _kurt(out, "envelope") - _kurt(ref, "envelope"),
        "am_kurtosis_change": _kurt(out, "am") - _kurt(ref, "am"),
        "pm_kurtosis_change": _kurt(out, "pm") - _kurt(ref, "pm"),
    }


def seen_by(ind: dict, thresholds: dict) -> list[str]:
    """The methods whose indicator passes its threshold."""
    k = thresholds["kurtosis_change"]
    tests = {
        "fault orders": ind["fault_order_rise_db"] > thresholds["fault_order_rise_db"],
        "residual": ind["residual_std_ratio"] > thresholds["residual_std_ratio"],
        "FM4": abs(ind["fm4_change"]) > k,
        "envelope": abs(ind["envelope_kurtosis_change"]) > k,
        "AM": abs(ind["am_kurtosis_change"]) > k,
        "PM": abs(ind["pm_kurtosis_change"]) > k,
    }
    return [m for m in METHODS if tests[m]]  # a NaN indicator passes nothing

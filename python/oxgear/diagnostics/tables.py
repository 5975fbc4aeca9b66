"""Statistics tables like the thesis's Tables 4.4, 7.1 and 7.2: one column per
signal, one row per statistic.

Rows (``STATISTICS``): mean; std (N − 1, MATLAB); skewness and kurtosis (population
moments, kurtosis 3 for Gaussian noise); crest factor of the fluctuation
``max|x − x̄| / RMS(x − x̄)`` (the thesis tabulates signals with a large mean, e.g. the
carrier speed at 27.6 rad/s, whose crest factors of 3-4 are only possible about the
mean). Any indicator of :mod:`~oxgear.diagnostics.indicators` taking one signal may
be added by name, and a row can be any callable.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .. import _validate as v
from ..errors import InputError
from . import _checks as c
from . import indicators as ind


def _mean(x) -> float:
    u, e = c.unit(ind._sig(x))  # the mean of values near the float limit overflows
    return c.rescale("x", "mean", np.mean(u), e)


def _crest_about_mean(x) -> float:
    return ind.crest_factor(x, remove_mean=True)


STATISTICS: dict[str, Callable] = {
    "mean": _mean,
    "std": ind.std,
    "skewness": ind.skewness,
    "kurtosis": ind.kurtosis,
    "crest_factor": _crest_about_mean,
}
_EXTRA = ("rms", "fm4", "m6a", "m8a", "na4")


@dataclass(frozen=True)
class StatisticsTable:
    """Values ``values[row, column]`` of statistics (rows) of signals (columns)."""

    rows: tuple[str, ...]
    columns: tuple[str, ...]
    values: np.ndarray

    def __getitem__(self, key: tuple[str, str]) -> float:
        row, col = key
        return float(self.values[self.rows.index(row), self.columns.index(col)])

    def as_dict(self) -> dict[str, dict[str, float]]:
        """``{column: {row: value}}``."""
        return {
            col: {row: float(self.values[i, j]) for i, row in enumerate(self.rows)}
            for j, col in enumerate(self.columns)
        }

    def to_markdown(self, digits: int = 4) -> str:
        """A Markdown table, values to ``digits`` significant digits."""
        head = "| | " + " | ".join(self.columns) + " |"
        sep = "|---" * (len(self.columns) + 1) + "|"
        lines = [head, sep]
        for i, row in enumerate(self.rows):
            cells = " | ".join(f"{val:.{digits}g}" for val in self.values[i])
            lines.append(f"| {row} | {cells} |")
        return "\n".join(lines)

    def to_dataframe(self):
        """A ``pandas.DataFrame`` (rows × columns)."""
        import pandas as pd

        return pd.DataFrame(self.values, index=list(self.rows), columns=list(self.columns))


def statistics_table(
    signals: Mapping[str, object], rows: Sequence[str | tuple[str, Callable]] | None = None
) -> StatisticsTable:
    """Statistics of each named signal.

    Parameters
    ----------
    signals : mapping of str to array_like
        Column name → signal (e.g. ``{"healthy": x0, "sun crack": x1}``).
    rows : sequence, optional
        Row names from ``STATISTICS`` or ``rms, fm4, m6a, m8a, na4``, or
        ``(name, callable)`` pairs; default: mean, std, skewness, kurtosis, crest factor.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(1000) / 1000
    >>> t = dx.statistics_table({"tone": 27.6 + np.sin(th)})
    >>> round(t["kurtosis", "tone"], 12), round(t["crest_factor", "tone"], 12)
    (1.5, 1.414213562373)
    """
    if not isinstance(signals, Mapping) or not signals:
        raise InputError(
            f"signals = {v.describe(signals)}: needs a mapping of at least one named signal"
        )
    specs = [_row(r) for r in _rows(rows)]
    columns = {}
    for key, sig in signals.items():
        # Each signal checked under its own name, so that an error says which one.
        columns[key] = c.signal(f"signals[{key!r}]", sig, min_length=1)
    values = np.empty((len(specs), len(columns)))
    for i, (row, fn) in enumerate(specs):
        for j, (key, sig) in enumerate(columns.items()):
            try:
                values[i, j] = fn(sig)
            except InputError as e:
                raise type(e)(f"signals[{key!r}] (row {row!r}): {e}") from None
    return StatisticsTable(tuple(n for n, _ in specs), tuple(signals), values)


def _rows(rows) -> Sequence:
    """The row specs; None or an empty list: the default rows."""
    is_list = isinstance(rows, Sequence) and not isinstance(rows, str)
    if rows is None or (is_list and len(rows) == 0):
        return tuple(STATISTICS)
    if not is_list:
        raise InputError(
            f"rows = {v.describe(rows)}: must be a non-empty list of statistic names or "
            f"(name, callable) pairs"
        )
    return rows


def _row(r) -> tuple[str, Callable]:
    """A row spec: a known statistic's name, or a (name, callable) pair."""
    if isinstance(r, tuple):
        if len(r) != 2 or not isinstance(r[0], str) or not callable(r[1]):
            raise InputError(f"rows: {v.describe(r)} is not a (name, callable) pair")
        return r
    if isinstance(r, str) and r in STATISTICS:
        return r, STATISTICS[r]
    if isinstance(r, str) and r in _EXTRA:
        return r, getattr(ind, r)
    raise InputError(
        f"rows: unknown statistic {v.describe(r)}; known: {', '.join([*STATISTICS, *_EXTRA])}"
    )

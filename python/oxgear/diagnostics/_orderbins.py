"""Order bins of an angle-domain record.

A record of ``n`` samples over ``revolutions`` whole revolutions has its real-FFT
bin ``k`` at order ``k / revolutions`` (cycles per revolution) exactly: periodic
components fall on bins, so they can be removed or kept by zeroing bins, with no
leakage and no filter transient. The highest order is the Nyquist order
``(n // 2) / revolutions``.
"""

from __future__ import annotations

import numpy as np

from .. import _validate as v
from ..errors import InputError
from . import _checks as c

#: How far (in bins) an order may sit from a bin and still be "on" it.
ON_BIN = 1e-6


def record(name: str, x, revolutions) -> tuple[np.ndarray, int]:
    """An angle-domain record and its (integer) number of revolutions."""
    a = c.signal(name, x, min_length=4)
    r = v.integer("revolutions", revolutions, lo=1)
    if r > a.size:
        # Fewer samples than revolutions resolves no order at all (and a huge count
        # would overflow numpy's integers).
        raise InputError(
            f"revolutions = {r}: must be <= {a.size}, the samples of {name} (at least one "
            f"sample per revolution)"
        )
    return a, r


def nyquist_order(n: int, revolutions: int) -> float:
    return (n // 2) / revolutions


def harmonic_orders(
    order: float, num_harmonics: int | None, nyquist: float, name: str = "num_harmonics"
) -> np.ndarray:
    """order·(1..num_harmonics); all harmonics up to Nyquist when None."""
    top = int(np.floor(nyquist / order * (1 + 1e-12))) if num_harmonics is None else num_harmonics
    if num_harmonics is not None and num_harmonics * order > nyquist * (1 + 1e-12):
        raise InputError(
            f"{name} = {num_harmonics}: harmonic {num_harmonics} of order {order:g} "
            f"is above the Nyquist order {nyquist:g} (pass None for all harmonics below it)"
        )
    return order * np.arange(1, top + 1)


def bins_of(orders: np.ndarray, n: int, revolutions: int, bandwidth_orders: float | None):
    """Indices of the rfft bins holding ``orders`` (all bins within ±bandwidth/2 of
    each order when a bandwidth is given; otherwise the exact bin, which must exist)."""
    n_bins = n // 2 + 1
    pos = np.asarray(orders, float) * revolutions
    pos = pos[(pos >= -0.5) & (pos <= n_bins - 1 + 0.5)]
    if bandwidth_orders is None:
        k = np.rint(pos)
        off = np.abs(pos - k) > ON_BIN
        if np.any(off):
            o = pos[off][0] / revolutions
            raise InputError(
                f"order {o:g} falls between the bins of a record of {revolutions} "
                f"revolution(s) (bin {o * revolutions:.6g}): use a record of more "
                f"revolutions, or give bandwidth_orders"
            )
        return np.unique(k.astype(np.intp))
    half = 0.5 * bandwidth_orders * revolutions
    # Each band clipped to the bins that exist before it is converted to integers (a
    # huge bandwidth would overflow them), then marked on a coverage count: memory in
    # the number of bins, however wide or many the bands.
    lo = np.clip(np.ceil(pos - half - ON_BIN), 0, n_bins).astype(np.intp)
    hi = np.clip(np.floor(pos + half + ON_BIN), -1, n_bins - 1).astype(np.intp)
    keep = lo <= hi
    edges = np.zeros(n_bins + 1, np.intp)
    np.add.at(edges, lo[keep], 1)
    np.add.at(edges, hi[keep] + 1, -1)
    return np.flatnonzero(np.cumsum(edges[:-1]) > 0)


def bandwidth(value) -> float | None:
    return None if value is None else v.real("bandwidth_orders", value, lo=0.0)

"""Regular, residual and difference signals by exact order-bin removal.

Definitions (a record of ``revolutions`` whole revolutions; orders per revolution):

* **regular** ``y``: the listed orders and their harmonics, plus the shaft order 1
  and its harmonics (MATLAB: order 1 is always implied). The mean is not in ``y``.
* **residual** ``r = x − y``: everything else, the mean included, so
  ``regular + residual == x`` exactly.
* **difference** ``d``: the residual less the first ``num_sidebands`` sidebands
  ``h·o ± j·sideband_spacing`` about every listed-order harmonic ``h·o``.

``num_harmonics=None`` keeps every harmonic of the listed orders below the Nyquist
order. The shaft order gets ``shaft_harmonics`` harmonics: by default as many as
``num_harmonics``, or only the fundamental when ``num_harmonics`` is None (every
integer order is a shaft harmonic, so "all" would leave nothing); 0 leaves the shaft
orders alone, as the thesis does for its carrier-order records.

The removal zeros the exact bins of those orders (a periodic component occupies one
bin), or every bin within ±``bandwidth_orders``/2 of each one when a bandwidth is
given, e.g. for orders that do not fall on a bin.
"""

from __future__ import annotations

import numpy as np
from scipy import fft as sfft

from .. import _validate as v
from . import _checks as c
from . import _orderbins as ob


def _removal_bins(
    n: int,
    revolutions: int,
    orders,
    num_harmonics,
    shaft_harmonics,
    num_sidebands: int,
    sideband_spacing: float,
    bandwidth_orders,
) -> tuple[np.ndarray, np.ndarray]:
    """(bins of the regular signal, bins of the sidebands of the difference signal)."""
    nyq = ob.nyquist_order(n, revolutions)
    listed = c.positive_orders("orders", orders, nyq, 1 / revolutions)
    nh = None if num_harmonics is None else c.count("num_harmonics", num_harmonics, lo=1)
    if shaft_harmonics is None:
        shaft_harmonics = 1 if nh is None else nh
    sh = c.count("shaft_harmonics", shaft_harmonics, lo=0)
    bw = ob.bandwidth(bandwidth_orders)
    mesh = np.concatenate([ob.harmonic_orders(o, nh, nyq) for o in listed])
    shaft = ob.harmonic_orders(1.0, sh, nyq, "shaft_harmonics") if sh else np.empty(0)
    regular = ob.bins_of(np.concatenate([mesh, shaft]), n, revolutions, bw)
    sidebands = np.empty(0, np.intp)
    if num_sidebands:
        # Every harmonic gets 2·num_sidebands candidate orders: refused up front when
        # they would not fit (bins_of then keeps the distinct bins, at most n_bins).
        c.memory(
            f"num_sidebands = {num_sidebands} about {mesh.size} harmonic(s)",
            mesh.size * 2 * num_sidebands * 8 * 4,
            c.DEFAULT_MAX_MEMORY,
            "fewer sidebands or harmonics",
        )
        j = sideband_spacing * np.arange(1, num_sidebands + 1)
        sb = (mesh[:, None] + np.concatenate([-j, j])[None, :]).ravel()
        sidebands = ob.bins_of(sb[sb > 0], n, revolutions, bw)
    return regular, np.setdiff1d(sidebands, regular)


def _regular(ta, orders, num_harmonics, shaft_harmonics, revolutions, bandwidth_orders):
    """The record and the bins of its regular signal."""
    x, r = ob.record("ta", ta, revolutions)
    reg, _ = _removal_bins(
        x.size, r, orders, num_harmonics, shaft_harmonics, 0, 1.0, bandwidth_orders
    )
    return x, reg


def _keep_bins(x: np.ndarray, bins: np.ndarray) -> np.ndarray:
    spec = sfft.rfft(x)
    kept = np.zeros_like(spec)
    kept[bins] = spec[bins]
    return sfft.irfft(kept, x.size)


def _zero_bins(x: np.ndarray, bins: np.ndarray) -> np.ndarray:
    spec = sfft.rfft(x)
    spec[bins] = 0.0
    return sfft.irfft(spec, x.size)


def tsa_regular(
    ta,
    orders,
    num_harmonics: int | None = None,
    *,
    shaft_harmonics: int | None = None,
    revolutions: int = 1,
    bandwidth_orders: float | None = None,
) -> np.ndarray:
    """The regular signal: the listed orders, the shaft order and their harmonics.

    Parameters
    ----------
    ta : array_like
        Angle-domain record (e.g. a TSA) over ``revolutions`` whole revolutions.
    orders : float or sequence of float
        Orders per revolution to keep (e.g. the mesh order, the tooth count).
    num_harmonics : int, optional
        Harmonics of each listed order (None: all below the Nyquist order).
    shaft_harmonics : int, optional
        Harmonics of the shaft order 1 (see the module docstring).
    revolutions : int
        Revolutions the record holds.
    bandwidth_orders : float, optional
        Total width (orders) of the band kept about each order; default: exact bins.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(23 * th) + 0.1 * np.sin(7 * th)
    >>> y = dx.tsa_regular(x, [23], shaft_harmonics=0)
    >>> bool(np.allclose(y, np.sin(23 * th)))
    True
    """
    x, reg = _regular(ta, orders, num_harmonics, shaft_harmonics, revolutions, bandwidth_orders)
    return _keep_bins(x, reg)


def tsa_residual(
    ta,
    orders,
    num_harmonics: int | None = None,
    *,
    shaft_harmonics: int | None = None,
    revolutions: int = 1,
    bandwidth_orders: float | None = None,
) -> np.ndarray:
    """The residual signal ``ta − tsa_regular(ta, ...)`` (same parameters).

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(23 * th) + 0.1 * np.sin(7 * th)
    >>> r = dx.tsa_residual(x, [23], shaft_harmonics=0)
    >>> bool(np.allclose(r, 0.1 * np.sin(7 * th)))
    True
    """
    x, reg = _regular(ta, orders, num_harmonics, shaft_harmonics, revolutions, bandwidth_orders)
    return _zero_bins(x, reg)


def tsa_difference(
    ta,
    orders,
    num_harmonics: int | None = None,
    num_sidebands: int = 1,
    *,
    sideband_spacing: float = 1.0,
    shaft_harmonics: int | None = None,
    revolutions: int = 1,
    bandwidth_orders: float | None = None,
) -> np.ndarray:
    """The difference signal: the residual less ``num_sidebands`` sidebands
    (spaced ``sideband_spacing`` orders, the shaft order by default; the planet-pass
    order N for a ring-mounted sensor) about every listed-order harmonic.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.sin(23 * th) + 0.5 * np.sin(24 * th) + 0.1 * np.sin(7 * th)
    >>> d = dx.tsa_difference(x, [23], shaft_harmonics=0)
    >>> bool(np.allclose(d, 0.1 * np.sin(7 * th)))
    True
    """
    x, r = ob.record("ta", ta, revolutions)
    # More sidebands than the record has bins cannot all be distinct orders.
    ns = c.count("num_sidebands", num_sidebands, lo=0, hi=x.size // 2 + 1)
    spacing = v.positive("sideband_spacing", sideband_spacing)
    reg, sb = _removal_bins(
        x.size, r, orders, num_harmonics, shaft_harmonics, ns, spacing, bandwidth_orders
    )
    return _zero_bins(x, np.concatenate([reg, sb]))

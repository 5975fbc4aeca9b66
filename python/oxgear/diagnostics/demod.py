"""Narrowband envelope and amplitude / phase demodulation about a mesh harmonic
(McFadden 1986), on angle-domain records.

The band ``[center − bandwidth/2, center + bandwidth/2]`` (orders, edges included) of
the record's spectrum is kept on the positive orders only and doubled: the inverse
FFT is the analytic signal ``z`` of the band-passed record. Then

* envelope / amplitude modulation: ``|z|`` (in the unit of the record);
* phase modulation: ``unwrap(arg z) − 2π·center·θ/2π``, the carrier's linear phase
  removed exactly, then the mean removed (rad). ``detrend="linear"`` removes a
  least-squares line instead, for a carrier order that is not known exactly (note
  that a least-squares line also takes a share of a slow modulation).

For the thesis's narrowband envelope of the sidebands alone, pass the residual
signal (mesh harmonics removed) to :func:`envelope`.
"""

from __future__ import annotations

import numpy as np
from scipy import fft as sfft
from scipy.signal import detrend as _detrend

from .. import _validate as v
from ..errors import InputError
from . import _checks as c
from . import _orderbins as ob

DETRENDS = ("carrier", "linear")


def analytic_band(ta, center_order, bandwidth_orders, revolutions: int = 1) -> np.ndarray:
    """Analytic signal of the record band-passed about ``center_order``."""
    z, e = _scaled_band(ta, center_order, bandwidth_orders, revolutions)
    return c.rescale("ta", "analytic signal", z.real, e) + 1j * c.rescale(
        "ta", "analytic signal", z.imag, e
    )


def _scaled_band(ta, center_order, bandwidth_orders, revolutions) -> tuple[np.ndarray, int]:
    """``(z, e)``: the analytic band of the record scaled (exactly, by a power of two)
    to a peak of 1, so that its FFT cannot overflow; the band of ``ta`` is z·2**e."""
    x, r = ob.record("ta", ta, revolutions)
    centre = v.positive("center_order", center_order)
    bw = v.positive("bandwidth_orders", bandwidth_orders)
    nyq = ob.nyquist_order(x.size, r)
    lo, hi = centre - bw / 2, centre + bw / 2
    if lo <= 0:
        raise InputError(
            f"bandwidth_orders = {bw:.6g}: the band [{lo:g}, {hi:g}] about center_order = "
            f"{centre:.6g} must stay above order 0"
        )
    if hi >= nyq:
        raise InputError(
            f"center_order = {centre:.6g}, bandwidth_orders = {bw:.6g}: the band reaches "
            f"order {hi:g}, at or above the Nyquist order {nyq:g} of the record"
        )
    # The band lies strictly inside (0, Nyquist): its bins are one-sided, read from
    # the real FFT and doubled.
    k_lo = int(np.ceil((lo - ob.ON_BIN) * r))
    k_hi = int(np.floor((hi + ob.ON_BIN) * r))
    u, e = c.unit(x)
    z_spec = np.zeros(x.size, complex)
    z_spec[k_lo : k_hi + 1] = 2.0 * sfft.rfft(u)[k_lo : k_hi + 1]
    return sfft.ifft(z_spec, overwrite_x=True), e


def envelope(ta, center_order, bandwidth_orders, *, revolutions: int = 1) -> np.ndarray:
    """Narrowband envelope ``|z|`` about ``center_order`` (see the module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(2048) / 2048
    >>> x = (1 + 0.5 * np.cos(3 * th)) * np.cos(100 * th)
    >>> e = dx.envelope(x, 100, 10)
    >>> bool(np.allclose(e, 1 + 0.5 * np.cos(3 * th)))
    True
    """
    z, e = _scaled_band(ta, center_order, bandwidth_orders, revolutions)
    return c.rescale("ta", "envelope", np.abs(z), e)


def demodulate(
    ta,
    center_order,
    bandwidth_orders,
    *,
    revolutions: int = 1,
    detrend: str = "carrier",
) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude and phase modulation about ``center_order``: ``(am, pm)``.

    Parameters
    ----------
    ta : array_like
        Angle-domain record over ``revolutions`` whole revolutions.
    center_order : float
        Carrier order, e.g. a mesh harmonic (the thesis uses the 2nd or 5th).
    bandwidth_orders : float
        Total band width in orders (thesis: 98 for ±49 about the 2nd mesh harmonic).
    detrend : {"carrier", "linear"}
        How the carrier's phase ramp is removed (see the module docstring).

    Returns
    -------
    am : ndarray
        Amplitude envelope (unit of ``ta``).
    pm : ndarray
        Phase modulation (rad), zero mean.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(2048) / 2048
    >>> x = np.cos(100 * th + 0.3 * np.sin(2 * th))
    >>> am, pm = dx.demodulate(x, 100, 20)
    >>> bool(np.allclose(pm, 0.3 * np.sin(2 * th), atol=1e-6))
    True
    """
    detrend = v.choice("detrend", detrend, DETRENDS)
    # The phase does not depend on the record's scale: the scaled band gives it.
    z, e = _scaled_band(ta, center_order, bandwidth_orders, revolutions)
    # The unwrapped phase as the running sum of sample-to-sample increments: exact
    # because the band lies below Nyquist (every increment is within ±π), and about
    # three times faster than np.unwrap.
    step = np.empty(z.size)
    step[0] = np.angle(z[0])
    step[1:] = np.angle(z[1:] * np.conj(z[:-1]))
    if detrend == "carrier":
        step[1:] -= 2 * np.pi * float(center_order) * int(revolutions) / z.size
        pm = np.cumsum(step)
        pm -= pm.mean()
    else:
        pm = _detrend(np.cumsum(step), type="linear")
    return c.rescale("ta", "amplitude modulation", np.abs(z), e), pm

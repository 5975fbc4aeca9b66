"""Order spectra of angle-domain records: amplitude, RMS or power, linear or in dB.

Bin ``k`` of a record of ``revolutions`` whole revolutions is order
``k / revolutions``. A component ``A cos(o θ + φ)`` at an order ``o`` on a bin
reads ``A`` in the amplitude spectrum, ``A / √2`` in the RMS spectrum (the thesis's
"RMS spectrum in orders") and ``A² / 2`` in the power spectrum; the mean reads
itself in all three (squared for power).
"""

from __future__ import annotations

import numpy as np
from scipy import fft as sfft

from .. import _validate as v
from ..errors import InputError
from . import _checks as c
from . import _orderbins as ob

SCALES = ("amplitude", "rms", "power")
#: The amplitude (or RMS) an empty bin reads in dB: the smallest positive normal
#: float, so that a zero bin sorts below every real level yet stays finite.
DB_FLOOR = float(np.finfo(float).tiny)


def order_spectrum(
    ta,
    revolutions: int = 1,
    *,
    scale: str = "rms",
    db: bool = False,
    reference: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """One-sided order spectrum of an angle-domain record.

    Parameters
    ----------
    ta : array_like
        Record over ``revolutions`` whole revolutions.
    scale : {"rms", "amplitude", "power"}
        What each bin reads (see the module docstring).
    db : bool
        In decibels re ``reference``: 20·log10 for amplitude and RMS, 10·log10 for
        power. An empty bin (exactly zero, as MATLAB's ``mag2db`` would give −Inf)
        reads a finite floor instead: its amplitude is taken as :data:`DB_FLOOR`
        (2.2e-308, the smallest positive normal float), i.e. −6153.1 dB re 1 for
        amplitude and RMS, and the same −6153.1 dB for power (the floor squared),
        always below any level a non-empty bin can read.
    reference : float
        Reference value of the dB scale (in the unit of ``ta``, squared for power).

    Returns
    -------
    orders, values : ndarray
        Orders of the bins and the spectrum.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(512) / 512
    >>> o, s = dx.order_spectrum(2.0 * np.cos(10 * th), scale="amplitude")
    >>> float(o[10]), round(float(s[10]), 12)
    (10.0, 2.0)
    """
    x, r = ob.record("ta", ta, revolutions)
    scale = v.choice("scale", scale, SCALES)
    db = c.flag("db", db)
    ref = v.positive("reference", reference)
    # The spectrum of the record scaled (exactly) to a peak of 1, so the FFT cannot
    # overflow: amp·2**e is the spectrum of ta.
    u, e = c.unit(x)
    amp = amplitude_spectrum(u)
    if scale != "amplitude":  # power is the square of the RMS spectrum
        amp[1 : _last_two_sided_bin(x.size) + 1] /= np.sqrt(2.0)
    orders = np.arange(amp.size) / r
    if db:
        return orders, _decibels(amp, e, scale, ref)
    if scale == "power":
        return orders, c.rescale("ta", "power spectrum", amp**2, 2 * e)
    return orders, c.rescale("ta", f"{scale} spectrum", amp, e)


def _decibels(amp: np.ndarray, e: int, scale: str, ref: float) -> np.ndarray:
    """dB re ``ref`` of the spectrum amp·2**e, empty bins at the :data:`DB_FLOOR`.

    The plain formula where its ratio is a normal float; elsewhere (a power or a
    ratio to ``ref`` that would overflow or underflow) the sum of the logarithms."""
    power = scale == "power"
    with np.errstate(over="ignore", under="ignore", divide="ignore"):
        amp_phys = np.maximum(np.ldexp(amp, e), DB_FLOOR)
        ratio = (amp_phys**2 if power else amp_phys) / ref
        out = (10.0 if power else 20.0) * np.log10(ratio)
    bad = ~(np.isfinite(ratio) & (ratio >= DB_FLOOR))
    if np.any(bad):
        with np.errstate(divide="ignore"):
            log_amp = np.log10(amp[bad]) + e * np.log10(2.0)
        log_amp = np.maximum(log_amp, np.log10(DB_FLOOR))
        out[bad] = 20.0 * log_amp - (10.0 if power else 20.0) * np.log10(ref)
    return out


def _last_two_sided_bin(n: int) -> int:
    # The Nyquist bin of an even-length record has no negative-frequency twin.
    return n // 2 - 1 if n % 2 == 0 else n // 2


def amplitude_spectrum(x: np.ndarray) -> np.ndarray:
    """Peak amplitude of each one-sided bin (DC and Nyquist as they are)."""
    amp = np.abs(sfft.rfft(x)) / x.size
    amp[1 : _last_two_sided_bin(x.size) + 1] *= 2.0
    return amp


def level_at(ta, order: float, revolutions: int = 1, *, scale: str = "rms", db: bool = True):
    """The spectrum's value at one order (which must fall on a bin)."""
    x, r = ob.record("ta", ta, revolutions)
    k = ob.bins_of(np.array([v.real("order", order, lo=0.0)]), x.size, r, None)
    if k.size == 0:
        raise InputError(
            f"order = {order:.6g}: above the Nyquist order {ob.nyquist_order(x.size, r):g}"
        )
    return float(order_spectrum(x, r, scale=scale, db=db)[1][k[0]])

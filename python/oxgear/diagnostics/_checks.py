"""Boundary checks of the diagnostics package (on top of :mod:`oxgear._validate`).

Every check names the parameter, its value and the valid range, and raises an
:class:`oxgear.errors.InputError` (a ValueError) or, for a request refused on its
memory estimate, an :class:`oxgear.errors.ResourceError`.
"""

from __future__ import annotations

import math
import numbers

import numpy as np
from scipy.signal import get_window

from .. import _validate as v
from ..errors import InputError, ResourceError

#: Default ceiling for the memory a time-frequency request may use (bytes).
DEFAULT_MAX_MEMORY = 1 << 30
#: The largest count numpy can index or allocate: a Python int above it raises
#: OverflowError inside numpy, so counts are refused above it at the boundary.
INDEX_MAX = int(np.iinfo(np.intp).max)
#: Largest sample time t0 may shift by, in sample periods: beyond it the instants
#: t0 + i / fs are not resolved to 1e-3 of a sample by a float64.
T0_MAX_SAMPLES = 1e-3 / np.finfo(float).eps
_MEMORY_ADVICE = "use a larger hop, fewer frequencies or a shorter record"


class TachoWaveformError(InputError):
    """A tachometer waveform was passed where pulse times were expected."""


class DiagnosticsWarning(UserWarning):
    """Data were dropped or a result is incomplete (the message says what and why)."""


def signal(name: str, x, *, min_length: int = 2) -> np.ndarray:
    """A 1-D finite float array of at least ``min_length`` samples."""
    a = v.finite_array(name, x, ndim=1)
    if a.size < min_length:
        raise InputError(f"{name}: has {a.size} sample(s), needs at least {min_length}")
    return a


def same_length(name_a: str, a: np.ndarray, name_b: str, b: np.ndarray) -> None:
    if a.shape != b.shape:
        raise InputError(
            f"{name_b}: has {b.size} samples but {name_a} has {a.size}: they must match"
        )


def positive_orders(name: str, orders, nyquist: float, resolution: float) -> np.ndarray:
    """A non-empty 1-D list of finite orders in [resolution, nyquist] (a record of R
    revolutions resolves orders 1/R apart: nothing below 1/R can be told from the mean)."""
    is_bool = isinstance(orders, bool | np.bool_) or (
        isinstance(orders, np.ndarray) and orders.dtype == bool
    )
    if is_bool or (
        isinstance(orders, list | tuple) and any(isinstance(o, bool | np.bool_) for o in orders)
    ):
        raise InputError(f"{name} = {v.describe(orders)}: must be orders (numbers), not bool")
    o = np.atleast_1d(v.finite_array(name, orders))
    if o.ndim != 1 or o.size == 0:
        raise InputError(f"{name} = {orders!r}: must be a non-empty list of orders")
    if np.any(o <= 0):
        raise InputError(f"{name} = {o.tolist()}: orders must be > 0")
    below = o[o < resolution * (1 - 1e-9)]
    if below.size:
        raise InputError(
            f"{name} = {o.tolist()}: order(s) {below.tolist()} below the order resolution "
            f"{resolution:g} of the record (1 / revolutions)"
        )
    above = o[o > nyquist * (1 + 1e-12)]
    if above.size:
        raise InputError(
            f"{name} = {o.tolist()}: order(s) {above.tolist()} above the Nyquist order "
            f"{nyquist:g} of the record"
        )
    return o


def memory(what: str, estimate_bytes: float, limit_bytes, advice: str = _MEMORY_ADVICE) -> None:
    """Refuses up front a request whose memory estimate exceeds the limit."""
    limit = v.positive("max_memory", limit_bytes)
    if not estimate_bytes <= limit:  # also refuses an estimate that overflowed to inf
        raise ResourceError(
            f"{what} needs about {_human(estimate_bytes)}, more than max_memory = "
            f"{_human(limit)}: {advice}"
        )


def flag(name: str, value) -> bool:
    """A bool (:func:`oxgear._validate.flag`), or the integers 0 and 1, which callers
    of the diagnostics passed before their flags were checked."""
    if isinstance(value, numbers.Integral) and not isinstance(value, bool) and value in (0, 1):
        return bool(value)
    return v.flag(name, value)


def count(name: str, value, *, lo: int, hi: int | None = None) -> int:
    """An integer in [lo, hi], never above :data:`INDEX_MAX`."""
    return v.integer(name, value, lo=lo, hi=INDEX_MAX if hi is None else min(hi, INDEX_MAX))


def sampling_rate(name: str, value, n_samples: int) -> float:
    """A positive rate whose period and record duration are finite floats (a
    subnormal rate would turn every instant into inf)."""
    fs = v.positive(name, value)
    if not math.isfinite(max(n_samples, 1) / fs):
        raise InputError(
            f"{name} = {fs:.6g}: too small, the duration of {n_samples} samples "
            f"(n / {name}) exceeds the float range; must be >= {n_samples / 1.7e308:.6g}"
        )
    return fs


def time_origin(t0, fs: float) -> float:
    """The time of the first sample, close enough to 0 that the sample instants
    t0 + i / fs stay distinct (resolved to 1e-3 of a sample)."""
    t = v.real("t0", t0)
    if abs(t) * fs > T0_MAX_SAMPLES:
        raise InputError(
            f"t0 = {t:.6g}: too far from 0 for fs = {fs:.6g} Hz: the sample instants "
            f"t0 + i / fs lose their resolution; |t0| must be <= "
            f"{T0_MAX_SAMPLES / fs:.6g} s (subtract a common offset)"
        )
    return t


def window(name: str, spec, n: int, *, fftbins: bool = True) -> np.ndarray:
    """``scipy.signal.get_window(spec, n)``, its refusals and non-finite or zero-sum
    windows (a NaN parameter) raised as an InputError naming the parameter."""
    if not isinstance(spec, str | tuple) and not (
        isinstance(spec, numbers.Real) and not isinstance(spec, bool)
    ):
        raise InputError(
            f"{name} = {v.describe(spec)}: must be a scipy.signal.get_window name, a "
            f"(name, parameter...) tuple or a Kaiser beta"
        )
    try:
        with np.errstate(all="ignore"):  # a NaN window is refused just below
            w = get_window(spec, n, fftbins=fftbins)
    except (ValueError, TypeError, OverflowError) as e:
        raise InputError(
            f"{name} = {v.describe(spec)}: refused by scipy.signal.get_window ({e})"
        ) from None
    if not (np.all(np.isfinite(w)) and w.sum() > 0):
        raise InputError(
            f"{name} = {v.describe(spec)}: gives a window of {n} samples that is not finite "
            f"with a positive sum (check its parameter)"
        )
    return w


def unit(a: np.ndarray) -> tuple[np.ndarray, int]:
    """``(u, e)`` with ``a = u·2**e`` and max|u| in [0.5, 1) (e = 0 for zeros).

    Scaling by a power of two is exact, so statistics computed on ``u`` are those of
    ``a`` bit for bit, without the overflow of squares (|a| > 1e154) or higher powers,
    and without the underflow of tiny signals."""
    peak = float(np.max(np.abs(a))) if a.size else 0.0
    if peak == 0.0:
        return a, 0
    e = math.frexp(peak)[1]
    return np.ldexp(a, -e), e


def rescale(name: str, what: str, value, e: int):
    """``value·2**e``, or an InputError naming ``name`` when the true result is
    beyond the float range (rather than returning inf)."""
    with np.errstate(over="ignore"):
        out = np.ldexp(value, e)
    if not np.all(np.isfinite(out)):
        top = np.finfo(np.result_type(out)).max
        raise InputError(
            f"{name}: its {what} exceeds the range of the result's floats ({top:.6g}): "
            f"rescale {name}"
        )
    return float(out) if np.ndim(out) == 0 else out


def _human(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if n < 1024 or unit == "TiB":
            return f"{n:.3g} {unit}"
        n /= 1024
    return f"{n:.3g} TiB"  # unreachable, keeps type checkers quiet


def pulse_times(
    tp, *, x_size: int, fs: float, t0: float, max_memory=DEFAULT_MAX_MEMORY
) -> np.ndarray:
    """Tachometer pulse times: strictly increasing, finite, 1-D; a scalar is a period.

    A tachometer waveform passed by mistake is recognised (as many values as the
    signal, or values that go up and down like a voltage) and refused with a
    :class:`TachoWaveformError` that says how to convert it."""
    a = v.finite_array("pulse_times", tp)
    if a.ndim == 0:
        period = v.positive("pulse_times (a period)", float(a))
        duration = (x_size - 1) / fs
        n_pulses = duration / period * (1 + 1e-12) + 1  # inf for a subnormal period
        memory(
            f"pulse_times = {period:.6g} s (a period: {n_pulses:.6g} pulses)",
            n_pulses * 4 * 8,
            max_memory,
            "a longer period (is pulse_times a period in seconds?)",
        )
        return t0 + period * np.arange(math.floor(n_pulses))
    if a.ndim != 1:
        raise InputError(f"pulse_times: must be 1-D, got shape {a.shape}")
    if a.size < 2:
        raise InputError(f"pulse_times: has {a.size} pulse(s), needs at least 2")
    d = np.diff(a)
    looks_like_waveform = a.size == x_size or (a.size >= 32 and np.mean(d <= 0) > 0.2)
    if looks_like_waveform:
        raise TachoWaveformError(
            f"pulse_times: looks like a tachometer waveform ({a.size} values, "
            f"{np.mean(d <= 0):.0%} of its steps not increasing; the signal x has {x_size} "
            f"samples), not pulse times: convert it with "
            f"oxgear.diagnostics.tacho_pulses(tacho, fs)"
        )
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        i = int(bad[0])
        raise InputError(
            f"pulse_times: must be strictly increasing; pulse {i + 1} ({a[i + 1]:.9g} s) "
            f"is not after pulse {i} ({a[i]:.9g} s)"
        )
    return a

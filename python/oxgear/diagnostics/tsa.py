"""Time-synchronous averaging, compatible with MATLAB's ``tsa``.

``ta, t, phase, rpm = tsa(x, fs, pulse_times, ...)`` returns the average of the
signal over segments of ``num_rotations`` shaft rotations, each resampled to the same
number of samples ``N`` (MATLAB: ``N = round(min segment duration * fs)``, times
``resample_factor``). Periodic content at the shaft's orders adds coherently; noise
and components asynchronous with the shaft average out (white noise power falls by
the number of segments).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy import fft as sfft

from .. import _validate as v
from . import _checks as c
from .ordertrack import ANGLE_MODELS, _plan, _resample, _samples_per_segment

TSA_METHODS = ("linear", "spline", "pchip", "fft")


class TSA(NamedTuple):
    """Result of :func:`tsa` (unpacks as ``ta, t, phase, rpm``)."""

    ta: np.ndarray
    """The average: N samples over ``num_rotations`` rotations."""
    t: np.ndarray
    """Time of each sample in the mean segment (s), from 0."""
    phase: np.ndarray
    """Shaft angle of each sample (rad), from 0 to 2π·num_rotations (excluded)."""
    rpm: float
    """Mean shaft speed over the segments averaged (rev/min)."""


def tsa(
    x,
    fs: float,
    pulse_times,
    pulses_per_rotation: int = 1,
    num_rotations: int = 1,
    method: str = "linear",
    *,
    resample_factor: int = 1,
    samples_per_rotation: int | None = None,
    angle_model: str = "linear",
    t0: float = 0.0,
    max_memory: float = c.DEFAULT_MAX_MEMORY,
) -> TSA:
    """Time-synchronous average of ``x`` over the shaft rotations marked by pulses.

    Parameters
    ----------
    x : array_like
        Time signal, first sample at ``t0`` (s), sampled at ``fs`` (Hz).
    fs : float
        Sampling rate (Hz).
    pulse_times : array_like or float
        Tachometer pulse times (s), strictly increasing, or one scalar period (MATLAB
        accepts both). A tacho *waveform* is refused with a
        :class:`~oxgear.diagnostics.TachoWaveformError`: convert it with
        :func:`tacho_pulses`; for a known speed use :func:`speed_pulses`.
    pulses_per_rotation : int
        Pulses per shaft rotation (equally spaced on the shaft).
    num_rotations : int
        Rotations per averaged segment.
    method : {"linear", "spline", "pchip", "fft"}
        How each segment is brought onto the common grid. The time-domain methods
        interpolate ``x`` at the instants of equal angle steps; ``"fft"`` (MATLAB's
        frequency-domain method) averages the spectra of the raw segments truncated to
        the shortest one, each corrected for its sub-sample start.
    resample_factor : int
        Multiplies the number of samples per segment (MATLAB ``ResampleFactor``).
    samples_per_rotation : int, optional
        Imposes the samples per rotation instead (an oxgear extension).
    angle_model : {"linear", "cubic"}
        Angle between pulses: constant speed per pulse interval (MATLAB) or a cubic
        spline through all pulses, which follows speed changes within an interval.
    t0 : float
        Time of the first sample (s).
    max_memory : float
        Bytes the resampling may use: the number of samples per segment is known
        before any work, and a request above it is refused with a
        :class:`~oxgear.ResourceError` quoting the estimate.

    Returns
    -------
    TSA
        ``(ta, t, phase, rpm)``.

    Raises
    ------
    InputError
        Pulses not increasing, fewer pulses than one segment needs, NaN samples.
    TachoWaveformError
        A tacho waveform passed as ``pulse_times``.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> fs = 2048.0
    >>> t = np.arange(8 * 2048) / fs                      # 8 rotations at 1 rev/s
    >>> rng = np.random.default_rng(0)
    >>> x = np.sin(2 * np.pi * 5 * t) + rng.normal(0, 1, t.size)
    >>> ta, tt, phase, rpm = dx.tsa(x, fs, np.arange(9.0))
    >>> ta.size, round(rpm, 6)
    (2048, 60.0)
    """
    x = c.signal("x", x)
    fs = c.sampling_rate("fs", fs, x.size)
    ppr = c.count("pulses_per_rotation", pulses_per_rotation, lo=1)
    nr = c.count("num_rotations", num_rotations, lo=1)
    method = v.choice("method", method, TSA_METHODS)
    factor = c.count("resample_factor", resample_factor, lo=1)
    angle_model = v.choice("angle_model", angle_model, ANGLE_MODELS)
    t0 = c.time_origin(t0, fs)
    plan = _plan(x.size, fs, t0, pulse_times, ppr, nr, max_memory)
    # The "fft" method holds one segment's spectra at a time, the others every row.
    rows = 1 if method == "fft" else None
    n = _samples_per_segment(plan, fs, samples_per_rotation, factor, max_memory, "tsa", rows)
    if method == "fft":
        ta = _fft_average(x, fs, t0, plan.segment_bounds(), n)
    else:
        rows, _ = _resample(x, fs, t0, plan, n, method, angle_model)
        ta = rows.mean(axis=0)
    duration = float(np.mean(np.diff(plan.segment_bounds())))
    k = np.arange(n)
    return TSA(ta, k * duration / n, 2 * math.pi * nr * k / n, 60.0 * nr / duration)


def _fft_average(x, fs, t0, bounds, n) -> np.ndarray:
    """Mean of the segments' spectra truncated to n samples (MATLAB's 'fft' method)."""
    first = np.ceil((bounds - t0) * fs - 1e-9).astype(np.intp)
    bins = n // 2 + 1
    total = np.zeros(bins, complex)
    k = np.arange(bins)
    # One FFT per segment (a loop over segments, not samples).
    for j in range(bounds.size - 1):
        i0, i1 = first[j], first[j + 1]
        seg = x[i0:i1]
        # Truncate (or zero-pad: band-limited upsampling) to the common length.
        spec = sfft.rfft(seg)[:bins] / seg.size
        spec = np.pad(spec, (0, bins - spec.size))
        # The segment starts at a sample, a fraction delta of it after its pulse.
        delta = ((t0 + i0 / fs) - bounds[j]) / (bounds[j + 1] - bounds[j])
        total += spec * np.exp(-2j * math.pi * k * delta)
    return sfft.irfft(total / (bounds.size - 1) * n, n)

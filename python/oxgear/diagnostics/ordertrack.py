"""Computed order tracking: from tachometer pulses (or a tacho waveform, or a known
speed) to a signal sampled at equal steps of shaft angle.

Conventions
-----------
* A time signal ``x`` has sample ``i`` at time ``t0 + i / fs`` (s).
* Pulse ``k`` of ``pulse_times`` marks shaft angle ``k / pulses_per_rotation``
  revolutions after the first pulse: the pulses are equally spaced on the shaft
  (a once-per-rev key, an encoder, a gear read by a proximity probe).
* The angle between pulses follows ``angle_model``: ``"linear"`` holds the speed
  constant between two pulses (MATLAB's ``tsa``), ``"cubic"`` fits a C² cubic spline
  of time against angle through all pulses, which follows speed changes within a
  pulse interval (Fyfe & Munck 1997 fit quadratics over three pulses for the same
  reason).
* Nothing is extrapolated: pulses outside the signal are dropped with a
  :class:`~oxgear.diagnostics.DiagnosticsWarning`, and only complete rotations
  between pulses are resampled.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline, PchipInterpolator

from .. import _validate as v
from ..errors import InputError, InternalError
from ..results import Result
from . import _checks as c

METHODS = ("linear", "spline", "pchip")
ANGLE_MODELS = ("linear", "cubic")


def tacho_pulses(
    tacho, fs: float, *, threshold: float | None = None, hysteresis: float = 0.1, t0: float = 0.0
) -> np.ndarray:
    """Pulse times (s) of a tachometer waveform: its rising crossings of ``threshold``.

    A Schmitt trigger (a band of ``hysteresis`` times the waveform's range about the
    threshold) keeps noise from producing double pulses; each crossing time is
    interpolated linearly between the two samples that straddle the threshold.

    Parameters
    ----------
    tacho : array_like
        The tachometer waveform (V or any unit), sampled at ``fs``.
    fs : float
        Sampling rate (Hz).
    threshold : float, optional
        Crossing level; by default midway between the 1st and 99th percentiles.
    hysteresis : float
        Width of the trigger band as a fraction of that percentile range, in [0, 1).
    t0 : float
        Time of the first sample (s).

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> fs = 10_000.0
    >>> t = np.arange(10_000) / fs
    >>> square = (np.sin(2 * np.pi * 5 * t - 0.1) > 0).astype(float)   # 5 pulses/s
    >>> np.round(dx.tacho_pulses(square, fs)[:3], 3)
    array([0.003, 0.203, 0.403])
    """
    x = c.signal("tacho", tacho)
    fs = c.sampling_rate("fs", fs, x.size)
    hysteresis = v.real("hysteresis", hysteresis, lo=0.0, hi=1.0, hi_open=True)
    t0 = c.time_origin(t0, fs)
    # The crossings do not depend on the waveform's scale: it is scaled (exactly, by
    # a power of two) to a peak of 1, and the threshold with it, so the percentile
    # range cannot overflow.
    x, e = c.unit(x)
    lo_p, hi_p = np.percentile(x, [1.0, 99.0])
    span = hi_p - lo_p
    if span <= 0:
        raise InputError("tacho: is constant (no pulses): is it the right channel?")
    if threshold is None:
        level = 0.5 * (lo_p + hi_p)
    else:
        with np.errstate(over="ignore"):  # an inf level is refused below
            level = float(np.ldexp(v.real("threshold", threshold), -e))
    if not lo_p < level < hi_p:
        shown = np.ldexp(level, e) if threshold is None else threshold
        raise InputError(
            f"threshold = {shown:.6g}: must lie inside the range of the tacho waveform "
            f"({np.ldexp(lo_p, e):.6g}, {np.ldexp(hi_p, e):.6g}; its 1st to 99th "
            f"percentiles)"
        )
    high, low = level + 0.5 * hysteresis * span, level - 0.5 * hysteresis * span
    # Schmitt trigger without a loop over samples: every sample above the band sets
    # the state to 1, below it to 0, inside it keeps the last set state.
    idx = np.arange(x.size)
    last_set = np.maximum.accumulate(np.where((x > high) | (x < low), idx, -1))
    state = np.where(last_set >= 0, x[np.maximum(last_set, 0)] > high, False)
    # A rising edge where the state was 0 (not merely undefined at the start).
    known = last_set >= 0
    rises = np.flatnonzero(state[1:] & ~state[:-1] & known[:-1]) + 1
    if rises.size == 0:
        raise InputError("tacho: holds no rising edge across the threshold")
    # The threshold crossing is between the last sample at or below the level before
    # the edge and the next one.
    last_below = np.maximum.accumulate(np.where(x <= level, idx, -1))
    j = last_below[rises]
    j = j[(j >= 0) & (j < x.size - 1)]
    frac = (level - x[j]) / (x[j + 1] - x[j])
    return t0 + (j + frac) / fs


def speed_pulses(
    speed,
    fs: float,
    pulses_per_rotation: int = 1,
    *,
    t0: float = 0.0,
    max_memory: float = c.DEFAULT_MAX_MEMORY,
):
    """Pulse times (s) of a shaft whose speed (rad/s) is known at every sample.

    The angle is the trapezoidal integral of ``speed`` from 0 at ``t0``; pulse ``k``
    is the instant the angle reaches ``2πk / pulses_per_rotation`` (interpolated
    linearly between samples). Pass the result to :func:`tsa` or
    :func:`resample_to_angle`. The pulse count is estimated first and a request for
    more pulses than ``max_memory`` (bytes) holds is refused with a
    :class:`~oxgear.ResourceError`.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> w = np.full(1001, 2 * np.pi * 10.0)           # 10 rev/s for 1 s at 1 kHz
    >>> dx.speed_pulses(w, 1000.0)[:3]
    array([0. , 0.1, 0.2])
    """
    w = c.signal("speed", speed)
    fs = c.sampling_rate("fs", fs, w.size)
    ppr = c.count("pulses_per_rotation", pulses_per_rotation, lo=1)
    t0 = c.time_origin(t0, fs)
    if np.any(w <= 0):
        i = int(np.flatnonzero(w <= 0)[0])
        raise InputError(
            f"speed: must be > 0 at every sample (order tracking needs the shaft to turn "
            f"one way); speed[{i}] = {w[i]:.6g}"
        )
    # Integrated scaled (exactly) to a peak speed of 1, so the sum of two speeds
    # cannot overflow; the angle itself is refused if beyond the float range.
    u, e = c.unit(w)
    with np.errstate(over="ignore"):
        angle = np.ldexp(np.concatenate([[0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) / fs)]), e)
        n_pulses = angle[-1] * ppr / (2 * math.pi) * (1 + 1e-12) + 1
    if not np.isfinite(angle[-1]):
        raise InputError(
            f"speed: the shaft angle it integrates to over {w.size} samples at fs = "
            f"{fs:.6g} Hz exceeds the float range (max speed {w.max():.6g} rad/s)"
        )
    # The pulses (and the interpolation's work arrays) before they are allocated.
    c.memory(
        f"speed_pulses ({n_pulses:.6g} pulses: speed up to {w.max():.6g} rad/s over "
        f"{(w.size - 1) / fs:.6g} s at pulses_per_rotation = {ppr})",
        n_pulses * 3 * 8,
        max_memory,
        "check the speed (rad/s), use fewer pulses_per_rotation or a shorter record",
    )
    levels = 2 * math.pi * np.arange(math.floor(n_pulses)) / ppr
    return t0 + np.interp(levels, angle, np.arange(w.size) / fs)


@dataclass(frozen=True, eq=False)
class AngleSignal(Result):
    """A signal resampled at equal steps of shaft angle over whole rotations.

    ``x`` holds ``rotations * samples_per_rotation`` samples; sample ``j`` is at
    shaft angle ``angle[j] = 2π j / samples_per_rotation`` from the first pulse used
    and at time ``time[j]``."""

    SCHEMA = {
        "x": (("sample",), "1", "signal at equal angle steps"),
        "angle": (("sample",), "rad", "shaft angle from the first pulse used"),
        "time": (("sample",), "s", "instant of each sample"),
    }
    x: np.ndarray
    angle: np.ndarray
    time: np.ndarray
    samples_per_rotation: int = 0
    rotations: int = 0
    meta: dict = field(default_factory=dict)

    def rotation_matrix(self, rotations_per_row: int = 1) -> np.ndarray:
        """The samples as (segments, rotations_per_row * samples_per_rotation)."""
        k = c.count("rotations_per_row", rotations_per_row, lo=1, hi=self.rotations)
        n = k * self.samples_per_rotation
        segs = self.rotations // k
        return self.x[: segs * n].reshape(segs, n)


@dataclass(frozen=True)
class _Plan:
    """Where the rotations are: pulses kept, their angles (rev), and counts."""

    pulses: np.ndarray
    angles: np.ndarray
    segments: int
    rotations_per_segment: int
    pulses_per_rotation: int

    def segment_bounds(self) -> np.ndarray:
        step = self.rotations_per_segment * self.pulses_per_rotation
        return self.pulses[: self.segments * step + 1 : step]


def _plan(x_size, fs, t0, pulse_times, ppr, rotations_per_segment, max_memory) -> _Plan:
    tp = c.pulse_times(pulse_times, x_size=x_size, fs=fs, t0=t0, max_memory=max_memory)
    t_end = t0 + (x_size - 1) / fs
    inside = (tp >= t0) & (tp <= t_end)
    if not np.all(inside):
        # The pulses increase, so those outside are at the ends: the angle count of the
        # rest is unaffected.
        dropped = int(np.count_nonzero(~inside))
        warnings.warn(
            f"{dropped} pulse(s) outside the signal [{t0:g}, {t_end:g}] s dropped",
            c.DiagnosticsWarning,
            stacklevel=3,
        )
        tp = tp[inside]
    need = ppr * rotations_per_segment + 1
    if tp.size < need:
        raise InputError(
            f"pulse_times: {tp.size} pulse(s) inside the signal x [{t0:.6g}, {t_end:.6g}] s "
            f"(its {x_size} samples at fs = {fs:.6g} Hz); one segment of "
            f"num_rotations = {rotations_per_segment} rotation(s) at pulses_per_rotation = "
            f"{ppr} needs {need}"
        )
    segments = (tp.size - 1) // (ppr * rotations_per_segment)
    return _Plan(tp, np.arange(tp.size) / ppr, segments, rotations_per_segment, ppr)


def _angle_to_time(plan: _Plan, angles_rev: np.ndarray, angle_model: str) -> np.ndarray:
    if angle_model == "linear" or plan.pulses.size < 3:
        return np.interp(angles_rev, plan.angles, plan.pulses)
    t = CubicSpline(plan.angles, plan.pulses)(angles_rev)
    if np.any(np.diff(t) <= 0):
        raise InputError(
            "pulse_times: the cubic angle model turns back in time (erratic pulses?): "
            "use angle_model='linear'"
        )
    return t


def _sample_at(x: np.ndarray, u: np.ndarray, method: str) -> np.ndarray:
    """x at fractional sample positions u in [0, len(x) - 1]."""
    if u.size and (u.min() < -1e-9 or u.max() > x.size - 1 + 1e-9):
        raise InternalError("resampling would extrapolate the signal (a bug: please report)")
    u = np.clip(u, 0.0, x.size - 1)  # only removes rounding of order 1e-9 (checked above)
    if method == "linear":
        i = np.minimum(u.astype(np.intp), x.size - 2)
        f = u - i
        return x[i] + f * (x[i + 1] - x[i])
    # Fit only the span of samples used (plus a margin for the spline's end effects).
    lo = max(int(u.min()) - 8, 0)
    hi = min(math.ceil(u.max()) + 9, x.size)
    knots = np.arange(lo, hi, dtype=float)
    interp = CubicSpline if method == "spline" else PchipInterpolator
    return interp(knots, x[lo:hi])(u)


#: Bytes per resampled sample: the angle grid, its times, the sample positions, the
#: interpolation's indices and fractions, the result and its temporaries.
BYTES_PER_RESAMPLED = 10 * 8


def _samples_per_segment(
    plan: _Plan, fs, samples_per_rotation, resample_factor, max_memory, what: str, rows=None
) -> int:
    """Samples per segment, refused up front when ``rows`` resampled rows (default:
    one per segment) do not fit in ``max_memory``."""
    if samples_per_rotation is not None:
        n, name = _imposed_samples(plan, fs, samples_per_rotation), "samples_per_rotation"
    else:
        n, name = _recorded_samples(plan, fs) * resample_factor, "resample_factor"
    c.memory(
        f"{what} ({plan.segments} segment(s) of {n} samples)",
        float(plan.segments if rows is None else rows) * n * BYTES_PER_RESAMPLED,
        max_memory,
        f"a smaller {name}, or fewer rotations",
    )
    return n


def _shortest_segment(plan: _Plan) -> float:
    return float(np.min(np.diff(plan.segment_bounds())))


def _imposed_samples(plan: _Plan, fs, samples_per_rotation) -> int:
    spr = c.count("samples_per_rotation", samples_per_rotation, lo=4)
    shortest = _shortest_segment(plan)
    if shortest * fs < 1:
        # A segment shorter than one sample holds no data to resample (and its
        # duration may not even be a normal float).
        raise InputError(
            f"pulse_times: the shortest segment ({shortest:.3g} s) is shorter than one "
            f"sample at fs = {fs:g} Hz: pulses too close (is pulses_per_rotation right?)"
        )
    return spr * plan.rotations_per_segment


def _recorded_samples(plan: _Plan, fs) -> int:
    """MATLAB: N = round(min(diff(segment starts)) * fs): never more samples than the
    fastest segment had, so no segment is upsampled beyond its data."""
    shortest = _shortest_segment(plan)
    n = shortest * fs
    if n < 3.5:  # rounds to fewer than 4
        raise InputError(
            f"pulse_times: the shortest segment ({shortest:.3g} s) holds {round(n)} "
            f"sample(s) at fs = {fs:g} Hz, fewer than 4: pulses too close (is "
            f"pulses_per_rotation right?)"
        )
    # Capped where a Python int would stop fitting numpy's (the memory check refuses it).
    return round(n) if n < c.INDEX_MAX else c.INDEX_MAX


def _resample(x, fs, t0, plan: _Plan, n_seg: int, method: str, angle_model: str):
    """Rows of n_seg samples, one per segment, at equal angle steps; and their times."""
    rps = plan.rotations_per_segment
    grid = (
        np.arange(plan.segments)[:, None] * rps + rps * np.arange(n_seg)[None, :] / n_seg
    ).ravel()
    times = _angle_to_time(plan, grid, angle_model)
    rows = _sample_at(x, (times - t0) * fs, method)
    return rows.reshape(plan.segments, n_seg), times.reshape(plan.segments, n_seg)


def resample_to_angle(
    x,
    fs: float,
    pulse_times,
    *,
    pulses_per_rotation: int = 1,
    samples_per_rotation: int | None = None,
    method: str = "linear",
    angle_model: str = "cubic",
    t0: float = 0.0,
    max_memory: float = c.DEFAULT_MAX_MEMORY,
) -> AngleSignal:
    """Resamples ``x`` at equal shaft-angle steps over every complete rotation.

    Parameters
    ----------
    x : array_like
        Time signal sampled at ``fs`` (Hz), first sample at ``t0`` (s).
    pulse_times : array_like or float
        Tachometer pulse times (s), strictly increasing; a scalar is a constant
        period. For a waveform use :func:`tacho_pulses`, for a known speed
        :func:`speed_pulses`.
    pulses_per_rotation : int
        Pulses per shaft rotation.
    samples_per_rotation : int, optional
        Samples per rotation of the result; by default the number of time samples of
        the fastest rotation.
    method : {"linear", "spline", "pchip"}
        Interpolation of ``x`` between its samples.
    angle_model : {"cubic", "linear"}
        How the angle runs between pulses (see the module docstring).
    max_memory : float
        Bytes the resampling may use; a request above it is refused up front with
        a :class:`~oxgear.ResourceError` quoting the estimate.

    Returns
    -------
    AngleSignal

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> fs = 1000.0
    >>> t = np.arange(2000) / fs
    >>> x = np.sin(2 * np.pi * 3 * t)                 # order 3 of a 1 rev/s shaft
    >>> a = dx.resample_to_angle(x, fs, np.arange(3.0), samples_per_rotation=64)
    >>> a.rotations, a.x.size
    (1, 64)
    """
    x = c.signal("x", x)
    fs = c.sampling_rate("fs", fs, x.size)
    ppr = c.count("pulses_per_rotation", pulses_per_rotation, lo=1)
    method = v.choice("method", method, METHODS)
    angle_model = v.choice("angle_model", angle_model, ANGLE_MODELS)
    t0 = c.time_origin(t0, fs)
    plan = _plan(x.size, fs, t0, pulse_times, ppr, 1, max_memory)
    n = _samples_per_segment(plan, fs, samples_per_rotation, 1, max_memory, "resample_to_angle")
    rows, times = _resample(x, fs, t0, plan, n, method, angle_model)
    return AngleSignal(
        x=rows.ravel(),
        angle=2 * math.pi * np.arange(rows.size) / n,
        time=times.ravel(),
        samples_per_rotation=n,
        rotations=plan.segments,
        meta={"method": method, "angle_model": angle_model, "pulses_per_rotation": ppr},
    )

"""Simulated sensor channels and their measurement as on a test rig.

:class:`SensorSignal` is the contract between the stages that simulate (dynamics,
ring) and the diagnostics: a time record of one sensor with the rotation of its
reference shaft (the carrier; a spur pair's pinion) at every sample, from the steady
state; "carrier" below means that shaft. :func:`measure` turns it into what a data
acquisition system would record (:class:`Measurement`):

* resampled at the rig's sampling rate,
* optionally re-timed by a sinusoidal carrier speed fluctuation of relative
  amplitude ``a`` at ``f`` Hz: θ'(t) = θ(t) + a·ω̄/(2πf)·(1 − cos 2πft). The
  fluctuation is kinematic: the record keeps its shape in carrier angle and is
  played back at the fluctuating speed (no dynamic response to it); a signal that is
  the carrier speed itself (``is_carrier_speed``) also gains the a·ω̄·sin 2πft,
* with white measurement noise of standard deviation ``noise`` × the signal's own
  standard deviation (seeded: the same options give the same samples),
* and a tachometer channel: a 0/5 V pulse train rising through 2.5 V once every 1/ppr
  carrier revolution (duty 25 %, edges ramped over 1 % of the period like a magnetic
  pickup's, so that the threshold crossing interpolates to a fraction of a sample),
  from which the diagnostics recover the angle as on a rig. The marks sit half a
  pulse period after the record's carrier angle 0 (``tacho_offset_rev``, the known
  angle of the key on a rig), so that the first one is seen by the trigger.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..results import Result

__all__ = ["Measurement", "RigOptions", "SensorSignal", "measure", "tacho_waveform"]


@dataclass(frozen=True, eq=False)
class SensorSignal(Result):
    """One simulated sensor channel over whole steady-state revolutions of its
    reference shaft.

    ``carrier_angle`` is the rotation of the reference shaft the tachometer sits on
    (``shaft``: the carrier of a planetary set, the pinion of a spur pair) and must
    increase strictly; ``unit`` is the unit of ``x``; ``is_carrier_speed`` marks a
    signal that is that shaft's angular speed (the torsional signal of thesis §7.2.1,
    the pinion speed of §4.5).
    """

    SCHEMA = {
        "time": (("sample",), "s", "time of each sample"),
        "x": (("sample",), "see unit", "sensor signal"),
        "carrier_angle": (("sample",), "rad", "carrier rotation at each sample (unwrapped)"),
    }
    time: np.ndarray
    x: np.ndarray
    carrier_angle: np.ndarray
    name: str = ""
    quantity: str = ""
    unit: str = ""
    is_carrier_speed: bool = False
    shaft: str = "carrier"
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        t = v.finite_array("time", self.time, ndim=1)
        th = v.finite_array("carrier_angle", self.carrier_angle, ndim=1)
        x = v.finite_array("x", self.x, ndim=1)
        if not t.size == th.size == x.size or t.size < 4:
            raise InputError(
                f"SensorSignal {self.name!r}: time, x and carrier_angle need the same length "
                f">= 4, got {t.size}, {x.size}, {th.size}"
            )
        if np.any(np.diff(t) <= 0) or np.any(np.diff(th) <= 0):
            raise InputError(
                f"SensorSignal {self.name!r}: time and carrier_angle must increase strictly"
            )

    @property
    def mean_speed(self) -> float:
        """Mean carrier speed (rad/s)."""
        return float(
            (self.carrier_angle[-1] - self.carrier_angle[0]) / (self.time[-1] - self.time[0])
        )


@dataclass(frozen=True)
class RigOptions:
    """How a signal is measured (see the module docstring)."""

    sample_rate: float = 20e3
    noise: float = 0.0
    speed_fluctuation: float = 0.0
    speed_fluctuation_hz: float = 0.5
    tacho_pulses_per_rev: int = 1
    seed: int = 2016

    def __post_init__(self):
        v.positive("sample_rate", self.sample_rate)
        v.real("noise", self.noise, lo=0.0)
        v.real("speed_fluctuation", self.speed_fluctuation, lo=0.0, hi=0.5, hi_open=True)
        v.positive("speed_fluctuation_hz", self.speed_fluctuation_hz)
        v.integer("tacho_pulses_per_rev", self.tacho_pulses_per_rev, lo=1)
        v.integer("seed", self.seed, lo=0, hi=2**64 - 1)

    @classmethod
    def from_config(cls, sensors: dict) -> RigOptions:
        """From a study's ``[sensors]`` table."""
        return cls(**{k: sensors[k] for k in cls.__dataclass_fields__})


@dataclass(frozen=True, eq=False)
class Measurement(Result):
    """A measured channel: the signal and the tachometer, both at ``fs``."""

    SCHEMA = {
        "x": (("sample",), "see unit", "measured signal"),
        "tacho": (("sample",), "V", "carrier tachometer"),
        "carrier_angle": (("sample",), "rad", "true carrier angle (for checks only)"),
    }
    x: np.ndarray
    tacho: np.ndarray
    carrier_angle: np.ndarray
    fs: float = 0.0
    t0: float = 0.0
    name: str = ""
    unit: str = ""
    pulses_per_rev: int = 1
    tacho_offset_rev: float = 0.0
    shaft: str = "carrier"
    options: dict = field(default_factory=dict)


def tacho_waveform(
    carrier_angle,
    pulses_per_rev: int = 1,
    high: float = 5.0,
    edge: float = 0.01,
    offset_rev: float = 0.0,
) -> np.ndarray:
    """0/``high`` V pulses, high during the first quarter of every 1/ppr carrier
    revolution after ``offset_rev``, with linear edges ``edge`` of a period wide: the
    rising edge passes ``high / 2`` exactly at the angles 2π(offset_rev + k/ppr)."""
    phase = (np.asarray(carrier_angle) / (2 * math.pi) - offset_rev) * pulses_per_rev
    p = np.mod(phase + 0.5, 1.0) - 0.5  # in [-0.5, 0.5), 0 at a pulse angle
    up = (p + edge / 2) / edge
    down = (0.25 + edge / 2 - p) / edge
    return high * np.clip(np.minimum(up, down), 0.0, 1.0)


def measure(signal: SensorSignal, options: RigOptions | None = None) -> Measurement:
    """The signal as a rig records it (see the module docstring)."""
    o = options or RigOptions()
    t_src, th_src = np.asarray(signal.time), np.asarray(signal.carrier_angle)
    x_src = np.asarray(signal.x, float)
    fs = o.sample_rate
    t = t_src[0] + np.arange(math.floor((t_src[-1] - t_src[0]) * fs) + 1) / fs
    w_mean = signal.mean_speed
    theta = np.interp(t, t_src, th_src)
    extra_speed = np.zeros_like(t)
    if o.speed_fluctuation > 0:
        wf = 2 * math.pi * o.speed_fluctuation_hz
        a = o.speed_fluctuation * w_mean
        theta = theta + a / wf * (1.0 - np.cos(wf * (t - t[0])))
        extra_speed = a * np.sin(wf * (t - t[0]))
        keep = theta <= th_src[-1]  # the re-timed record ends with the source's angle
        t, theta, extra_speed = t[keep], theta[keep], extra_speed[keep]
    x = np.interp(theta, th_src, x_src)
    if signal.is_carrier_speed:
        x = x + extra_speed
    if o.noise > 0:
        rng = np.random.default_rng(o.seed)
        x = x + rng.normal(0.0, o.noise * float(np.std(x_src)), x.size)
    offset = 0.5 / o.tacho_pulses_per_rev
    return Measurement(
        x=x,
        tacho=tacho_waveform(theta - th_src[0], o.tacho_pulses_per_rev, offset_rev=offset),
        carrier_angle=theta,
        fs=fs,
        t0=float(t[0]),
        name=signal.name,
        unit=signal.unit,
        pulses_per_rev=o.tacho_pulses_per_rev,
        tacho_offset_rev=offset,
        shaft=signal.shaft,
        options=asdict(o),
    )

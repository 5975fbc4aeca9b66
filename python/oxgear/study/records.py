"""What the time-domain stages hand on: the steady-state part of a simulated record as
:class:`~oxgear.study.signals.SensorSignal` s, and the planetary drive line's forces
and planet positions (:class:`PlanetaryForces`, the ring's loads), plus the small
helpers they share (run lengths in whole revolutions, the cracked window's tooth)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..results import Result
from .signals import SensorSignal

__all__ = ["PlanetaryForces", "run_steps", "steady_signal", "steady_start", "window_tooth"]


@dataclass(frozen=True, eq=False)
class PlanetaryForces(Result):
    """The planetary drive line's mesh forces, stiffness and planet positions over the
    whole run (start-up included), every ``output_every``-th step: what the ring is
    loaded with (:meth:`oxgear.dynamics.RingLoads.from_planetary` reads it) and what
    the report plots."""

    SCHEMA = {
        "t": (("time",), "s", "time"),
        "carrier_angle": (("time",), "rad", "carrier rotation"),
        "carrier_speed": (("time",), "rad/s", "carrier speed"),
        "planet_position": (("time", "planet"), "rad", "fixed-frame angle of each planet"),
        "sun_mesh_force": (("time", "planet"), "N", "sun-planet mesh force"),
        "ring_mesh_force": (("time", "planet"), "N", "ring-planet mesh force"),
        "sun_mesh_stiffness": (("time", "planet"), "N/m", "sun-planet mesh stiffness"),
        "ring_mesh_stiffness": (("time", "planet"), "N/m", "ring-planet mesh stiffness"),
    }
    t: np.ndarray
    carrier_angle: np.ndarray
    carrier_speed: np.ndarray
    planet_position: np.ndarray
    sun_mesh_force: np.ndarray
    ring_mesh_force: np.ndarray
    sun_mesh_stiffness: np.ndarray
    ring_mesh_stiffness: np.ndarray
    pressure_angle_deg: dict = field(default_factory=dict)
    planet_angles_deg: list = field(default_factory=list)
    meta: dict = field(default_factory=dict)

    @classmethod
    def from_response(cls, r, every: int = 1) -> PlanetaryForces:
        """From a :class:`~oxgear.dynamics.PlanetaryResponse`, every ``every``-th
        record."""
        s = slice(None, None, every)
        return cls(
            t=np.asarray(r.t)[s],
            carrier_angle=r.carrier_angle[s],
            carrier_speed=r.carrier_speed[s],
            planet_position=r.planet_position[s],
            sun_mesh_force=np.asarray(r.sun_mesh_force)[s],
            ring_mesh_force=np.asarray(r.ring_mesh_force)[s],
            sun_mesh_stiffness=np.asarray(r.sun_mesh_stiffness)[s],
            ring_mesh_stiffness=np.asarray(r.ring_mesh_stiffness)[s],
            pressure_angle_deg=dict(r.pressure_angle_deg),
            planet_angles_deg=list(r.planet_angles_deg),
        )


def run_steps(transient: int, revolutions: int, speed: float, dt: float, every: int = 1) -> int:
    """Time steps (a multiple of ``every``) for ``transient`` start-up revolutions and
    ``revolutions`` analysed ones of a shaft turning at ``speed`` rad/s. One more
    revolution is run: the rig's tachometer marks sit half a revolution into the
    steady record (:mod:`oxgear.study.signals`), so that ``revolutions`` whole
    revolutions lie between marks."""
    steps = math.ceil((transient + revolutions + 1) * 2 * math.pi / speed / dt) + 2 * every
    return every * math.ceil(steps / every)


def steady_start(angle: np.ndarray, revolutions: int) -> int:
    """Index of the first sample at least ``revolutions`` turns after the first one:
    the end of the start-up transient (the record then starts within one sample of
    angle 0, mod 2π)."""
    angle = np.asarray(angle)
    return int(np.searchsorted(angle - angle[0], 2 * math.pi * revolutions - 1e-12))


def steady_signal(
    t, x, angle, start: int, *, name: str, quantity: str, unit: str, shaft: str, speed=False
) -> SensorSignal:
    """The record from sample ``start`` on as a SensorSignal."""
    return SensorSignal(
        time=np.asarray(t, float)[start:],
        x=np.asarray(x, float)[start:],
        carrier_angle=np.asarray(angle, float)[start:],
        name=name,
        quantity=quantity,
        unit=unit,
        is_carrier_speed=speed,
        shaft=shaft,
    )


def window_tooth(cracked_curve) -> int:
    """The tooth carrying the crack of a cracked window curve of the stiffness stage."""
    (info,) = cracked_curve.cracks.values()
    return int(info["tooth"])

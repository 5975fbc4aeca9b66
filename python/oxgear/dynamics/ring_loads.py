"""Force histories for :class:`oxgear.dynamics.RingModel`: the ring–planet mesh
forces and where each planet is on the ring, from arrays, from a planetary time
response, or synthesised (a documented stand-in for the planetary model's forces).

Conventions (docs/dynamics.md, "Flexible ring"): angles counter-clockwise in the fixed
frame of the ring's nodes; planet n at ``carrier_angle + planet_angles[n]``; the mesh
force F along the line of action is positive in compression and acts on the ring as
a tangential part −F cos α and a radial (outward) part +F sin α.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _validate as v
from ..errors import InputError, ResourceError

__all__ = ["RingLoads"]

#: Force samples (steps × planets) a synthetic history may hold: 0.4 GB of forces and
#: as much again of planet positions.
_MAX_SAMPLES = 5e7
#: Relative tolerance on the uniformity of the time grid.
_GRID_TOL = 1e-9


def _uniform_dt(t: np.ndarray) -> float:
    if t.size < 2:
        raise InputError(f"t: needs at least 2 samples, got {t.size}")
    steps = np.diff(t)
    dt = float(steps.mean())
    if dt <= 0.0 or np.abs(steps - dt).max() > _GRID_TOL * max(dt, abs(t).max()) + 1e-15:
        raise InputError(
            "t: must be increasing with a constant step (the integration step); resample "
            "the forces first, e.g. with RingLoads.resampled(dt)"
        )
    return dt


class RingLoads:
    """Ring–planet mesh forces of N planets and their positions on the ring.

    Parameters
    ----------
    t : array_like, shape (T,)
        Times (s), equally spaced: the ring is integrated with this step.
    force : array_like, shape (T, N)
        Ring–planet mesh force of each planet along the line of action (N, positive in
        compression).
    carrier_angle : array_like, shape (T,), optional
        Carrier rotation (rad, counter-clockwise, unwrapped); planet n is at
        ``carrier_angle + planet_angles_deg[n]`` unless ``positions`` are given. Kept
        for the response's resampling to carrier angle.
    positions : array_like, shape (T, N), optional
        Each planet's angle on the ring (rad); any number of turns (they wrap around
        the circumference). At least one of ``carrier_angle`` and ``positions``.
    planet_angles_deg : sequence of float, optional
        Planet angles in the carrier frame (degrees); default equally spaced from 0.
    pressure_angle_deg : float
        Operating pressure angle of the ring–planet mesh (degrees), which splits the
        force into its tangential and radial parts.
    """

    def __init__(
        self,
        t,
        force,
        *,
        carrier_angle=None,
        positions=None,
        planet_angles_deg=None,
        pressure_angle_deg: float = 20.0,
    ):
        self.t = v.finite_array("t", t, ndim=1)
        self.force = v.finite_array("force", force, ndim=2)
        if self.force.shape[0] != self.t.size:
            raise InputError(
                f"force: shape {self.force.shape} must be (len(t), planets) = "
                f"({self.t.size}, planets)"
            )
        self.dt = _uniform_dt(self.t)
        n = self.force.shape[1]
        if n < 1:
            raise InputError("force: needs at least one planet column")
        self.pressure_angle_deg = v.real(
            "pressure_angle_deg", pressure_angle_deg, lo=0.0, hi=90.0, lo_open=True, hi_open=True
        )
        if carrier_angle is None and positions is None:
            raise InputError("give carrier_angle or positions (or both)")
        self.carrier_angle = None
        self.planet_angles_deg = None
        if carrier_angle is not None:
            ca = v.finite_array("carrier_angle", carrier_angle, ndim=1)
            if ca.size != self.t.size:
                raise InputError(f"carrier_angle: {ca.size} samples, len(t) = {self.t.size}")
            self.carrier_angle = ca
        if positions is not None:
            if planet_angles_deg is not None:
                raise InputError("planet_angles_deg: only used with carrier_angle alone")
            self.positions = v.finite_array("positions", positions, ndim=2)
            if self.positions.shape != self.force.shape:
                raise InputError(
                    f"positions: shape {self.positions.shape} must equal force's {self.force.shape}"
                )
        else:
            if planet_angles_deg is None:
                psi = 360.0 * np.arange(n) / n
            else:
                psi = v.finite_array("planet_angles_deg", planet_angles_deg, ndim=1)
                if psi.size != n:
                    raise InputError(
                        f"planet_angles_deg: {psi.size} angles for {n} planets (force columns)"
                    )
            self.planet_angles_deg = psi
            self.positions = self.carrier_angle[:, None] + np.radians(psi)[None, :]

    @property
    def n_planets(self) -> int:
        return self.force.shape[1]

    @property
    def pressure_angle(self) -> float:
        return math.radians(self.pressure_angle_deg)

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    # -- constructors ---------------------------------------------------------------------
    @classmethod
    def from_planetary(cls, result, *, planet_angles_deg=None, pressure_angle_deg=None):
        """From a planetary time response (``PlanetaryModel.simulate``): its ``t``,
        ``ring_mesh_force`` (T, N), ``carrier_angle`` and ``planet_position`` (the
        fixed-frame angle of each planet centre) and its ring-planet pressure angle
        (``pressure_angle_deg["ring"]``).

        Any object with ``t``, ``ring_mesh_force`` and ``carrier_angle`` (or
        ``carrier_speed``, integrated by the trapezoidal rule from 0) works; without
        ``planet_position`` the planets sit at ``planet_angles_deg`` (argument, else
        ``result.planet_angles_deg``, else equally spaced) from the carrier, and the
        pressure angle is the argument, else the result's, else 20°.
        """
        t = np.asarray(result.t, float)
        force = np.asarray(result.ring_mesh_force, float)
        if force.ndim == 1:
            force = force[:, None]
        ca = getattr(result, "carrier_angle", None)
        if ca is None:
            w = np.asarray(result.carrier_speed, float)
            ca = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
        if pressure_angle_deg is None:
            given = getattr(result, "pressure_angle_deg", None)
            pressure_angle_deg = given["ring"] if isinstance(given, dict) else 20.0
        kw = {"carrier_angle": ca, "pressure_angle_deg": pressure_angle_deg}
        positions = getattr(result, "planet_position", None)
        if positions is not None and planet_angles_deg is None:
            kw["positions"] = np.asarray(positions, float)
        else:
            kw["planet_angles_deg"] = (
                planet_angles_deg
                if planet_angles_deg is not None
                else getattr(result, "planet_angles_deg", None)
            )
        return cls(t, force, **kw)

    @classmethod
    def synthetic(
        cls,
        carrier_speed: float,
        duration: float,
        dt: float,
        mean_force: float,
        *,
        n_planets: int = 3,
        planet_angles_deg=None,
        mesh_order: float = 99.0,
        mesh_ripple: float = 0.0,
        mesh_phases=None,
        pin_order: float | None = None,
        pin_ripple: float = 0.0,
        pressure_angle_deg: float = 20.0,
    ) -> RingLoads:
        """A stand-in for the planetary model's ring–planet forces at a constant carrier
        speed (rad/s), documented so that results can be compared with it:

        ``F_n(t) = F0 · [1 + a·cos(Z θc − 2π γ_n)] · [1 + b·cos(P θc)]``,
        θc = Ω t,

        with F0 = ``mean_force``, Z = ``mesh_order`` (mesh cycles per carrier revolution,
        Zr for a held ring), a = ``mesh_ripple`` (the mesh-stiffness fluctuation),
        γ_n = ``mesh_phases`` (mesh cycles; default 0, the thesis set's in-phase
        meshes), P = ``pin_order`` and b = ``pin_ripple`` (the modulation of the
        ring–planet stiffness by n pins, applied to every planet in phase as the
        thesis's eq. 3.35 does; default none).
        """
        w = v.positive("carrier_speed", carrier_speed)
        dt = v.positive("dt", dt)
        dur = v.positive("duration", duration)
        n = v.integer("n_planets", n_planets, lo=1, hi=64)
        # Estimate the samples before making them (a duration of 1e300 s must not
        # reach np.arange).
        if not dur / dt <= _MAX_SAMPLES / n:
            raise ResourceError(
                f"duration / dt = {dur / dt:.3g} steps (duration = {dur:.6g} s, dt = "
                f"{dt:.6g} s) of {n} planets: more than the {_MAX_SAMPLES:.0e} force samples "
                "a synthetic history may hold; shorten duration or raise dt"
            )
        steps = round(dur / dt)
        if steps < 1 or abs(dur / dt - steps) > 1e-6 * max(1.0, steps):
            raise InputError(f"duration = {dur}: must be a whole number of steps of dt = {dt}")
        a = v.real("mesh_ripple", mesh_ripple, lo=0.0)
        b = v.real("pin_ripple", pin_ripple, lo=0.0)
        z = v.positive("mesh_order", mesh_order)
        if mesh_phases is None:
            gam = np.zeros(n)
        else:
            gam = v.finite_array("mesh_phases", mesh_phases, ndim=1)
        if gam.size != n:
            raise InputError(f"mesh_phases: {gam.size} values for {n} planets")
        t = np.arange(steps + 1) * dt
        theta = w * t
        f = v.real("mean_force", mean_force) * (
            1.0 + a * np.cos(z * theta[:, None] - 2.0 * math.pi * gam[None, :])
        )
        if pin_order is not None:
            p = v.positive("pin_order", pin_order)
            f = f * (1.0 + b * np.cos(p * theta))[:, None]
        return cls(
            t,
            f,
            carrier_angle=theta,
            planet_angles_deg=planet_angles_deg,
            pressure_angle_deg=pressure_angle_deg,
        )

    def resampled(self, dt: float) -> RingLoads:
        """The same history linearly interpolated onto steps of ``dt`` from t[0]
        (within the record only; the last step ends at or before t[-1])."""
        dt = v.positive("dt", dt)
        steps = math.floor(self.duration / dt * (1 + 1e-12))
        if steps < 1:
            raise InputError(f"dt = {dt}: longer than the record ({self.duration} s)")
        t = self.t[0] + np.arange(steps + 1) * dt
        force = np.column_stack([np.interp(t, self.t, c) for c in self.force.T])
        kw = {
            "pressure_angle_deg": self.pressure_angle_deg,
            "positions": np.column_stack([np.interp(t, self.t, c) for c in self.positions.T]),
        }
        if self.carrier_angle is not None:
            kw["carrier_angle"] = np.interp(t, self.t, self.carrier_angle)
        return RingLoads(t, force, **kw)

    def __repr__(self):
        return (
            f"RingLoads({self.t.size} samples, dt={self.dt:g} s, {self.n_planets} planets, "
            f"α={self.pressure_angle_deg:g}°)"
        )

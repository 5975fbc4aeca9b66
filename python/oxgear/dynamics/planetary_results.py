"""Result of :meth:`oxgear.dynamics.PlanetaryModel.simulate`: the time response of the
planetary drive line, its mesh forces, the fixed-frame transformation (thesis eqs.
6.7-6.9) and the resampling to carrier angle."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..results import Result
from . import _checks
from .results import AngleDomainSignals, resample_to_angle

__all__ = ["PlanetaryResponse"]

_STATE = "m (translations, u = r·θ) or rad (motor, load): see dof_labels"
_MESH = ("time", "planet")


@dataclass(frozen=True, eq=False)
class PlanetaryResponse(Result):
    """Time response of the planetary drive line, one row per recorded step (the
    start included).

    State arrays ``displacement``, ``velocity``, ``acceleration`` have the columns
    ``dof_labels``: per body x, y (translations in the frame turning with the carrier,
    m) and u = r·θ (the **absolute** rotation on the base radius, m; the carrier's on
    the planet-centre radius), planets radial ζ, tangential η, u; then the motor and
    load angles (rad). Mesh arrays are (time, planet), planet 1 first: force along the
    line of action (N, positive in compression, 0 when the teeth separate), deflection
    δ (the dynamic transmission error, m), stiffness along the line of action (N/m),
    contact flag.

    For the ring model (moving planet loads): ``t``, ``carrier_angle`` and
    ``carrier_speed``, ``planet_position`` (fixed-frame angle of each planet centre)
    and ``ring_mesh_force`` F (T, N). Planet n pushes on the ring with
    F·(−cos α e_t + sin α e_r), α = ``pressure_angle_deg["ring"]`` and (e_r, e_t) the
    radial and counter-clockwise tangential directions at the planet's position: a
    tangential part F cos α against the carrier's (counter-clockwise) rotation and a
    radial part F sin α outward (thesis eq. 6.13's F cos α and F sin α).
    """

    SCHEMA = {
        "t": (("time",), "s", "time"),
        "displacement": (("time", "dof"), _STATE, "state (see dof_labels)"),
        "velocity": (("time", "dof"), _STATE + " per s", "state velocity"),
        "acceleration": (("time", "dof"), _STATE + " per s²", "state acceleration"),
        "frame_angle": (("time",), "rad", "angle Φ of the frame the translations are in"),
        "sun_mesh_force": (_MESH, "N", "sun-planet mesh force (line of action)"),
        "ring_mesh_force": (_MESH, "N", "ring-planet mesh force (line of action)"),
        "sun_mesh_deflection": (_MESH, "m", "sun-planet mesh deflection δ (dynamic TE)"),
        "ring_mesh_deflection": (_MESH, "m", "ring-planet mesh deflection δ (dynamic TE)"),
        "sun_mesh_stiffness": (_MESH, "N/m", "sun-planet mesh stiffness used"),
        "ring_mesh_stiffness": (_MESH, "N/m", "ring-planet mesh stiffness used"),
        "sun_in_contact": (_MESH, "1", "sun-planet teeth in contact"),
        "ring_in_contact": (_MESH, "1", "ring-planet teeth in contact"),
        "iterations": (("time",), "1", "linear solves of the step (max since the last sample)"),
    }
    t: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    frame_angle: np.ndarray
    sun_mesh_force: np.ndarray
    ring_mesh_force: np.ndarray
    sun_mesh_deflection: np.ndarray
    ring_mesh_deflection: np.ndarray
    sun_mesh_stiffness: np.ndarray
    ring_mesh_stiffness: np.ndarray
    sun_in_contact: np.ndarray
    ring_in_contact: np.ndarray
    iterations: np.ndarray
    dof_labels: list = field(default_factory=list)
    teeth: dict = field(default_factory=dict)
    base_radius: dict = field(default_factory=dict)
    pressure_angle_deg: dict = field(default_factory=dict)
    planet_angles_deg: list = field(default_factory=list)
    frame: str = "carrier"
    steady_speed: float | None = None
    total_solves: int = 0
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        # The class's own invariants, which the generic Result.load cannot know: the
        # state columns are named by dof_labels, the mesh columns are the planets, and
        # the views need the tooth numbers and base radii (a file whose header lost its
        # fields must not load into a result that fails on first use).
        dim = np.shape(self.displacement)[1] if np.ndim(self.displacement) == 2 else None
        labels = self.dof_labels
        if (
            not isinstance(labels, list)
            or not all(isinstance(x, str) for x in labels)
            or len(labels) != dim
        ):
            raise InputError(
                f"dof_labels: {len(labels) if isinstance(labels, list) else labels!r} labels "
                f"for {dim} state columns (displacement shape {np.shape(self.displacement)})"
            )
        angles = self.planet_angles_deg
        n_mesh = np.shape(self.sun_mesh_force)[1] if np.ndim(self.sun_mesh_force) == 2 else None
        if not isinstance(angles, list) or len(angles) != n_mesh or not angles:
            raise InputError(
                f"planet_angles_deg: {len(angles) if isinstance(angles, list) else angles!r} "
                f"planet angles for {n_mesh} mesh columns"
            )
        for name, keys in (
            ("teeth", ("sun", "planet", "ring")),
            ("base_radius", ("sun", "ring", "carrier", "planet")),
            ("pressure_angle_deg", ("sun", "ring")),
        ):
            d = getattr(self, name)
            if not isinstance(d, dict) or any(k not in d for k in keys):
                raise InputError(f"{name} = {v.describe(d)}: needs the keys {list(keys)}")
            for k in keys:
                v.positive(f"{name}[{k!r}]", d[k])
        v.choice("frame", self.frame, ("carrier", "nominal"))
        for lab in (*(f"{b}.u" for b in ("sun", "ring", "carrier")), "motor", "load"):
            if lab not in labels:
                raise InputError(f"dof_labels: {lab!r} is missing")

    # -- named views ----------------------------------------------------------------------
    def _col(self, arr, label: str) -> np.ndarray:
        return np.asarray(arr)[:, self.dof_labels.index(label)]

    def _angle(self, arr, body: str) -> np.ndarray:
        return self._col(arr, f"{body}.u") / self.base_radius[body]

    @property
    def n_planets(self) -> int:
        return len(self.planet_angles_deg)

    carrier_angle = property(lambda s: s._angle(s.displacement, "carrier"), doc="θc (rad)")
    carrier_speed = property(lambda s: s._angle(s.velocity, "carrier"), doc="θ̇c (rad/s)")
    sun_angle = property(lambda s: s._angle(s.displacement, "sun"), doc="θs (rad)")
    sun_speed = property(lambda s: s._angle(s.velocity, "sun"), doc="θ̇s (rad/s)")
    ring_angle = property(lambda s: s._angle(s.displacement, "ring"), doc="θr (rad)")
    motor_speed = property(lambda s: s._col(s.velocity, "motor"), doc="θ̇m (rad/s)")
    load_speed = property(lambda s: s._col(s.velocity, "load"), doc="θ̇out (rad/s)")
    sun_x = property(lambda s: s._col(s.displacement, "sun.x"), doc="xs, carrier frame (m)")
    sun_y = property(lambda s: s._col(s.displacement, "sun.y"), doc="ys, carrier frame (m)")

    @property
    def carrier_angle_on_ring(self) -> np.ndarray:
        """θc − θr (rad): the angle the mesh curves are read at."""
        return self.carrier_angle - self.ring_angle

    @property
    def planet_speed(self) -> np.ndarray:
        """Absolute planet speeds (T, N) (rad/s; negative: against the carrier)."""
        rb = self.base_radius["planet"]
        cols = [self.dof_labels.index(f"planet{k + 1}.u") for k in range(self.n_planets)]
        return np.asarray(self.velocity)[:, cols] / rb

    @property
    def planet_position(self) -> np.ndarray:
        """Fixed-frame angle of each planet centre (T, N): θc + ψ_n (rad), ψ_n from
        planet 1 (the fixed frame's X axis is planet 1's direction at θc = 0)."""
        psi = np.radians(np.asarray(self.planet_angles_deg) - self.planet_angles_deg[0])
        return self.carrier_angle[:, None] + psi[None, :]

    @property
    def transmission_error(self) -> np.ndarray:
        """Torsional transmission error of the sun against the carrier,
        θs − θr − (1 + Zr/Zs)(θc − θr) (rad): 0 for rigid gears."""
        z = self.teeth
        i = 1.0 + z["ring"] / z["sun"]
        return self.sun_angle - self.ring_angle - i * self.carrier_angle_on_ring

    def _frame_rates(self) -> tuple[np.ndarray, np.ndarray]:
        """Ω and Ω̇ of the frame."""
        if self.frame == "carrier":
            return self.carrier_speed, self._angle(self.acceleration, "carrier")
        w = np.gradient(np.unwrap(np.asarray(self.frame_angle)), self.t)
        return w, np.zeros_like(w)

    def fixed_frame(self, body: str = "sun") -> dict:
        """Translation of ``body`` ("sun", "ring", "carrier" or "planet<n>", the
        planet's deflection from its nominal position) in the fixed frame: {"x", "y",
        "vx", "vy", "ax", "ay"} (m, m/s, m/s²), thesis eqs. 6.7-6.9 with
        (X, Y) = Rᵀ(Φ)(x, y), R = [[cos Φ, sin Φ], [−sin Φ, cos Φ]]."""
        if not isinstance(body, str):
            raise InputError(
                f"body = {v.describe(body)}: must be 'sun', 'ring', 'carrier' or 'planet<n>'"
            )
        if body.startswith("planet"):
            k = int(body[6:]) - 1 if body[6:].isdigit() else -1
            if not 0 <= k < self.n_planets:
                raise InputError(f"body = {body!r}: planets are planet1 … planet{self.n_planets}")
            labels = (f"{body}.zeta", f"{body}.eta")
            extra = math.radians(self.planet_angles_deg[k] - self.planet_angles_deg[0])
        elif body in ("sun", "ring", "carrier"):
            labels = (f"{body}.x", f"{body}.y")
            extra = 0.0
        else:
            raise InputError(f"body = {body!r}: must be 'sun', 'ring', 'carrier' or 'planet<n>'")
        x, y = (self._col(self.displacement, lab) for lab in labels)
        vx, vy = (self._col(self.velocity, lab) for lab in labels)
        ax, ay = (self._col(self.acceleration, lab) for lab in labels)
        phi = np.asarray(self.frame_angle) + extra
        w, wd = self._frame_rates()
        c, s = np.cos(phi), np.sin(phi)
        # Position, then its derivatives with the frame turning at Ω (Ω̇).
        X, Y = c * x - s * y, s * x + c * y
        dx, dy = c * vx - s * vy, s * vx + c * vy  # R^T applied to the rates
        VX, VY = dx - w * Y, dy + w * X
        ddx, ddy = c * ax - s * ay, s * ax + c * ay
        AX = ddx - 2 * w * dy - wd * Y - w * w * X
        AY = ddy + 2 * w * dx + wd * X - w * w * Y
        return {"x": X, "y": Y, "vx": VX, "vy": VY, "ax": AX, "ay": AY}

    # -- conversion ---------------------------------------------------------------------
    def to_xarray(self):
        ds = super().to_xarray()
        return ds.assign_coords(dof=list(self.dof_labels), planet=np.arange(1, self.n_planets + 1))

    def _series(self, name: str) -> dict:
        """name → (T,) arrays; a per-planet array "x" gives "x[0]" … "x[N-1]", and
        "x[k]" selects one column."""
        base, k = name, None
        if name.endswith("]") and "[" in name:
            base, idx = name[:-1].split("[", 1)
            if not idx.isdigit():
                raise InputError(f"quantities: {name!r}: the index must be a planet column 0…N-1")
            k = int(idx)
        try:
            y = np.asarray(getattr(self, base), dtype=float)
        except AttributeError:
            raise InputError(f"quantities: {base!r} is not a series of this result") from None
        if y.ndim == 1 and k is None:
            return {name: y}
        if y.ndim == 2 and y.shape[1] == self.n_planets:
            if k is None:
                return {f"{base}[{j}]": y[:, j] for j in range(y.shape[1])}
            if k < y.shape[1]:
                return {name: y[:, k]}
        raise InputError(f"quantities: {name!r} is not a per-sample or per-planet series")

    def _unit(self, name: str) -> str:
        base = name.split("[", 1)[0]
        return self.SCHEMA[base][1] if base in self.SCHEMA else _PROPERTY_UNITS.get(base, "")

    def to_angle_domain(
        self,
        quantities=("carrier_speed", "ring_mesh_force", "sun_mesh_force"),
        samples_per_revolution: int | None = None,
        method: str = "cubic",
    ) -> AngleDomainSignals:
        """Resamples signals to equal steps of the carrier angle relative to the ring
        over the whole carrier revolutions the record holds (thesis §1.5: 210 points
        per revolution for its force plots; spectra need more). Per-planet arrays give
        one signal per planet, "name[k]" (column k, planet k + 1)."""
        series: dict = {}
        for q in _checks.names("quantities", quantities):
            series |= self._series(q)
        units = {q: self._unit(q) for q in series}
        if samples_per_revolution is not None:
            v.integer("samples_per_revolution", samples_per_revolution, lo=4)
        return resample_to_angle(
            self.t,
            self.carrier_angle_on_ring,
            series,
            units,
            "carrier",
            samples_per_revolution,
            method,
            self.meta,
        )

    # -- plotting -------------------------------------------------------------------------
    def plot(self, quantities=("carrier_speed", "sun_mesh_force", "ring_mesh_force"), axes=None):
        """One panel per quantity against time (per-planet arrays: one line per
        planet); returns the array of Axes."""
        import matplotlib.pyplot as plt

        names = list(quantities)
        if axes is None:
            _, axes = plt.subplots(
                len(names), 1, sharex=True, figsize=(7.0, 1.9 * len(names)), layout="constrained"
            )
        axes = np.atleast_1d(axes)
        for ax, name in zip(axes, names, strict=True):
            for label, y in self._series(name).items():
                ax.plot(self.t, y, lw=0.7, label=label)
            if len(self._series(name)) > 1:
                ax.legend(fontsize=7, ncol=self.n_planets)
            ax.set_ylabel(f"{name}\n({self._unit(name)})", fontsize=8)
        axes[-1].set_xlabel("time (s)")
        return axes


_PROPERTY_UNITS = {
    "carrier_angle": "rad",
    "carrier_speed": "rad/s",
    "sun_angle": "rad",
    "sun_speed": "rad/s",
    "ring_angle": "rad",
    "motor_speed": "rad/s",
    "load_speed": "rad/s",
    "sun_x": "m",
    "sun_y": "m",
    "carrier_angle_on_ring": "rad",
    "planet_speed": "rad/s",
    "planet_position": "rad",
    "transmission_error": "rad",
}

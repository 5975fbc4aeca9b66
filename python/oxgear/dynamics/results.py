"""Result objects of the spur-pair dynamics: the time response and its resampling to
the shaft-angle domain."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..results import Result
from . import _checks

__all__ = ["DOF", "AngleDomainSignals", "SpurResponse", "resample_to_angle"]

#: Degrees of freedom of the state arrays, in order (thesis eq. 4.9).
DOF = ("motor_angle", "pinion_y", "pinion_angle", "gear_y", "gear_angle", "load_angle")
_DOF_UNITS = ("rad", "m", "rad", "m", "rad", "rad")
_STATE = "m for pinion_y and gear_y, rad for the angles (see the dof coordinate)"


@dataclass(frozen=True, eq=False)
class SpurResponse(Result):
    """Time response of :class:`oxgear.dynamics.SpurPair` (one row per recorded step,
    the start included).

    The state arrays ``displacement``, ``velocity`` and ``acceleration`` have the
    columns of :data:`DOF`; named views (``pinion_speed``, ``gear_y_velocity``, ...)
    are properties. ``meta["stiffness_source"]`` says where the mesh stiffness came
    from.
    """

    SCHEMA = {
        "t": (("time",), "s", "time"),
        "displacement": (("time", "dof"), _STATE, "state x = [θm, yp, θp, yg, θg, θout]"),
        "velocity": (("time", "dof"), _STATE + " per s", "state velocity"),
        "acceleration": (("time", "dof"), _STATE + " per s²", "state acceleration"),
        "mesh_stiffness": (("time",), "N*m/rad", "torsional mesh stiffness used"),
        "mesh_force": (("time",), "N", "mesh force along the line of action"),
        "mesh_deflection": (("time",), "m", "p = yp + rp θp − yg − rg θg (eq. 4.7)"),
        "in_contact": (("time",), "1", "contact flag h (False: teeth separated)"),
        "center_distance": (("time",), "m", "operating centre distance d' (eq. 4.17)"),
        "pressure_angle": (("time",), "rad", "operating pressure angle α' (eq. 4.18)"),
        "contact_ratio": (("time",), "1", "path of contact / (π m cos α)"),
        "contact_ratio_thesis_code": (
            ("time",),
            "1",
            "path of contact / (π m cos α'), the thesis MATLAB's formula",
        ),
        "transmission_error": (("time",), "m", "rp θp − rg θg (the MATLAB's te)"),
        "iterations": (("time",), "1", "linear solves of the step (max since the last sample)"),
        "center_distance_change_before": (
            ("time",),
            "m",
            "Model II: |Δd(first solve) − Δd(start)|, thesis |b1 − b2| before iterating",
        ),
        "center_distance_change_after": (
            ("time",),
            "m",
            "Model II: |b1 − b2| after the last solve (≤ the tolerance)",
        ),
    }
    t: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    mesh_stiffness: np.ndarray
    mesh_force: np.ndarray
    mesh_deflection: np.ndarray
    in_contact: np.ndarray
    center_distance: np.ndarray
    pressure_angle: np.ndarray
    contact_ratio: np.ndarray
    contact_ratio_thesis_code: np.ndarray
    transmission_error: np.ndarray
    iterations: np.ndarray
    center_distance_change_before: np.ndarray
    center_distance_change_after: np.ndarray
    design_center_distance: float = 0.0
    base_radii: list = field(default_factory=list)
    model: str = "II"
    steady_speed: float | None = None
    total_solves: int = 0
    meta: dict = field(default_factory=dict)

    # -- named views ----------------------------------------------------------------------
    def _col(self, arr, name):
        return np.asarray(arr)[:, DOF.index(name)]

    pinion_speed = property(lambda s: s._col(s.velocity, "pinion_angle"), doc="θ̇p (rad/s)")
    gear_speed = property(lambda s: s._col(s.velocity, "gear_angle"), doc="θ̇g (rad/s)")
    motor_speed = property(lambda s: s._col(s.velocity, "motor_angle"), doc="θ̇m (rad/s)")
    load_speed = property(lambda s: s._col(s.velocity, "load_angle"), doc="θ̇out (rad/s)")
    pinion_angle = property(lambda s: s._col(s.displacement, "pinion_angle"), doc="θp (rad)")
    gear_angle = property(lambda s: s._col(s.displacement, "gear_angle"), doc="θg (rad)")
    pinion_y = property(lambda s: s._col(s.displacement, "pinion_y"), doc="yp (m)")
    gear_y = property(lambda s: s._col(s.displacement, "gear_y"), doc="yg (m)")
    pinion_y_velocity = property(lambda s: s._col(s.velocity, "pinion_y"), doc="ẏp (m/s)")
    gear_y_velocity = property(
        lambda s: s._col(s.velocity, "gear_y"), doc="ẏg (m/s), the thesis's output signal"
    )

    @property
    def center_distance_change(self) -> np.ndarray:
        """Δd = d' − d0 (m), thesis Fig. 4.18a."""
        return np.asarray(self.center_distance) - self.design_center_distance

    @property
    def pressure_angle_deg(self) -> np.ndarray:
        """α' (degrees)."""
        return np.degrees(self.pressure_angle)

    @property
    def transmission_error_angle(self) -> np.ndarray:
        """θp − (rg/rp) θg (rad): the TE of thesis Table 4.4 (θp − θg for 23/23)."""
        rp, rg = self.base_radii
        return self.pinion_angle - (rg / rp) * self.gear_angle

    # -- conversion ---------------------------------------------------------------------
    def to_xarray(self):
        ds = super().to_xarray()
        ds = ds.assign_coords(dof=list(DOF))
        ds["dof_units"] = ("dof", list(_DOF_UNITS))
        return ds

    def to_angle_domain(
        self,
        quantities=("pinion_speed", "gear_y_velocity", "transmission_error_angle"),
        samples_per_revolution: int | None = None,
        shaft: str = "pinion",
        method: str = "cubic",
    ) -> AngleDomainSignals:
        """Resamples signals to equal steps of shaft angle over the whole revolutions
        the record holds (thesis §4.4: signals "resampled to equispaced phase").

        Parameters
        ----------
        quantities : sequence of str
            Names of per-sample arrays or properties of this result.
        samples_per_revolution : int, optional
            Default: the mean number of time samples per revolution, rounded up to an
            even number (no coarser than the time record).
        shaft : {"pinion", "gear"}
        method : {"cubic", "linear"}
            Interpolation in angle (cubic: scipy's CubicSpline).
        """
        v.choice("shaft", shaft, ("pinion", "gear"))
        theta = np.asarray(self.pinion_angle if shaft == "pinion" else self.gear_angle)
        series = {}
        for name in _checks.names("quantities", quantities):
            try:
                series[name] = np.asarray(getattr(self, name), dtype=float)
            except AttributeError:
                raise InputError(f"quantities: {name!r} is not a series of this result") from None
        units = {
            q: self.SCHEMA[q][1] if q in self.SCHEMA else _PROPERTY_UNITS.get(q, "") for q in series
        }
        return resample_to_angle(
            self.t, theta, series, units, shaft, samples_per_revolution, method, self.meta
        )

    # -- plotting -------------------------------------------------------------------------
    def plot(
        self,
        quantities=(
            "pinion_speed",
            "center_distance_change",
            "pressure_angle_deg",
            "contact_ratio_thesis_code",
        ),
        axes=None,
    ):
        """One panel per quantity against time (thesis Fig. 4.18 style); returns the
        array of Axes."""
        import matplotlib.pyplot as plt

        names = list(quantities)
        if axes is None:
            _, axes = plt.subplots(
                len(names), 1, sharex=True, figsize=(7.0, 1.8 * len(names)), layout="constrained"
            )
        axes = np.atleast_1d(axes)
        for ax, name in zip(axes, names, strict=True):
            ax.plot(self.t, getattr(self, name), lw=0.8)
            unit = self.SCHEMA[name][1] if name in self.SCHEMA else _PROPERTY_UNITS.get(name, "")
            ax.set_ylabel(f"{name}\n({unit})", fontsize=8)
        axes[-1].set_xlabel("time (s)")
        return axes


_PROPERTY_UNITS = {
    "pinion_speed": "rad/s",
    "gear_speed": "rad/s",
    "motor_speed": "rad/s",
    "load_speed": "rad/s",
    "pinion_angle": "rad",
    "gear_angle": "rad",
    "pinion_y": "m",
    "gear_y": "m",
    "pinion_y_velocity": "m/s",
    "gear_y_velocity": "m/s",
    "center_distance_change": "m",
    "pressure_angle_deg": "deg",
    "transmission_error_angle": "rad",
}


def resample_to_angle(
    t,
    theta,
    series: dict,
    units: dict,
    shaft: str,
    samples_per_revolution: int | None = None,
    method: str = "cubic",
    meta: dict | None = None,
) -> AngleDomainSignals:
    """Resamples per-sample ``series`` (name → (T,) array) recorded at times ``t`` to
    equal steps of the shaft angle ``theta`` (rad, increasing at every sample) over
    the whole revolutions the record holds.

    ``samples_per_revolution`` defaults to the mean number of time samples per
    revolution rounded up to an even number (no coarser than the time record);
    ``method`` is "cubic" (scipy's CubicSpline) or "linear".
    """
    v.choice("method", method, ("cubic", "linear"))
    theta = np.asarray(theta, dtype=float)
    if theta.size < 4 or np.any(np.diff(theta) <= 0.0):
        raise InputError(f"the {shaft} angle must increase at every sample to resample to angle")
    turns = (theta[-1] - theta[0]) / (2.0 * math.pi)
    revolutions = math.floor(turns + 1e-9)
    if revolutions < 1:
        raise InputError(
            f"the record covers {turns:.3f} {shaft} revolutions; at least one is needed"
        )
    if samples_per_revolution is None:
        per_rev = (theta.size - 1) / turns
        samples_per_revolution = 2 * math.ceil(per_rev / 2)
    n = v.integer("samples_per_revolution", samples_per_revolution, lo=4)
    angle = theta[0] + 2.0 * math.pi * np.arange(revolutions * n) / n
    names = list(series)
    for name, y in series.items():
        if y.shape != theta.shape:
            raise InputError(f"quantities: {name!r} is not a per-sample series")
    data = np.column_stack([np.asarray(t), *series.values()])
    if method == "cubic":
        from scipy.interpolate import CubicSpline

        res = CubicSpline(theta, data, axis=0)(angle)
    else:
        res = np.column_stack([np.interp(angle, theta, c) for c in data.T])
    return AngleDomainSignals(
        angle=angle - angle[0],
        time=res[:, 0],
        values=res[:, 1:],
        names=names,
        units=[units.get(q, "") for q in names],
        shaft=shaft,
        revolutions=revolutions,
        samples_per_revolution=n,
        meta=dict(meta or {}),
    )


@dataclass(frozen=True, eq=False)
class AngleDomainSignals(Result):
    """Signals resampled to equal steps of a shaft angle: ``values[:, k]`` is the
    series ``names[k]`` (unit ``units[k]``) at ``angle`` (rad from the first sample,
    ``revolutions`` whole revolutions of ``samples_per_revolution`` points), reached at
    ``time``. Ready for ``oxgear.diagnostics`` (orders per revolution of ``shaft``)."""

    SCHEMA = {
        "angle": (("sample",), "rad", "shaft angle from the first sample"),
        "time": (("sample",), "s", "time at which the shaft reached the angle"),
        "values": (("sample", "signal"), "see units", "resampled signals"),
    }
    angle: np.ndarray
    time: np.ndarray
    values: np.ndarray
    names: list = field(default_factory=list)
    units: list = field(default_factory=list)
    shaft: str = "pinion"
    revolutions: int = 1
    samples_per_revolution: int = 1
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return np.asarray(self.values)[:, self.names.index(name)]
        except ValueError:
            raise KeyError(f"{name!r}: the signals are {self.names}") from None

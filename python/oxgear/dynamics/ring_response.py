"""The result of :meth:`oxgear.dynamics.RingModel.simulate`: the rim sensors' signals
with their units, and their resampling to carrier angle for order analysis."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..results import Result
from .results import AngleDomainSignals, resample_to_angle

__all__ = ["RingResponse"]


@dataclass(frozen=True, eq=False)
class RingResponse(Result):
    """Signals of the sensors on the ring (one row per recorded step, the start
    included): ``signals[:, k]`` is sensor ``sensor_names[k]``, reading
    ``quantities[k]`` in ``units[k]`` at ``sensor_angles[k]`` (rad) and
    ``sensor_radii[k]`` (m). ``carrier_angle`` is the carrier rotation at each record
    when the loads carried one. ``response["name"]`` gives one signal."""

    SCHEMA = {
        "t": (("time",), "s", "time"),
        "signals": (("time", "sensor"), "see units", "sensor readings"),
        "sensor_angles": (("sensor",), "rad", "sensor angle (fixed frame)"),
        "sensor_radii": (("sensor",), "m", "sensor radius within the rim"),
        "carrier_angle": (("time",), "rad", "carrier rotation"),
    }
    t: np.ndarray
    signals: np.ndarray
    sensor_angles: np.ndarray
    sensor_radii: np.ndarray
    carrier_angle: np.ndarray | None = None
    sensor_names: list = field(default_factory=list)
    quantities: list = field(default_factory=list)
    units: list = field(default_factory=list)
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return np.asarray(self.signals)[:, self.sensor_names.index(name)]
        except ValueError:
            raise KeyError(f"{name!r}: the sensors are {self.sensor_names}") from None

    def to_xarray(self):
        ds = super().to_xarray()
        ds = ds.assign_coords(sensor=list(self.sensor_names))
        ds["sensor_units"] = ("sensor", list(self.units))
        ds["sensor_quantity"] = ("sensor", list(self.quantities))
        return ds

    def to_angle_domain(
        self,
        sensors=None,
        samples_per_revolution: int | None = None,
        skip_revolutions: int = 0,
        method: str = "cubic",
    ) -> AngleDomainSignals:
        """Resamples sensor signals to equal steps of carrier angle over the whole
        carrier revolutions after the first ``skip_revolutions`` (to leave a start-up
        transient out), ready for ``oxgear.diagnostics`` (orders per carrier
        revolution).

        Parameters
        ----------
        sensors : sequence of str, optional
            Sensor names (default all).
        samples_per_revolution : int, optional
            Default: the mean number of time samples per revolution, rounded up to an
            even number.
        method : {"cubic", "linear"}
        """
        if self.carrier_angle is None:
            raise InputError(
                "this response has no carrier angle (the loads were given as positions)"
            )
        skip = v.integer("skip_revolutions", skip_revolutions, lo=0)
        theta = np.asarray(self.carrier_angle)
        # The first sample at or after the skipped revolutions (to round-off).
        start = theta[0] + 2.0 * math.pi * skip * (1.0 - 1e-12)
        i0 = int(np.searchsorted(theta, start)) if theta.size and skip else 0
        if i0 >= theta.size - 1:
            raise InputError(
                f"skip_revolutions = {skip}: the record covers "
                f"{(theta[-1] - theta[0]) / (2 * math.pi):.3f} carrier revolutions"
            )
        names = list(self.sensor_names) if sensors is None else list(sensors)
        series = {name: self[name][i0:] for name in names}
        units = {name: self.units[self.sensor_names.index(name)] for name in names}
        return resample_to_angle(
            np.asarray(self.t)[i0:],
            theta[i0:],
            series,
            units,
            "carrier",
            samples_per_revolution,
            method,
            self.meta,
        )

    def plot(self, sensors=None, axes=None):
        """One panel per sensor against time; returns the array of Axes."""
        import matplotlib.pyplot as plt

        names = list(self.sensor_names) if sensors is None else list(sensors)
        if not names:
            raise InputError("the response has no sensors to plot")
        if axes is None:
            _, axes = plt.subplots(
                len(names), 1, sharex=True, figsize=(7.0, 1.8 * len(names)), layout="constrained"
            )
        axes = np.atleast_1d(axes)
        for ax, name in zip(axes, names, strict=True):
            k = self.sensor_names.index(name)
            ax.plot(self.t, self[name], lw=0.8)
            ax.set_ylabel(f"{name}\n({self.units[k]})", fontsize=8)
        axes[-1].set_xlabel("time (s)")
        return axes

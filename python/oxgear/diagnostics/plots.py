"""Matplotlib plots of diagnostics results, with axes in shaft angle (degrees) and
orders for angle-domain records. Every function takes an optional ``ax`` and returns
the Axes it drew on; nothing is shown or saved here."""

from __future__ import annotations

import numbers

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..plotting import _axes as _new_or_given_axes
from . import _checks as c
from . import _orderbins as ob
from .spectra import order_spectrum


def _axes(ax, figsize):
    """A new figure's Axes, or the matplotlib Axes given."""
    if ax is not None:
        from matplotlib.axes import Axes

        if not isinstance(ax, Axes):
            raise InputError(f"ax = {v.describe(ax)}: must be a matplotlib Axes or None")
    return _new_or_given_axes(ax, figsize=figsize)


def _result(name: str, value, cls):
    if not isinstance(value, cls):
        raise InputError(f"{name} = {v.describe(value)}: must be a {cls.__name__}")
    return value


def plot_angle_record(ta, revolutions: int = 1, ax=None, *, label=None, **kwargs):
    """An angle-domain record against shaft angle (degrees)."""
    return _plot_record("ta", ta, revolutions, ax, label, **kwargs)


def _plot_record(name, ta, revolutions, ax, label, **kwargs):
    x, r = ob.record(name, ta, revolutions)
    if label is not None and not isinstance(label, str | numbers.Number):
        raise InputError(f"label = {v.describe(label)}: must be a string or None")
    ax = _axes(ax, figsize=(7.0, 3.0))
    ax.plot(360.0 * r * np.arange(x.size) / x.size, x, label=label, **kwargs)
    ax.set_xlabel("shaft angle (°)")
    ax.set_xlim(0.0, 360.0 * r)
    if label is not None:
        ax.legend()
    return ax


def plot_order_spectrum(
    ta, revolutions: int = 1, ax=None, *, scale="rms", db=True, max_order=None, **kwargs
):
    """Order spectrum as stems-free lines (RMS in dB by default)."""
    orders, values = order_spectrum(ta, revolutions, scale=scale, db=db)
    top = orders[-1] if max_order is None else v.real("max_order", max_order, lo=0.0)
    ax = _axes(ax, figsize=(7.0, 3.0))
    keep = orders <= top
    ax.plot(orders[keep], values[keep], **kwargs)
    ax.set_xlabel("order (per revolution)")
    ax.set_ylabel(f"{scale}{' (dB)' if db else ''}")
    return ax


def plot_demodulation(am, pm, revolutions: int = 1, ax=None):
    """AM (left axis) and PM in degrees (right axis) against shaft angle."""
    pm = c.signal("pm", pm)
    ax = _plot_record("am", am, revolutions, ax, None, color="C0")
    ax.set_ylabel("amplitude modulation", color="C0")
    twin = ax.twinx()
    twin.plot(360.0 * revolutions * np.arange(pm.size) / pm.size, np.degrees(pm), color="C1")
    twin.set_ylabel("phase modulation (°)", color="C1")
    return ax


def plot_time_frequency(tf, ax=None, *, db: bool = False, **kwargs):
    """Image of a :class:`TimeFrequency` (angle in degrees and orders in the angle
    domain)."""
    from .timefreq import TimeFrequency

    tf = _result("tf", tf, TimeFrequency)
    db = c.flag("db", db)
    ax = _axes(ax, figsize=(7.0, 4.0))
    vals = np.asarray(tf.values, float)
    if db:
        with np.errstate(divide="ignore"):
            vals = 20.0 * np.log10(np.abs(vals))
    x = tf.time * (360.0 if tf.domain == "angle" else 1.0)
    mesh = ax.pcolormesh(x, tf.frequency, vals, shading="auto", **kwargs)
    ax.figure.colorbar(mesh, ax=ax, label=f"{tf.kind}{' (dB)' if db else ''}")
    if tf.domain == "angle":
        ax.set_xlabel("shaft angle (°)")
        ax.set_ylabel("order")
    else:
        ax.set_xlabel("time (s)")
        ax.set_ylabel("frequency (Hz)")
    ax.set_title(tf.method)
    return ax


def plot_separation(sep, ax=None, **kwargs):
    """Separated planet averages against planet-tooth number."""
    from .planetary import Separation

    sep = _result("sep", sep, Separation)
    ax = _axes(ax, figsize=(7.0, 3.0))
    for p, avg in enumerate(sep.planets):
        teeth = np.arange(avg.size) / sep.samples_per_tooth
        ax.plot(teeth, avg, label=f"planet {p} ({sep.planet_coverage[p]:.0%} covered)", **kwargs)
    ax.set_xlabel("planet tooth")
    ax.legend()
    return ax

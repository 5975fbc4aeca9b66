"""Boundary checks shared by the Python layer: each names the parameter, its value
and the valid range, and raises :class:`oxgear.errors.InputError` (a ValueError)."""

from __future__ import annotations

import math
import numbers
import sys

import numpy as np

from .errors import InputError


def real(
    name: str,
    value,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
) -> float:
    """A finite real number within [lo, hi] (open ends on request)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{name} = {describe(value)}: must be a real number")
    v = float(value)
    if not math.isfinite(v):
        raise InputError(f"{name} = {v}: must be finite")
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise InputError(f"{name} = {v}: must be {'>' if lo_open else '>='} {lo}")
    if hi is not None and (v > hi or (hi_open and v == hi)):
        raise InputError(f"{name} = {v}: must be {'<' if hi_open else '<='} {hi}")
    return v


def positive(name: str, value, *, hi: float | None = None) -> float:
    """A finite real number in (0, hi] whose reciprocal is finite too (a subnormal would
    make every quantity divided by it overflow: a mass of 5e-324 kg, a step of 1e-320 s)."""
    v = real(name, value, lo=0.0, lo_open=True, hi=hi)
    if v < sys.float_info.min:
        raise InputError(
            f"{name} = {v!r}: must be >= {sys.float_info.min!r} (a subnormal number, whose "
            "reciprocal overflows)"
        )
    return v


def optional_positive(name: str, value) -> float | None:
    return None if value is None else positive(name, value)


#: Largest |torque| (N·m) any model takes: 100 times the largest gear drives built
#: (~1e7 N·m, ship and wind-turbine gearboxes). Beyond it the static deflections leave
#: any tooth geometry and the contact iteration has nothing to converge to.
MAX_TORQUE = 1e9


def torque(name: str, value, *, signed: bool = False) -> float:
    """A torque (N·m): > 0 (or, ``signed``, any sign) and at most :data:`MAX_TORQUE` in
    magnitude."""
    if signed:
        return real(name, value, lo=-MAX_TORQUE, hi=MAX_TORQUE)
    return positive(name, value, hi=MAX_TORQUE)


#: Largest integer any count or index of the API takes when the caller sets no
#: tighter bound: it still fits the engine's 32-bit tooth and index types and NumPy's
#: default integer, so a huge Python int is refused here, not as an OverflowError.
MAX_INT = 2**31 - 1


def integer(name: str, value, *, lo: int | None = None, hi: int | None = None) -> int:
    """An integer (Python or NumPy; a float with an integral value is refused) in
    [lo, hi]; ``hi`` defaults to :data:`MAX_INT`."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name} = {describe(value)}: must be an integer")
    v = int(value)
    hi = MAX_INT if hi is None else hi
    if lo is not None and v < lo:
        raise InputError(f"{name} = {v}: must be >= {lo}")
    if hi is not None and v > hi:
        raise InputError(f"{name} = {v}: must be <= {hi}")
    return v


def choice(name: str, value, options: tuple[str, ...]) -> str:
    """One of ``options`` (compared as strings: an array or other unhashable value is
    refused, not compared element-wise)."""
    if not isinstance(value, str) or value not in options:
        raise InputError(
            f"{name} = {describe(value)}: must be one of {', '.join(map(repr, options))}"
        )
    return value


def finite_array(name: str, value, *, ndim: int | None = None, dtype=float) -> np.ndarray:
    """A finite float array (copied), optionally of a given number of dimensions."""
    try:
        a = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as e:
        raise InputError(f"{name}: cannot be read as a numeric array ({e})") from None
    if ndim is not None and a.ndim != ndim:
        raise InputError(f"{name}: must be {ndim}-dimensional, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = np.flatnonzero(~np.isfinite(a.ravel()))
        raise InputError(
            f"{name}: holds {bad.size} non-finite value(s) (NaN or inf), first at flat index "
            f"{bad[0]}"
        )
    return a


def describe(value, limit: int = 80) -> str:
    """A value for a message: an array by its shape, anything else by its repr cut to
    ``limit`` characters (a value passed by mistake must not fill the message)."""
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape}"
    r = repr(value)
    return r if len(r) <= limit else r[: limit - 3] + "..."


def flag(name: str, value) -> bool:
    """True or False (a Python or NumPy bool): a number, a string or an array is
    refused rather than read for its truth value."""
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} = {describe(value)}: must be True or False")
    return bool(value)

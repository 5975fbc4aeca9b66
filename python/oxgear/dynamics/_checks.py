"""Boundary checks of the dynamics layer that :mod:`oxgear._validate` has no generic
form of: bounded angles, true/false flags and lists of quantity names. Each names the
parameter, its value and the valid range, and raises :class:`oxgear.errors.InputError`."""

from __future__ import annotations

import numpy as np

from .. import _validate as v
from ..errors import InputError

#: Largest |angle| (rad) a start angle, a look-up angle or a pin position may have.
#: The engine reduces angles modulo a table period (a mesh cycle, ~0.1-0.3 rad); at
#: 1e8 rad the spacing of doubles is 1.5e-8 rad, just below the look-up tolerance
#: ``angle_tol`` (1e-7 rad by default). Beyond it the reduced angle, the steady
#: deflections and the per-step angle iteration lose their precision (at 1e30 rad no
#: digit of the phase is left). 1e8 rad is ~10 days at the thesis's 114 rad/s.
MAX_ANGLE = 1e8


#: Largest |angle| (degrees) of a pin, node or planet position given in degrees: at
#: 1e9° the spacing of doubles is 1.2e-7° (2e-9 rad), far below the 1e-6 rad the pins
#: must be apart; at 1e30° no digit of the position within a turn is left.
MAX_ANGLE_DEG = 1e9

#: Largest |value| of a state's velocity (rad/s, or m/s for u = r·θ and the
#: translations): 1e6 rad/s is ~1e7 rpm, beyond any gear; far beyond it the load law
#: c·ω² and the centripetal terms Ω²·m overflow.
MAX_SPEED = 1e6


#: Largest |carrier angle| (rad) of a planetary start or static equilibrium. The
#: planetary state holds absolute rotations u = r·θ (m), and the mesh deflections
#: (~1e-5 m) are differences of them: at 1e6 rad their round-off ε·r·θ (~1e-10 m) is
#: 1e-5 of a deflection, and the equilibrium's look-up-angle iteration still resolves
#: its tolerance; at 1e8 rad it no longer converges. 1e6 rad is ~10 h at 27.6 rad/s.
MAX_CARRIER_ANGLE = 1e6


def angle(name: str, value, limit: float = MAX_ANGLE) -> float:
    """A finite angle (rad) with ``|value| <= limit`` (default :data:`MAX_ANGLE`)."""
    return v.real(name, value, lo=-limit, hi=limit)


def angle_deg(name: str, value) -> float:
    """A finite angle (degrees) with ``|value| <= MAX_ANGLE_DEG``."""
    return v.real(name, value, lo=-MAX_ANGLE_DEG, hi=MAX_ANGLE_DEG)


def angle_array(name: str, value) -> np.ndarray:
    """A finite float array of angles (rad) with every ``|value| <= MAX_ANGLE``."""
    a = v.finite_array(name, value)
    if a.size and np.abs(a).max() > MAX_ANGLE:
        k = int(np.argmax(np.abs(a).ravel()))
        raise InputError(
            f"{name}: value {a.ravel()[k]:.6g} rad at flat index {k} is outside "
            f"[-{MAX_ANGLE:.0e}, {MAX_ANGLE:.0e}] rad (beyond it the angle's phase within a "
            "mesh cycle loses its precision)"
        )
    return a


def state(name: str, value) -> np.ndarray:
    """A 1-D state vector: displacements (``name`` without "velocity") bounded by
    :data:`MAX_ANGLE`, velocities by :data:`MAX_SPEED`."""
    a = v.finite_array(name, value, ndim=1)
    limit = MAX_SPEED if "velocity" in name or name.endswith("[1]") else MAX_ANGLE
    if a.size and np.abs(a).max() > limit:
        k = int(np.argmax(np.abs(a)))
        raise InputError(
            f"{name}: value {a[k]:.6g} at index {k} is outside [-{limit:.0e}, {limit:.0e}] "
            "(rad or m, per second for a velocity): no state of a gear drive"
        )
    return a


def names(name: str, value) -> list[str]:
    """A sequence of quantity names (a single string counts as one name)."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, (list, tuple)) and value and all(isinstance(q, str) for q in value):
        return list(value)
    raise InputError(
        f"{name} = {v.describe(value)}: must be a name or a non-empty sequence of names (str)"
    )

"""Checks shared by the time integrators' ``simulate``: the step count, whether the
step resolves the mesh period, the memory of the recorded samples, the scheme and the
start state — refused up front with what to change, before any integration."""

from __future__ import annotations

import math

from .. import _validate as v
from ..errors import InputError, ResourceError
from . import _checks

SCHEMES = ("newmark", "hht", "generalized_alpha")

#: Steps one simulate() call may take (about 1 h of wall time at 1e-5 s steps).
MAX_STEPS = 1e9
#: Recorded samples one call may return.
MAX_SAMPLES = 20_000_000
#: The mesh stiffness changes stepwise at every change of tooth pairs; an implicit step
#: is stable at any size but follows that change only with several steps per mesh
#: period. Ten keeps the period error of average-acceleration Newmark below 0.1 %
#: (Δ T/T ≈ (ω Δt)²/12 at ω Δt = 2π/10 ... 3 % for the mesh harmonic itself) and
#: places a few steps on each single-contact zone; coarser steps give a smooth,
#: silently wrong response.
MIN_STEPS_PER_MESH_PERIOD = 10


def mesh_frequency(steady_speed, teeth: int) -> float:
    """Mesh frequency (Hz) at the steady speed ``steady_speed()`` (rad/s) of the member
    with ``teeth`` teeth relative to its mate; NaN (no resolution check) when the load
    law has no steady speed (a constant load with a start state)."""
    try:
        return abs(steady_speed()) * teeth / (2.0 * math.pi)
    except InputError:
        return math.nan


def plan(
    duration,
    dt,
    output_every,
    *,
    mesh_frequency: float,
    bytes_per_sample: float,
    speed_from: str = "",
) -> tuple[float, int, int]:
    """Validated ``(dt, n_steps, output_every)`` of a run of ``duration`` seconds.
    ``speed_from`` says what sets the steady speed (e.g. "input_torque = 100 N·m,
    load_coef = 0.0075"), for the message of a step too coarse for it."""
    if speed_from:
        speed_from = f", the steady speed of {speed_from}"
    dt = v.positive("dt", dt)
    duration = v.positive("duration", duration)
    n_float = duration / dt
    if not n_float <= MAX_STEPS:
        raise ResourceError(
            f"duration / dt = {n_float:.3g} steps (duration = {duration} s, dt = {dt} s): "
            f"more than the {MAX_STEPS:.0e} steps one call may take; raise dt or split "
            "the run"
        )
    n_steps = round(n_float)
    if n_steps < 1 or abs(n_float - n_steps) > 1e-6 * max(1.0, n_float):
        raise InputError(
            f"duration = {duration}: must be a whole number of steps of dt = {dt} "
            f"(got {n_float:.6f} steps)"
        )
    if math.isfinite(mesh_frequency) and mesh_frequency > 0.0:
        # period / dt, not 1 / (f · dt): f · dt underflows to 0 for a tiny speed.
        per_period = (1.0 / mesh_frequency) / dt
        if per_period < MIN_STEPS_PER_MESH_PERIOD:
            raise InputError(
                f"dt = {dt} s: resolves the mesh period ({1.0 / mesh_frequency:.4g} s at the "
                f"steady mesh frequency {mesh_frequency:.4g} Hz{speed_from}) with "
                f"{per_period:.3g} steps; at least {MIN_STEPS_PER_MESH_PERIOD} are needed to "
                f"follow the mesh-stiffness variation: use dt <= "
                f"{1.0 / (MIN_STEPS_PER_MESH_PERIOD * mesh_frequency):.3g} s"
            )
    every = v.integer("output_every", output_every, lo=1)
    samples = n_steps // every + 1
    if samples > MAX_SAMPLES:
        raise ResourceError(
            f"duration / (dt · output_every) = {samples} samples would need about "
            f"{samples * bytes_per_sample / 1e9:.1f} GB; raise output_every"
        )
    return dt, n_steps, every


def scheme_value(scheme: str, alpha, rho_inf) -> float:
    """The scheme's parameter: 0 for Newmark, HHT's α in [0, 1/3], generalised-α's ρ∞
    in [0, 1]."""
    v.choice("scheme", scheme, SCHEMES)
    # The parameter of the other schemes is unused, but must still be a number.
    v.real("alpha", alpha)
    v.real("rho_inf", rho_inf)
    if scheme == "hht":
        return v.real("alpha", alpha, lo=0.0, hi=1.0 / 3.0)
    if scheme == "generalized_alpha":
        return v.real("rho_inf", rho_inf, lo=0.0, hi=1.0)
    return 0.0


def start_state(start: str, initial_state, labels) -> tuple[list | None, list | None]:
    """``(u0, v0)`` for ``start = "state"`` (two sequences of ``len(labels)``), else
    ``(None, None)``."""
    v.choice("start", start, ("steady", "rest", "state"))
    if start != "state":
        return None, None
    if initial_state is None:
        raise InputError('start = "state" needs initial_state = (displacement, velocity)')
    try:
        u0, v0 = initial_state
    except (TypeError, ValueError):
        raise InputError("initial_state: must be (displacement, velocity)") from None
    u0 = _checks.state("initial_state[0]", u0)
    v0 = _checks.state("initial_state[1]", v0)
    n = len(labels)
    if u0.size != n or v0.size != n:
        raise InputError(f"initial_state: two arrays of {n} ({', '.join(labels)}) expected")
    return u0.tolist(), v0.tolist()

"""Subprocess-isolated fuzzing of oxgear's public API.

A catalogue of calls, each with a valid, fast baseline and named slots (the
parameters), is run in worker subprocesses with one or two slots replaced by hostile
values: NaN, ±inf, −1, 0, a subnormal, ±1e300, huge integers, wrong types, empty,
wrongly shaped and NaN-holding arrays, corrupted result files. Every outcome is
classified:

* ``ok``: the call returned and every float in the result is finite;
* ``nonfinite``: the call returned a NaN or inf somewhere in its result;
* ``oxgear_error``: an :class:`oxgear.OxgearError`, with whether its message names
  the mutated parameter (``named``) or not (``unnamed``);
* ``raw_exception``: any other exception (TypeError, OverflowError, a Rust panic...);
* ``crash``: the worker process died (a segfault, an abort, the memory limit);
* ``hang``: the call did not return within the timeout;
* ``harness_error``: an exception raised before any oxgear code ran (a bug of the
  catalogue entry, not of oxgear).

Workers are isolated so that a crash or a hang is counted instead of killing the
run: each is a ``python tests/fuzz_api.py --worker`` process under an address-space
limit, reading one call per JSON line on stdin and answering on stdout. A call is
named by its catalogue entry and an index ``k``; the mutation is derived from the
entry, ``k`` and the master seed only, so every failure can be replayed::

    python tests/fuzz_api.py --replay ENTRY K --seed SEED

Run the whole harness as a script (``--calls``, ``--workers``, ``--json``;
``python tests/fuzz_api.py --calls 12000`` is the deep run, which tries every
single-slot mutation of the catalogue at least once, except for the two FE entries,
capped because each valid call costs seconds) or through
``tests/test_reliability_fuzz_api.py`` (``OXGEAR_FUZZ_CALLS`` sets the count).
The calls are shared among the entries in proportion to their single-slot mutations,
which come first in each entry's seeded order; beyond them come random one- and
two-slot mutations.
"""

from __future__ import annotations

import argparse
import dataclasses
import fnmatch
import functools
import json
import math
import numbers
import os
import random
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import traceback
import warnings
from collections import Counter, defaultdict
from collections.abc import Callable
from pathlib import Path

import numpy as np

DEFAULT_CALLS = 3000
DEFAULT_SEED = 20261221
#: Per-call limit (s) before a call counts as a hang: the slowest valid calls (the FE
#: entries) take 1-3 s, so 30 s leaves room for a loaded machine.
DEFAULT_TIMEOUT = float(os.environ.get("OXGEAR_FUZZ_TIMEOUT", "30"))
#: Address-space limit of a worker: far above what any baseline needs, low enough
#: that a runaway allocation ends the worker instead of the machine.
WORKER_ADDRESS_SPACE = 4 << 30
#: A fresh worker every so many calls, so that a slow leak cannot build up into a
#: limit hit that would be blamed on an innocent call.
CALLS_PER_WORKER = 500
OUTCOMES = ("ok", "nonfinite", "oxgear_error", "raw_exception", "crash", "hang", "harness_error")

# The library is imported by the workers only: the parent must survive whatever the
# calls do, so it never loads the engine.
ox = dx = dyn = None


def _import_library() -> None:
    global ox, dx, dyn
    import oxgear
    import oxgear.diagnostics
    import oxgear.dynamics

    ox, dx, dyn = oxgear, oxgear.diagnostics, oxgear.dynamics


# ------------------------------------------------------------------ hostile values
GENERIC = (
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "subnormal",
    "1e300",
    "-1e300",
    "2**63",
    "2**70",
    "10**30",
    "str",
    "None",
    "dict",
    "str_list",
    "empty_array",
    "2d_array",
    "array_for_choice",
    "bool",
)
#: Extra values for slots whose baseline is a numeric array.
ARRAY_EXTRA = (
    "nan_in_array",
    "inf_in_array",
    "array_x1e300",
    "array_x_subnormal",
    "array_negated",
    "int_array",
)
#: Corruptions of a saved result file (for the ``path`` slot of ``Result.load``).
FILE_CORRUPTIONS = (
    "truncated",
    "empty_file",
    "random_bytes",
    "npz_nan",
    "npz_inf",
    "npz_wrong_shape",
    "npz_wrong_dtype",
    "npz_missing_array",
    "npz_no_header",
    "npz_header_not_json",
    "npz_header_not_object",
    "npz_unknown_field",
    "npz_missing_field",
    "npz_field_nan",
    "npz_field_wrong_type",
    "other_result_type",
    "renamed_suffix",
    "missing_file",
    "directory",
)


def _is_numeric_array(x) -> bool:
    if isinstance(x, np.ndarray):
        return x.dtype.kind in "iuf" and x.size > 0
    return (
        isinstance(x, (list, tuple))
        and len(x) > 0
        and all(isinstance(e, numbers.Real) and not isinstance(e, bool) for e in x)
    )


def pool_for(entry: Entry, slot: str, baseline) -> tuple[str, ...]:
    """The hostile labels tried in ``slot``."""
    if slot in entry.pools:
        return entry.pools[slot]
    return GENERIC + (ARRAY_EXTRA if _is_numeric_array(baseline) else ())


def hostile(label: str, baseline):
    """The hostile value ``label`` for a slot whose valid value is ``baseline``."""
    simple = {
        "nan": math.nan,
        "inf": math.inf,
        "-inf": -math.inf,
        "-1": -1,
        "0": 0,
        "subnormal": 5e-324,
        "1e300": 1e300,
        "-1e300": -1e300,
        "2**63": 2**63,
        "2**70": 2**70,
        "10**30": 10**30,
        "str": "fuzz",
        "None": None,
        "bool": True,
    }
    if label in simple:
        return simple[label]
    if label == "dict":
        return {"fuzz": 1}
    if label == "str_list":
        return ["fuzz", "zz"]
    if label == "empty_array":
        return np.array([])
    if label == "2d_array":
        # Where a 1-D array is expected, the same values twice as a 2-D array; where
        # a 2-D one is, a 3-D one.
        if _is_numeric_array(baseline) or isinstance(baseline, np.ndarray):
            a = np.asarray(baseline, dtype=float)
            return np.stack([a, a]) if a.ndim != 1 else np.vstack([a, a])
        return np.ones((2, 3))
    if label == "array_for_choice":
        return np.array([baseline]) if isinstance(baseline, str) else np.arange(3.0)
    a = np.array(baseline, dtype=float)
    if label == "nan_in_array":
        a.flat[a.size // 2] = np.nan
        return a
    if label == "inf_in_array":
        a.flat[a.size // 2] = np.inf
        return a
    if label == "array_x1e300":
        return a * 1e300
    if label == "array_x_subnormal":
        return a * 5e-324
    if label == "array_negated":
        return -a
    if label == "int_array":
        return np.round(a).astype(np.int64)
    raise KeyError(f"unknown hostile label {label!r}")


# ------------------------------------------------------------------ catalogue
@dataclasses.dataclass
class Entry:
    """One call of the catalogue.

    ``build()`` gives the valid baseline as a dict slot -> value (the slots are the
    parameters, in the order of ``slots``); ``call(params)`` makes the call and returns
    what to check for non-finite values. ``aliases`` lists, per slot, other names an
    error message may use for it (the documented parameter it feeds). ``allow`` are
    result paths (fnmatch patterns) where NaN is legitimate.
    """

    name: str
    target: str
    slots: tuple[str, ...]
    build: Callable[[], dict]
    call: Callable[[dict], object]
    aliases: dict = dataclasses.field(default_factory=dict)
    pools: dict = dataclasses.field(default_factory=dict)
    allow: tuple[str, ...] = ()
    weight: float = 1.0
    cap: int | None = None
    requires: str | None = None


CATALOGUE: dict[str, Entry] = {}


def entry(name, target, slots, build, *, call=None, **kw):
    """Registers an entry; used as a decorator of its call (or with ``call=``)."""

    def register(fn):
        CATALOGUE[name] = Entry(name, target, tuple(slots.split()), build, fn, **kw)
        return fn

    return register(call) if call is not None else register


def kwcall(path: str) -> Callable[[dict], object]:
    """A call of the library function at dotted ``path`` with the slots as keywords."""

    def call(p):
        fn = _resolve(path)
        return fn(**p)

    return call


def _resolve(path: str):
    obj = {"ox": ox, "dx": dx, "dyn": dyn}[path.split(".")[0]]
    for part in path.split(".")[1:]:
        obj = getattr(obj, part)
    return obj


# -- shared fixtures (built once per worker: they are valid and immutable) ----------
@functools.cache
def _sun_planet():
    return ox.thesis.sun_planet_pair()


@functools.cache
def _planet_ring():
    return ox.thesis.planet_ring_pair()


@functools.cache
def _type1():
    return ox.thesis.spur_pair_type1()


@functools.cache
def _pset():
    return ox.thesis.planetary_set()


@functools.cache
def _spur_model():
    return dyn.SpurPair(_type1())


@functools.cache
def _planetary_model():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return dyn.PlanetaryModel.from_set(_pset(), positions_per_cycle=16)


@functools.cache
def _analytic_curve():
    return ox.mesh_stiffness(_type1(), positions=32, cycles=1, method="analytic")


def _table_arrays():
    period = 2 * math.pi / 23
    angle = np.linspace(0.0, period, 16, endpoint=False)
    tors = 2.5e5 + 2e4 * np.cos(23 * angle)[None, :] + np.array([[0.0], [-5e3]])
    return angle, np.array([0.0, 1e-4]), tors, period


@functools.cache
def _table():
    a, o, t, p = _table_arrays()
    return dyn.StiffnessTable(a, o, t, p)


_C20 = math.cos(math.radians(20.0))


def _rng():
    return np.random.default_rng(12345)


def _tone(n=2048, orders=(23.0,), noise=0.1, revs=1):
    th = 2 * np.pi * revs * np.arange(n) / n
    x = sum(np.sin(o * th) for o in orders) + 0.2 * np.sin(2 * orders[0] * th)
    return x + noise * _rng().standard_normal(n)


def _timesig(revs=4, fs=1024.0):
    """A signal of ``revs`` rotations at 1 rev/s and its once-per-rev pulses."""
    n = int(revs * fs) + 1
    t = np.arange(n) / fs
    x = np.sin(2 * np.pi * 17 * t) + 0.2 * _rng().standard_normal(n)
    return x, fs, np.arange(revs + 1.0)


# -- geometry -------------------------------------------------------------------------
entry(
    "Gear",
    "oxgear.Gear",
    "teeth module pressure_angle_deg face_width internal addendum_coef dedendum_coef "
    "cutter_tip_radius_coef profile_shift_coef hub_radius rim_outer_radius material "
    "tip_round_radius tip_relief",
    lambda: dict(
        teeth=21,
        module=10e-3,
        pressure_angle_deg=20.0,
        face_width=17e-3,
        internal=False,
        addendum_coef=1.0,
        dedendum_coef=1.25,
        cutter_tip_radius_coef=0.38,
        profile_shift_coef=0.0,
        hub_radius=0.04,
        rim_outer_radius=None,
        material=ox.STEEL,
        tip_round_radius=1e-4,
        tip_relief=None,
    ),
    call=kwcall("ox.Gear"),
)
entry(
    "Gear(internal)",
    "oxgear.Gear",
    "teeth module addendum_coef dedendum_coef rim_outer_radius cutter_tip_radius_coef "
    "tip_round_radius",
    lambda: dict(
        teeth=99,
        module=10e-3,
        addendum_coef=0.849,
        dedendum_coef=1.25,
        rim_outer_radius=0.609,
        cutter_tip_radius_coef=0.38,
        tip_round_radius=1e-4,
    ),
    call=lambda p: ox.Gear(internal=True, **p),
)
entry(
    "Gear(tip_relief)",
    "oxgear.Gear / oxgear.TipRelief",
    "teeth amount length",
    lambda: dict(teeth=23, amount=2e-5, length=3e-3),
    call=lambda p: ox.Gear(p["teeth"], 6e-3, tip_relief=ox.TipRelief(p["amount"], p["length"])),
    aliases={"amount": ("tip_relief",), "length": ("tip_relief",)},
)
entry(
    "Material",
    "oxgear.Material",
    "youngs_modulus poisson_ratio density",
    lambda: dict(youngs_modulus=206e9, poisson_ratio=0.3, density=7850.0),
    call=lambda p: dataclasses.asdict(ox.Material(**p)),
)
entry(
    "Gear.tooth_thickness_at",
    "oxgear.Gear.tooth_thickness_at",
    "radius",
    lambda: dict(radius=0.105),
    call=lambda p: _sun_planet().driver.tooth_thickness_at(**p),
)
entry(
    "Gear.outline",
    "oxgear.Gear.outline",
    "spacing",
    lambda: dict(spacing=2e-3),
    call=lambda p: _sun_planet().driver.outline(**p),
)
entry(
    "Gear.half_profile",
    "oxgear.Gear.half_profile",
    "points_per_segment",
    lambda: dict(points_per_segment=20),
    call=lambda p: [pts for _, pts in _sun_planet().driver.half_profile(**p)],
)
entry(
    "Gear.fillet_tangent_point",
    "oxgear.Gear.fillet_tangent_point",
    "angle_deg",
    lambda: dict(angle_deg=30.0),
    call=lambda p: _sun_planet().driver.fillet_tangent_point(**p),
)
entry(
    "Gear.material_depth",
    "oxgear.Gear.material_depth",
    "points",
    lambda: dict(points=np.array([[0.0, 0.1], [0.001, 0.105], [0.0, 0.05], [0.01, 0.11]])),
    call=lambda p: _sun_planet().driver.material_depth(**p),
)
entry(
    "GearPair",
    "oxgear.GearPair",
    "driver driven center_distance",
    lambda: dict(driver=_sun_planet().driver, driven=_sun_planet().driven, center_distance=0.3),
    call=kwcall("ox.GearPair"),
)
entry(
    "GearPair(teeth)",
    "oxgear.GearPair",
    "driver_teeth driven_teeth module",
    lambda: dict(driver_teeth=23, driven_teeth=31, module=6e-3),
    call=lambda p: ox.GearPair(
        ox.Gear(p["driver_teeth"], p["module"]), ox.Gear(p["driven_teeth"], p["module"])
    ),
    aliases={"driver_teeth": ("teeth",), "driven_teeth": ("teeth",)},
)
entry(
    "GearPair.backlash_at",
    "oxgear.GearPair.backlash_at",
    "center_distance",
    lambda: dict(center_distance=0.301),
    call=lambda p: _sun_planet().backlash_at(**p),
)
entry(
    "GearPair.pairs_in_contact",
    "oxgear.GearPair.pairs_in_contact",
    "angle",
    lambda: dict(angle=0.01),
    call=lambda p: _sun_planet().pairs_in_contact(**p),
)
entry(
    "GearPair.placement",
    "oxgear.GearPair.placement",
    "angle",
    lambda: dict(angle=0.1),
    call=lambda p: _sun_planet().placement(**p),
)
entry(
    "PlanetarySet",
    "oxgear.PlanetarySet",
    "sun planet ring n_planets planet_angles_deg",
    lambda: dict(
        sun=_pset().sun,
        planet=_pset().planet,
        ring=_pset().ring,
        n_planets=3,
        planet_angles_deg=[0.0, 120.0, 240.0],
    ),
    call=kwcall("ox.PlanetarySet"),
)
entry(
    "PlanetarySet.mesh_phases+orders",
    "oxgear.PlanetarySet (mesh_phases, orders)",
    "sun_teeth planet_teeth ring_teeth n_planets ring_addendum_coef",
    lambda: dict(
        sun_teeth=21, planet_teeth=39, ring_teeth=99, n_planets=3, ring_addendum_coef=0.849
    ),
    call=lambda p: (lambda ps: (ps.mesh_phases(), ps.orders()))(
        ox.PlanetarySet(
            ox.Gear(p["sun_teeth"], 10e-3),
            ox.Gear(p["planet_teeth"], 10e-3),
            ox.Gear(p["ring_teeth"], 10e-3, internal=True, addendum_coef=p["ring_addendum_coef"]),
            n_planets=p["n_planets"],
        )
    ),
    aliases={
        "sun_teeth": ("teeth", "sun"),
        "planet_teeth": ("teeth", "planet"),
        "ring_teeth": ("teeth", "ring"),
        "ring_addendum_coef": ("addendum_coef", "ring"),
    },
)
entry(
    "PlanetarySet.frequencies",
    "oxgear.PlanetarySet.frequencies",
    "carrier_speed",
    lambda: dict(carrier_speed=27.6),
    call=lambda p: _pset().frequencies(**p),
)
entry(
    "PlanetarySet.speed_ratio",
    "oxgear.PlanetarySet.speed_ratio",
    "input output",
    lambda: dict(input="sun", output="carrier"),
    call=lambda p: _pset().speed_ratio(**p),
)
entry(
    "PlanetarySet.placement",
    "oxgear.PlanetarySet.placement",
    "sun_rotation",
    lambda: dict(sun_rotation=0.1),
    call=lambda p: _pset().placement(**p),
)
entry(
    "Crack",
    "oxgear.Crack",
    "length angle_deg tooth",
    lambda: dict(length=5e-3, angle_deg=60.0, tooth=0),
    call=lambda p: dataclasses.asdict(ox.Crack(**p)),
)

# -- mesh stiffness ---------------------------------------------------------------------
#: contact_point holds NaN for the tooth pairs not in contact at a position.
_MS_ALLOW = ("result.contact_point",)
entry(
    "mesh_stiffness(analytic)",
    "oxgear.mesh_stiffness",
    "pair torque positions cycles driver_crack driven_crack method",
    lambda: dict(
        pair=_sun_planet(),
        torque=100.0,
        positions=24,
        cycles=1.0,
        driver_crack=None,
        driven_crack=None,
        method="analytic",
    ),
    call=kwcall("ox.mesh_stiffness"),
    allow=_MS_ALLOW,
)
entry(
    "mesh_stiffness(analytic, internal)",
    "oxgear.mesh_stiffness",
    "torque positions cycles",
    lambda: dict(torque=300.0, positions=24, cycles=2.0),
    call=lambda p: ox.mesh_stiffness(_planet_ring(), method="analytic", **p),
    allow=_MS_ALLOW,
)
entry(
    "mesh_stiffness(analytic, crack)",
    "oxgear.mesh_stiffness / oxgear.Crack",
    "positions cycles crack_length crack_angle_deg crack_tooth",
    lambda: dict(positions=36, cycles=3.0, crack_length=5e-3, crack_angle_deg=60.0, crack_tooth=1),
    call=lambda p: ox.mesh_stiffness(
        _sun_planet(),
        positions=p["positions"],
        cycles=p["cycles"],
        driven_crack=ox.Crack(p["crack_length"], p["crack_angle_deg"], p["crack_tooth"]),
        method="analytic",
    ),
    aliases={
        "crack_length": ("length", "crack"),
        "crack_angle_deg": ("angle_deg", "crack"),
        "crack_tooth": ("tooth", "crack"),
    },
    allow=_MS_ALLOW,
)
entry(
    "mesh_stiffness(fe, fast)",
    "oxgear.mesh_stiffness(method='fe')",
    "torque positions cycles accuracy",
    lambda: dict(torque=100.0, positions=2, cycles=0.5, accuracy="fast"),
    call=lambda p: ox.mesh_stiffness(_sun_planet(), method="fe", **p),
    # Each valid FE call costs about a second: a few per run.
    weight=0.3,
    cap=40,
    allow=(*_MS_ALLOW, "result.cracks*"),
)
entry(
    "planetary_stiffness(sun_planet, fast)",
    "oxgear.planetary_stiffness",
    "ps torque positions cycles input subsystem",
    lambda: dict(
        ps=_pset(), torque=300.0, positions=1, cycles=0.5, input="sun", subsystem="sun_planet"
    ),
    call=lambda p: ox.planetary_stiffness(accuracy="fast", **p),
    # A valid call meshes and factorises the set's bodies: about 3 s.
    weight=0.06,
    cap=10,
)
entry(
    "stiffness.kiekbusch_stiffness",
    "oxgear.stiffness.kiekbusch_stiffness",
    "pair torque",
    lambda: dict(pair=_sun_planet(), torque=100.0),
    call=lambda p: ox.stiffness.kiekbusch_stiffness(**p),
)
entry(
    "stiffness.tooth_compliance",
    "oxgear.stiffness.tooth_compliance",
    "pair s k",
    lambda: dict(pair=_sun_planet(), s=0.0, k=0),
    call=lambda p: ox.stiffness.tooth_compliance(**p),
)
entry(
    "MeshStiffness.mean",
    "oxgear.MeshStiffness.mean",
    "quantity",
    lambda: dict(quantity="torsional"),
    call=lambda p: _analytic_curve().mean(**p),
)


entry(
    "iso6336.details",
    "oxgear.iso6336.details",
    "pair torque",
    lambda: dict(pair=_sun_planet(), torque=100.0),
    call=lambda p: ox.iso6336.details(**p),
)


# -- FE meshes ---------------------------------------------------------------------------
def _fe_summary(mesh):
    return {"nodes": mesh.nodes, "quality": mesh.quality()}


entry(
    "fe.GearMesh",
    "oxgear.fe.GearMesh",
    "gear level detail crack crack_flank quarter_point transition_depth",
    lambda: dict(
        gear=_sun_planet().driver,
        level=1,
        detail=[0, 1],
        crack=ox.Crack(3e-3, 60.0, 0),
        crack_flank="left",
        quarter_point=False,
        transition_depth=None,
    ),
    call=lambda p: _fe_summary(ox.fe.GearMesh(**p)),
)
entry(
    "fe.GearMesh(pins)",
    "oxgear.fe.GearMesh",
    "level pins pin_radius pin_circle_radius",
    lambda: dict(level=1, pins=11, pin_radius=5e-3, pin_circle_radius=None),
    call=lambda p: _fe_summary(ox.fe.GearMesh(_pset().ring, **p)),
)


@functools.cache
def _sun_mesh():
    return ox.fe.GearMesh(_sun_planet().driver, level=1)


def _flank_node() -> int:
    nodes, _ = _sun_mesh().flank(0, "left")
    return int(nodes[len(nodes) // 2])


entry(
    "GearMesh.flank",
    "oxgear.fe.GearMesh.flank",
    "tooth side",
    lambda: dict(tooth=1, side="right"),
    call=lambda p: _sun_mesh().flank(**p),
)
entry(
    "GearMesh.nearest_flank_node",
    "oxgear.fe.GearMesh.nearest_flank_node",
    "tooth side radius",
    lambda: dict(tooth=0, side="left", radius=0.105),
    call=lambda p: _sun_mesh().nearest_flank_node(**p),
)
entry(
    "GearMesh.solve",
    "oxgear.fe.GearMesh.solve",
    "forces support material thickness plane_strain pin_stiffness",
    lambda: dict(
        forces=np.array([[_flank_node(), 100.0, -50.0]]),
        support="rigid_hub",
        material=None,
        thickness=17e-3,
        plane_strain=False,
        pin_stiffness=None,
    ),
    call=lambda p: (
        lambda sol: {"u": sol.displacement, "von_mises": sol.von_mises, "stress": sol.stress}
    )(_sun_mesh().solve(**p)),
)


# -- predictive model ----------------------------------------------------------------------
entry(
    "predictive.carrier_arm_stiffness",
    "oxgear.predictive.carrier_arm_stiffness",
    "youngs_modulus side length",
    lambda: dict(youngs_modulus=206e9, side=0.06, length=0.3),
    call=lambda p: ox.predictive.carrier_arm_stiffness(**p),
)
entry(
    "predictive.branch_stiffness",
    "oxgear.predictive.branch_stiffness",
    "k_sun_planet k_ring_planet k_carrier ratios view",
    lambda: dict(
        k_sun_planet=np.array([4e8, 5e8]),
        k_ring_planet=np.array([7e8, 8e8]),
        k_carrier=2.16e6,
        ratios=ox.predictive.Ratios(21, 39, 99),
        view="carrier",
    ),
    call=lambda p: ox.predictive.branch_stiffness(**p),
)
entry(
    "predictive.Ratios",
    "oxgear.predictive.Ratios",
    "sun planet ring",
    lambda: dict(sun=21, planet=39, ring=99),
    call=lambda p: (lambda r: (r.u_sp, r.u_sc, r.mesh_angle))(ox.predictive.Ratios(**p)),
)
entry(
    "predictive.crack_sensitivity",
    "oxgear.predictive.crack_sensitivity / square_wave_sensitivity",
    "coefficients k_sun_planet k_ring_planet k_carrier n_planets cracked_mesh view",
    lambda: dict(
        coefficients=[0.1, 0.5, 1.0],
        k_sun_planet=(4e8, 8e8),
        k_ring_planet=(7e8, 1.4e9),
        k_carrier=2.16e6,
        n_planets=3,
        cracked_mesh="sun_planet",
        view="sun",
    ),
    call=lambda p: ox.predictive.crack_sensitivity(ratios=ox.predictive.Ratios(21, 39, 99), **p),
)
entry(
    "predictive.overall_stiffness",
    "oxgear.predictive.overall_stiffness",
    "sun_planet ring_planet k_carrier carrier_angle view crack_coefficient cracked_mesh",
    lambda: dict(
        sun_planet=_set_curve("sun_planet"),
        ring_planet=_set_curve("planet_ring"),
        k_carrier=2.16e6,
        carrier_angle=np.linspace(0.0, 0.1, 11),
        view="sun",
        crack_coefficient=0.5,
        cracked_mesh="sun_planet",
    ),
    call=lambda p: ox.predictive.overall_stiffness(_pset(), **p),
)


@functools.cache
def _set_curve(which: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ox.mesh_stiffness(getattr(_pset(), which), positions=24, cycles=1, method="analytic")


# -- dynamics ----------------------------------------------------------------------------
entry(
    "SpurPair",
    "oxgear.dynamics.SpurPair",
    "pair mesh_stiffness bearing_stiffness input_torque load_coef iterate_center_distance "
    "motor_inertia pinion_mass shaft_stiffness bearing_damping mesh_damping_ratio "
    "mesh_damping center_distance_tol center_distance_start angle_tol extrapolate",
    lambda: dict(
        pair=_type1(),
        mesh_stiffness=None,
        bearing_stiffness=1e6,
        input_torque=100.0,
        load_coef=0.0075,
        iterate_center_distance=True,
        motor_inertia=0.07,
        pinion_mass=0.7,
        shaft_stiffness=500.0,
        bearing_damping=100.0,
        mesh_damping_ratio=0.03,
        mesh_damping="standard",
        center_distance_tol=1e-7,
        center_distance_start="previous",
        angle_tol=1e-6,
        extrapolate=None,
    ),
    call=lambda p: (lambda sp: {"steady_speed": sp.steady_speed, "d0": sp.design_center_distance})(
        dyn.SpurPair(**p)
    ),
    aliases={"pair": ("pair.center_distance",)},
)
entry(
    "SpurPair(constant k).simulate",
    "oxgear.dynamics.SpurPair (+ simulate)",
    "mesh_stiffness bearing_stiffness input_torque load_coef pinion_inertia duration dt",
    lambda: dict(
        mesh_stiffness=2.5e5,
        bearing_stiffness=1e6,
        input_torque=100.0,
        load_coef=0.0075,
        pinion_inertia=0.0025,
        duration=2e-4,
        dt=1e-5,
    ),
    call=lambda p: dyn.SpurPair(
        _type1(),
        mesh_stiffness=p["mesh_stiffness"],
        bearing_stiffness=p["bearing_stiffness"],
        input_torque=p["input_torque"],
        load_coef=p["load_coef"],
        pinion_inertia=p["pinion_inertia"],
    ).simulate(duration=p["duration"], dt=p["dt"]),
)
entry(
    "SpurPair.simulate",
    "oxgear.dynamics.SpurPair.simulate",
    "duration dt start initial_angle initial_state scheme alpha rho_inf max_iterations "
    "output_every",
    lambda: dict(
        duration=2e-4,
        dt=1e-5,
        start="steady",
        initial_angle=0.0,
        initial_state=None,
        scheme="newmark",
        alpha=0.05,
        rho_inf=0.8,
        max_iterations=50,
        output_every=1,
    ),
    call=lambda p: _spur_model().simulate(**p),
)
entry(
    "SpurPair.simulate(state)",
    "oxgear.dynamics.SpurPair.simulate",
    "displacement velocity scheme",
    lambda: dict(
        displacement=np.zeros(6),
        velocity=np.array([114.0, 0.0, 114.0, 0.0, 114.0, 114.0]),
        scheme="hht",
    ),
    call=lambda p: _spur_model().simulate(
        duration=1e-4,
        dt=1e-5,
        start="state",
        initial_state=(p["displacement"], p["velocity"]),
        scheme=p["scheme"],
    ),
    aliases={"displacement": ("initial_state",), "velocity": ("initial_state",)},
)
entry(
    "SpurPair.steady_state",
    "oxgear.dynamics.SpurPair.steady_state",
    "initial_angle",
    lambda: dict(initial_angle=0.1),
    call=lambda p: _spur_model().steady_state(**p),
)
entry(
    "SpurPair.static_equilibrium",
    "oxgear.dynamics.SpurPair.static_equilibrium",
    "angle torque",
    lambda: dict(angle=0.1, torque=100.0),
    call=lambda p: _spur_model().static_equilibrium(**p),
)
entry(
    "SpurPair.operating",
    "oxgear.dynamics.SpurPair.operating",
    "center_distance",
    lambda: dict(center_distance=0.1385),
    call=lambda p: _spur_model().operating(**p),
)
entry(
    "PlanetaryModel.from_set",
    "oxgear.dynamics.PlanetaryModel.from_set",
    "ps mesh_stiffness input_torque load_coef crack crack_location cracked_planet "
    "ring_modulation positions_per_cycle carrier_arm",
    lambda: dict(
        ps=_pset(),
        mesh_stiffness=None,
        input_torque=100.0,
        load_coef=0.75,
        crack=None,
        crack_location=None,
        cracked_planet=1,
        ring_modulation=None,
        positions_per_cycle=16,
        carrier_arm=60e-3,
    ),
    call=lambda p: (lambda pm: {"steady_speed": pm.steady_speed, "mass": pm.mass_matrix()})(
        dyn.PlanetaryModel.from_set(**p)
    ),
)
entry(
    "PlanetaryModel.from_set(crack)",
    "oxgear.dynamics.PlanetaryModel.from_set",
    "crack_length crack_angle_deg crack_tooth crack_location cracked_planet",
    lambda: dict(
        crack_length=5e-3,
        crack_angle_deg=60.0,
        crack_tooth=0,
        crack_location="planet_ring_side",
        cracked_planet=2,
    ),
    call=lambda p: (
        dyn.PlanetaryModel.from_set(
            _pset(),
            crack=ox.Crack(p["crack_length"], p["crack_angle_deg"], p["crack_tooth"]),
            crack_location=p["crack_location"],
            cracked_planet=p["cracked_planet"],
            positions_per_cycle=8,
        ).steady_speed
    ),
    aliases={
        "crack_length": ("length", "crack"),
        "crack_angle_deg": ("angle_deg", "crack"),
        "crack_tooth": ("tooth", "crack"),
    },
)
entry(
    "PlanetaryModel.from_set(overrides)",
    "oxgear.dynamics.PlanetaryModel.from_set",
    "planet_mass sun_bearing_stiffness ring_torsional_stiffness mesh_damping_ratio "
    "motor_inertia frame",
    lambda: dict(
        planet_mass=12.0,
        sun_bearing_stiffness=1e8,
        ring_torsional_stiffness=1e9,
        mesh_damping_ratio=0.03,
        motor_inertia=0.07,
        frame="carrier",
    ),
    call=lambda p: dyn.PlanetaryModel.from_set(
        _pset(),
        positions_per_cycle=8,
        mass={"planet": p["planet_mass"]},
        bearing_stiffness={"sun": p["sun_bearing_stiffness"]},
        torsional_stiffness={"ring": p["ring_torsional_stiffness"]},
        mesh_damping_ratio=p["mesh_damping_ratio"],
        motor_inertia=p["motor_inertia"],
        frame=p["frame"],
    ).modes(hold_load=True),
    aliases={
        "planet_mass": ("mass",),
        "sun_bearing_stiffness": ("bearing_stiffness",),
        "ring_torsional_stiffness": ("torsional_stiffness",),
    },
)
entry(
    "PlanetaryModel.simulate",
    "oxgear.dynamics.PlanetaryModel.simulate",
    "duration dt start initial_angle scheme alpha rho_inf max_iterations output_every",
    lambda: dict(
        duration=2e-4,
        dt=1e-5,
        start="steady",
        initial_angle=0.0,
        scheme="newmark",
        alpha=0.05,
        rho_inf=0.8,
        max_iterations=50,
        output_every=1,
    ),
    call=lambda p: _planetary_model().simulate(**p),
)
entry(
    "PlanetaryModel.modes",
    "oxgear.dynamics.PlanetaryModel.modes",
    "carrier_speed hold_load",
    lambda: dict(carrier_speed=10.0, hold_load=True),
    call=lambda p: _planetary_model().modes(**p),
)
entry(
    "PlanetaryModel.mesh_stiffness_at",
    "oxgear.dynamics.PlanetaryModel.mesh_stiffness_at",
    "carrier_angle",
    lambda: dict(carrier_angle=np.linspace(0.0, 0.5, 7)),
    call=lambda p: _planetary_model().mesh_stiffness_at(**p),
)
entry(
    "PlanetaryModel.static_equilibrium",
    "oxgear.dynamics.PlanetaryModel.static_equilibrium",
    "angle torque",
    lambda: dict(angle=0.1, torque=100.0),
    call=lambda p: _planetary_model().static_equilibrium(**p),
)
entry(
    "PlanetaryModel.operators",
    "oxgear.dynamics.PlanetaryModel.operators",
    "t displacement velocity",
    lambda: dict(t=0.0, displacement=np.zeros(20), velocity=np.full(20, 1e-3)),
    call=lambda p: _planetary_model().operators(**p),
)
entry(
    "LumpedPlanetary.modes",
    "oxgear.dynamics.LumpedPlanetary",
    "n_planets planet_angles_deg sun_mass planet_inertia_over_r2 bearing_stiffness "
    "mesh_stiffness_sun carrier_speed",
    lambda: dict(
        n_planets=3,
        planet_angles_deg=[0.0, 120.0, 240.0],
        sun_mass=0.4,
        planet_inertia_over_r2=0.61,
        bearing_stiffness=1e8,
        mesh_stiffness_sun=5e8,
        carrier_speed=0.0,
    ),
    call=lambda p: dyn.LumpedPlanetary(
        n_planets=p["n_planets"],
        planet_angles_deg=p["planet_angles_deg"],
        mass=dict(sun=p["sun_mass"], ring=2.35, carrier=5.43, planet=0.66),
        inertia_over_r2=dict(sun=0.39, ring=3.0, carrier=6.29, planet=p["planet_inertia_over_r2"]),
        # Sun-planet and ring-planet centre distances agree (0.18 m) at 20°.
        base_radius=dict(sun=0.1 * _C20, ring=0.26 * _C20, carrier=0.18, planet=0.08 * _C20),
        bearing_stiffness=dict(
            sun=p["bearing_stiffness"], ring=1e8, carrier=1e8, planet=p["bearing_stiffness"]
        ),
        torsional_stiffness=dict(sun=0.0, ring=1e9, carrier=0.0),
        mesh_stiffness=dict(sun=p["mesh_stiffness_sun"], ring=5e8),
        pressure_angle_deg=dict(sun=20.0, ring=20.0),
    ).modes(carrier_speed=p["carrier_speed"]),
    aliases={
        "sun_mass": ("mass",),
        "planet_inertia_over_r2": ("inertia_over_r2",),
        "mesh_stiffness_sun": ("mesh_stiffness",),
    },
)
entry(
    "mesh_stiffness_table",
    "oxgear.dynamics.mesh_stiffness_table",
    "pair offsets method positions_per_cycle driver_crack torque interpolation extrapolate",
    lambda: dict(
        pair=_type1(),
        offsets=np.array([0.0, 1e-4, 2e-4]),
        method="analytic",
        positions_per_cycle=16,
        driver_crack=None,
        torque=100.0,
        interpolation="pchip",
        extrapolate="error",
    ),
    call=kwcall("dyn.mesh_stiffness_table"),
)
entry(
    "StiffnessTable",
    "oxgear.dynamics.StiffnessTable",
    "angle offset torsional period extrapolate interpolation",
    lambda: dict(
        zip(
            ("angle", "offset", "torsional", "period"),
            _table_arrays(),
            strict=True,
        ),
        extrapolate="error",
        interpolation="spline",
    ),
    call=kwcall("dyn.StiffnessTable"),
)
entry(
    "StiffnessTable.evaluate",
    "oxgear.dynamics.StiffnessTable.evaluate",
    "angle offset",
    lambda: dict(angle=np.linspace(-1.0, 1.0, 9), offset=5e-5),
    call=lambda p: _table().evaluate(**p),
)
entry(
    "StiffnessTable.mean",
    "oxgear.dynamics.StiffnessTable.mean",
    "offset",
    lambda: dict(offset=5e-5),
    call=lambda p: _table().mean(**p),
)
entry(
    "StiffnessTable.with_extrapolation",
    "oxgear.dynamics.StiffnessTable.with_extrapolation",
    "extrapolate offset",
    lambda: dict(extrapolate="linear", offset=3e-4),
    call=lambda p: _table().with_extrapolation(p["extrapolate"]).evaluate(0.1, p["offset"]),
)
entry(
    "StiffnessTable.from_curve",
    "oxgear.dynamics.StiffnessTable.from_curve",
    "curve pair period interpolation",
    lambda: dict(curve=_analytic_curve(), pair=_type1(), period=None, interpolation="pchip"),
    call=kwcall("dyn.StiffnessTable.from_curve"),
)
entry(
    "StiffnessTable.from_curves",
    "oxgear.dynamics.StiffnessTable.from_curves",
    "curves offsets pair period interpolation",
    lambda: dict(
        curves=[_analytic_curve(), _analytic_curve()],
        offsets=[0.0, 1e-4],
        pair=_type1(),
        period=2 * math.pi / 23,
        interpolation="spline",
    ),
    call=kwcall("dyn.StiffnessTable.from_curves"),
)
entry(
    "standin_stiffness",
    "oxgear.dynamics.standin_stiffness",
    "pair offsets samples_per_cycle level bending_ratio ramp_deg crack crack_factor extrapolate",
    lambda: dict(
        pair=_type1(),
        offsets=np.array([0.0, 5e-4, 1e-3]),
        samples_per_cycle=32,
        level=2.53e5,
        bending_ratio=0.4,
        ramp_deg=1.5,
        crack=None,
        crack_factor=0.7,
        extrapolate="error",
    ),
    call=kwcall("dyn.standin_stiffness"),
)
entry(
    "pin_modulation",
    "oxgear.dynamics.pin_modulation",
    "pins depth phase_deg theta",
    lambda: dict(pins=11, depth=0.2, phase_deg=0.0, theta=np.linspace(0.0, 6.0, 13)),
    call=lambda p: dyn.pin_modulation(p["pins"], p["depth"], p["phase_deg"])(p["theta"]),
)
entry(
    "default_properties",
    "oxgear.dynamics.default_properties",
    "ps carrier_arm",
    lambda: dict(ps=_pset(), carrier_arm=60e-3),
    call=kwcall("dyn.default_properties"),
)
entry(
    "RingModel.modes",
    "oxgear.dynamics.RingModel",
    "elements radial tangential first_node_angle_deg",
    lambda: dict(elements=16, radial=1e9, tangential=1e9, first_node_angle_deg=0.0),
    call=lambda p: dyn.RingModel(
        _pset().ring,
        elements=p["elements"],
        support=dyn.Foundation(p["radial"], p["tangential"]),
        first_node_angle_deg=p["first_node_angle_deg"],
    ).modes(),
    aliases={"radial": ("Foundation",), "tangential": ("Foundation",)},
)
entry(
    "RingModel(pins).modes",
    "oxgear.dynamics.RingModel / Pins",
    "count stiffness first_angle_deg",
    lambda: dict(count=4, stiffness=1e9, first_angle_deg=0.0),
    call=lambda p: dyn.RingModel(_pset().ring, elements=16, support=dyn.Pins(**p)).modes(),
)
entry(
    "RingLoads.synthetic",
    "oxgear.dynamics.RingLoads.synthetic",
    "carrier_speed duration dt mean_force n_planets mesh_order mesh_ripple pin_order "
    "pin_ripple pressure_angle_deg",
    lambda: dict(
        carrier_speed=27.6,
        duration=1e-2,
        dt=1e-4,
        mean_force=1e4,
        n_planets=3,
        mesh_order=99.0,
        mesh_ripple=0.1,
        pin_order=11.0,
        pin_ripple=0.05,
        pressure_angle_deg=20.0,
    ),
    call=lambda p: (lambda r: {"t": r.t, "force": r.force})(dyn.RingLoads.synthetic(**p)),
)


@functools.cache
def _spur_run():
    # Two pinion revolutions (114 rad/s), ten steps per mesh period.
    return _spur_model().simulate(duration=0.12, dt=2e-4)


@functools.cache
def _planetary_run():
    # Two carrier revolutions at 27.6 rad/s.
    return _planetary_model().simulate(duration=0.5, dt=2e-4)


entry(
    "SpurResponse.to_angle_domain",
    "oxgear.dynamics.SpurResponse.to_angle_domain",
    "quantities samples_per_revolution shaft method",
    lambda: dict(
        quantities=("pinion_speed", "transmission_error_angle"),
        samples_per_revolution=128,
        shaft="gear",
        method="cubic",
    ),
    call=lambda p: _spur_run().to_angle_domain(**p),
)
entry(
    "PlanetaryResponse.to_angle_domain",
    "oxgear.dynamics.PlanetaryResponse.to_angle_domain",
    "quantities samples_per_revolution method",
    lambda: dict(
        quantities=("carrier_speed", "ring_mesh_force"), samples_per_revolution=256, method="linear"
    ),
    call=lambda p: _planetary_run().to_angle_domain(**p),
)
entry(
    "PlanetaryResponse.fixed_frame",
    "oxgear.dynamics.PlanetaryResponse.fixed_frame",
    "body",
    lambda: dict(body="carrier"),
    call=lambda p: _planetary_run().fixed_frame(**p),
)


@functools.cache
def _ring_model():
    return dyn.RingModel(_pset().ring, elements=16, support=dyn.Foundation(1e9, 1e9))


def _ring_loads_build():
    t = np.arange(51) * 1e-4
    return dict(
        t=t,
        force=1e4 * (1.0 + 0.1 * np.cos(99 * 27.6 * t))[:, None] * np.ones((1, 3)),
        carrier_angle=27.6 * t,
        planet_angles_deg=[0.0, 120.0, 240.0],
        pressure_angle_deg=20.0,
    )


entry(
    "RingLoads",
    "oxgear.dynamics.RingLoads",
    " ".join(_ring_loads_build()),
    _ring_loads_build,
    call=lambda p: (lambda r: {"positions": r.positions, "dt": r.dt})(dyn.RingLoads(**p)),
)
entry(
    "RingModel.simulate",
    "oxgear.dynamics.RingModel.simulate",
    "sensor_angle_deg quantity radius scheme alpha rho_inf start output_every",
    lambda: dict(
        sensor_angle_deg=0.0,
        quantity="radial_acceleration",
        radius=None,
        scheme="hht",
        alpha=0.05,
        rho_inf=0.8,
        start="static",
        output_every=1,
    ),
    call=lambda p: _ring_model().simulate(
        dyn.RingLoads(**_ring_loads_build()),
        [dyn.RingSensor(p["sensor_angle_deg"], p["quantity"], p["radius"])],
        scheme=p["scheme"],
        alpha=p["alpha"],
        rho_inf=p["rho_inf"],
        start=p["start"],
        output_every=p["output_every"],
    ),
    aliases={"sensor_angle_deg": ("angle_deg",)},
)
entry(
    "RingModel.static_displacement",
    "oxgear.dynamics.RingModel.static_displacement",
    "angles_deg tangential radial",
    lambda: dict(angles_deg=[10.0, 130.0, 250.0], tangential=1e3, radial=-4e2),
    call=lambda p: _ring_model().static_displacement(**p),
)


# -- diagnostics -------------------------------------------------------------------------
def _tsa_build():
    x, fs, pulses = _timesig()
    return dict(
        x=x,
        fs=fs,
        pulse_times=pulses,
        pulses_per_rotation=1,
        num_rotations=1,
        method="linear",
        resample_factor=1,
        samples_per_rotation=None,
        angle_model="linear",
        t0=0.0,
    )


entry("tsa", "oxgear.diagnostics.tsa", " ".join(_tsa_build()), _tsa_build, call=kwcall("dx.tsa"))
entry(
    "tsa(fft)",
    "oxgear.diagnostics.tsa",
    "x fs pulse_times num_rotations",
    lambda: dict(zip(("x", "fs", "pulse_times"), _timesig(), strict=True), num_rotations=2),
    call=lambda p: dx.tsa(method="fft", **p),
)


def _resample_build():
    x, fs, pulses = _timesig(revs=2)
    return dict(
        x=x,
        fs=fs,
        pulse_times=pulses,
        pulses_per_rotation=1,
        samples_per_rotation=64,
        method="spline",
        angle_model="cubic",
        t0=0.0,
    )


entry(
    "resample_to_angle",
    "oxgear.diagnostics.resample_to_angle",
    " ".join(_resample_build()),
    _resample_build,
    call=kwcall("dx.resample_to_angle"),
)
entry(
    "AngleSignal.rotation_matrix",
    "oxgear.diagnostics.AngleSignal.rotation_matrix",
    "rotations_per_row",
    lambda: dict(rotations_per_row=1),
    call=lambda p: dx.resample_to_angle(
        *_timesig(revs=3)[:2], np.arange(4.0), samples_per_rotation=32
    ).rotation_matrix(**p),
)


def _square():
    fs = 2000.0
    t = np.arange(2000) / fs
    return (np.sin(2 * np.pi * 5 * t - 0.1) > 0).astype(float), fs


entry(
    "tacho_pulses",
    "oxgear.diagnostics.tacho_pulses",
    "tacho fs threshold hysteresis t0",
    lambda: dict(
        zip(("tacho", "fs"), _square(), strict=True), threshold=0.5, hysteresis=0.1, t0=0.0
    ),
    call=kwcall("dx.tacho_pulses"),
)
entry(
    "speed_pulses",
    "oxgear.diagnostics.speed_pulses",
    "speed fs pulses_per_rotation t0",
    lambda: dict(
        speed=2 * np.pi * (10.0 + np.sin(np.linspace(0, 3, 501))),
        fs=500.0,
        pulses_per_rotation=2,
        t0=0.0,
    ),
    call=kwcall("dx.speed_pulses"),
)
entry(
    "stft",
    "oxgear.diagnostics.stft",
    "x fs nperseg hop window domain max_memory",
    lambda: dict(
        x=_tone(1024),
        fs=1024.0,
        nperseg=64,
        hop=16,
        window="hann",
        domain="time",
        max_memory=float(1 << 30),
    ),
    call=kwcall("dx.stft"),
    aliases={"window": ("window",)},
)
entry(
    "wigner_ville",
    "oxgear.diagnostics.wigner_ville",
    "x fs lag_length lag_window time_smoothing hop analytic domain max_memory",
    lambda: dict(
        x=_tone(512),
        fs=512.0,
        lag_length=32,
        lag_window="hann",
        time_smoothing=5,
        hop=8,
        analytic=True,
        domain="angle",
        max_memory=float(1 << 30),
    ),
    call=kwcall("dx.wigner_ville"),
)
entry(
    "cwt",
    "oxgear.diagnostics.cwt",
    "x fs frequencies omega0 hop domain max_memory",
    lambda: dict(
        x=_tone(1024),
        fs=1024.0,
        frequencies=np.array([10.0, 23.0, 100.0]),
        omega0=6.0,
        hop=4,
        domain="time",
        max_memory=float(1 << 30),
    ),
    call=kwcall("dx.cwt"),
)
for _name, _slot in (
    ("kurtosis", "x"),
    ("skewness", "x"),
    ("rms", "x"),
    ("std", "x"),
    ("fm4", "difference"),
    ("m6a", "difference"),
    ("m8a", "difference"),
    ("na4", "residual"),
):
    entry(
        _name,
        f"oxgear.diagnostics.{_name}",
        _slot,
        lambda _slot=_slot: {_slot: _tone(1024)},
        call=kwcall(f"dx.{_name}"),
    )
entry(
    "crest_factor",
    "oxgear.diagnostics.crest_factor",
    "x remove_mean",
    lambda: dict(x=_tone(1024), remove_mean=True),
    call=kwcall("dx.crest_factor"),
)
entry(
    "energy_ratio",
    "oxgear.diagnostics.energy_ratio",
    "difference regular",
    lambda: dict(difference=_tone(512, noise=1.0), regular=_tone(512, noise=0.0)),
    call=kwcall("dx.energy_ratio"),
)
entry(
    "fm0",
    "oxgear.diagnostics.fm0",
    "ta mesh_order revolutions num_harmonics",
    lambda: dict(ta=_tone(1024), mesh_order=23.0, revolutions=1, num_harmonics=3),
    call=kwcall("dx.fm0"),
)
entry(
    "sideband_level_factor",
    "oxgear.diagnostics.sideband_level_factor",
    "ta mesh_order revolutions spacing",
    lambda: dict(ta=_tone(1024), mesh_order=23.0, revolutions=1, spacing=1.0),
    call=kwcall("dx.sideband_level_factor"),
)
entry(
    "NA4State.update",
    "oxgear.diagnostics.NA4State",
    "freeze_sigma min_baseline residual",
    lambda: dict(freeze_sigma=3.0, min_baseline=2, residual=_tone(256)),
    # Three valid records of growing variance, then the (perhaps hostile) one.
    call=lambda p: (
        lambda s: [s.update(r) for r in (*(_tone(256) * (1 + k) for k in range(3)), p["residual"])]
    )(dx.NA4State(freeze_sigma=p["freeze_sigma"], min_baseline=p["min_baseline"])),
)
entry(
    "gear_condition_metrics",
    "oxgear.diagnostics.gear_condition_metrics",
    "ta difference regular residual mesh_order revolutions envelope sideband_spacing",
    lambda: dict(
        ta=_tone(1024),
        difference=None,
        regular=None,
        residual=None,
        mesh_order=23.0,
        revolutions=1,
        envelope=None,
        sideband_spacing=1.0,
    ),
    call=kwcall("dx.gear_condition_metrics"),
)
entry(
    "statistics_table",
    "oxgear.diagnostics.statistics_table",
    "signals rows",
    lambda: dict(
        signals={"a": _tone(512), "b": 27.6 + _tone(512)},
        rows=["mean", "std", "kurtosis", "rms", "fm4"],
    ),
    call=lambda p: dx.statistics_table(**p).values,
)
entry(
    "statistics_table(signal)",
    "oxgear.diagnostics.statistics_table",
    "signal",
    lambda: dict(signal=_tone(512)),
    call=lambda p: dx.statistics_table({"signal": p["signal"]}).values,
    aliases={"signal": ("signals", "x")},
)
entry(
    "order_spectrum",
    "oxgear.diagnostics.order_spectrum",
    "ta revolutions scale db reference",
    lambda: dict(ta=_tone(1024), revolutions=2, scale="rms", db=False, reference=1.0),
    call=kwcall("dx.order_spectrum"),
)
entry(
    "level_at",
    "oxgear.diagnostics.level_at",
    "ta order revolutions scale db",
    lambda: dict(ta=_tone(1024), order=23.0, revolutions=1, scale="amplitude", db=True),
    call=kwcall("dx.level_at"),
)
entry(
    "sideband_levels",
    "oxgear.diagnostics.sideband_levels",
    "ta center_order spacing num_sidebands revolutions scale db",
    lambda: dict(
        ta=_tone(1024, orders=(23.0, 20.0, 26.0)),
        center_order=23.0,
        spacing=3.0,
        num_sidebands=1,
        revolutions=1,
        scale="amplitude",
        db=True,
    ),
    call=kwcall("dx.sideband_levels"),
)
for _name in ("tsa_regular", "tsa_residual"):
    entry(
        _name,
        f"oxgear.diagnostics.{_name}",
        "ta orders num_harmonics shaft_harmonics revolutions bandwidth_orders",
        lambda: dict(
            ta=_tone(1024),
            orders=[23.0],
            num_harmonics=2,
            shaft_harmonics=None,
            revolutions=1,
            bandwidth_orders=None,
        ),
        call=kwcall(f"dx.{_name}"),
    )
entry(
    "tsa_difference",
    "oxgear.diagnostics.tsa_difference",
    "ta orders num_harmonics num_sidebands sideband_spacing shaft_harmonics revolutions "
    "bandwidth_orders",
    lambda: dict(
        ta=_tone(1024),
        orders=[23.0],
        num_harmonics=2,
        num_sidebands=1,
        sideband_spacing=1.0,
        shaft_harmonics=None,
        revolutions=1,
        bandwidth_orders=None,
    ),
    call=kwcall("dx.tsa_difference"),
)
entry(
    "envelope",
    "oxgear.diagnostics.envelope",
    "ta center_order bandwidth_orders revolutions",
    lambda: dict(ta=_tone(1024), center_order=23.0, bandwidth_orders=6.0, revolutions=1),
    call=kwcall("dx.envelope"),
)
entry(
    "demodulate",
    "oxgear.diagnostics.demodulate",
    "ta center_order bandwidth_orders revolutions detrend",
    lambda: dict(
        ta=_tone(1024), center_order=23.0, bandwidth_orders=6.0, revolutions=1, detrend="carrier"
    ),
    call=kwcall("dx.demodulate"),
)
entry(
    "analytic_band",
    "oxgear.diagnostics.analytic_band",
    "ta center_order bandwidth_orders revolutions",
    lambda: dict(ta=_tone(1024), center_order=23.0, bandwidth_orders=6.0, revolutions=1),
    call=kwcall("dx.analytic_band"),
)


@functools.cache
def _teeth():
    return dx.PlanetaryTeeth.equally_spaced(19, 32, 83, 3)


entry(
    "PlanetaryTeeth",
    "oxgear.diagnostics.PlanetaryTeeth",
    "sun planet ring planet_angles_deg",
    lambda: dict(sun=19, planet=32, ring=83, planet_angles_deg=(0.0, 120.0, 240.0)),
    call=lambda p: dataclasses.asdict(dx.PlanetaryTeeth(**p)),
)
entry(
    "PlanetaryTeeth.equally_spaced",
    "oxgear.diagnostics.PlanetaryTeeth.equally_spaced",
    "sun planet ring n_planets",
    lambda: dict(sun=19, planet=32, ring=83, n_planets=3),
    call=lambda p: dataclasses.asdict(dx.PlanetaryTeeth.equally_spaced(**p)),
)
entry(
    "planet_separation",
    "oxgear.diagnostics.planet_separation",
    "x samples_per_tooth teeth transducer_angle_deg window window_teeth tukey_alpha",
    lambda: dict(
        x=np.sin(np.arange(33 * 83 * 2) * 0.3),
        samples_per_tooth=2,
        teeth=_teeth(),
        transducer_angle_deg=90.0,
        window="hann",
        window_teeth=2.0,
        tukey_alpha=0.5,
    ),
    call=kwcall("dx.planet_separation"),
)
entry(
    "virtual_transducer_average",
    "oxgear.diagnostics.virtual_transducer_average",
    "records ring_tooth_positions samples_per_tooth teeth planet window window_teeth tukey_alpha",
    lambda: dict(
        records=np.sin(np.arange(32 * 83 * 2).reshape(32, 83 * 2) * 0.1),
        ring_tooth_positions=np.arange(32),
        samples_per_tooth=2,
        teeth=_teeth(),
        planet=0,
        window="rectangular",
        window_teeth=1.0,
        tukey_alpha=0.5,
    ),
    call=kwcall("dx.virtual_transducer_average"),
    # Only the chosen planet is averaged: the others are NaN by contract.
    allow=("result.planets",),
)
entry(
    "fault_orders",
    "oxgear.diagnostics.fault_orders",
    "orders member mesh_harmonics num_sidebands carrier_sidebands",
    lambda: dict(
        orders=_pset().orders(),
        member="sun",
        mesh_harmonics=(1, 2),
        num_sidebands=2,
        carrier_sidebands=1,
    ),
    call=kwcall("dx.fault_orders"),
)


# -- Result.load on damaged files ---------------------------------------------------------
@functools.cache
def _result_samples() -> dict:
    """A small valid instance of every Result class that has save/load."""
    from oxgear.diagnostics import AngleSignal, Separation, TimeFrequency

    x, fs, pulses = _timesig(revs=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sep = dx.planet_separation(np.sin(np.arange(33 * 83 * 2) * 0.3), 2, _teeth())
    return {
        "MeshStiffness": _analytic_curve(),
        "StiffnessTable": _table(),
        "SpurResponse": _spur_model().simulate(duration=1e-4, dt=1e-5),
        "PlanetaryResponse": _planetary_model().simulate(duration=1e-4, dt=1e-5),
        "TimeFrequency": dx.stft(_tone(256), 256.0, nperseg=32),
        "AngleSignal": dx.resample_to_angle(x, fs, pulses, samples_per_rotation=32),
        "Modes": _planetary_model().modes(hold_load=True),
        "Separation": sep,
        "_classes": {
            "MeshStiffness": ox.MeshStiffness,
            "StiffnessTable": dyn.StiffnessTable,
            "SpurResponse": dyn.SpurResponse,
            "PlanetaryResponse": dyn.PlanetaryResponse,
            "TimeFrequency": TimeFrequency,
            "AngleSignal": AngleSignal,
            "Modes": dyn.Modes,
            "Separation": Separation,
        },
    }


@functools.cache
def _saved(kind: str) -> Path:
    """The path of a pristine saved result of class ``kind`` (one per worker)."""
    samples = _result_samples()
    return samples[kind].save(_workdir() / f"pristine-{kind}.npz")


@functools.cache
def _workdir() -> Path:
    # Under the parent's run folder when there is one: the parent removes it, even
    # after workers that crashed.
    return Path(tempfile.mkdtemp(prefix="oxgear-fuzz-", dir=os.environ.get("OXGEAR_FUZZ_TMP")))


_SCRATCH = []


def _scratch(name: str) -> Path:
    p = _workdir() / f"call-{len(_SCRATCH)}-{name}"
    _SCRATCH.append(p)
    return p


def _rewrite_npz(src: Path, dst: Path, edit) -> Path:
    with np.load(src, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    edit(arrays)
    with open(dst, "wb") as f:
        np.savez(f, **arrays)
    return dst


def _first_float_array(arrays: dict) -> str:
    for k, a in arrays.items():
        if k.startswith("a_") and a.dtype.kind == "f" and a.size > 1:
            return k
    raise KeyError("no float array")


def _header(arrays) -> dict:
    return json.loads(str(arrays["__header__"]))


def _set_header(arrays, header) -> None:
    arrays["__header__"] = np.array(json.dumps(header))


def corrupted_file(label: str, kind: str) -> Path:
    """A damaged copy of the pristine ``kind`` file (see FILE_CORRUPTIONS)."""
    src = _saved(kind)
    dst = _scratch(f"{label}.npz")
    data = src.read_bytes()
    if label == "truncated":
        dst.write_bytes(data[: len(data) // 2])
    elif label == "empty_file":
        dst.write_bytes(b"")
    elif label == "random_bytes":
        dst.write_bytes(random.Random(len(data)).randbytes(4096))
    elif label in ("npz_nan", "npz_inf"):

        def edit(a):
            k = _first_float_array(a)
            a[k] = a[k].copy()
            a[k].flat[a[k].size // 2] = np.nan if label == "npz_nan" else np.inf

        _rewrite_npz(src, dst, edit)
    elif label == "npz_wrong_shape":

        def edit(a):
            k = _first_float_array(a)
            a[k] = a[k].ravel()[: max(1, a[k].size // 3)]

        _rewrite_npz(src, dst, edit)
    elif label == "npz_wrong_dtype":

        def edit(a):
            k = _first_float_array(a)
            a[k] = np.array(["x"] * a[k].size).reshape(a[k].shape)

        _rewrite_npz(src, dst, edit)
    elif label == "npz_missing_array":
        _rewrite_npz(src, dst, lambda a: a.pop(_first_float_array(a)))
    elif label == "npz_no_header":
        _rewrite_npz(src, dst, lambda a: a.pop("__header__"))
    elif label == "npz_header_not_json":
        _rewrite_npz(src, dst, lambda a: a.__setitem__("__header__", np.array("{not json")))
    elif label == "npz_header_not_object":
        _rewrite_npz(src, dst, lambda a: a.__setitem__("__header__", np.array("[1, 2]")))
    elif label == "npz_unknown_field":

        def edit(a):
            h = _header(a)
            h["fields"]["fuzz_field"] = 1
            _set_header(a, h)

        _rewrite_npz(src, dst, edit)
    elif label == "npz_missing_field":

        def edit(a):
            h = _header(a)
            h["fields"] = {}
            _set_header(a, h)

        _rewrite_npz(src, dst, edit)
    elif label in ("npz_field_nan", "npz_field_wrong_type"):
        # A scalar field of the header (a number where there is one) made NaN or a
        # string: a file written by something else than oxgear.

        def edit(a):
            h = _header(a)
            fields = h["fields"]
            numeric = [k for k, v in fields.items() if isinstance(v, (int, float))]
            key = (numeric or sorted(fields) or ["fuzz_field"])[0]
            fields[key] = math.nan if label == "npz_field_nan" else "fuzz"
            _set_header(a, h)

        _rewrite_npz(src, dst, edit)
    elif label == "other_result_type":
        # Another class's file renamed to look like this one (type field kept).
        other = "StiffnessTable" if kind != "StiffnessTable" else "MeshStiffness"
        dst.write_bytes(_saved(other).read_bytes())
    elif label == "renamed_suffix":
        dst = dst.with_suffix(".txt")
        _SCRATCH.append(dst)
        dst.write_bytes(data)
    elif label == "missing_file":
        dst = _workdir() / "no-such-file.npz"
    elif label == "directory":
        dst = _workdir()
    else:
        raise KeyError(label)
    return dst


_LOAD_POOL = (
    *FILE_CORRUPTIONS,
    "None",
    "2**63",
    "-1",
    "nan",
    "dict",
    "str_list",
    "empty_array",
    "bool",
)
#: The NaN the classes document (and their own load accepts).
_LOAD_ALLOW = {
    "MeshStiffness": ("result.contact_point",),
    "Separation": ("result.planets", "result.sun"),
}
for _kind in (
    "MeshStiffness",
    "StiffnessTable",
    "SpurResponse",
    "PlanetaryResponse",
    "TimeFrequency",
    "AngleSignal",
    "Modes",
    "Separation",
):

    def _load_call(p, _kind=_kind):
        path = p["path"]
        if isinstance(path, str) and path.startswith("corrupt:"):
            path = str(corrupted_file(path.split(":", 1)[1], _kind))
        res = _result_samples()["_classes"][_kind].load(path)
        # A loaded result must be usable, not only constructed.
        res.to_xarray()
        return res

    entry(
        f"{_kind}.load",
        "oxgear.results.Result.load (every Result class)",
        "path",
        lambda _kind=_kind: dict(path=str(_saved(_kind))),
        call=_load_call,
        pools={"path": _LOAD_POOL},
        aliases={"path": ("path", ".npz", "oxgear-fuzz-")},
        allow=_LOAD_ALLOW.get(_kind, ()),
    )


# -- the harness's own self-test: every outcome class on purpose ------------------------
def _selftest(kind: str) -> Callable[[dict], object]:
    def call(p):
        if p["x"] == 1.0:
            return 1.0
        if kind == "crash":
            os.abort()
        if kind == "hang":
            time.sleep(3600)
        if kind == "raw":
            # An AttributeError raised inside oxgear (a method called on None).
            return ox.Gear.summary(None)
        if kind == "harness":
            raise TypeError("a bug of the catalogue entry")
        if kind == "nonfinite":
            return {"value": np.array([1.0, math.nan])}
        if kind == "named":
            raise ox.InputError(f"x = {p['x']!r}: refused")
        raise ox.InputError("refused without saying what")

    return call


for _kind in ("crash", "hang", "raw", "harness", "nonfinite", "named", "unnamed"):
    entry(
        f"_selftest.{_kind}",
        "the harness itself",
        "x",
        lambda: dict(x=1.0),
        call=_selftest(_kind),
        pools={"x": ("nan", "str")},
    )
#: Entries that test the harness, left out of the API runs.
SELFTEST = tuple(n for n in CATALOGUE if n.startswith("_selftest."))

#: Labels resolved by the entry's own call rather than by ``hostile``.
_FILE_LABELS = set(FILE_CORRUPTIONS)


# ------------------------------------------------------------------ worker side
def mutation_for(e: Entry, params: dict, k: int, seed: int) -> list[tuple[str, str]]:
    """The mutation of call ``k`` of entry ``e``: the single-slot mutations first, in
    a seeded order (so that any count covers as many as it can), then random one- or
    two-slot ones. ``k < 0`` is the baseline."""
    if k < 0:
        return []
    singles = [(s, lab) for s in e.slots for lab in pool_for(e, s, params[s])]
    random.Random(f"{seed}/{e.name}").shuffle(singles)
    if k < len(singles):
        return [singles[k]]
    rng = random.Random(f"{seed}/{e.name}/{k}")
    n = 2 if len(e.slots) >= 2 and rng.random() < 0.5 else 1
    picked = rng.sample(list(e.slots), n)
    return [(s, rng.choice(pool_for(e, s, params[s]))) for s in picked]


def apply(e: Entry, params: dict, mutation) -> dict:
    p = dict(params)
    for slot, label in mutation:
        if label in _FILE_LABELS:
            p[slot] = f"corrupt:{label}"
        else:
            p[slot] = hostile(label, params[slot])
    return p


def nonfinite_paths(obj, path="result", depth=0, out=None, seen=None) -> list[str]:
    """Paths of every non-finite float (array) in ``obj``: arrays, numbers, dicts,
    sequences, dataclass fields, named tuples, and ``summary()`` of objects with one."""
    out = [] if out is None else out
    seen = set() if seen is None else seen
    if depth > 8 or len(out) >= 8 or id(obj) in seen:
        return out
    if obj is None or isinstance(obj, (bool, int, str, bytes, np.integer, np.bool_)):
        return out
    if isinstance(obj, (float, complex, np.floating, np.complexfloating)):
        if not np.isfinite(obj):
            out.append(path)
        return out
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "fc":
            if not np.all(np.isfinite(obj)):
                out.append(path)
        elif obj.dtype.kind == "O":
            for i, v in enumerate(obj.ravel()[:1000]):
                nonfinite_paths(v, f"{path}[{i}]", depth + 1, out, seen)
        return out
    if isinstance(obj, dict):
        for k, v in obj.items():
            nonfinite_paths(v, f"{path}[{k!r}]", depth + 1, out, seen)
        return out
    if isinstance(obj, tuple) and hasattr(obj, "_fields"):
        for k in obj._fields:
            nonfinite_paths(getattr(obj, k), f"{path}.{k}", depth + 1, out, seen)
        return out
    if isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj[:10000]):
            nonfinite_paths(v, f"{path}[{i}]", depth + 1, out, seen)
        return out
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            nonfinite_paths(getattr(obj, f.name), f"{path}.{f.name}", depth + 1, out, seen)
        return out
    summary = getattr(obj, "summary", None)
    if callable(summary):
        nonfinite_paths(summary(), f"{path}.summary()", depth + 1, out, seen)
    return out


def _mentions(name: str, message: str) -> bool:
    """Whether ``message`` names ``name`` (as a whole word when it is an identifier,
    so that slot "x" is not found in "max")."""
    if name.isidentifier():
        return (
            re.search(rf"(?<![A-Za-z0-9_]){re.escape(name)}(?![A-Za-z0-9_])", message) is not None
        )
    return name in message


def _names_parameter(e: Entry, slots, message: str) -> bool:
    return any(
        _mentions(name, message) for slot in slots for name in (slot, *e.aliases.get(slot, ()))
    )


def _where(tb) -> str:
    """The innermost frame of the oxgear package in a traceback (where to fix)."""
    where = ""
    for frame in traceback.extract_tb(tb):
        fn = frame.filename.replace("\\", "/")
        if "/oxgear/" in fn and "/tests/" not in fn:
            short = fn[fn.rfind("/oxgear/") + 1 :]
            where = f"{short}:{frame.lineno} ({frame.name})"
    return where


def run_call(e: Entry, params: dict, mutation) -> dict:
    """Makes one call and classifies it (never raises)."""
    t0 = time.perf_counter()
    out: dict = {}
    try:
        p = apply(e, params, mutation)
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            res = e.call(p)
            bad = nonfinite_paths(res)
        bad = [b for b in bad if not any(fnmatch.fnmatch(b, a) for a in e.allow)]
        out = {"outcome": "nonfinite", "paths": bad} if bad else {"outcome": "ok"}
    except BaseException as exc:  # PanicException derives from BaseException
        if isinstance(exc, KeyboardInterrupt):
            raise
        msg = str(exc)
        out = {
            "type": type(exc).__name__,
            "message": msg[:600],
            "where": _where(exc.__traceback__),
        }
        if ox is not None and isinstance(exc, ox.OxgearError):
            mutated = [slot for slot, _ in mutation]
            named = bool(msg.strip()) and _names_parameter(e, mutated, msg)
            out.update(outcome="oxgear_error", named=named)
            if not named:
                # For triage: a cross-parameter check names the slot it found at fault.
                out["names_other"] = [
                    s for s in e.slots if s not in mutated and _names_parameter(e, [s], msg)
                ]
        elif not out["where"]:
            # Raised before any oxgear code ran: a bug of the catalogue entry itself.
            out.update(outcome="harness_error", traceback=traceback.format_exc()[-1500:])
        else:
            out.update(outcome="raw_exception")
    finally:
        for f in _SCRATCH:
            try:
                f.unlink()
            except OSError:
                pass
        _SCRATCH.clear()
    out["seconds"] = round(time.perf_counter() - t0, 4)
    return out


def _prepare(name: str, k: int, seed: int):
    e = CATALOGUE[name]
    if e.requires and not hasattr(dx, e.requires):
        return e, None, None
    params = e.build()
    if tuple(params) != e.slots:
        raise AssertionError(f"{name}: baseline keys {tuple(params)} != slots {e.slots}")
    return e, params, mutation_for(e, params, k, seed)


def worker_main() -> None:
    """The worker loop: one JSON request per line on stdin, JSON answers on stdout."""
    # The protocol owns the real stdout; anything the library prints goes to stderr.
    proto = os.fdopen(os.dup(1), "w", buffering=1)
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    warnings.simplefilter("ignore")
    try:
        _import_library()
    except BaseException as exc:  # reported to the parent, which retries
        proto.write(json.dumps({"fatal": f"{type(exc).__name__}: {exc}"}) + "\n")
        return
    proto.write(json.dumps({"ready": True}) + "\n")
    for line in sys.stdin:
        req = json.loads(line)
        name, k, seed = req["entry"], req["k"], req["seed"]
        try:
            e, params, mutation = _prepare(name, k, seed)
        except BaseException as exc:  # a broken baseline is reported
            proto.write(
                json.dumps(
                    {
                        "phase": "done",
                        "outcome": "baseline_error",
                        "type": type(exc).__name__,
                        "message": str(exc)[:600],
                        "where": _where(exc.__traceback__),
                        "mutation": [],
                    }
                )
                + "\n"
            )
            continue
        if params is None:
            proto.write(json.dumps({"phase": "done", "outcome": "unavailable"}) + "\n")
            continue
        proto.write(json.dumps({"phase": "start", "mutation": mutation}) + "\n")
        out = run_call(e, params, mutation)
        out["phase"] = "done"
        out["mutation"] = mutation
        if k < 0:
            out["pool_sizes"] = {s: len(pool_for(e, s, params[s])) for s in e.slots}
        proto.write(json.dumps(out, default=str) + "\n")


# ------------------------------------------------------------------ parent side
#: The folder of the current run (the workers' scratch files live under it).
_RUN_DIR = None


def worker_env() -> dict:
    env = dict(os.environ)
    if _RUN_DIR:
        env["OXGEAR_FUZZ_TMP"] = _RUN_DIR
    env.update(
        OXGEAR_MAX_MEMORY="2G",
        RAYON_NUM_THREADS="1",
        OMP_NUM_THREADS="1",
        OPENBLAS_NUM_THREADS="1",
        MKL_NUM_THREADS="1",
        MPLBACKEND="Agg",
        PYTHONHASHSEED="0",
    )
    return env


def _limit_memory() -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (WORKER_ADDRESS_SPACE, WORKER_ADDRESS_SPACE))


class WorkerDied(Exception):
    pass


class WorkerTimeout(Exception):
    pass


class Worker:
    """One worker subprocess and its line protocol, with timeouts."""

    def __init__(self, start_timeout: float = 120.0):
        self.log = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(
            [sys.executable, "-u", str(Path(__file__).resolve()), "--worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.log,
            env=worker_env(),
            preexec_fn=_limit_memory,
            start_new_session=True,
        )
        self.buf = b""
        self.calls = 0
        first = self.read(start_timeout)
        if "fatal" in first:
            self.close()
            raise WorkerDied(first["fatal"])

    def read(self, timeout: float) -> dict:
        deadline = time.monotonic() + timeout
        fd = self.proc.stdout.fileno()
        while b"\n" not in self.buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise WorkerTimeout()
            ready, _, _ = select.select([fd], [], [], left)
            if ready:
                chunk = os.read(fd, 65536)
                if not chunk:
                    raise WorkerDied(self.stderr_tail())
                self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        return json.loads(line)

    def send(self, msg: dict) -> None:
        try:
            self.proc.stdin.write((json.dumps(msg) + "\n").encode())
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError):
            raise WorkerDied(self.stderr_tail()) from None

    def stderr_tail(self, n: int = 1500) -> str:
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
        try:
            self.log.seek(0, os.SEEK_END)
            size = self.log.tell()
            self.log.seek(max(0, size - n))
            return self.log.read().decode(errors="replace")
        except (OSError, ValueError):
            return ""

    def mark(self) -> None:
        self.log.seek(0, os.SEEK_END)
        self.log.truncate(0)

    def returncode(self):
        return self.proc.poll()

    def close(self, kill: bool = False) -> None:
        if self.proc.poll() is None:
            if kill:
                try:
                    os.killpg(self.proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            else:
                try:
                    self.proc.stdin.close()
                    self.proc.wait(timeout=10)
                except (OSError, subprocess.TimeoutExpired):
                    try:
                        os.killpg(self.proc.pid, signal.SIGKILL)
                    except ProcessLookupError:
                        pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pass
        for f in (self.proc.stdin, self.proc.stdout, self.log):
            try:
                f.close()
            except OSError:
                pass


def start_worker(retries: int, wait: float) -> Worker:
    """A new worker; retries while the extension cannot be imported (it may be being
    rebuilt by someone else)."""
    last = ""
    for attempt in range(retries + 1):
        try:
            return Worker()
        except (WorkerDied, WorkerTimeout) as exc:
            last = str(exc)
            if attempt < retries:
                print(f"fuzz: worker failed to start ({last[-200:]}); retrying", file=sys.stderr)
                time.sleep(wait)
    raise RuntimeError(f"fuzz: no worker could start: {last}")


def run_one(w: Worker, name: str, k: int, seed: int, timeout: float):
    """Sends one call; returns (record, worker still usable)."""
    w.mark()
    w.send({"entry": name, "k": k, "seed": seed})
    w.calls += 1
    rec = {"entry": name, "k": k, "mutation": None}
    t0 = time.monotonic()
    try:
        msg = w.read(timeout)
        if msg.get("phase") == "start":
            rec["mutation"] = msg["mutation"]
            msg = w.read(max(0.1, timeout - (time.monotonic() - t0)))
        rec.update(msg)
        rec.pop("phase", None)
        return rec, True
    except WorkerTimeout:
        w.close(kill=True)
        rec.update(outcome="hang", seconds=round(time.monotonic() - t0, 1))
        return rec, False
    except WorkerDied as exc:
        code = w.returncode()
        rec.update(
            outcome="crash",
            returncode=code,
            signal=signal.Signals(-code).name if code is not None and code < 0 else None,
            stderr=str(exc)[-1200:],
            seconds=round(time.monotonic() - t0, 1),
        )
        w.close(kill=True)
        return rec, False


def allocate(calls: int, info: dict, seed: int) -> list[tuple[str, int]]:
    """The call list: ``calls`` calls shared by the entries in proportion to their
    single-slot mutation counts times their weight (capped), interleaved."""
    names = sorted(info)
    size = {n: max(1.0, sum(info[n]["pool_sizes"].values())) * CATALOGUE[n].weight for n in names}
    count = dict.fromkeys(names, 0)
    left, active = calls, set(names)
    while left > 0 and active:
        total = sum(size[n] for n in active)
        granted = 0
        for n in sorted(active):
            share = max(1, int(left * size[n] / total))
            cap = CATALOGUE[n].cap
            if cap is not None:
                share = min(share, cap - count[n])
            share = min(share, left - granted)
            count[n] += share
            granted += share
            if cap is not None and count[n] >= cap:
                active.discard(n)
            if granted >= left:
                break
        left -= granted
        if granted == 0:
            break
    todo = [(n, k) for n in names for k in range(count[n])]
    random.Random(seed).shuffle(todo)
    return todo


def fuzz(
    calls: int = DEFAULT_CALLS,
    workers: int = 2,
    seed: int = DEFAULT_SEED,
    timeout: float = DEFAULT_TIMEOUT,
    entries: list[str] | None = None,
    start_retries: int = 10,
    start_wait: float = 30.0,
    progress: bool = True,
) -> dict:
    """Runs the harness; returns the summary (see :func:`summarise`)."""
    names = sorted(entries or (n for n in CATALOGUE if n not in SELFTEST))
    t_start = time.monotonic()
    global _RUN_DIR
    run_dir = _RUN_DIR = tempfile.mkdtemp(prefix="oxgear-fuzz-run-")
    lock = threading.Lock()
    records: list[dict] = []
    baselines: dict[str, dict] = {}

    def pool(jobs, sink):
        jobs = list(jobs)
        done = [0]
        errors = []

        def loop():
            try:
                work()
            except BaseException as exc:  # re-raised in the main thread below
                errors.append(exc)
                with lock:
                    jobs.clear()

        def work():
            w = None
            try:
                while True:
                    with lock:
                        if not jobs:
                            break
                        name, k = jobs.pop(0)
                    if w is None or w.calls >= CALLS_PER_WORKER:
                        if w is not None:
                            w.close()
                        w = None
                        w = start_worker(start_retries, start_wait)
                    rec, alive = run_one(w, name, k, seed, timeout)
                    if not alive:
                        w = None
                    with lock:
                        sink(rec)
                        done[0] += 1
                        if progress and done[0] % 500 == 0:
                            print(
                                f"fuzz: {done[0]} calls, {time.monotonic() - t_start:.0f} s",
                                file=sys.stderr,
                            )
            finally:
                if w is not None:
                    w.close()

        threads = [threading.Thread(target=loop) for _ in range(max(1, workers))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        if errors:
            raise errors[0]

    try:
        pool([(n, -1) for n in names], lambda r: baselines.__setitem__(r["entry"], r))
        usable = {n: r for n, r in baselines.items() if r.get("outcome") == "ok"}
        todo = allocate(calls, usable, seed)
        pool(todo, records.append)
    finally:
        shutil.rmtree(run_dir, ignore_errors=True)
    return summarise(records, baselines, seed, time.monotonic() - t_start)


def _norm_message(msg: str) -> str:
    """A message with its numbers and paths blanked, to deduplicate failures."""
    msg = re.sub(r"/[^\s'\"]*oxgear-fuzz-[^\s'\"]*", "<tmp>", msg)
    msg = re.sub(r"-?\d+(\.\d+)?(e[-+]?\d+)?", "#", msg)
    return msg[:220]


def is_failure(rec: dict) -> bool:
    o = rec.get("outcome")
    return o in ("nonfinite", "raw_exception", "crash", "hang", "harness_error") or (
        o == "oxgear_error" and not rec.get("named")
    )


#: Values no slot of the catalogue accepts as valid: a call that returns with one of
#: them took a wrong type silently (reported for information, not a failure).
WRONG_TYPE_LABELS = ("str", "dict", "str_list")


def summarise(records: list[dict], baselines: dict, seed: int, seconds: float) -> dict:
    s = _summarise(records, baselines, seed, seconds)
    s["defects"] = condense(s["grouped_failures"])
    accepted = defaultdict(set)
    for r in records:
        if r["outcome"] == "ok" and len(r.get("mutation") or []) == 1:
            slot, label = r["mutation"][0]
            if label in WRONG_TYPE_LABELS:
                accepted[f"{r['entry']}: {slot}"].add(label)
    s["accepted_wrong_type"] = {k: sorted(v) for k, v in sorted(accepted.items())}
    return s


def _summarise(records: list[dict], baselines: dict, seed: int, seconds: float) -> dict:
    outcomes = Counter(r["outcome"] for r in records)
    per_entry: dict[str, Counter] = defaultdict(Counter)
    for r in records:
        c = per_entry[r["entry"]]
        c["calls"] += 1
        c[r["outcome"]] += 1
        if r["outcome"] == "oxgear_error" and not r.get("named"):
            c["unnamed"] += 1
    failures: dict[tuple, dict] = {}
    for r in records:
        if not is_failure(r):
            continue
        mutation = r.get("mutation") or []
        kind = r["outcome"] if r["outcome"] != "oxgear_error" else "oxgear_error_unnamed"
        detail = (
            ",".join(r.get("paths", []))
            if kind == "nonfinite"
            else f"{r.get('type', '')}: {_norm_message(r.get('message', r.get('stderr', '')))}"
        )
        key = (r["entry"], json.dumps(mutation), kind, detail)
        if key not in failures:
            failures[key] = {
                "entry": r["entry"],
                "target": CATALOGUE[r["entry"]].target,
                "mutation": mutation,
                "outcome": kind,
                "type": r.get("type") or r.get("signal") or "",
                "message": (r.get("message") or r.get("stderr") or "")[:400],
                "paths": r.get("paths"),
                "where": r.get("where", ""),
                "names_other": r.get("names_other"),
                "replay": f"python tests/fuzz_api.py --replay '{r['entry']}' {r['k']} "
                f"--seed {seed}",
                "count": 0,
            }
        failures[key]["count"] += 1
    bad_baselines = {
        n: {k: r.get(k) for k in ("outcome", "type", "message", "paths", "where")}
        for n, r in baselines.items()
        if r.get("outcome") not in ("ok", "unavailable")
    }
    return {
        "calls": len(records),
        "seconds": round(seconds, 1),
        "seed": seed,
        "outcomes": {o: outcomes.get(o, 0) for o in OUTCOMES},
        "oxgear_error_unnamed": sum(
            1 for r in records if r["outcome"] == "oxgear_error" and not r.get("named")
        ),
        "error_classes": dict(
            Counter(r["type"] for r in records if r["outcome"] == "oxgear_error").most_common()
        ),
        "baseline_failures": bad_baselines,
        "unavailable": sorted(n for n, r in baselines.items() if r.get("outcome") == "unavailable"),
        "per_entry": {n: dict(c) for n, c in sorted(per_entry.items())},
        "slowest": sorted(
            ((r["entry"], r.get("seconds", 0.0)) for r in records),
            key=lambda x: -(x[1] or 0.0),
        )[:10],
        "failures": sorted(
            failures.values(), key=lambda f: (f["target"], f["entry"], f["outcome"], f["type"])
        ),
        "grouped_failures": group_failures(failures.values()),
    }


_TYPE_WORDS = re.compile(
    r"\b(NoneType|None|float|int|bool|list|dict|str|tuple|(numpy\.)?ndarray)\b"
)


def condense(grouped: list[dict]) -> list[dict]:
    """The grouped failures merged further across entries of the same library function
    that fail at the same place with the same message (type names and numbers
    blanked): the list to fix, one line per defect."""
    out: dict[tuple, dict] = {}
    for g in grouped:
        if g["outcome"] == "nonfinite":
            detail = ",".join(g["paths"] or [])
        else:
            detail = _TYPE_WORDS.sub("<T>", _norm_message(g["message"]))
        key = (g["target"], g["outcome"], g["type"], g["where"], detail)
        c = out.setdefault(
            key,
            {
                "target": g["target"],
                "outcome": g["outcome"],
                "type": g["type"],
                "where": g["where"],
                "message": g["message"],
                "paths": g["paths"],
                "entries": [],
                "slots": [],
                "values": [],
                "names_other": [],
                "replay": g["replay"],
                "count": 0,
            },
        )
        for field, new in (
            ("entries", [g["entry"]]),
            ("slots", ["+".join(g["slots"])]),
            ("values", g["values"]),
            ("names_other", g.get("names_other") or []),
        ):
            c[field] += [x for x in new if x not in c[field]]
        c["count"] += g["count"]
    return sorted(out.values(), key=lambda c: (c["target"], c["outcome"], c["where"]))


def format_condensed(c: dict) -> str:
    """One line of the condensed failure list."""
    what = (
        f"non-finite at {', '.join(c['paths'] or [])}"
        if c["outcome"] == "nonfinite"
        else f"{c['type']}: {c['message'][:240]!r}"
    )
    other = f" (names {', '.join(c['names_other'])} instead)" if c["names_other"] else ""
    where = f" [{c['where']}]" if c["where"] else ""
    replay = c["replay"].split("--replay ", 1)[1].split(" --seed")[0]
    return (
        f"{', '.join(c['entries'])} | {', '.join(c['slots'])} = "
        f"{', '.join(sorted(set(c['values'])))} | {c['outcome']}{other} | {what}{where} "
        f"(x{c['count']}; --replay {replay})"
    )


def group_failures(failures) -> list[dict]:
    """The distinct failures with the hostile values that give the same failure in the
    same slots merged: one line per (function, entry, slots, outcome, error)."""
    groups: dict[tuple, dict] = {}
    for f in failures:
        slots = tuple(slot for slot, _ in f["mutation"])
        detail = (
            ",".join(f["paths"] or [])
            if f["outcome"] == "nonfinite"
            else f"{f['type']}: {_norm_message(f['message'])}"
        )
        key = (f["target"], f["entry"], slots, f["outcome"], detail)
        g = groups.setdefault(
            key,
            {
                "target": f["target"],
                "entry": f["entry"],
                "slots": list(slots),
                "values": [],
                "outcome": f["outcome"],
                "type": f["type"],
                "message": f["message"],
                "paths": f["paths"],
                "where": f["where"],
                "names_other": f.get("names_other"),
                "replay": f["replay"],
                "count": 0,
            },
        )
        g["values"].append("+".join(lab for _, lab in f["mutation"]))
        g["count"] += f["count"]
    return sorted(
        groups.values(), key=lambda g: (g["target"], g["entry"], g["slots"], g["outcome"])
    )


def format_failure(g: dict) -> str:
    """One line of the grouped failure list."""
    what = (
        f"non-finite at {', '.join(g['paths'] or [])}"
        if g["outcome"] == "nonfinite"
        else f"{g['type']}: {g['message'][:240]!r}"
    )
    slots = "+".join(g["slots"]) or "(baseline)"
    other = f" (names {', '.join(g['names_other'])} instead)" if g.get("names_other") else ""
    where = f" [{g['where']}]" if g.get("where") else ""
    return (
        f"{g['entry']} | {slots} = {', '.join(sorted(set(g['values'])))} | {g['outcome']}"
        f"{other} | {what}{where}"
    )


def format_summary(s: dict) -> str:
    lines = [
        f"oxgear API fuzz: {s['calls']} calls in {s['seconds']} s (seed {s['seed']})",
        "outcomes: "
        + ", ".join(f"{k} {v}" for k, v in s["outcomes"].items())
        + f"  (oxgear errors not naming the parameter: {s['oxgear_error_unnamed']})",
    ]
    if s.get("error_classes"):
        lines.append(
            "oxgear errors by class: "
            + ", ".join(f"{k} {v}" for k, v in s["error_classes"].items())
        )
    if s["baseline_failures"]:
        lines.append(f"BASELINE FAILURES: {json.dumps(s['baseline_failures'])}")
    if s["unavailable"]:
        lines.append(f"entries skipped (not in this build): {', '.join(s['unavailable'])}")
    cols = (
        "calls",
        "ok",
        "nonfinite",
        "oxgear_error",
        "unnamed",
        "raw_exception",
        "crash",
        "hang",
        "harness_error",
    )
    lines.append(f"{'entry':44s}" + "".join(f"{c[:9]:>10s}" for c in cols))
    for n, c in s["per_entry"].items():
        lines.append(f"{n[:44]:44s}" + "".join(f"{c.get(k, 0):>10d}" for k in cols))
    if s.get("accepted_wrong_type"):
        lines.append(
            "accepted silently (information): "
            + "; ".join(f"{k} = {', '.join(v)}" for k, v in s["accepted_wrong_type"].items())
        )
    condensed = s["defects"]
    if condensed:
        lines.append(
            f"{len(s['failures'])} distinct failures, {len(condensed)} defects, "
            "by library function:"
        )
        target = None
        for c in condensed:
            if c["target"] != target:
                target = c["target"]
                lines.append(f"{target}:")
            lines.append(f"  {format_condensed(c)}")
    return "\n".join(lines)


def replay(name: str, k: int, seed: int) -> None:
    """Runs one call in this process and prints its outcome and traceback."""
    _import_library()
    e, params, mutation = _prepare(name, k, seed)
    print(f"entry {name}, call {k}, seed {seed}: mutation {mutation}")
    p = apply(e, params, mutation)
    try:
        res = e.call(p)
    except BaseException:  # shown to the person replaying
        traceback.print_exc()
        return
    print("returned; non-finite at:", nonfinite_paths(res) or "nowhere")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument(
        "--calls", type=int, default=int(os.environ.get("OXGEAR_FUZZ_CALLS", 0) or DEFAULT_CALLS)
    )
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    ap.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT)
    ap.add_argument("--entries", nargs="*", help="only these catalogue entries")
    ap.add_argument(
        "--json",
        default=str(Path(tempfile.gettempdir()) / "oxgear-fuzz-api-summary.json"),
        help="where to write the summary (JSON)",
    )
    ap.add_argument("--replay", nargs=2, metavar=("ENTRY", "K"))
    ap.add_argument("--list", action="store_true", help="list the catalogue")
    args = ap.parse_args(argv)
    if args.worker:
        worker_main()
        return 0
    if args.list:
        for e in CATALOGUE.values():
            print(f"{e.name}: {' '.join(e.slots)}")
        return 0
    if args.replay:
        replay(args.replay[0], int(args.replay[1]), args.seed)
        return 0
    s = fuzz(args.calls, args.workers, args.seed, args.timeout, args.entries)
    print(format_summary(s))
    Path(args.json).write_text(json.dumps(s, indent=1, default=str))
    print(f"summary written to {args.json}")
    failed = (
        any(s["outcomes"][o] for o in OUTCOMES if o not in ("ok", "oxgear_error"))
        or s["oxgear_error_unnamed"]
        or s["baseline_failures"]
    )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

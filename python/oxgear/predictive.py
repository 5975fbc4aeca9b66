"""The predictive model of a planetary set's overall torsional stiffness from its
sub-system stiffnesses (thesis §3.4, eqs. 3.37-3.42) and the crack sensitivity
analysis built on it (thesis §3.5, eqs. 3.44-3.57).

Each branch n is a chain of springs in series, referred to the input hub with the
squared speed ratios (eq. 3.37: a stiffness K measured at a hub turning u times
slower than the input appears there as K/u²):

    1/K'_n = 1/K_sp,n + u_sp²/K_rp,n + u_sc²/K_c        (reducer, sun hub)

with K_sp measured at the sun hub, K_rp at the planet hub, K_c the carrier arm of the
branch at the carrier hub, u_sp = Zp/Zs and u_sc = 1 + Zr/Zs; the N branches act in
parallel, K'_so = Σ K'_n. Seen from the carrier hub (multiplier) the same springs give
K'_co = u_sc² K'_so(θ - δθ_m) with δ = 1/2: the other flanks mesh when the driving
member changes (eq. 3.38). These forms are reconstructed from the thesis's
garbled equations; with the thesis's square-wave inputs they reproduce its printed
crack sensitivities exactly (tests/test_predictive.py), which a single shared
carrier spring would not.

A crack on one tooth is a coefficient C (0 < C <= 1) on the stiffness of one mesh of
one branch (eq. 3.44); ζ = 1 - K'_cracked / K'_healthy is the relative loss of
overall stiffness seen from the sun hub, η the same from the carrier hub.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import _validate as v
from .errors import InputError
from .geometry import PlanetarySet

__all__ = [
    "Ratios",
    "branch_stiffness",
    "carrier_arm_stiffness",
    "crack_sensitivity",
    "overall_stiffness",
    "square_wave_sensitivity",
]

VIEWS = ("sun", "carrier")
MESHES = ("sun_planet", "ring_planet")


@dataclass(frozen=True)
class Ratios:
    """Speed ratios of a set with the ring held: u_sp = Zp/Zs (planet to sun),
    u_sc = 1 + Zr/Zs (sun to carrier), and the carrier angle per mesh cycle
    θ_m = 2π/Zr."""

    sun: int
    planet: int
    ring: int

    def __post_init__(self):
        for name in ("sun", "planet", "ring"):
            v.integer(f"teeth.{name}", getattr(self, name), lo=3)

    @classmethod
    def of(cls, ps: PlanetarySet) -> Ratios:
        return cls(ps.sun.teeth, ps.planet.teeth, ps.ring.teeth)

    @property
    def u_sp(self) -> float:
        return self.planet / self.sun

    @property
    def u_sc(self) -> float:
        return 1.0 + self.ring / self.sun

    @property
    def mesh_angle(self) -> float:
        return 2.0 * math.pi / self.ring


def carrier_arm_stiffness(
    youngs_modulus: float = 206e9, side: float = 0.06, length: float = 0.3
) -> float:
    """Torsional stiffness (N·m/rad) at the carrier hub of one carrier arm, a
    cantilever of square section ``side`` and ``length`` loaded at its tip by the
    planet pin (thesis eq. 3.34: K = 3EI/l with the tip deflection δ = θ·l). The
    thesis's 2.16e6 N·m/rad corresponds to E = 200 GPa."""
    e = v.positive("youngs_modulus", youngs_modulus)
    # Arm dimensions from a micrometre to 10 m (side) and 100 m (length): no carrier is
    # outside them, and a side of 1e300 m overflows the fourth power.
    a = v.real("side", side, lo=1e-6, hi=10.0)
    length = v.real("length", length, lo=1e-6, hi=100.0)
    k = 3.0 * e * (a**4 / 12.0) / length
    if not math.isfinite(k) or k <= 0.0:
        raise InputError(
            f"youngs_modulus = {e:.6g} Pa with side = {a:.6g} m and length = {length:.6g} m: "
            f"the stiffness 3EI/l = {k:.6g} N*m/rad is not a positive finite number"
        )
    return k


def branch_stiffness(
    k_sun_planet, k_ring_planet, k_carrier: float, ratios: Ratios, view: str = "sun"
):
    """Stiffness of one branch (N·m/rad) from its mesh and carrier stiffnesses
    (N·m/rad; K_sp at the sun hub, K_rp at the planet hub, K_c at the carrier hub),
    seen from the sun hub (reducer) or the carrier hub (multiplier). Arrays
    broadcast."""
    v.choice("view", view, VIEWS)
    if not isinstance(ratios, Ratios):
        raise InputError(f"ratios = {v.describe(ratios)}: must be an oxgear.predictive.Ratios")
    ksp = _positive_array("k_sun_planet", k_sun_planet)
    krp = _positive_array("k_ring_planet", k_ring_planet)
    kc = v.positive("k_carrier", k_carrier)
    try:
        np.broadcast_shapes(ksp.shape, krp.shape)
    except ValueError:
        raise InputError(
            f"k_sun_planet (shape {ksp.shape}) and k_ring_planet (shape {krp.shape}): "
            "must broadcast together"
        ) from None
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        k_sun = 1.0 / (1.0 / ksp + ratios.u_sp**2 / krp + ratios.u_sc**2 / kc)
        out = k_sun * ratios.u_sc**2 if view == "carrier" else k_sun
    if not np.all(np.isfinite(out) & (out > 0)):
        raise InputError(
            "k_sun_planet, k_ring_planet and k_carrier: a stiffness so small that its "
            "compliance overflows (the branch stiffness is not a positive finite number)"
        )
    return out


def overall_stiffness(
    ps: PlanetarySet,
    sun_planet,
    ring_planet,
    k_carrier: float,
    carrier_angle=None,
    view: str = "sun",
    crack_coefficient: float = 1.0,
    cracked_mesh: str = "sun_planet",
):
    """Overall torsional stiffness of the set over the carrier angle (thesis eqs.
    3.39-3.42), from the sub-system curves measured with the carrier held.

    Parameters
    ----------
    ps : PlanetarySet
    sun_planet, ring_planet : MeshStiffness or (angle, torsional)
        Sub-system curves: sun-planet at the sun hub over the sun's rotation relative
        to the carrier; ring-planet at the planet hub over the planet's rotation
        relative to the carrier, both from their pitch-point position and periodic
        over one mesh cycle (their samples must cover a whole cycle).
    k_carrier : float
        Carrier arm stiffness per branch at the carrier hub (N·m/rad).
    carrier_angle : array, optional
        Carrier angles (rad); default two mesh cycles in 72 steps.
    view : {"sun", "carrier"}
        Reducer (sun hub) or multiplier (carrier hub, shifted by half a mesh cycle).
    crack_coefficient, cracked_mesh
        A crack coefficient C on the sun-planet or ring-planet mesh of branch 1.

    Returns
    -------
    (carrier_angle, stiffness) : arrays (rad, N·m/rad)
    """
    v.choice("view", view, VIEWS)
    v.choice("cracked_mesh", cracked_mesh, MESHES)
    c = _coefficient("crack_coefficient", crack_coefficient)
    r = Ratios.of(ps)
    theta = (
        np.arange(72) * 2 * r.mesh_angle / 72
        if carrier_angle is None
        else v.finite_array("carrier_angle", carrier_angle, ndim=1)
    )
    if theta.size == 0:
        raise InputError("carrier_angle: is empty; give at least one carrier angle")
    if view == "carrier":
        theta = theta - 0.5 * r.mesh_angle
    sp = _periodic_curve("sun_planet", sun_planet, 2 * math.pi / ps.sun.teeth)
    rp = _periodic_curve("ring_planet", ring_planet, 2 * math.pi / ps.planet.teeth)
    ph = ps.mesh_phases()
    total = np.zeros_like(theta)
    for n in range(ps.n_planets):
        # Sub-system angles from the kinematics (ring held): the sun turns Zr/Zs times
        # and the planet Zr/Zp times the carrier angle relative to the carrier.
        cycles = theta / r.mesh_angle
        k_sp = sp((cycles - ph.sun[n]) * 2 * math.pi / ps.sun.teeth)
        k_rp = rp((cycles - ph.ring[n] - ph.ring_sun) * 2 * math.pi / ps.planet.teeth)
        if n == 0 and cracked_mesh == "sun_planet":
            k_sp = c * k_sp
        if n == 0 and cracked_mesh == "ring_planet":
            k_rp = c * k_rp
        total += branch_stiffness(k_sp, k_rp, k_carrier, r, view)
    return (theta + (0.5 * r.mesh_angle if view == "carrier" else 0.0)), total


def square_wave_sensitivity(
    k_sun_planet: tuple[float, float],
    k_ring_planet: tuple[float, float],
    k_carrier: float,
    ratios: Ratios,
    n_planets: int = 3,
    crack_coefficient: float = 0.1,
    cracked_mesh: str = "sun_planet",
    view: str = "sun",
) -> dict[str, float]:
    """Crack sensitivity with square-wave mesh stiffnesses (thesis Fig. 3.45): every
    mesh in single contact, or every mesh in double contact. ``k_*`` are (single,
    double) values in N·m/rad. Returns {"single": ζ, "double": ζ} (η for the carrier
    view) and the healthy overall stiffnesses."""
    v.choice("cracked_mesh", cracked_mesh, MESHES)
    n = v.integer("n_planets", n_planets, lo=1)
    c = _coefficient("crack_coefficient", crack_coefficient)
    pairs = [
        _single_double(name, k)
        for name, k in (("k_sun_planet", k_sun_planet), ("k_ring_planet", k_ring_planet))
    ]
    out = {}
    for zone, ksp, krp in zip(("single", "double"), *pairs, strict=True):
        healthy = branch_stiffness(ksp, krp, k_carrier, ratios, view)
        if cracked_mesh == "sun_planet":
            cracked = branch_stiffness(c * ksp, krp, k_carrier, ratios, view)
        else:
            cracked = branch_stiffness(ksp, c * krp, k_carrier, ratios, view)
        with np.errstate(over="ignore", invalid="ignore"):
            out[zone] = float((healthy - cracked) / (n * healthy))
            out[f"overall_{zone}"] = float(n * healthy)
        if not (math.isfinite(out[zone]) and math.isfinite(out[f"overall_{zone}"])):
            raise InputError(
                f"k_sun_planet, k_ring_planet and k_carrier ({zone} contact): give a "
                "sensitivity that is not finite (a stiffness too small or too large)"
            )
    return out


def _coefficient(name: str, value) -> float:
    """A crack coefficient in (0, 1], not subnormal (a stiffness scaled by it would be
    subnormal too, and its compliance overflow)."""
    return v.positive(name, value, hi=1.0)


def _single_double(name: str, value) -> tuple[float, float]:
    """The (single, double) contact values of a square-wave stiffness."""
    a = _positive_array(name, value)
    if a.shape != (2,):
        raise InputError(
            f"{name}: must be the two values (single, double) in N*m/rad, got shape {a.shape}"
        )
    return float(a[0]), float(a[1])


def crack_sensitivity(coefficients: Sequence[float], **kwargs) -> dict[str, np.ndarray]:
    """:func:`square_wave_sensitivity` over a range of crack coefficients (the thesis
    sweeps C from 0.1 to 1): {"coefficient", "single", "double"} arrays."""
    cs = v.finite_array("coefficients", coefficients, ndim=1)
    if cs.size and not np.all((cs > 0.0) & (cs <= 1.0)):
        bad = cs[~((cs > 0.0) & (cs <= 1.0))][0]
        raise InputError(f"coefficients: hold {bad:.6g}; every crack coefficient must be in (0, 1]")
    rows = [square_wave_sensitivity(crack_coefficient=float(c), **kwargs) for c in cs]
    return {
        "coefficient": cs,
        "single": np.array([r["single"] for r in rows]),
        "double": np.array([r["double"] for r in rows]),
    }


def _positive_array(name: str, value) -> np.ndarray:
    a = v.finite_array(name, value)
    if a.size == 0:
        raise InputError(f"{name}: is empty; give at least one stiffness value")
    if np.any(a < sys.float_info.min):
        raise InputError(
            f"{name}: stiffness values must be >= {sys.float_info.min!r} (> 0 and not "
            f"subnormal, whose reciprocal overflows; min {a.min():.4g})"
        )
    return a


def _periodic_curve(name: str, curve, period: float):
    """A periodic linear interpolant of a sub-system curve over one mesh cycle."""
    if hasattr(curve, "angle") and hasattr(curve, "torsional"):
        angle, k = np.asarray(curve.angle, float), np.asarray(curve.torsional, float)
    else:
        try:
            angle, k = (np.asarray(x, float) for x in curve)
        except (TypeError, ValueError):
            raise InputError(
                f"{name}: must be a MeshStiffness or (angle, torsional) arrays"
            ) from None
    angle = v.finite_array(f"{name}.angle", angle, ndim=1)
    k = _positive_array(f"{name}.torsional", k)
    if angle.shape != k.shape or angle.size < 2:
        raise InputError(f"{name}: angle and torsional must be 1-D of the same length >= 2")
    span = angle.max() - angle.min()
    step = np.median(np.diff(np.sort(angle)))
    if span + step < period * (1 - 1e-9):
        raise InputError(
            f"{name}: the curve spans {span + step:.6g} rad but one mesh cycle is "
            f"{period:.6g} rad; compute it over at least one cycle"
        )
    phase = np.mod(angle, period)
    order = np.argsort(phase)
    phase, k = phase[order], k[order]

    def at(x):
        return np.interp(np.mod(x, period), phase, k, period=period)

    return at

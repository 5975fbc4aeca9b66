"""What :meth:`oxgear.dynamics.PlanetaryModel.from_set` derives from a
:class:`oxgear.PlanetarySet`: default masses and inertias from the gear geometry and
density, and the mesh-stiffness curves of every mesh (healthy, cracked, pin-modulated).

Defaults (the thesis gives no Chapter 6 values; docs/dynamics.md):

* **Gears** are annuli of the face width between the bore (``Gear.hub_radius``; none:
  solid) and the pitch circle (the teeth fill about half the ring between root and
  tip circles, so the pitch circle is the equivalent outer radius); the ring is the
  annulus from its pitch circle to ``Gear.rim_outer_radius`` (none: 1.2 × the root
  radius, the thesis's ``psai_kong3``). I = m (r_o² + r_i²)/2.
* **Carrier**: N straight arms of square section ``carrier_arm`` (60 mm, thesis
  Appendix B's BEAM188) and length r_c, of the planet's material: m = N ρ a² r_c,
  I = m r_c²/3.
* **Bearings** 1e8 N/m for every body, ring torsional support 1e9 N/m on u = r θ
  (Lin & Parker 1999's values); sun and carrier are held torsionally only by the
  shafts. **Support damping** c = 2 ζ √(k m) with ζ = 0.02 for each bearing and the
  ring's torsional support.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..geometry import Crack, Gear, PlanetarySet
from . import _checks
from .tables import StiffnessTable

__all__ = [
    "CRACK_LOCATIONS",
    "default_properties",
    "pin_modulation",
    "set_curves",
]

#: Where a crack can be: a sun tooth (seen by every sun-planet mesh in turn), a planet
#: tooth on its sun-side or ring-side flank (one mesh of one planet), a ring tooth
#: (seen by every ring-planet mesh in turn).
CRACK_LOCATIONS = ("sun", "planet_sun_side", "planet_ring_side", "ring")

BEARING_STIFFNESS = 1e8
RING_TORSIONAL_STIFFNESS = 1e9
SUPPORT_DAMPING_RATIO = 0.02
CARRIER_ARM = 60e-3


def _annulus(gear: Gear, r_in: float, r_out: float) -> tuple[float, float]:
    """Mass (kg) and polar inertia (kg·m²) of an annulus of the gear's face width."""
    if not r_out > r_in >= 0.0:
        raise InputError(
            f"gear with {gear.teeth} teeth: body radii {r_in:.6g} m to {r_out:.6g} m do not make "
            "an annulus (check hub_radius / rim_outer_radius)"
        )
    m = gear.material.density * gear.face_width * math.pi * (r_out**2 - r_in**2)
    return m, 0.5 * m * (r_out**2 + r_in**2)


def default_properties(ps: PlanetarySet, carrier_arm: float = CARRIER_ARM) -> dict:
    """Masses, I/r², base radii, pressure angles and supports of the set's bodies
    (module docstring), as the keyword dicts of :class:`PlanetaryModel`.

    ``carrier_arm`` (m) is at most the carrier radius (planet-centre radius): a
    square arm wider than the radius it spans is no arm."""
    if not isinstance(ps, PlanetarySet):
        raise InputError(f"ps = {v.describe(ps)}: must be an oxgear.PlanetarySet")
    arm = v.positive("carrier_arm", carrier_arm, hi=ps.carrier_radius)
    sun, planet, ring = ps.sun, ps.planet, ps.ring
    m_s, i_s = _annulus(sun, sun.hub_radius or 0.0, sun.pitch_radius)
    m_p, i_p = _annulus(planet, planet.hub_radius or 0.0, planet.pitch_radius)
    rim = ring.rim_outer_radius or 1.2 * ring.root_radius
    m_r, i_r = _annulus(ring, ring.pitch_radius, rim)
    rc = ps.carrier_radius
    n = ps.n_planets
    m_c = n * planet.material.density * arm * arm * rc
    i_c = m_c * rc * rc / 3.0
    rb = {"sun": sun.base_radius, "ring": ring.base_radius, "planet": planet.base_radius}
    mass = {"sun": m_s, "ring": m_r, "carrier": m_c, "planet": m_p}
    iu = {
        "sun": i_s / rb["sun"] ** 2,
        "ring": i_r / rb["ring"] ** 2,
        "carrier": i_c / rc**2,
        "planet": i_p / rb["planet"] ** 2,
    }
    kb = dict.fromkeys(("sun", "ring", "carrier", "planet"), BEARING_STIFFNESS)
    z = SUPPORT_DAMPING_RATIO
    return {
        "mass": mass,
        "inertia_over_r2": iu,
        "base_radius": rb | {"carrier": rc},
        "pressure_angle_deg": {
            "sun": ps.sun_planet.operating_pressure_angle_deg,
            "ring": ps.planet_ring.operating_pressure_angle_deg,
        },
        "bearing_stiffness": kb,
        "torsional_stiffness": {"sun": 0.0, "ring": RING_TORSIONAL_STIFFNESS, "carrier": 0.0},
        "bearing_damping": {b: 2 * z * math.sqrt(kb[b] * mass[b]) for b in kb},
        "torsional_damping": {
            "sun": 0.0,
            "ring": 2 * z * math.sqrt(RING_TORSIONAL_STIFFNESS * iu["ring"]),
            "carrier": 0.0,
        },
    }


def pin_modulation(pins: int = 11, depth: float = 0.2, phase_deg: float = 0.0) -> Callable:
    """A **stand-in** for the ring-planet stiffness of a ring held by ``pins`` equally
    spaced pins (thesis Chapter 5, Pin-11), as a factor of the planet's angular
    position θ on the ring: each bay between two pins is a beam on two supports, whose
    deflection under the moving mesh load grows as x²(L − x)² (x from the last pin, L
    the pin pitch), in series with the mesh:

        factor = 1 / (1 + ε · 16 x² (L − x)² / L⁴),   ε = depth / (1 − depth),

    1 over a pin and 1 − depth midway (``phase_deg``: the first pin's position).
    Not an FE result: the thesis's curves come from its Chapter 5 FE (thin rim, rigid
    pins), which this build does not have."""
    p = v.integer("pins", pins, lo=1)
    d = v.real("depth", depth, lo=0.0, hi=1.0, hi_open=True)
    ph = math.radians(v.real("phase_deg", phase_deg))
    eps = d / (1.0 - d)

    def factor(theta):
        theta = _checks.angle_array("theta", theta)
        x = np.mod(theta - ph, 2 * math.pi / p) * p / (2 * math.pi)
        return 1.0 / (1.0 + eps * 16.0 * x * x * (1.0 - x) ** 2)

    factor.description = f"pin_modulation(pins={p}, depth={d}, phase_deg={math.degrees(ph)})"
    return factor


def _analytic(pair, cycles: int, per_cycle: int, torque: float, **crack) -> StiffnessTable:
    from ..stiffness import mesh_stiffness

    ms = mesh_stiffness(
        pair,
        torque=torque,
        positions=cycles * per_cycle,
        cycles=cycles,
        method="analytic",
        **crack,
    )
    # The analytic handovers are jumps: PCHIP does not ring there.
    return StiffnessTable.from_curve(
        ms, pair, period=cycles * pair.mesh_cycle, interpolation="pchip"
    )


def _modulated(
    table: StiffnessTable, ps: PlanetarySet, factor: Callable, per_cycle: int
) -> StiffnessTable:
    """A ring-planet curve over a whole carrier revolution: `table` × the factor of the
    planet's position on the ring. The curve of planet n is read at
    χ = (Zr/Zp)(θ_cr + ψ_n) − γ_rs·2π/Zp (gear_dyn::planetary::meshes), so position
    θ_cr + ψ_n = (χ + γ_rs·2π/Zp)·Zp/Zr for every planet."""
    zp, zr = ps.planet.teeth, ps.ring.teeth
    gamma_rs = ps.mesh_phases().ring_sun
    period = 2 * math.pi * zr / zp
    chi = np.arange(zr * per_cycle) * (period / (zr * per_cycle))
    position = (chi + gamma_rs * 2 * math.pi / zp) * zp / zr
    f = np.asarray(factor(position), dtype=float)
    if f.shape != chi.shape or not np.all(np.isfinite(f)) or np.any(f <= 0.0):
        raise InputError(
            "ring_modulation: must return finite factors > 0, one per angle of the array it is "
            "given"
        )
    meta = dict(table.meta) | {
        "ring_modulation": getattr(factor, "description", repr(factor)),
    }
    return StiffnessTable(
        chi,
        np.array([0.0]),
        (table.evaluate(chi) * f)[None, :],
        period,
        interpolation=table.interpolation,
        meta=meta,
    )


def set_curves(
    ps: PlanetarySet,
    input_torque: float,
    crack: Crack | None = None,
    crack_location: str | None = None,
    cracked_planet: int = 1,
    ring_modulation: Callable | None = None,
    positions_per_cycle: int = 360,
) -> tuple[list[StiffnessTable], list[StiffnessTable]]:
    """Torsional curves of every sun-planet and ring-planet mesh from
    ``ox.mesh_stiffness(method="analytic")`` of the set's pairs, one mesh cycle each,
    or the driver revolution holding the cracked tooth (``Crack.tooth`` in the pair's
    meshing order: a sun tooth of the sun-planet pair, a planet tooth of the
    sun-planet (sun side) or planet-ring (ring side) pair, a ring tooth of the
    planet-ring pair)."""
    n = ps.n_planets
    per = v.integer("positions_per_cycle", positions_per_cycle, lo=8, hi=100_000)
    # The analytic curves do not depend on the torque (linear model); it only has to
    # be positive.
    torque = max(abs(v.torque("input_torque", input_torque, signed=True)), 1.0) / n
    sp, pr = ps.sun_planet, ps.planet_ring
    zs, zp, zr = ps.sun.teeth, ps.planet.teeth, ps.ring.teeth
    healthy_s = _analytic(sp, 1, per, torque)
    healthy_r = _analytic(pr, 1, per, torque * zp / zs)
    sun = [healthy_s] * n
    ring = [healthy_r] * n
    v.integer("cracked_planet", cracked_planet, lo=1, hi=n)
    if crack is not None:
        if not isinstance(crack, Crack):
            raise InputError(f"crack = {crack!r}: must be an oxgear.Crack")
        loc = v.choice("crack_location", crack_location, CRACK_LOCATIONS)
        k = v.integer("cracked_planet", cracked_planet, lo=1, hi=n) - 1
        if loc == "sun":
            sun = [_analytic(sp, zs, per, torque, driver_crack=crack)] * n
        elif loc == "planet_sun_side":
            sun[k] = _analytic(sp, zp, per, torque, driven_crack=crack)
        elif loc == "planet_ring_side":
            ring[k] = _analytic(pr, zp, per, torque * zp / zs, driver_crack=crack)
        else:
            ring = [_analytic(pr, zr, per, torque * zp / zs, driven_crack=crack)] * n
    elif crack_location is not None:
        raise InputError(f"crack_location = {crack_location!r} without a crack")
    if ring_modulation is not None:
        if not callable(ring_modulation):
            raise InputError(
                f"ring_modulation = {ring_modulation!r}: must be a function of the planet's "
                "angular position on the ring (rad), e.g. oxgear.dynamics.pin_modulation()"
            )
        done: dict[int, StiffnessTable] = {}
        for t in ring:
            if id(t) not in done:
                done[id(t)] = _modulated(t, ps, ring_modulation, per)
        ring = [done[id(t)] for t in ring]
    return sun, ring

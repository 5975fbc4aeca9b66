"""From a validated study document (nested dicts) to oxgear objects: gears, the
planetary set, the spur pair, the cracks and the operating point; and the model
checks of the study, which report oxgear's geometry errors under the dotted key that
caused them.

Crack sites. Each crack case loads one tooth flank of one mesh type:

====================  ==============  ===============================================
case                  mesh            cracked gear of the pair
====================  ==============  ===============================================
``sun``               sun→planet      driver (the sun); every sun-planet mesh in turn
``planet_sun_side``   sun→planet      driven (planet ``planet``); its mesh only
``planet_ring_side``  planet→ring     driver (planet ``planet``); its mesh only
``ring``              planet→ring     driven (the ring); every ring-planet mesh in turn
====================  ==============  ===============================================
"""

from __future__ import annotations

import functools
import json
import math
import warnings
from dataclasses import dataclass

from ..errors import CrackError, GeometryError, InputError
from ..geometry import Crack, Gear, GearPair, Material, PlanetarySet
from .schema import Issue

__all__ = [
    "CRACK_SITES",
    "CrackSite",
    "carrier_speed",
    "check",
    "crack",
    "gear",
    "planetary_set",
    "spur_pair",
]

MESHES = ("sun_planet", "planet_ring")


@dataclass(frozen=True)
class CrackSite:
    """Where a crack case lies: the mesh type, the cracked gear's role in that pair
    (driver or driven) and the member that carries it."""

    mesh: str
    role: str
    member: str


CRACK_SITES = {
    "sun": CrackSite("sun_planet", "driver", "sun"),
    "planet_sun_side": CrackSite("sun_planet", "driven", "planet"),
    "planet_ring_side": CrackSite("planet_ring", "driver", "planet"),
    "ring": CrackSite("planet_ring", "driven", "ring"),
}


def material(doc: dict) -> Material:
    return Material(doc["youngs_modulus"], doc["poisson_ratio"], doc["density"])


def gear(values: dict, member: str) -> Gear:
    gs = values["gear_set"]
    g = gs[member]
    extra = {"rim_outer_radius": g["rim_outer_radius"]} if member == "ring" else {}
    return Gear(
        teeth=g["teeth"],
        module=gs["module"],
        pressure_angle_deg=gs["pressure_angle_deg"],
        face_width=gs["face_width"],
        internal=member == "ring",
        addendum_coef=g["addendum_coef"],
        dedendum_coef=g["dedendum_coef"],
        cutter_tip_radius_coef=gs["cutter_tip_radius_coef"],
        profile_shift_coef=g["profile_shift_coef"],
        material=material(values["material"]),
        tip_round_radius=gs["tip_round_radius"],
        **extra,
    )


def _memo_key(values: dict, *sections: str) -> str:
    return json.dumps({s: values[s] for s in sections}, sort_keys=True)


def planetary_set(values: dict) -> PlanetarySet:
    """The planetary set (built once per process for equal inputs: assembly checks
    take a fraction of a second)."""
    return _planetary_set(_memo_key(values, "gear_set", "material"))


@functools.lru_cache(maxsize=16)
def _planetary_set(key: str) -> PlanetarySet:
    values = json.loads(key)
    gs = values["gear_set"]
    return PlanetarySet(
        gear(values, "sun"),
        gear(values, "planet"),
        gear(values, "ring"),
        n_planets=gs["n_planets"],
        planet_angles_deg=gs["planet_angles_deg"] or None,
    )


def spur_pair(values: dict, center_distance_offset: float = 0.0) -> GearPair:
    """The spur pair at its zero-backlash centre distance plus an offset (m)."""
    return _spur_pair(_memo_key(values, "spur_pair", "gear_set"), center_distance_offset)


@functools.lru_cache(maxsize=64)
def _spur_pair(key: str, center_distance_offset: float) -> GearPair:
    values = json.loads(key)
    sp = values["spur_pair"]
    gs = values["gear_set"]

    def g(teeth):
        return Gear(
            teeth=teeth,
            module=sp["module"],
            pressure_angle_deg=gs["pressure_angle_deg"],
            face_width=sp["face_width"],
            cutter_tip_radius_coef=gs["cutter_tip_radius_coef"],
            material=material(sp["material"]),
            tip_round_radius=gs["tip_round_radius"],
        )

    base = (
        GearPair(g(sp["driver_teeth"]), g(sp["driven_teeth"]))
        if (center_distance_offset == 0.0)
        else _spur_pair(key, 0.0)
    )
    if center_distance_offset == 0.0:
        return base
    return GearPair(base.driver, base.driven, base.center_distance + center_distance_offset)


def crack(values: dict, case: str) -> Crack:
    """The crack of a case, its length and angle defaulting to cracks.length/angle_deg;
    ``tooth`` as configured (meshing order, see the schema)."""
    c = values["cracks"]
    own = c[case]
    length = c["length"] if own["length"] is None else own["length"]
    angle = c["angle_deg"] if own["angle_deg"] is None else own["angle_deg"]
    return Crack(length=length, angle_deg=angle, tooth=own["tooth"])


def carrier_speed(values: dict) -> float:
    """The configured carrier speed, or the steady state of the torque balance
    T_in · (ω_s/ω_c) = c · ω_c² (thesis: 100 N·m · 5.714 = 0.75 · 27.6²)."""
    op = values["operating"]
    if op["carrier_speed"] is not None:
        return op["carrier_speed"]
    ratio = planetary_set(values).speed_ratio("sun", "carrier")
    return math.sqrt(op["input_torque"] * ratio / op["load_coefficient"])


def _try(issues: list[Issue], key: str, fn):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return fn()
    except GeometryError as e:
        issues.append(Issue(key, f": impossible geometry: {e}"))
    except InputError as e:
        issues.append(Issue(key, f": {e}"))
    return None


def _crack_fits(pair: GearPair, role: str, c: Crack, method: str) -> None:
    """Raises CrackError when the crack does not fit the tooth of the stiffness model
    that will carry it (the analytic tooth, or the FE mesh's crack seam)."""
    probe = Crack(c.length, c.angle_deg, 0)
    gear = pair.driver if role == "driver" else pair.driven
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if method == "fe":
            from ..fe import GearMesh

            GearMesh(gear, level=1, detail=[0], crack=probe)
        else:
            from ..stiffness import mesh_stiffness

            mesh_stiffness(
                pair, positions=1, cycles=1, method="analytic", **{f"{role}_crack": probe}
            )


def check(values: dict) -> list[Issue]:
    """Model checks of a schema-valid study: cross-key ranges and buildable geometry.
    Returns the issues (empty when the study can run)."""
    issues: list[Issue] = []
    gs = values["gear_set"]
    n = gs["n_planets"]
    if gs["planet_angles_deg"] and len(gs["planet_angles_deg"]) != n:
        issues.append(
            Issue(
                "gear_set.planet_angles_deg",
                f": holds {len(gs['planet_angles_deg'])} angles, n_planets = {n} needed",
            )
        )
        return issues
    gears = {
        m: _try(issues, f"gear_set.{m}", lambda m=m: gear(values, m))
        for m in ("sun", "planet", "ring")
    }
    if issues:
        return issues
    ps = _try(issues, "gear_set", lambda: planetary_set(values))
    if ps is None:
        return issues
    teeth = {m: g.teeth for m, g in gears.items()}
    c = values["cracks"]
    pairs = {"sun_planet": ps.sun_planet, "planet_ring": ps.planet_ring}
    for case, site in CRACK_SITES.items():
        own = c[case]
        if own["tooth"] >= teeth[site.member]:
            issues.append(
                Issue(
                    f"cracks.{case}.tooth",
                    f" = {own['tooth']}: must be < {teeth[site.member]} "
                    f"(the {site.member} has {teeth[site.member]} teeth)",
                )
            )
        if "planet" in own and own["planet"] > n:
            issues.append(
                Issue(f"cracks.{case}.planet", f" = {own['planet']}: must be <= n_planets = {n}")
            )
        if case in c["cases"]:
            key = f"cracks.{case}.length" if own["length"] is not None else "cracks.length"
            cr = crack(values, case)
            try:
                _crack_fits(pairs[site.mesh], site.role, cr, values["stiffness"]["method"])
            except CrackError as e:
                if all(i.key != key for i in issues):  # one message per key
                    issues.append(
                        Issue(
                            key, f" = {cr.length!r}: the crack does not fit the {site.member}: {e}"
                        )
                    )
    op = values["operating"]
    if op["carrier_speed"] is None:
        ratio = ps.speed_ratio("sun", "carrier")
        if not ratio > 0:
            issues.append(Issue("operating.carrier_speed", ": must be given for this set"))
    sp = values["spur_pair"]
    if sp["enabled"]:
        for i, dd in enumerate(sp["center_distance_offsets"]):
            key = "spur_pair" if dd == 0 else f"spur_pair.center_distance_offsets[{i}]"
            _try(issues, key, lambda dd=dd: spur_pair(values, dd))
    issues += _check_signal_band(values, ps)
    issues += _check_dynamics(values, ps)
    return issues


def _band_issues(prefix: str, d: dict, mesh: float, shaft_hz: float, rate: float) -> list[Issue]:
    """The demodulation band about harmonic h of the mesh order must stay above order
    0, below the angle resampling's Nyquist order and below the sampling rate's."""
    centre = d["mesh_harmonic"] * mesh
    top = centre + d["bandwidth_orders"] / 2
    if centre - d["bandwidth_orders"] / 2 <= 0:
        return [
            Issue(
                f"{prefix}.bandwidth_orders",
                f" = {d['bandwidth_orders']!r}: the band about order {centre:g} must stay "
                "above order 0",
            )
        ]
    if top >= d["samples_per_rev"] / 2:
        return [
            Issue(
                f"{prefix}.samples_per_rev",
                f" = {d['samples_per_rev']}: too few for the band up to order {top:g} "
                f"(needs more than {2 * top:g})",
            )
        ]
    if rate <= 2 * top * shaft_hz:
        return [
            Issue(
                "sensors.sample_rate" if prefix == "diagnostics" else f"{prefix}.sample_rate",
                f" = {rate!r}: must exceed {2 * top * shaft_hz:.1f} Hz, twice the highest "
                f"analysed frequency (order {top:g} at {shaft_hz:.3f} Hz)",
            )
        ]
    return []


def _check_dynamics(values: dict, ps: PlanetarySet) -> list[Issue]:
    """Cross-key checks of the time-domain stages: records long enough for the
    averages, a record rate no lower than the sampling rate, sensors on the ring."""
    issues = []
    dyn, diag, sensors = values["dynamics"], values["diagnostics"], values["sensors"]
    if diag["average_revolutions"] > dyn["revolutions"]:
        issues.append(
            Issue(
                "diagnostics.average_revolutions",
                f" = {diag['average_revolutions']}: more than the "
                f"dynamics.revolutions = {dyn['revolutions']} recorded",
            )
        )
    rate = 1.0 / (dyn["output_every"] * dyn["time_step"])
    if rate < sensors["sample_rate"] * (1 - 1e-9):
        issues.append(
            Issue(
                "dynamics.output_every",
                f" = {dyn['output_every']}: records at {rate:g} Hz, below "
                f"sensors.sample_rate = {sensors['sample_rate']:g} Hz",
            )
        )
    zr = ps.ring.teeth
    for i, tooth in enumerate(sensors["ring_transducer_teeth"]):
        if tooth >= zr:
            issues.append(
                Issue(
                    f"sensors.ring_transducer_teeth[{i}]",
                    f" = {tooth!r}: must be < {zr} (the ring has {zr} teeth)",
                )
            )
    if values["supports"]["first_pin_tooth"] >= zr:
        issues.append(
            Issue(
                "supports.first_pin_tooth",
                f" = {values['supports']['first_pin_tooth']!r}: must be < {zr} (ring teeth)",
            )
        )
    sp = values["spur_pair"]
    if sp["enabled"]:
        sd, sg = sp["dynamics"], sp["diagnostics"]
        if sg["average_revolutions"] > sd["revolutions"]:
            issues.append(
                Issue(
                    "spur_pair.diagnostics.average_revolutions",
                    f" = {sg['average_revolutions']}: more than the "
                    f"spur_pair.dynamics.revolutions = {sd['revolutions']} recorded",
                )
            )
        if 1.0 / sd["time_step"] < sg["sample_rate"] * (1 - 1e-9):
            issues.append(
                Issue(
                    "spur_pair.dynamics.time_step",
                    f" = {sd['time_step']!r}: records at {1.0 / sd['time_step']:g} Hz, below "
                    f"spur_pair.diagnostics.sample_rate = {sg['sample_rate']:g} Hz",
                )
            )
        if sd["crack_tooth"] >= sp["driver_teeth"]:
            issues.append(
                Issue(
                    "spur_pair.dynamics.crack_tooth",
                    f" = {sd['crack_tooth']}: must be < {sp['driver_teeth']} (pinion teeth)",
                )
            )
        # Upper bound of the pinion speed: Tin = c w^2 without the small damping torque.
        w = math.sqrt(sp["input_torque"] / sd["load_coefficient"])
        issues += _band_issues(
            "spur_pair.diagnostics",
            sg,
            float(sp["driver_teeth"]),
            w / (2 * math.pi),
            sg["sample_rate"],
        )
    return issues


def _check_signal_band(values: dict, ps: PlanetarySet) -> list[Issue]:
    """The demodulation band must fit the angle resampling and the sampling rate."""
    fc = carrier_speed(values) / (2 * math.pi)
    return _band_issues(
        "diagnostics", values["diagnostics"], ps.orders().mesh, fc, values["sensors"]["sample_rate"]
    )

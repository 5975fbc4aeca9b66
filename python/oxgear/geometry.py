"""Gear geometry and kinematics: materials, gears, pairs, planetary sets, cracks.

All lengths are in metres and angles in radians, except parameters whose names end in
``_deg``. The exact profiles are computed by the Rust engine (``gear-fe``); this module
validates input at the boundary, adds plotting, pickling and readable summaries.

Frames
------
A gear's own frame has its centre at the origin and the centre line of tooth 0 along
+y. A pair's frame has the driver at the origin and the pitch point on +y; the driver
turns counter-clockwise and at driver position 0 the driving flank of driver tooth 0
passes through the pitch point (see :meth:`GearPair.placement`).
"""

from __future__ import annotations

import math
import sys
from dataclasses import asdict, dataclass, field, fields

import numpy as np

from . import _oxgear
from . import _validate as v
from .errors import AssemblyError, InputError

__all__ = [
    "STEEL",
    "CharacteristicOrders",
    "Crack",
    "Gear",
    "GearPair",
    "Material",
    "MeshPhases",
    "PlanetarySet",
    "TipRelief",
]


@dataclass(frozen=True)
class Material:
    """Linear elastic, isotropic material.

    Parameters
    ----------
    youngs_modulus : float
        Young's modulus E (Pa). Default 206 GPa, the value of the thesis's ANSYS
        scripts (``mp,ex,1,2.06e5`` N/mm²).
    poisson_ratio : float
        Poisson's ratio, in [0, 0.5).
    density : float
        Density (kg/m³).
    """

    youngs_modulus: float = 206e9
    poisson_ratio: float = 0.3
    density: float = 7850.0

    def __post_init__(self):
        object.__setattr__(
            self, "youngs_modulus", v.positive("youngs_modulus", self.youngs_modulus)
        )
        object.__setattr__(
            self,
            "poisson_ratio",
            v.real("poisson_ratio", self.poisson_ratio, lo=0.0, hi=0.5, hi_open=True),
        )
        object.__setattr__(self, "density", v.positive("density", self.density))

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) (Pa)."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))


STEEL = Material()


@dataclass(frozen=True)
class TipRelief:
    """Linear tip relief: ``amount`` (m, normal to the flank at the tip) growing
    linearly over the last ``length`` (m of roll length along the line of action)."""

    amount: float
    length: float

    def __post_init__(self):
        object.__setattr__(self, "amount", v.positive("tip_relief.amount", self.amount))
        object.__setattr__(self, "length", v.positive("tip_relief.length", self.length))


#: Valid module range (m) of :class:`Gear` (see the comment where it is checked).
MODULE_RANGE = (1e-5, 1.0)


def _rebuild(cls, kwargs):
    return cls(**kwargs)


class Gear:
    """An exact spur gear, external or internal (ring).

    The flank is the involute from the form circle to the tip; the root fillet is the
    trochoid cut by the tip round of a rack cutter (external gears) or a circular arc
    tangent to flank and root circle (internal gears, as in the thesis's APDL scripts);
    the tip can be rounded and linearly relieved.

    Parameters
    ----------
    teeth : int
        Number of teeth z.
    module : float
        Module m (m).
    pressure_angle_deg : float
        Generating pressure angle (degrees).
    face_width : float
        Face width b (m); also the plane-stress thickness of the FE models.
    internal : bool
        True for an internal (ring) gear.
    addendum_coef, dedendum_coef : float
        Addendum and dedendum over the module (the thesis ring uses 0.849, see
        :mod:`oxgear.thesis`).
    cutter_tip_radius_coef : float
        Cutter tip radius over the module: the rack tip round (external) or the root
        fillet arc (internal). The default 0.38 equals c/(1 - sin 20°) for a clearance
        c = 0.25 (thesis Appendix A).
    profile_shift_coef : float
        Profile shift x; positive thickens the tooth on the reference circle,
        s = πm/2 + 2xm·tan α, for external and internal gears alike.
    hub_radius : float, optional
        Bore radius of an external gear (m); default 0.4 × pitch radius (thesis).
    rim_outer_radius : float, optional
        Outer rim radius of an internal gear (m); default 1.2 × root radius (thesis).
    material : Material, optional
        Default :data:`STEEL`.
    tip_round_radius : float
        Radius of the tip round-off (m); the thesis's FE models use 0.1 mm.
    tip_relief : TipRelief or (amount, length), optional
        Linear tip relief.
    """

    def __init__(
        self,
        teeth: int,
        module: float,
        pressure_angle_deg: float = 20.0,
        face_width: float = 17e-3,
        internal: bool = False,
        addendum_coef: float = 1.0,
        dedendum_coef: float = 1.25,
        cutter_tip_radius_coef: float = 0.38,
        profile_shift_coef: float = 0.0,
        hub_radius: float | None = None,
        rim_outer_radius: float | None = None,
        material: Material | None = None,
        tip_round_radius: float = 0.0,
        tip_relief: TipRelief | tuple[float, float] | None = None,
    ):
        teeth = v.integer("teeth", teeth, lo=1, hi=100_000)
        # Module range: 10 µm (below any micro-gear) to 1 m (ten times the largest
        # industrial gear modules); beyond it the radii overflow or lose all precision.
        module = v.real("module", module, lo=MODULE_RANGE[0], hi=MODULE_RANGE[1])
        if not isinstance(internal, (bool, np.bool_)):
            raise InputError(f"internal = {internal!r}: must be True or False")
        material = STEEL if material is None else material
        if not isinstance(material, Material):
            raise InputError(f"material = {material!r}: must be an oxgear.Material")
        if tip_relief is not None and not isinstance(tip_relief, TipRelief):
            try:
                tip_relief = TipRelief(*tip_relief)
            except TypeError:
                raise InputError(
                    f"tip_relief = {tip_relief!r}: must be TipRelief(amount, length)"
                ) from None
        self._kwargs = dict(
            teeth=teeth,
            module=module,
            pressure_angle_deg=v.real("pressure_angle_deg", pressure_angle_deg),
            face_width=v.positive("face_width", face_width),
            internal=bool(internal),
            addendum_coef=v.real("addendum_coef", addendum_coef),
            dedendum_coef=v.real("dedendum_coef", dedendum_coef),
            cutter_tip_radius_coef=v.real("cutter_tip_radius_coef", cutter_tip_radius_coef),
            profile_shift_coef=v.real("profile_shift_coef", profile_shift_coef),
            hub_radius=v.optional_positive("hub_radius", hub_radius),
            rim_outer_radius=v.optional_positive("rim_outer_radius", rim_outer_radius),
            material=material,
            tip_round_radius=v.real("tip_round_radius", tip_round_radius, lo=0.0),
            tip_relief=tip_relief,
        )
        k = self._kwargs
        self._core = _oxgear.Gear(
            k["teeth"],
            k["module"],
            k["pressure_angle_deg"],
            k["face_width"],
            k["internal"],
            k["addendum_coef"],
            k["dedendum_coef"],
            k["cutter_tip_radius_coef"],
            k["profile_shift_coef"],
            k["hub_radius"],
            k["rim_outer_radius"],
            k["tip_round_radius"],
            None if tip_relief is None else (tip_relief.amount, tip_relief.length),
        )

    # -- parameters -------------------------------------------------------------------
    teeth = property(lambda self: self._kwargs["teeth"], doc="Number of teeth.")
    module = property(lambda self: self._kwargs["module"], doc="Module (m).")
    pressure_angle_deg = property(lambda self: self._kwargs["pressure_angle_deg"])
    face_width = property(lambda self: self._kwargs["face_width"], doc="Face width (m).")
    internal = property(lambda self: self._kwargs["internal"], doc="True for a ring gear.")
    material = property(lambda self: self._kwargs["material"])
    addendum_coef = property(lambda self: self._kwargs["addendum_coef"])
    dedendum_coef = property(lambda self: self._kwargs["dedendum_coef"])
    profile_shift_coef = property(lambda self: self._kwargs["profile_shift_coef"])

    @property
    def pressure_angle(self) -> float:
        """Generating pressure angle (rad)."""
        return math.radians(self.pressure_angle_deg)

    # -- derived geometry ---------------------------------------------------------------
    @property
    def pitch_radius(self) -> float:
        """Reference (pitch) radius m·z/2 (m)."""
        return self._core.pitch_radius

    @property
    def base_radius(self) -> float:
        """Base radius (m)."""
        return self._core.base_radius

    @property
    def tip_radius(self) -> float:
        """Tip radius (m); for an internal gear the inner radius of the teeth."""
        return self._core.tip_radius

    @property
    def root_radius(self) -> float:
        """Root radius (m); for an internal gear the outer radius of the spaces."""
        return self._core.root_radius

    @property
    def form_radius(self) -> float:
        """Radius where the involute meets the fillet (m)."""
        return self._core.form_radius

    @property
    def hub_radius(self) -> float | None:
        """Bore radius of an external gear (m); None for internal gears."""
        return None if self.internal else self._core.body_radius

    @property
    def rim_outer_radius(self) -> float | None:
        """Outer rim radius of an internal gear (m); None for external gears."""
        return self._core.body_radius if self.internal else None

    @property
    def base_pitch(self) -> float:
        """Base pitch π·m·cos α (m)."""
        return self._core.base_pitch

    @property
    def reference_thickness(self) -> float:
        """Circular tooth thickness on the reference circle (m)."""
        return self._core.reference_thickness

    def tooth_thickness_at(self, radius: float) -> float:
        """Circular tooth thickness (arc, m) of the involute at ``radius``."""
        # The involute exists from the base circle outwards and the tooth ends at the
        # tip (external) or the root (internal) circle: outside there is no thickness.
        lo = max(self.base_radius, self.tip_radius if self.internal else 0.0)
        hi = self.root_radius if self.internal else self.tip_radius
        r = v.real("radius", radius)
        if not lo <= r <= hi:
            raise InputError(
                f"radius = {r:.6g} m: must lie on the involute flank, in "
                f"[{lo:.6g}, {hi:.6g}] m (base or tip circle to "
                f"{'root' if self.internal else 'tip'} circle)"
            )
        return self._core.tooth_thickness_at(r)

    def outline(self, spacing: float | None = None) -> np.ndarray:
        """Closed outline of all teeth, counter-clockwise, shape (n, 2), in metres.

        ``spacing`` is the target point spacing (default module / 20). The hub bore or
        the rim's outer circle is not part of it (:attr:`hub_radius`,
        :attr:`rim_outer_radius`).
        """
        spacing = self.module / 20.0 if spacing is None else v.positive("spacing", spacing)
        if self.teeth * 2.0 * math.pi * self.tip_radius / spacing > 5e6:
            raise InputError(f"spacing = {spacing}: would give more than 5e6 outline points")
        return self._core.outline(spacing)

    def half_profile(self, points_per_segment: int = 50) -> list[tuple[str, np.ndarray]]:
        """The right half of tooth 0 as (segment kind, points) from the middle of the
        root space to the tip: root_arc, fillet, involute, [tip_round], tip_arc."""
        n = v.integer("points_per_segment", points_per_segment, lo=2, hi=100_000)
        return self._core.half_profile(n)

    def fillet_tangent_point(self, angle_deg: float = 30.0) -> np.ndarray:
        """Point (gear frame) on the right-flank fillet of tooth 0 where a tangent
        inclined at ``angle_deg`` to the tooth centre line touches it: the 30° tangent
        critical section (thesis §3.5), where cracks start."""
        return np.array(self._core.fillet_tangent_point(v.real("angle_deg", angle_deg)))

    def material_depth(self, points) -> np.ndarray:
        """Signed depth (m) of gear-frame points inside the tooth material."""
        pts = v.finite_array("points", points, ndim=2)
        return self._core.material_depth(np.ascontiguousarray(pts))

    def summary(self) -> dict:
        """Parameters and derived radii as a plain dict (SI units)."""
        d = {k: val for k, val in self._kwargs.items() if k not in ("material", "tip_relief")}
        d["material"] = asdict(self.material)
        d["tip_relief"] = (
            None if self._kwargs["tip_relief"] is None else asdict(self._kwargs["tip_relief"])
        )
        for k in (
            "pitch_radius",
            "base_radius",
            "tip_radius",
            "root_radius",
            "form_radius",
            "hub_radius",
            "rim_outer_radius",
            "base_pitch",
            "reference_thickness",
        ):
            d[k] = getattr(self, k)
        return d

    def plot(self, ax=None, **kwargs):
        """Draw the gear (outline, pitch/base circles, bore or rim); returns the Axes."""
        from .plotting import plot_gear

        return plot_gear(self, ax=ax, **kwargs)

    def __reduce__(self):
        return (_rebuild, (Gear, self._kwargs))

    def __eq__(self, other):
        return isinstance(other, Gear) and self._kwargs == other._kwargs

    def __hash__(self):
        return hash(tuple(sorted((k, repr(x)) for k, x in self._kwargs.items())))

    def __repr__(self):
        kind = "internal" if self.internal else "external"
        return (
            f"Gear(teeth={self.teeth}, module={self.module}, {kind}, "
            f"pressure_angle_deg={self.pressure_angle_deg}, face_width={self.face_width})"
        )


class GearPair:
    """A meshing spur pair: external, or internal when one gear is a ring.

    Parameters
    ----------
    driver, driven : Gear
        The driving gear (torque input) and the driven gear.
    center_distance : float, optional
        Operating centre distance (m). Default: the zero-backlash centre distance
        (the standard one without profile shift). A larger distance on an external pair
        opens backlash and lowers the contact ratio (thesis Chapter 4).

    Raises
    ------
    GeometryError
        For base pitches that differ, overlapping teeth, involute or tip interference,
        insufficient radial clearance, or a contact ratio below one.
    """

    def __init__(self, driver: Gear, driven: Gear, center_distance: float | None = None):
        for name, g in (("driver", driver), ("driven", driven)):
            if not isinstance(g, Gear):
                raise InputError(f"{name} = {g!r}: must be an oxgear.Gear")
        cd = v.optional_positive("center_distance", center_distance)
        self._init(driver, driven, _oxgear.GearPair(driver._core, driven._core, cd), cd)

    def _init(self, driver, driven, core, center_distance):
        self.driver = driver
        self.driven = driven
        self._core = core
        self._center_distance_arg = center_distance

    @classmethod
    def _from_core(cls, driver: Gear, driven: Gear, core) -> GearPair:
        obj = cls.__new__(cls)
        obj._init(driver, driven, core, core.center_distance)
        return obj

    @property
    def internal(self) -> bool:
        """True when one gear is internal."""
        return self._core.internal

    @property
    def center_distance(self) -> float:
        """Operating centre distance (m)."""
        return self._core.center_distance

    @property
    def standard_center_distance(self) -> float:
        """(r1 + r2), or |r2 - r1| for internal pairs (m)."""
        return self._core.standard_center_distance

    @property
    def zero_backlash_center_distance(self) -> float:
        """Centre distance at which the circumferential backlash is zero (m)."""
        return self._core.zero_backlash_center_distance

    @property
    def operating_pressure_angle(self) -> float:
        """Operating pressure angle α' (rad)."""
        return self._core.operating_pressure_angle

    @property
    def operating_pressure_angle_deg(self) -> float:
        """Operating pressure angle α' (degrees)."""
        return math.degrees(self._core.operating_pressure_angle)

    @property
    def operating_pitch_radii(self) -> tuple[float, float]:
        """Operating pitch radii (driver, driven) (m)."""
        return self._core.operating_pitch_radius

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio: path of contact / base pitch (π m cos α)."""
        return self._core.contact_ratio

    @property
    def contact_ratio_thesis_code(self) -> float:
        """The contact ratio as the thesis's MATLAB code computes it: path of contact
        over π·m·cos α' (the operating pressure angle in the base pitch). Not a
        standard quantity: it reproduces the thesis's 1.43 at Δd = 1.07 mm."""
        return self._core.contact_ratio_thesis_code

    @property
    def backlash(self) -> float:
        """Circumferential backlash on the driver's operating pitch circle (m)."""
        return self._core.backlash

    def backlash_at(self, center_distance: float) -> float:
        """Circumferential backlash (m) if the pair ran at ``center_distance``."""
        rb1, rb2 = self.driver.base_radius, self.driven.base_radius
        base_sum = abs(rb1 - rb2) if self.internal else rb1 + rb2
        # Below the sum (difference) of the base radii there is no operating pressure
        # angle; at twice the standard distance the operating pitch circles lie far
        # outside the teeth, which no longer mesh.
        hi = max(2.0 * self.standard_center_distance, 1.5 * self.center_distance)
        a = v.real("center_distance", center_distance)
        if not base_sum <= a <= hi:
            raise InputError(
                f"center_distance = {a:.6g} m: must be in [{base_sum:.6g}, {hi:.6g}] m "
                "(from the base-radius sum, where the operating pressure angle is zero, to "
                "twice the standard centre distance)"
            )
        return self._core.backlash_at(a)

    @property
    def path_of_contact(self) -> tuple[float, float]:
        """Start (tip of the driven gear) and end (tip of the driver) of the path of
        contact, as signed distances (m) from the pitch point along the line of action
        in the direction the contact travels."""
        return self._core.path_of_contact

    @property
    def mesh_cycle(self) -> float:
        """Driver rotation per mesh cycle, 2π/z1 (rad)."""
        return self._core.mesh_cycle

    @property
    def ratio(self) -> float:
        """Speed ratio |ω_driven / ω_driver| = z1 / z2."""
        return self.driver.teeth / self.driven.teeth

    @property
    def contact_roll_limits(self) -> tuple[float, float]:
        """Driver rotation (rad, from the pitch-point position) at which tooth 0 enters
        and leaves contact on the theoretical path."""
        return self._core.contact_roll_limits

    @property
    def single_contact_zone(self) -> tuple[float, float] | None:
        """Driver rotation interval (rad) of single-tooth contact nearest the pitch
        point; None when the contact ratio is 2 or more."""
        return self._core.single_contact_zone

    def pairs_in_contact(self, angle: float) -> int:
        """Tooth pairs on the theoretical path at driver rotation ``angle`` (rad)."""
        return self._core.pairs_in_contact(v.real("angle", angle))

    def placement(self, angle: float = 0.0) -> tuple[tuple[float, float, float], ...]:
        """((x, y, orientation) of the driver, (x, y, orientation) of the driven gear)
        in the pair frame at driver rotation ``angle`` (rad). Orientation is the
        counter-clockwise rotation applied to the gear's own frame."""
        return self._core.placement(v.real("angle", angle))

    def summary(self) -> dict:
        """Kinematic quantities as a plain dict (SI units, angles in degrees where the
        key ends in _deg)."""
        sz = self.single_contact_zone
        return {
            "driver_teeth": self.driver.teeth,
            "driven_teeth": self.driven.teeth,
            "internal": self.internal,
            "center_distance": self.center_distance,
            "standard_center_distance": self.standard_center_distance,
            "operating_pressure_angle_deg": self.operating_pressure_angle_deg,
            "contact_ratio": self.contact_ratio,
            "contact_ratio_thesis_code": self.contact_ratio_thesis_code,
            "backlash": self.backlash,
            "path_of_contact": self.path_of_contact,
            "mesh_cycle_deg": math.degrees(self.mesh_cycle),
            "single_contact_zone_deg": None if sz is None else tuple(map(math.degrees, sz)),
        }

    def plot(self, ax=None, angle: float = 0.0, **kwargs):
        """Draw the pair in mesh at driver rotation ``angle``; returns the Axes."""
        from .plotting import plot_pair

        return plot_pair(self, ax=ax, angle=angle, **kwargs)

    def __reduce__(self):
        return (GearPair, (self.driver, self.driven, self._center_distance_arg))

    def __repr__(self):
        kind = "internal" if self.internal else "external"
        return (
            f"GearPair({self.driver.teeth}/{self.driven.teeth} {kind}, "
            f"center_distance={self.center_distance:.6g}, contact_ratio={self.contact_ratio:.4f})"
        )


@dataclass(frozen=True)
class MeshPhases:
    """Mesh phases of a planetary set, in mesh cycles in [0, 1) (thesis eqs. 3.1, 3.15;
    Parker & Lin 2004). Mesh n's tooth-pair passage through its pitch point lags that
    of mesh 1 by ``sun[n]`` (sun-planet) or ``ring[n]`` (ring-planet) mesh cycles;
    ring-planet mesh 1 lags sun-planet mesh 1 by ``ring_sun``. Hence
    k_sp,n(t) = k_sp,1(t - γ_sn T_m) and k_rp,n(t) = k_rp(t - (γ_rn + γ_rs) T_m)."""

    sun: np.ndarray
    ring: np.ndarray
    ring_sun: float


@dataclass(frozen=True)
class CharacteristicOrders:
    """Characteristic orders per carrier revolution (ring held), or the same in Hz.

    ``unit`` is "order" or "Hz". Absolute speeds are magnitudes (the planet turns
    against the carrier); "relative" is relative to the carrier. Fault orders are the
    impact rates of a local tooth fault seen by a fixed sensor (thesis eqs. 7.1-7.6).
    """

    carrier: float
    mesh: float
    sun_absolute: float
    planet_absolute: float
    sun_relative: float
    planet_relative: float
    planet_pass: float
    sun_fault: float
    planet_fault: float
    planet_fault_both_flanks: float
    ring_fault: float
    unit: str = field(default="order")

    def as_dict(self) -> dict[str, float]:
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "unit"}

    def scaled(self, factor: float, unit: str) -> CharacteristicOrders:
        return CharacteristicOrders(**{k: x * factor for k, x in self.as_dict().items()}, unit=unit)


class PlanetarySet:
    """A single-stage spur planetary set: sun, N identical planets, ring.

    Parameters
    ----------
    sun, planet, ring : Gear
        External sun and planet, internal ring, same base pitch.
    n_planets : int
        Number of planets N.
    planet_angles_deg : sequence of float, optional
        Planet angles (degrees, counter-clockwise, planet 1 first). Default: equally
        spaced, which needs (Zs + Zr)/N to be an integer. Given angles must be
        multiples of 360°/(Zs + Zr) from planet 1.

    Raises
    ------
    AssemblyError
        Equal spacing impossible, an angle that cannot be assembled, planets that
        collide, or sun-planet and ring-planet centre distances that differ.
    """

    def __init__(
        self, sun: Gear, planet: Gear, ring: Gear, n_planets: int = 3, planet_angles_deg=None
    ):
        for name, g in (("sun", sun), ("planet", planet), ("ring", ring)):
            if not isinstance(g, Gear):
                raise InputError(f"{name} = {g!r}: must be an oxgear.Gear")
        n = v.integer("n_planets", n_planets, lo=1, hi=64)
        angles = None
        if planet_angles_deg is not None:
            angles = [
                float(a) for a in v.finite_array("planet_angles_deg", planet_angles_deg, ndim=1)
            ]
        self.sun, self.planet, self.ring = sun, planet, ring
        self._angles_arg = planet_angles_deg if angles is None else tuple(angles)
        try:
            self._core = _oxgear.PlanetarySet(sun._core, planet._core, ring._core, n, angles)
        except AssemblyError as e:
            if angles is None:
                raise
            # The angles the caller gave are what cannot be assembled: say so.
            raise AssemblyError(
                f"planet_angles_deg = {v.describe([float(f'{a:.6g}') for a in angles])}: {e}"
            ) from None
        self.sun_planet = GearPair._from_core(sun, planet, self._core.sun_planet)
        self.planet_ring = GearPair._from_core(planet, ring, self._core.planet_ring)

    @property
    def n_planets(self) -> int:
        return len(self._core.planet_angles)

    @property
    def planet_angles_deg(self) -> np.ndarray:
        """Planet angles (degrees, counter-clockwise, planet 1 first)."""
        return np.degrees(np.asarray(self._core.planet_angles))

    @property
    def carrier_radius(self) -> float:
        """Radius of the circle through the planet centres (m)."""
        return self._core.carrier_radius

    def mesh_phases(self) -> MeshPhases:
        """Mesh phases γ_sn, γ_rn and γ_rs (see :class:`MeshPhases`)."""
        s, r, rs = self._core.mesh_phases()
        return MeshPhases(np.asarray(s), np.asarray(r), float(rs))

    def speed_ratio(self, input: str = "sun", output: str = "carrier") -> float:
        """ω_input / ω_output with the third central member held (Willis)."""
        members = ("sun", "ring", "carrier")
        return self._core.speed_ratio(
            v.choice("input", input, members), v.choice("output", output, members)
        )

    def orders(self) -> CharacteristicOrders:
        """Characteristic orders per carrier revolution with the ring held."""
        return CharacteristicOrders(**self._core.orders())

    def frequencies(self, carrier_speed: float) -> CharacteristicOrders:
        """The characteristic orders in Hz for a carrier speed in rad/s."""
        w = v.positive("carrier_speed", carrier_speed)
        orders = self.orders()
        largest = max(orders.as_dict().values())
        # The fastest line is the largest order times the carrier frequency.
        v.real("carrier_speed", w, hi=0.1 * sys.float_info.max * 2.0 * math.pi / largest)
        return orders.scaled(w / (2.0 * math.pi), "Hz")

    def placement(self, sun_rotation: float = 0.0) -> dict:
        """Poses in the carrier frame (planet 1 on +y) when the sun has turned by
        ``sun_rotation`` (rad) relative to the carrier from the instant sun-planet mesh
        1 has a tooth pair at its pitch point: {"sun": orientation, "ring":
        orientation, "planets": [(x, y, orientation), ...]}."""
        return self._core.placement(v.real("sun_rotation", sun_rotation))

    def summary(self) -> dict:
        ph = self.mesh_phases()
        return {
            "teeth": {"sun": self.sun.teeth, "planet": self.planet.teeth, "ring": self.ring.teeth},
            "n_planets": self.n_planets,
            "planet_angles_deg": self.planet_angles_deg.tolist(),
            "carrier_radius": self.carrier_radius,
            "ratio_sun_to_carrier": self.speed_ratio("sun", "carrier"),
            "mesh_phases": {
                "sun": ph.sun.tolist(),
                "ring": ph.ring.tolist(),
                "ring_sun": ph.ring_sun,
            },
            "sun_planet": self.sun_planet.summary(),
            "planet_ring": self.planet_ring.summary(),
            "orders": self.orders().as_dict(),
        }

    def plot(self, ax=None, sun_rotation: float = 0.0, **kwargs):
        """Draw the assembled set; returns the Axes."""
        from .plotting import plot_planetary

        return plot_planetary(self, ax=ax, sun_rotation=sun_rotation, **kwargs)

    def __reduce__(self):
        return (PlanetarySet, (self.sun, self.planet, self.ring, self.n_planets, self._angles_arg))

    def __repr__(self):
        return (
            f"PlanetarySet({self.sun.teeth}/{self.planet.teeth}/{self.ring.teeth}, "
            f"n_planets={self.n_planets})"
        )


@dataclass(frozen=True)
class Crack:
    """A straight tooth-root crack through the whole face width.

    It starts at the 30° tangent point of the root fillet on the loaded flank ("German
    practice", thesis §3.5, Fig. 3.41) and runs into the tooth at ``angle_deg`` to the
    tooth centre line, for ``length`` metres.

    Parameters
    ----------
    length : float
        Crack length (m), > 0. Whether it fits the tooth is checked against the gear
        when the crack is used.
    angle_deg : float
        Angle between the crack and the tooth centre line (degrees), in (0, 90].
    tooth : int
        Index of the cracked tooth, counted in the order the teeth pass through the
        mesh: tooth 0 is in contact at the pitch point at position 0 and tooth n meshes
        n mesh cycles later (on either gear of the pair).
    """

    length: float = 5e-3
    angle_deg: float = 60.0
    tooth: int = 0

    def __post_init__(self):
        object.__setattr__(self, "length", v.positive("length", self.length))
        object.__setattr__(
            self, "angle_deg", v.real("angle_deg", self.angle_deg, lo=0.0, hi=90.0, lo_open=True)
        )
        object.__setattr__(self, "tooth", v.integer("tooth", self.tooth, lo=0))

"""Time-varying mesh stiffness of a spur pair: the shared :class:`MeshStiffness`
result and :func:`mesh_stiffness`, which dispatches to a method.

``method="analytic"`` is the potential-energy method (Rust ``gear_fe::analytic``):
each tooth is a non-uniform cantilever cut from the real profile (fillet and
involute) with bending, shear and axial compression, the gear body is the
fillet-foundation term of Sainsot et al. (2004), the contact the load-independent
Hertz term 4(1 − ν²)/(πEL) of Yang & Lin (1987); the tooth pairs on the theoretical
path act in parallel. This model is linear: its stiffness does not depend on the
torque, which only scales the transmission error and the contact forces. A straight
root crack reduces the bending and shear section over the cracked part (Chen & Shao
2011).

``method="fe"`` is the finite-element contact solution (Rust ``gear_fe::stiffness``):
both gears are whole 2-D plane-stress bodies (thickness = face width) meshed with
quadratic elements, the loaded teeth in detail; the driven hub (or the ring's rim or
pins) is held and the driver hub is a rigid disc whose rotation balances the torque.
Each body is factorised once and solved once for unit loads on every node of its
loaded flanks; every position is then a small frictionless contact problem on strips
along the exact tooth profiles, whose local (Hertzian) deformation comes from the
Flamant half-plane solution matched to the FE field a few elements below the surface.
Contact under load beyond the theoretical path (tip-corner contact) is included, so
the stiffness depends on the torque. Friction is not modelled.

Conventions (shared by every method): ``angle`` is the driver rotation from the
position where tooth pair 0 is at the pitch point; ``torsional`` is T/Δθ at the
driver hub (N·m/rad); ``linear = torsional / r_b,driver²`` (N/m along the line of
action); ``load_sharing`` has one column per tooth pair that comes into contact in
the window (``pair_index`` k, with driver tooth ``driver_tooth`` and driven tooth
``driven_tooth``) and each row sums to 1; ``transmission_error`` is the static
transmission error as driver rotation, T / torsional (rad, positive: the driver
lags a rigid conjugate pair).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np

from . import _oxgear
from . import _validate as v
from .errors import InputError
from .geometry import Crack, GearPair
from .results import Result

__all__ = [
    "ACCURACIES",
    "METHODS",
    "MeshStiffness",
    "fe_model",
    "kiekbusch_stiffness",
    "mesh_stiffness",
    "tooth_compliance",
]


_PLOT_QUANTITIES = ("torsional", "linear", "load_sharing", "transmission_error")


@dataclass(frozen=True, eq=False)
class MeshStiffness(Result):
    """Mesh stiffness over a range of driver positions (see the module docstring for
    the conventions). Arrays over (position,) or (position, pair); the optional ones
    are None when a method does not provide them.

    ``meta`` holds the pair summary, the face width, the model description and any
    warnings; ``cracks`` the cracks with where they lie on the tooth.

    ``contact_point`` is NaN for the (position, pair) cells where that tooth pair is
    not in contact (there is no point to give); every other array is finite.
    """

    #: A tooth pair out of contact has no contact point.
    NAN_FIELDS = frozenset({"contact_point"})
    SCHEMA = {
        "angle": (("position",), "rad", "driver rotation from the pitch-point position"),
        "torsional": (("position",), "N*m/rad", "torsional mesh stiffness at the driver hub"),
        "linear": (("position",), "N/m", "mesh stiffness along the line of action"),
        "pairs_in_contact": (("position",), "1", "tooth pairs in contact"),
        "load_sharing": (("position", "pair"), "1", "share of the load per tooth pair"),
        "transmission_error": (("position",), "rad", "static transmission error (driver)"),
        "pair_index": (("pair",), "1", "tooth pair k (0: at the pitch point at angle 0)"),
        "driver_tooth": (("pair",), "1", "driver tooth number of each pair"),
        "driven_tooth": (("pair",), "1", "driven tooth number of each pair"),
        "pair_stiffness": (("position", "pair"), "N/m", "stiffness of each tooth pair"),
        "contact_force": (("position", "pair"), "N", "normal contact force per tooth pair"),
        "contact_point": (
            ("position", "pair", "xy"),
            "m",
            "contact point, pair frame (NaN where the pair is not in contact)",
        ),
        "max_pressure": (("position", "pair"), "Pa", "largest contact pressure per pair"),
        "contact_width": (("position", "pair"), "m", "width of the loaded contact patch"),
        "corner_contact": (("position", "pair"), "1", "1 where a tip corner is in contact"),
    }
    angle: np.ndarray
    torsional: np.ndarray
    linear: np.ndarray
    pairs_in_contact: np.ndarray
    load_sharing: np.ndarray
    transmission_error: np.ndarray
    pair_index: np.ndarray
    driver_tooth: np.ndarray
    driven_tooth: np.ndarray
    pair_stiffness: np.ndarray | None = None
    contact_force: np.ndarray | None = None
    contact_point: np.ndarray | None = None
    max_pressure: np.ndarray | None = None
    contact_width: np.ndarray | None = None
    corner_contact: np.ndarray | None = None
    torque: float = 0.0
    method: str = ""
    cycles: float = 1.0
    cracks: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)

    @property
    def positions(self) -> int:
        return int(np.asarray(self.angle).size)

    def mean(self, quantity: str = "torsional") -> float:
        """Mean of ``torsional`` or ``linear`` over the (periodic) samples."""
        v.choice("quantity", quantity, ("torsional", "linear"))
        return float(np.mean(getattr(self, quantity)))

    def plot(self, ax=None, quantity: str = "torsional", **kwargs):
        """Plot ``quantity`` over the driver angle in degrees: "torsional",
        "linear", "load_sharing" or "transmission_error". Returns the Axes."""
        v.choice("quantity", quantity, _PLOT_QUANTITIES)
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(7.0, 4.0), layout="constrained")
        deg = np.degrees(self.angle)
        label = kwargs.pop("label", self.method)
        if quantity == "load_sharing":
            for j, k in enumerate(self.pair_index):
                share = np.where(self.load_sharing[:, j] > 0, self.load_sharing[:, j], np.nan)
                ax.plot(deg, share, label=f"pair {k} (driver tooth {self.driver_tooth[j]})")
            ax.set_ylabel("load share (1)")
            ax.legend(fontsize="small")
        elif quantity == "transmission_error":
            ax.plot(deg, 1e6 * self.transmission_error, label=label, **kwargs)
            ax.set_ylabel(f"static transmission error at T = {self.torque:g} N·m (µrad)")
        elif quantity == "linear":
            ax.plot(deg, self.linear, label=label, **kwargs)
            ax.set_ylabel("linear mesh stiffness (N/m)")
        else:
            ax.plot(deg, self.torsional, label=label, **kwargs)
            ax.set_ylabel("torsional mesh stiffness (N·m/rad)")
        ax.set_xlabel("driver rotation from the pitch point (deg)")
        return ax

    def plot_load_sharing(self, ax=None):
        return self.plot(ax, quantity="load_sharing")

    def plot_transmission_error(self, ax=None, **kwargs):
        return self.plot(ax, quantity="transmission_error", **kwargs)


def _check_pair(pair) -> GearPair:
    if not isinstance(pair, GearPair):
        raise InputError(f"pair = {pair!r}: must be an oxgear.GearPair")
    return pair


def _materials(pair: GearPair) -> list[tuple[float, float]]:
    return [
        (g.material.youngs_modulus, g.material.poisson_ratio) for g in (pair.driver, pair.driven)
    ]


def _crack_arg(name: str, crack) -> tuple[float, float, int] | None:
    if crack is None:
        return None
    if not isinstance(crack, Crack):
        raise InputError(f"{name} = {crack!r}: must be an oxgear.Crack or None")
    return (crack.length, crack.angle_deg, crack.tooth)


def _analytic(pair, torque, positions, cycles, driver_crack, driven_crack, **options):
    if options:
        raise InputError(
            f"{', '.join(sorted(options))}: not an option of method='analytic' "
            "(accuracy, level, support and progress belong to method='fe')"
        )
    d = _oxgear.analytic_mesh_stiffness(
        pair._core,
        _materials(pair),
        positions,
        cycles,
        _crack_arg("driver_crack", driver_crack),
        _crack_arg("driven_crack", driven_crack),
    )
    warn = []
    for role in ("driver", "driven"):
        ext = d[role]["foundation_extrapolated"]
        if ext:
            warn.append(
                f"{role} gear body: Sainsot coefficients {', '.join(ext)} lie outside the "
                f"range of the gears they were fitted to (h_f = {d[role]['foundation_h_f']:.3f}, "
                f"theta_f = {d[role]['foundation_theta_f']:.4f} rad): extrapolated"
            )
    for w in warn:
        warnings.warn(w, stacklevel=3)
    cracks = {}
    for role, crack in (("driver", driver_crack), ("driven", driven_crack)):
        if crack is not None:
            cracks[role] = asdict(crack) | {
                k: v_ for k, v_ in d[f"{role}_crack"].items() if k.startswith("crack_")
            }
    rb = pair.driver.base_radius
    force = d["load_sharing"] * (torque / rb)
    return MeshStiffness(
        angle=d["angle"],
        torsional=d["torsional"],
        linear=d["linear"],
        pairs_in_contact=d["pairs_in_contact"].astype(np.int64),
        load_sharing=d["load_sharing"],
        transmission_error=torque / d["torsional"],
        pair_index=d["pair_index"],
        driver_tooth=d["driver_tooth"].astype(np.int64),
        driven_tooth=d["driven_tooth"].astype(np.int64),
        pair_stiffness=d["pair_stiffness"],
        contact_force=force,
        contact_point=d["contact_point"],
        torque=torque,
        method="analytic",
        cycles=cycles,
        cracks=cracks,
        meta={
            "pair": pair.summary(),
            "face_width": d["face_width"],
            "model": "potential energy: Hertz (Yang & Lin) + bending, shear, axial over the "
            "real profile + Sainsot 2004 foundation; pairs in parallel on the theoretical path",
            "linear_in_torque": True,
            "hertz_compliance": d["hertz_compliance"],
            "driver": dict(d["driver"]),
            "driven": dict(d["driven"]),
            "warnings": warn,
        },
    )


ACCURACIES = ("fast", "default", "fine")


def _support_args(pair: GearPair, support) -> tuple[str, tuple | None]:
    """(support, pins) arguments of the engine for the driven gear."""
    if support is None:
        return ("rim" if pair.driven.internal else "hub"), None
    if isinstance(support, str):
        v.choice("support", support, ("hub", "rim"))
        return support, None
    if isinstance(support, dict):
        if not pair.driven.internal:
            raise InputError("support = {...pins...}: pins hold only an internal (ring) gear")
        pins = support.get("pins")
        unknown = set(support) - {"pins", "radius", "circle_radius", "stiffness"}
        if pins is None or unknown:
            raise InputError(
                f"support = {support!r}: a dict needs 'pins' (a count or angles in degrees) "
                "and may give 'radius', 'circle_radius' and 'stiffness' (N/m; None: rigid)"
            )
        if isinstance(pins, (int, np.integer)) and not isinstance(pins, bool):
            n = v.integer("support['pins']", pins, lo=1)
            angles = [360.0 * k / n for k in range(n)]
        else:
            angles = [float(a) for a in v.finite_array("support['pins']", pins, ndim=1)]
        return "pins", (
            angles,
            v.positive("support['radius']", support.get("radius", 5e-3)),
            v.optional_positive("support['circle_radius']", support.get("circle_radius")),
            v.optional_positive("support['stiffness']", support.get("stiffness")),
        )
    raise InputError(
        f"support = {support!r}: must be None, 'hub', 'rim' or a dict with 'pins' for a ring"
    )


def _progress_callback(progress):
    if progress is None or progress is False:
        return None
    if callable(progress):
        return progress
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:  # pragma: no cover - tqdm is a test dependency
            import sys

            def report(done, total):
                if done == total or done % max(1, total // 20) == 0:
                    print(f"mesh stiffness: {done}/{total} positions", file=sys.stderr)

            return report
        bar = {}

        def report(done, total):
            if "bar" not in bar:
                bar["bar"] = tqdm(total=total, desc="mesh stiffness", unit="position")
            b = bar["bar"]
            b.update(done - b.n)
            if done == total:
                b.close()

        return report
    raise InputError(f"progress = {progress!r}: must be a bool or a callable(done, total)")


def fe_model(
    pair: GearPair,
    angles,
    driver_crack: Crack | None = None,
    driven_crack: Crack | None = None,
    accuracy: str = "default",
    level: int | None = None,
    support=None,
    strips: tuple[int, int] | None = None,
    matching: tuple[float, float] | None = None,
):
    """The FE model of ``pair`` (engine object ``_oxgear.FePairModel``): both bodies
    meshed, factorised and solved for unit flank loads once, able to compute any of
    ``angles`` (rad from the pitch point) at any torque and, for the same gears, any
    centre distance. ``accuracy`` picks the mesh level and strips ("fast": level 3,
    "default": level 5, "fine": level 8; see docs/validation.md for their errors);
    ``level`` overrides the mesh level (1-8), ``strips`` the (coarse, fine) strip
    counts per contact zone, ``matching`` the (depth in element sizes, cap in tooth
    thicknesses) of the near-field matching points."""
    _check_pair(pair)
    v.choice("accuracy", accuracy, ACCURACIES)
    angles = np.ascontiguousarray(v.finite_array("angles", angles, ndim=1))
    if angles.size == 0:
        raise InputError("angles: at least one position is needed")
    sup, pins = _support_args(pair, support)
    return _oxgear.FePairModel(
        pair._core,
        _materials(pair),
        angles,
        accuracy,
        None if level is None else v.integer("level", level, lo=1, hi=8),
        strips,
        matching,
        _crack_arg("driver_crack", driver_crack),
        _crack_arg("driven_crack", driven_crack),
        sup,
        pins,
    )


def _from_fe_dict(pair, d, torque, cycles, driver_crack, driven_crack, meta) -> MeshStiffness:
    warn = []
    cracks = {}
    for role, crack in (("driver", driver_crack), ("driven", driven_crack)):
        if crack is None:
            continue
        opening = d[f"{role}_crack_min_opening"]
        cracks[role] = asdict(crack) | {
            "min_face_opening": float(np.nanmin(opening)),
            "face_opening": np.asarray(opening, dtype=float).tolist(),
        }
        if np.nanmin(opening) < -1e-9:
            warn.append(
                f"{role} crack: the crack faces overlap by up to {-np.nanmin(opening):.2e} m at "
                "some positions (the linear model lets them pass through each other; crack "
                "closure is not modelled)"
            )
    for w in warn:
        warnings.warn(w, stacklevel=4)
    return MeshStiffness(
        angle=d["angle"],
        torsional=d["torsional"],
        linear=d["linear"],
        pairs_in_contact=d["pairs_in_contact"].astype(np.int64),
        load_sharing=d["load_sharing"],
        transmission_error=d["transmission_error"],
        pair_index=d["pair_index"],
        driver_tooth=d["driver_tooth"].astype(np.int64),
        driven_tooth=d["driven_tooth"].astype(np.int64),
        contact_force=d["contact_force"],
        contact_point=d["contact_point"],
        max_pressure=d["max_pressure"],
        contact_width=d["contact_width"],
        corner_contact=d["corner_contact"].astype(np.int64),
        torque=torque,
        method="fe",
        cycles=cycles,
        cracks=cracks,
        meta=meta
        | {
            "pair": pair.summary(),
            "face_width": [pair.driver.face_width, pair.driven.face_width],
            "linear_in_torque": False,
            "closing_rotation": d["closing_rotation"].tolist(),
            "strips_per_position": d["strips"].tolist(),
            "seconds_sweep": d["seconds"],
            "warnings": warn,
        },
    )


def _fe(
    pair,
    torque,
    positions,
    cycles,
    driver_crack,
    driven_crack,
    accuracy="default",
    level=None,
    support=None,
    progress=None,
    strips=None,
    matching=None,
) -> MeshStiffness:
    # The same arithmetic as the analytic method's positions (span * i / positions).
    angles = (cycles * pair.mesh_cycle) * np.arange(positions) / positions
    model = fe_model(
        pair, angles, driver_crack, driven_crack, accuracy, level, support, strips, matching
    )
    res = _fe_sweep(model, pair, torque, angles, cycles, driver_crack, driven_crack, progress)
    res.meta.update(accuracy=accuracy, support=_support_args(pair, support)[0])
    return res


def _fe_sweep(model, pair, torque, angles, cycles, driver_crack, driven_crack, progress):
    """One sweep of an FE model (see :func:`fe_model`) as a MeshStiffness."""
    d = model.sweep(pair._core, torque, np.ascontiguousarray(angles), _progress_callback(progress))
    stats = model.stats()
    meta = {
        "model": "FE contact: whole plane-stress bodies (Q8), one factorisation per body, "
        "influence coefficients of the loaded flanks, Flamant near field matched below the "
        "surface, frictionless contact on the exact profiles with the driver hub rotation",
        "level": stats["level"],
        "strips": list(stats["strips"]),
        "matching": list(stats["matching"]),
        "bodies": {k: stats[k] for k in ("driver", "driven")},
        "seconds_build": stats["seconds_build"],
    }
    return _from_fe_dict(pair, d, torque, cycles, driver_crack, driven_crack, meta)


#: Stiffness methods by name: f(pair, torque, positions, cycles, driver_crack,
#: driven_crack) -> MeshStiffness, called with validated arguments.
METHODS: dict[str, Callable[..., MeshStiffness]] = {
    "fe": _fe,
    "analytic": _analytic,
}


def mesh_stiffness(
    pair: GearPair,
    torque: float = 100.0,
    positions: int = 72,
    cycles: float = 2,
    driver_crack: Crack | None = None,
    driven_crack: Crack | None = None,
    method: str = "fe",
    **options,
) -> MeshStiffness:
    """Mesh stiffness of ``pair`` at ``positions`` equal steps of driver rotation over
    ``cycles`` mesh cycles (2π/z_driver each), from the pitch-point position, the end
    excluded so that the samples are periodic.

    Parameters
    ----------
    pair : GearPair
    torque : float
        Driver torque (N·m), > 0. The analytical stiffness does not depend on it
        (linear model); it sets the transmission error and contact forces.
    positions : int
        Number of positions in total, >= 1.
    cycles : float
        Number of mesh cycles covered, > 0.
    driver_crack, driven_crack : Crack, optional
        A root crack on one tooth of either gear (``Crack.tooth`` numbers the teeth
        in the order they pass through the mesh: tooth n meshes n cycles after tooth
        0). Tooth 0 is at the pitch point at angle 0, so only its recess lies in the
        window; tooth 1 (the tooth of pair k = 1) passes the whole path when
        ``cycles`` >= 3.
    method : {"fe", "analytic"}
    **options
        For ``method="fe"``: ``accuracy`` ("fast", "default", "fine"), ``level`` (mesh
        level 1-8, overrides the accuracy's), ``support`` of the driven gear (None: hub
        for an external gear, fixed rim for a ring; "hub", "rim", or
        ``{"pins": n or angles_deg, "radius": m, "circle_radius": m, "stiffness": N/m}``
        for a ring on pins), ``progress`` (True for a progress bar, or a callable
        ``f(done, total)``), ``strips`` and ``matching`` (see :func:`fe_model`).

    Raises
    ------
    InputError
        Bad torque, positions, cycles or method; a tooth outside the method's
        validity (e.g. tip relief for the analytical method).
    CrackError
        A crack that does not fit the tooth (e.g. its tip passes the centre line).
    ConvergenceError
        ``method="fe"``: a contact problem that did not settle (the message names the
        position and what to change).
    """
    _check_pair(pair)
    torque = v.torque("torque", torque)
    positions = v.integer("positions", positions, lo=1, hi=10_000_000)
    cycles = v.positive("cycles", cycles)
    method = v.choice("method", method, tuple(METHODS))
    return METHODS[method](pair, torque, positions, cycles, driver_crack, driven_crack, **options)


def kiekbusch_stiffness(pair: GearPair, torque: float = 100.0) -> dict:
    """The Kiekbusch et al. (2011) fit of the thesis (eqs. 3.27-3.29): body, teeth and
    contact springs in series, torsional stiffness at the driver hub (N·m/rad), for
    external pairs. A rough third estimate: the thesis prints it without units and
    with a garbled body term; see ``gear_fe::analytic::kiekbusch`` for the reading."""
    _check_pair(pair)
    return _oxgear.kiekbusch_stiffness(pair._core, _materials(pair), v.torque("torque", torque))


def tooth_compliance(pair: GearPair, s: float = 0.0, k: int = 0) -> dict:
    """Compliances (m/N) of the driver and driven tooth of tooth pair ``k`` loaded at
    line-of-action coordinate ``s`` (m from the pitch point): bending, shear, axial and
    foundation per gear, plus the Hertz term."""
    _check_pair(pair)
    s = v.real("s", s)
    lo, hi = pair.path_of_contact
    if not lo <= s <= hi:
        raise InputError(f"s = {s}: must lie on the path of contact [{lo}, {hi}] m")
    return _oxgear.analytic_tooth_compliance(pair._core, _materials(pair), s, v.integer("k", k))

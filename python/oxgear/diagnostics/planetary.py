"""Planetary gearbox specifics: fault and sideband orders from the kinematics,
McFadden's vibration separation, the thesis's virtual-transducer assembly, and
sideband levels.

Separation conventions (ring held, carrier angle records)
---------------------------------------------------------
* The input is a ring-transducer signal resampled to carrier angle over whole
  carrier revolutions, with ``samples_per_tooth`` samples per ring-tooth step
  (``Zr · samples_per_tooth`` samples per carrier revolution). Every mesh passes one
  tooth per ring-tooth step of the carrier, so one planet (sun) revolution relative
  to the carrier is ``Zp`` (``Zs``) of those steps.
* Planets are numbered in the carrier's direction of rotation; planet ``p`` sits at
  ``planet_angles_deg[p]`` in the carrier frame and passes the transducer (at
  ``transducer_angle_deg`` in the fixed frame, carrier angle 0 at the start of the
  record) when ``carrier angle + φ_p ≡ θ_t``.
* Planet ``p``'s average is indexed by its teeth in the order they come into mesh
  with the ring; position 0 is the tooth in mesh at carrier angle 0. The sun's
  average is indexed by its teeth in the order they come into mesh with planet 1,
  position 0 the tooth in mesh with planet 1 at carrier angle 0; windows of planet
  ``p`` are shifted by its ``(φ_p − φ_1)·Zs/360`` tooth steps (rounded to a sample).
* Each pass contributes a window centred on the pass instant; the windows are
  overlap-added into the member's revolution and divided by the summed window
  weights (McFadden 1991: rectangular, one tooth wide; 1994: Hann / Tukey over
  several teeth). After ``Zp / gcd(Zr, Zp)`` revolutions a single transducer has seen
  every tooth slot it ever will: when gcd(Zr, Zp) > 1 only ``1/gcd`` of the planet's
  teeth are seen, the result marks the rest NaN and says so (``coverage``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as v
from ..errors import InputError
from ..results import Result
from . import _checks as c
from . import _orderbins as ob
from .spectra import order_spectrum

WINDOWS = ("rectangular", "hann", "tukey")


@dataclass(frozen=True)
class PlanetaryTeeth:
    """Tooth counts and planet positions, all the separation needs."""

    sun: int
    planet: int
    ring: int
    planet_angles_deg: tuple[float, ...]

    def __post_init__(self):
        for name in ("sun", "planet", "ring"):
            object.__setattr__(self, name, c.count(name, getattr(self, name), lo=3))
        a = np.atleast_1d(v.finite_array("planet_angles_deg", self.planet_angles_deg))
        if a.ndim != 1 or a.size == 0:
            raise InputError(
                f"planet_angles_deg: needs a 1-D list of at least one planet angle, got "
                f"shape {a.shape}"
            )
        object.__setattr__(self, "planet_angles_deg", tuple(a.tolist()))

    @classmethod
    def from_set(cls, ps) -> PlanetaryTeeth:
        """From an :class:`oxgear.PlanetarySet`."""
        return cls(
            ps.sun.teeth, ps.planet.teeth, ps.ring.teeth, tuple(ps.planet_angles_deg.tolist())
        )

    @classmethod
    def equally_spaced(cls, sun: int, planet: int, ring: int, n_planets: int):
        # One planet per ring tooth at most (and the angles are allocated).
        n = c.count("n_planets", n_planets, lo=1, hi=c.count("ring", ring, lo=3))
        return cls(sun, planet, ring, tuple(360.0 * k / n for k in range(n)))


@dataclass(frozen=True, eq=False)
class Separation(Result):
    """Separated averages: one planet revolution per planet and one sun revolution,
    each relative to the carrier, at ``samples_per_tooth`` samples per tooth; NaN
    where no window reached (see ``coverage``)."""

    #: Samples of a revolution no window reached are NaN.
    NAN_FIELDS = frozenset({"planets", "sun"})
    SCHEMA = {
        "planets": (("planet", "planet_sample"), "1", "average of each planet's revolution"),
        "sun": (("sun_sample",), "1", "average of the sun's revolution"),
        "planet_coverage": (("planet",), "1", "fraction of each planet revolution seen"),
    }
    planets: np.ndarray
    sun: np.ndarray
    planet_coverage: np.ndarray
    sun_coverage: float = 1.0
    samples_per_tooth: int = 1
    teeth: dict = field(default_factory=dict)
    complete: bool = True
    notes: list = field(default_factory=list)
    meta: dict = field(default_factory=dict)

    def plot(self, ax=None, **kwargs):
        """The planet averages against planet-tooth number; returns the Axes."""
        from .plots import plot_separation

        return plot_separation(self, ax=ax, **kwargs)


def _window(window, window_teeth, tukey_alpha, spt: int, size: int) -> tuple[str, np.ndarray]:
    """The pass window: its kind and its weights over ``window_teeth`` tooth steps
    (at most ``size`` samples, the record's length)."""
    kind = v.choice("window", window, WINDOWS)
    teeth = v.positive("window_teeth", window_teeth)
    if teeth * spt > size:
        # A window longer than the record has no complete pass (and would be allocated).
        raise InputError(
            f"window_teeth = {teeth:.6g}: {teeth * spt:.6g} samples, longer than the "
            f"record's {size}; must be <= {size / spt:.6g} tooth steps"
        )
    width = round(teeth * spt)
    if width < 1:
        raise InputError(f"window_teeth = {teeth:.6g}: narrower than one sample")
    alpha = v.real("tukey_alpha", tukey_alpha, lo=0.0, hi=1.0)
    if kind == "rectangular":
        return kind, np.ones(width)
    # Periodic windows: copies one tooth apart overlap-add to a constant; the tiny
    # offset keeps the end taps' weight above zero, so no sample they reach is lost.
    spec = "hann" if kind == "hann" else ("tukey", alpha)
    return kind, c.window("window", spec, width, fftbins=True) + 1e-12


def _overlap_add(records, passes, size: int, w: np.ndarray):
    """Sum of windowed pieces and of window weights on a circular buffer.

    passes: (record index, centre sample, buffer offset) per pass; a piece lands at
    buffer positions (centre + j − offset) mod size."""
    rec, centre, offset = (np.asarray(a, np.intp) for a in passes)
    j = np.arange(w.size) - w.size // 2
    src = centre[:, None] + j[None, :]
    inside = np.all((src >= 0) & (src < records.shape[1]), axis=1)
    rec, src, offset = rec[inside], src[inside], offset[inside]
    dst = np.mod(src - offset[:, None], size).ravel()
    vals = (records[rec[:, None], src] * w[None, :]).ravel()
    total = np.bincount(dst, weights=vals, minlength=size)
    weight = np.bincount(dst, weights=np.broadcast_to(w, src.shape).ravel(), minlength=size)
    return total, weight, int(np.count_nonzero(inside))


def _finish(total, weight):
    seen = weight > 0
    avg = np.full(total.size, np.nan)
    avg[seen] = total[seen] / weight[seen]
    return avg, float(np.mean(seen))


def _coverage_notes(name, coverage, teeth_n, ring_n, passes_used):
    if coverage >= 1.0:
        return []
    g = math.gcd(ring_n, teeth_n)
    why = (
        f"gcd(Zr={ring_n}, {teeth_n}) = {g}: one transducer only ever meets "
        f"{teeth_n // g} of the {teeth_n} tooth slots"
        if g > 1
        else f"{passes_used} complete pass window(s) in the record, at least {teeth_n} "
        f"needed (windows running past the record's ends are dropped)"
    )
    return [f"{name}: {coverage:.1%} of the revolution covered ({why}); the rest is NaN"]


def planet_separation(
    x,
    samples_per_tooth: int,
    teeth: PlanetaryTeeth,
    *,
    transducer_angle_deg: float = 0.0,
    window: str = "rectangular",
    window_teeth: float = 1.0,
    tukey_alpha: float = 0.5,
) -> Separation:
    """McFadden's vibration separation of each planet and of the sun.

    Parameters
    ----------
    x : array_like
        Ring-transducer signal at carrier angle steps over whole carrier revolutions,
        ``teeth.ring * samples_per_tooth`` samples per revolution.
    samples_per_tooth : int
        Samples per ring-tooth step of the carrier.
    teeth : PlanetaryTeeth
        Tooth counts and planet angles (:meth:`PlanetaryTeeth.from_set`).
    transducer_angle_deg : float
        Transducer position in the fixed frame, from the carrier's angle-0 position.
    window : {"rectangular", "hann", "tukey"}
        Window shape; ``window_teeth`` wide (tooth steps).

    Returns
    -------
    Separation
        With ``complete`` False and a warning when a revolution is not fully covered.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> teeth = dx.PlanetaryTeeth.equally_spaced(19, 32, 83, 3)
    >>> x = np.zeros(33 * 83 * 8)                        # 33 revolutions, 8 samples/tooth
    >>> s = dx.planet_separation(x, 8, teeth, transducer_angle_deg=90.0)
    >>> s.planets.shape, s.complete
    ((3, 256), True)
    """
    spt = c.count("samples_per_tooth", samples_per_tooth, lo=1)
    rec = c.signal("x", x)
    teeth = _teeth(teeth)
    n_rev = teeth.ring * spt
    if rec.size % n_rev:
        raise InputError(
            f"x: {rec.size} samples is not a whole number of carrier revolutions of "
            f"{n_rev} samples (ring teeth {teeth.ring} × samples_per_tooth {spt})"
        )
    revs = rec.size // n_rev
    theta_t = v.real("transducer_angle_deg", transducer_angle_deg)
    kind, w = _window(window, window_teeth, tukey_alpha, spt, rec.size)
    _member_memory(teeth, spt, revs * len(teeth.planet_angles_deg), w.size)
    records = rec[None, :]
    phi = np.asarray(teeth.planet_angles_deg)
    # Carrier sample at which planet p passes the transducer in revolution r.
    frac = np.mod(theta_t - phi, 360.0) / 360.0
    centres = np.rint((np.arange(revs)[None, :] + frac[:, None]) * n_rev).astype(np.intp)
    zeros = np.zeros(revs, np.intp)
    p_size, s_size = teeth.planet * spt, teeth.sun * spt
    planets, p_cov, notes, used = [], [], [], 0
    for p in range(phi.size):
        total, weight, k = _overlap_add(records, (zeros, centres[p], zeros), p_size, w)
        avg, cov = _finish(total, weight)
        planets.append(avg)
        p_cov.append(cov)
        used += k
        notes += _coverage_notes(f"planet {p}", cov, teeth.planet, teeth.ring, k)
    sun_shift = np.rint((phi - phi[0]) / 360.0 * teeth.sun * spt).astype(np.intp)
    passes = (
        np.zeros(centres.size, np.intp),
        centres.ravel(),
        np.repeat(sun_shift, revs),
    )
    s_total, s_weight, s_used = _overlap_add(records, passes, s_size, w)
    sun, s_cov = _finish(s_total, s_weight)
    notes += _coverage_notes("sun", s_cov, teeth.sun, teeth.ring, s_used)
    return _separation(planets, sun, p_cov, s_cov, spt, teeth, notes, kind, w.size, revs, used)


def _separation(planets, sun, p_cov, s_cov, spt, teeth, notes, kind, width, revs, used):
    complete = not notes
    if notes:
        warnings.warn("; ".join(notes), c.DiagnosticsWarning, stacklevel=3)
    return Separation(
        planets=np.asarray(planets),
        sun=sun,
        planet_coverage=np.asarray(p_cov),
        sun_coverage=s_cov,
        samples_per_tooth=spt,
        teeth={"sun": teeth.sun, "planet": teeth.planet, "ring": teeth.ring},
        complete=complete,
        notes=notes,
        meta={"window": kind, "window_samples": width, "revolutions": revs, "passes": used},
    )


def virtual_transducer_average(
    records,
    ring_tooth_positions,
    samples_per_tooth: int,
    teeth: PlanetaryTeeth,
    *,
    planet: int = 0,
    window: str = "rectangular",
    window_teeth: float = 1.0,
    tukey_alpha: float = 0.5,
) -> Separation:
    """The thesis's shortcut (§7.2.2): one carrier revolution recorded by transducers
    on several ring teeth, each contributing the pass of one planet only.

    A transducer on ring tooth ``j`` (at 360·j/Zr degrees) meets planet-tooth slot
    ``j mod Zp`` and sun-tooth slot ``j mod Zs`` (this module's numbering), so
    transducers on ring teeth 0…Zp−1 (0…Zs−1) fill a whole planet (sun) revolution
    from one carrier revolution whatever gcd(Zr, Zp). The records may hold several
    revolutions; every pass of the chosen planet is used.

    Parameters
    ----------
    records : array_like, shape (transducers, samples)
        One carrier-angle record per transducer (whole revolutions,
        ``Zr · samples_per_tooth`` samples each).
    ring_tooth_positions : sequence of int
        Ring tooth of each transducer.
    planet : int
        The planet whose passes are used.
    """
    spt = c.count("samples_per_tooth", samples_per_tooth, lo=1)
    recs = v.finite_array("records", records, ndim=2)
    teeth = _teeth(teeth)
    pos = _tooth_positions(ring_tooth_positions, recs.shape[0])
    n_rev = teeth.ring * spt
    if recs.shape[1] % n_rev:
        raise InputError(
            f"records: {recs.shape[1]} samples per record is not a whole number of carrier "
            f"revolutions of {n_rev} samples"
        )
    revs = recs.shape[1] // n_rev
    p = c.count("planet", planet, lo=0, hi=len(teeth.planet_angles_deg) - 1)
    kind, w = _window(window, window_teeth, tukey_alpha, spt, recs.shape[1])
    _member_memory(teeth, spt, revs * recs.shape[0], w.size)
    theta = 360.0 * pos / teeth.ring
    frac = np.mod(theta - teeth.planet_angles_deg[p], 360.0) / 360.0
    centres = np.rint((np.arange(revs)[None, :] + frac[:, None]) * n_rev).astype(np.intp)
    rec_idx = np.repeat(np.arange(recs.shape[0]), revs)
    zeros = np.zeros(centres.size, np.intp)
    sun_shift = round(
        (teeth.planet_angles_deg[p] - teeth.planet_angles_deg[0]) / 360.0 * teeth.sun * spt
    )
    total, weight, used = _overlap_add(
        recs, (rec_idx, centres.ravel(), zeros), teeth.planet * spt, w
    )
    planet_avg, p_cov = _finish(total, weight)
    s_total, s_weight, _ = _overlap_add(
        recs, (rec_idx, centres.ravel(), zeros + sun_shift), teeth.sun * spt, w
    )
    sun, s_cov = _finish(s_total, s_weight)
    notes = []
    if p_cov < 1:
        notes.append(f"planet {p}: {p_cov:.1%} covered (transducers on more ring teeth needed)")
    if s_cov < 1:
        notes.append(f"sun: {s_cov:.1%} covered (transducers on more ring teeth needed)")
    planets = np.full((len(teeth.planet_angles_deg), teeth.planet * spt), np.nan)
    planets[p] = planet_avg
    cov = np.zeros(len(teeth.planet_angles_deg))
    cov[p] = p_cov
    return _separation(planets, sun, cov, s_cov, spt, teeth, notes, kind, w.size, revs, used)


def _teeth(teeth) -> PlanetaryTeeth:
    if not isinstance(teeth, PlanetaryTeeth):
        raise InputError(
            f"teeth = {v.describe(teeth)}: must be a PlanetaryTeeth "
            f"(PlanetaryTeeth.from_set(planetary_set) or PlanetaryTeeth.equally_spaced)"
        )
    return teeth


def _tooth_positions(positions, n_records: int) -> np.ndarray:
    """One integer ring tooth per record, as numpy integers."""
    try:
        pos = np.asarray(positions)
    except (TypeError, ValueError):  # ragged nesting
        pos = None
    ok = pos is not None and pos.shape == (n_records,) and np.issubdtype(pos.dtype, np.integer)
    if not ok:
        raise InputError(
            f"ring_tooth_positions: needs one integer ring tooth per record "
            f"({n_records}, the rows of records), got {v.describe(positions)}"
        )
    return pos


def _member_memory(teeth: PlanetaryTeeth, spt: int, passes: int, width: int) -> None:
    """Refuses up front a separation whose arrays would not fit: the members'
    revolutions (sums and weights) and, for the planets and the sun, every pass
    window's indices, gathered samples and weights."""
    n_planets = len(teeth.planet_angles_deg)
    samples = (n_planets + 1) * (teeth.planet + teeth.sun) * spt + 2 * passes * width
    c.memory(
        f"the separation ({passes} pass(es) of {width} samples, {n_planets} planet(s))",
        samples * 4 * 8,
        c.DEFAULT_MAX_MEMORY,
        "fewer samples_per_tooth or a narrower window_teeth",
    )


def fault_orders(
    orders,
    member: str,
    *,
    mesh_harmonics=(1, 2),
    num_sidebands: int = 2,
    carrier_sidebands: int = 0,
) -> np.ndarray:
    """Candidate orders of a local fault: ``m·fm ± n·f_fault (± k·fc)``.

    ``orders`` is a :class:`oxgear.CharacteristicOrders` (``PlanetarySet.orders()``);
    ``member`` is "sun", "planet" or "ring"; the fault orders are its
    ``sun_fault``/``planet_fault``/``ring_fault`` (thesis eqs. 7.1–7.6). The torsional
    pattern is ``m·fm ± n·f_fault``; a ring-mounted transducer adds carrier sidebands
    ``± k·fc`` (``carrier_sidebands``). Returns the sorted unique positive orders.

    Examples
    --------
    >>> from oxgear import diagnostics as dx, thesis
    >>> o = thesis.planetary_set().orders()
    >>> [round(float(f), 2) for f in dx.fault_orders(o, "sun", mesh_harmonics=[2], num_sidebands=1)]
    [183.86, 198.0, 212.14]
    """
    member = v.choice("member", member, ("sun", "planet", "ring"))
    f_fault, mesh, carrier = _characteristic(orders, member)
    ns = c.count("num_sidebands", num_sidebands, lo=0)
    nc = c.count("carrier_sidebands", carrier_sidebands, lo=0)
    m = np.atleast_1d(v.finite_array("mesh_harmonics", mesh_harmonics))
    if m.ndim != 1 or m.size == 0 or np.any(m <= 0):
        raise InputError(
            f"mesh_harmonics = {v.describe(mesh_harmonics)}: must be a non-empty list of "
            f"positive harmonic numbers"
        )
    c.memory(
        f"fault_orders ({m.size} harmonic(s) × {2 * ns + 1} × {2 * nc + 1} sidebands)",
        float(m.size) * (2 * ns + 1) * (2 * nc + 1) * 8 * 4,
        c.DEFAULT_MAX_MEMORY,
        "fewer num_sidebands or carrier_sidebands",
    )
    n = np.arange(-ns, ns + 1)
    k = np.arange(-nc, nc + 1)
    with np.errstate(over="ignore", invalid="ignore"):
        grid = (
            m[:, None, None] * mesh + n[None, :, None] * f_fault + k[None, None, :] * carrier
        ).ravel()
    if not np.all(np.isfinite(grid)):
        raise InputError(
            f"mesh_harmonics = {v.describe(mesh_harmonics)}: the fault orders exceed the "
            f"float range (harmonic {m.max():.6g} of mesh order {mesh:.6g})"
        )
    pos = grid[grid > 0]
    # Rounded to 12 decimals to merge coincident orders; above 1e15 a float has no
    # decimals left to round (and np.round would overflow scaling it by 1e12).
    with np.errstate(over="ignore", invalid="ignore"):
        return np.unique(np.where(pos < 1e15, np.round(pos, 12), pos))


def _characteristic(orders, member: str) -> tuple[float, float, float]:
    """The fault, mesh and carrier orders of ``orders`` (finite reals)."""
    names = (f"{member}_fault", "mesh", "carrier")
    if not all(hasattr(orders, a) for a in names):
        raise InputError(
            f"orders = {v.describe(orders)}: must be the CharacteristicOrders of a "
            f"planetary set (PlanetarySet.orders()), with {', '.join(names)}"
        )
    return tuple(v.real(f"orders.{a}", getattr(orders, a)) for a in names)


def sideband_levels(
    ta,
    center_order: float,
    spacing: float,
    num_sidebands: int = 3,
    *,
    revolutions: int = 1,
    scale: str = "rms",
    db: bool = True,
) -> dict:
    """Spectrum levels at ``center_order + k·spacing`` for k = −K…K, and the
    asymmetry of each pair (upper − lower: dB, or ratio when linear), as in McFadden &
    Smith (1985) for the planet-pass sidebands ``fm ± k·N·fc`` of a ring transducer.
    With ``db=False`` an empty lower sideband (a ratio with no denominator) is
    refused; in dB it reads the floor of :func:`order_spectrum`.

    Examples
    --------
    >>> import numpy as np
    >>> from oxgear import diagnostics as dx
    >>> th = 2 * np.pi * np.arange(4096) / 4096
    >>> x = np.cos(99 * th) + 0.5 * np.cos(96 * th) + 0.25 * np.cos(102 * th)
    >>> s = dx.sideband_levels(x, 99, 3, 1, scale="amplitude", db=False)
    >>> s["orders"].tolist(), np.round(s["values"], 6).tolist(), round(float(s["asymmetry"][0]), 9)
    ([96.0, 99.0, 102.0], [0.5, 1.0, 0.25], 0.5)
    """
    x, r = ob.record("ta", ta, revolutions)
    k_max = c.count("num_sidebands", num_sidebands, lo=1)
    sp = v.positive("spacing", spacing)
    centre = v.positive("center_order", center_order)
    nyq = ob.nyquist_order(x.size, r)
    # Checked on the outermost pair before the orders are allocated: a sideband count
    # that cannot fit in the spectrum is refused at once, however large.
    if centre - k_max * sp <= 0 or centre + k_max * sp > nyq:
        raise InputError(
            f"center_order = {centre:.6g} ± num_sidebands = {k_max} × spacing = {sp:.6g}: "
            f"the outer sidebands (orders {centre - k_max * sp:.6g} and "
            f"{centre + k_max * sp:.6g}) leave (0, {nyq:g}], the orders of the record"
        )
    c.memory(
        f"sideband_levels ({2 * k_max + 1} orders)",
        (2 * k_max + 1) * 8 * 6,
        c.DEFAULT_MAX_MEMORY,
        "fewer num_sidebands",
    )
    k = np.arange(-k_max, k_max + 1)
    where = centre + k * sp
    bins = np.rint(where * r).astype(np.intp)
    ob.bins_of(where, x.size, r, None)  # refuses orders between bins
    vals = order_spectrum(x, r, scale=scale, db=db)[1][bins]
    upper, lower = vals[k_max + 1 :], vals[:k_max][::-1]
    if db:  # empty bins read the finite dB floor of order_spectrum
        return {"orders": where, "values": vals, "asymmetry": upper - lower}
    if np.any(lower == 0):
        j = int(np.flatnonzero(lower == 0)[0])
        raise InputError(
            f"ta: the lower sideband at order {where[k_max - 1 - j]:.6g} is empty, so the "
            f"ratio asymmetry is undefined: use db=True (an empty bin reads a finite floor)"
        )
    return {"orders": where, "values": vals, "asymmetry": upper / lower}

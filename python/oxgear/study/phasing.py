"""Per-planet mesh stiffness over carrier revolutions, from one mesh's pair curves:
the tables the planetary dynamics read (thesis §6.2.2, eq. 3.35, Figs. 6.5–6.12).

Kinematics (ring held, carrier and sun turning counter-clockwise, planets numbered
counter-clockwise as in :class:`oxgear.PlanetarySet`). Time is counted in mesh
cycles ``c``; one carrier revolution is ``Zr`` cycles. Mesh ``n`` of planet ``n`` (at
``φn`` from planet 1) lags mesh 1 by

* sun–planet: ``Ls,n = Zs·φn/360`` cycles (a sun tooth reaches planet n that much
  later, the sun turning ``Zr/Zs`` times per carrier revolution relative to it);
* ring–planet: ``Lr,n = γrs + Zr·(1 − φn/360)`` cycles (the ring turns backwards
  relative to the carrier, so a ring tooth meets planet 1, then the last planet).

Their fractional parts are the mesh phases γsn, γrn of
:meth:`~oxgear.PlanetarySet.mesh_phases` (checked here), so
``k_sp,n(c) = k_sp(c − Ls,n)`` and ``k_rp,n(c) = k_rp(c − Lr,n)``.

A cracked tooth ``j`` (numbered in meshing order, as :class:`oxgear.Crack`) passes
the pitch point of mesh ``n`` at ``c = L,n + j + m·Z`` with ``Z`` the tooth count
of the cracked member: every sun (ring) mesh in turn for the sun (ring), only the
cracked planet's own mesh for a planet. Around each passage the healthy curve is
replaced by the pair's cracked curve, computed once with the crack on a tooth that
passes the whole path of contact inside its window (outside the cracked tooth's
contact the two curves agree to round-off). Phases that are multiples of 1/P cycle
(P the positions per cycle) copy samples exactly; others interpolate linearly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InternalError
from ..results import Result
from ..stiffness import MeshStiffness
from .model import CRACK_SITES

__all__ = ["PhasedMeshStiffness", "crack_window", "mesh_lags", "phased_mesh_stiffness"]


@dataclass(frozen=True, eq=False)
class PhasedMeshStiffness(Result):
    """Mesh stiffness of every planet's sun–planet and ring–planet mesh against carrier
    angle (N/m along each line of action), ``positions_per_cycle`` samples per mesh
    cycle over ``revolutions`` carrier revolutions."""

    SCHEMA = {
        "carrier_angle": (("sample",), "rad", "carrier rotation from the reference position"),
        "sun_planet": (("sample", "planet"), "N/m", "sun-planet mesh stiffness per planet"),
        "planet_ring": (("sample", "planet"), "N/m", "ring-planet mesh stiffness per planet"),
        "sun_planet_lag": (("planet",), "1", "mesh cycles each sun-planet mesh lags mesh 1"),
        "planet_ring_lag": (("planet",), "1", "mesh cycles each ring-planet mesh lags mesh 1"),
    }
    carrier_angle: np.ndarray
    sun_planet: np.ndarray
    planet_ring: np.ndarray
    sun_planet_lag: np.ndarray
    planet_ring_lag: np.ndarray
    case: str = "healthy"
    mesh_cycles_per_rev: int = 0
    positions_per_cycle: int = 0
    revolutions: int = 1
    crack: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)

    @property
    def n_planets(self) -> int:
        return int(np.asarray(self.sun_planet).shape[1])

    def crack_passages_deg(self) -> dict[str, list[list[float]]]:
        """Carrier angles (deg, in [0, 360·revolutions)) at which the cracked tooth
        passes each mesh's pitch point: ``{mesh: [[planet 1 ...], [planet 2 ...]]}``."""
        return self.meta.get("passages_deg", {})


def crack_window(pair_roll_limits: tuple[float, float], mesh_cycle: float) -> tuple[int, int]:
    """(tooth j, window cycles W) such that tooth j's whole contact lies in [0, W)
    mesh cycles from the pitch-point position of tooth 0."""
    approach = -pair_roll_limits[0] / mesh_cycle
    recess = pair_roll_limits[1] / mesh_cycle
    j = max(1, math.ceil(approach))
    return j, math.ceil(j + recess) + 1


def mesh_lags(ps) -> tuple[np.ndarray, np.ndarray]:
    """(Ls,n, Lr,n) in mesh cycles (see the module docstring), checked against the
    set's mesh phases."""
    zs, zr = ps.sun.teeth, ps.ring.teeth
    phi = np.asarray(ps.planet_angles_deg, float)
    phi = phi - phi[0]
    ph = ps.mesh_phases()
    lag_s = zs * phi / 360.0
    lag_r = ph.ring_sun + np.mod(zr * (1.0 - phi / 360.0), zr)
    for name, lag, gamma in (("sun", lag_s, ph.sun), ("ring", lag_r - ph.ring_sun, ph.ring)):
        d = np.mod(lag - gamma + 0.5, 1.0) - 0.5
        if np.max(np.abs(d)) > 1e-9:
            raise InternalError(
                f"{name} mesh lags {lag.tolist()} disagree with the mesh phases "
                f"{gamma.tolist()} (a bug: please report)"
            )
    return lag_s, lag_r


def _sample(curve: np.ndarray, pos: np.ndarray, periodic: bool) -> np.ndarray:
    """``curve`` at sample positions ``pos``: exact values when the positions fall on
    samples (meshes whose phases are multiples of 1/P cycle), linear interpolation
    between samples otherwise; ``periodic`` wraps (one mesh cycle of P samples)."""
    near = np.rint(pos)
    if np.all(np.abs(pos - near) < 1e-9):
        i = near.astype(np.int64)
        return curve[np.mod(i, curve.size)] if periodic else curve[i]
    if periodic:
        return np.interp(np.mod(pos, curve.size), np.arange(curve.size), curve, period=curve.size)
    return np.interp(pos, np.arange(curve.size), curve)


def phased_mesh_stiffness(
    ps,
    healthy: dict[str, MeshStiffness],
    *,
    case: str = "healthy",
    cracked: MeshStiffness | None = None,
    window_tooth: int = 1,
    tooth: int = 0,
    planet: int = 1,
    revolutions: int = 1,
) -> PhasedMeshStiffness:
    """Per-planet stiffness tables for one crack case.

    Parameters
    ----------
    ps : PlanetarySet
    healthy : {"sun_planet": MeshStiffness, "planet_ring": MeshStiffness}
        Healthy pair curves over exactly one mesh cycle (P positions each).
    case : str
        "healthy", "sun", "planet_sun_side", "planet_ring_side" or "ring".
    cracked : MeshStiffness
        The cracked pair's curve with the crack on ``window_tooth``, over whole mesh
        cycles at the same P positions per cycle (:func:`crack_window`).
    tooth : int
        The cracked tooth in meshing order (with planet 1, or with the planet's own
        mesh for a planet).
    planet : int
        The cracked planet, 1-based (planet cases only).
    revolutions : int
        Carrier revolutions tabulated.
    """
    p = healthy["sun_planet"].positions
    if healthy["planet_ring"].positions != p:
        raise InternalError("healthy curves must share the positions per cycle")
    zr = ps.ring.teeth
    n = ps.n_planets
    samples = np.arange(zr * revolutions * p)
    lag_s, lag_r = mesh_lags(ps)
    lags = {"sun_planet": lag_s, "planet_ring": lag_r}
    tables = {}
    for mesh, lag in lags.items():
        base = np.asarray(healthy[mesh].linear, float)
        tables[mesh] = np.stack(
            [_sample(base, samples - p * lag[k], periodic=True) for k in range(n)], axis=1
        )
    passages: dict[str, list[list[float]]] = {}
    crack_info: dict = {}
    if case != "healthy":
        site = CRACK_SITES[case]
        z = {"sun": ps.sun.teeth, "planet": ps.planet.teeth, "ring": zr}[site.member]
        meshes = [planet - 1] if site.member == "planet" else list(range(n))
        curve = np.asarray(cracked.linear, float)
        if curve.size % p:
            raise InternalError("cracked curve must hold whole mesh cycles")
        width = curve.size // p
        if z < width:
            raise InternalError(f"{z} teeth: crack windows of {width} cycles would overlap")
        total = zr * revolutions
        passages[site.mesh] = [[] for _ in range(n)]
        for k in meshes:
            first = lags[site.mesh][k] + tooth
            m_lo = math.floor((-width - first) / z)
            m_hi = math.ceil((total + width - first) / z)
            for m in range(m_lo, m_hi + 1):
                e = first + m * z  # passage of the cracked tooth (mesh cycles)
                start = e - window_tooth  # window start (mesh cycles)
                pos = samples - p * start  # sample positions within the window
                inside = (pos >= -1e-9) & (pos <= curve.size - 1 + 1e-9)
                if inside.any():
                    pos_in = np.clip(pos[inside], 0.0, curve.size - 1)
                    tables[site.mesh][inside, k] = _sample(curve, pos_in, periodic=False)
                if 0 <= e < total:
                    passages[site.mesh][k].append(360.0 * e / zr)
        crack_info = {"site": site.__dict__, "tooth": tooth, "planet": planet, "period_cycles": z}
    return PhasedMeshStiffness(
        carrier_angle=2 * math.pi * samples / (zr * p),
        sun_planet=tables["sun_planet"],
        planet_ring=tables["planet_ring"],
        sun_planet_lag=lag_s,
        planet_ring_lag=lag_r,
        case=case,
        mesh_cycles_per_rev=zr,
        positions_per_cycle=p,
        revolutions=revolutions,
        crack=crack_info,
        meta={"passages_deg": passages},
    )

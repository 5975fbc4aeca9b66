"""ISO 6336-1 (method B) stiffness of a spur pair, per unit face width (N/m²;
multiply by the face width for N/m). Computed in the Rust engine
(``gear_fe::analytic::iso6336``), where the formula is written out:

* q′ = C1 + C2/z_n1 + C3/z_n2 + C4·x1 + C5·x1/z_n1 + C6·x2 + C7·x2/z_n2 + C8·x1² + C9·x2²
  (mm·µm/N), c′_th = 1/q′; gear 1 is the pinion (for an internal pair the external
  gear), an internal wheel has z_n2 = ∞.
* c′ = c′_th·C_M·C_R·C_B·cos β·(E/E_st), C_M = 0.8, C_R = 1 (solid discs),
  C_B = mean over the gears of [1 + 0.5(1.2 − h_fP/m)]·[1 − 0.02(20° − α_Pn)],
  E = 2E1E2/(E1 + E2), E_st = 206 GPa; times (F_t/b / 100 N/mm)^0.25 when a torque
  is given whose line load is below 100 N/mm.
* c_γα = c′·(0.75 ε_α + 0.25).
"""

from __future__ import annotations

from . import _oxgear
from . import _validate as v
from .geometry import GearPair
from .stiffness import _check_pair, _materials

__all__ = ["details", "mesh_stiffness", "single_stiffness"]


def details(pair: GearPair, torque: float | None = None) -> dict:
    """All ISO quantities: q_min (mm·µm/N), c_th, single (c′), mesh (c_γα) in N/m²,
    the factors c_b, material_factor and load_factor. ``torque`` (driver, N·m) gives
    the line load F_t/b = T/(r_1 b) on the driver's reference circle."""
    _check_pair(pair)
    line_load = None
    if torque is not None:
        torque = v.torque("torque", torque)
        b = min(pair.driver.face_width, pair.driven.face_width)
        line_load = torque / pair.driver.pitch_radius / b
    return _oxgear.iso6336_stiffness(pair._core, _materials(pair), line_load)


def single_stiffness(pair: GearPair, torque: float | None = None) -> float:
    """Single stiffness c′ per unit face width (N/m²)."""
    return details(pair, torque)["single"]


def mesh_stiffness(pair: GearPair, torque: float | None = None) -> float:
    """Mean mesh stiffness c_γα per unit face width (N/m²)."""
    return details(pair, torque)["mesh"]

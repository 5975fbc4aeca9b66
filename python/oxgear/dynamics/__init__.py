"""Gear dynamics (Rust engine ``gear-dyn``).

* :class:`LumpedPlanetary` and :class:`Modes` — the lumped planetary model and its
  modal analysis.
* :class:`SpurPair` — the flexibly supported spur pair of thesis Chapter 4: Model I
  (K(θ)) and Model II (K(θ, Δd) iterated on the centre distance each step), with
  :class:`SpurResponse` results (``to_xarray``, ``save``/``load``, ``plot``,
  ``to_angle_domain``).
* :class:`PlanetaryModel` — the planetary drive line of thesis Chapter 6 for any
  number of planets (``from_set``: defaults from the geometry, analytic, cracked or
  pin-modulated curves), with :class:`PlanetaryResponse` results (mesh forces per
  planet, fixed-frame transformation, carrier-angle resampling) and drive-line modes;
  :func:`pin_modulation` is a stand-in for the pin-supported ring's modulation.
* :class:`StiffnessTable` — periodic K(θ) curves and K(θ, Δd) tables with spline
  interpolation and an explicit out-of-range policy; :func:`mesh_stiffness_table`
  builds one from ``oxgear.mesh_stiffness`` (analytic now, FE when it lands) at each
  centre distance; :func:`standin_stiffness` is the geometric stand-in.
* :class:`RingModel` — the flexible ring gear under moving planet loads (thesis §6.3):
  supports :class:`Foundation` and :class:`Pins`, :class:`Rayleigh` damping,
  :class:`RingLoads` (arrays, a planetary response, or a synthetic stand-in),
  :class:`RingSensor` (rim displacement, velocity, acceleration, hoop strain) and the
  :class:`RingResponse` result.
"""

from .modes import Modes
from .planetary import LumpedPlanetary

# isort: split
# Spur-pair dynamics (issue 7).
from .results import DOF, AngleDomainSignals, SpurResponse
from .spur import SpurPair
from .tables import STANDIN_SOURCE, StiffnessTable, mesh_stiffness_table, standin_stiffness

# isort: split
# Planetary drive line (issue 8).
from .planetary_model import PlanetaryModel
from .planetary_results import PlanetaryResponse
from .planetary_set import CRACK_LOCATIONS, default_properties, pin_modulation

# isort: split
# Flexible ring (issue 9).
from .ring import QUANTITIES, Foundation, Pins, Rayleigh, RingModel, RingSensor
from .ring_loads import RingLoads
from .ring_response import RingResponse

__all__ = [
    "CRACK_LOCATIONS",
    "DOF",
    "QUANTITIES",
    "STANDIN_SOURCE",
    "AngleDomainSignals",
    "Foundation",
    "LumpedPlanetary",
    "Modes",
    "Pins",
    "PlanetaryModel",
    "PlanetaryResponse",
    "Rayleigh",
    "RingLoads",
    "RingModel",
    "RingResponse",
    "RingSensor",
    "SpurPair",
    "SpurResponse",
    "StiffnessTable",
    "default_properties",
    "mesh_stiffness_table",
    "pin_modulation",
    "standin_stiffness",
]

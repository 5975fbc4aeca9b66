"""oxgear: planetary and spur gearbox mesh stiffness, dynamics and crack diagnostics.

The public names below are a stable contract (see docs/architecture.md); the numerics
run in the Rust engine ``oxgear._oxgear``.
"""

from . import diagnostics, dynamics, errors, fe, predictive, thesis
from ._oxgear import __version__
from .errors import (
    AssemblyError,
    ContactRatioError,
    ConvergenceError,
    CrackError,
    GeometryError,
    InputError,
    InterferenceError,
    InternalError,
    MeshError,
    NumericalError,
    OxgearError,
    PointedToothError,
    RangeError,
    ResourceError,
    UndercutError,
)
from .geometry import (
    STEEL,
    CharacteristicOrders,
    Crack,
    Gear,
    GearPair,
    Material,
    MeshPhases,
    PlanetarySet,
    TipRelief,
)

# isort: split
# Mesh stiffness (issue 6): the shared result, the method dispatch, ISO 6336.
from . import iso6336
from .errors import MethodNotImplementedError
from .stiffness import MeshStiffness, mesh_stiffness

# isort: split
# The whole planetary set in FE (issue 5).
from .planetary_stiffness import PlanetaryStiffness, planetary_stiffness

# isort: split
# Study runner (issue 11): studies, reports and sweeps on any Executor.
from . import study
from .study import sweep

__all__ = [
    "STEEL",
    "AssemblyError",
    "CharacteristicOrders",
    "ContactRatioError",
    "ConvergenceError",
    "Crack",
    "CrackError",
    "Gear",
    "GearPair",
    "GeometryError",
    "InputError",
    "InterferenceError",
    "InternalError",
    "Material",
    "MeshError",
    "MeshPhases",
    "NumericalError",
    "OxgearError",
    "PlanetarySet",
    "PointedToothError",
    "RangeError",
    "ResourceError",
    "TipRelief",
    "UndercutError",
    "__version__",
    "diagnostics",
    "dynamics",
    "errors",
    "fe",
    "predictive",
    "thesis",
]
__all__ += ["MeshStiffness", "MethodNotImplementedError", "iso6336", "mesh_stiffness"]
__all__ += ["PlanetaryStiffness", "planetary_stiffness"]
__all__ += ["study", "sweep"]

"""The stages of the study pipeline and the default pipeline.

The default pipeline holds the stages this build implements. The stages of the
thesis chain that other work will add are listed in :data:`PLANNED_STAGES`: the
report names them with what they will add. To plug one in, write its
:class:`~oxgear.study.stage.Stage` (see that module) and insert it into
:data:`DEFAULT_STAGES` before ``diagnostics`` (which analyses every signal its
units declare).
"""

from __future__ import annotations

from ..pipeline import Pipeline, PlannedStage
from .diagnostics import DIAGNOSTICS
from .dynamics import DYNAMICS
from .geometry import GEOMETRY
from .phasing import PHASING
from .ring import RING
from .separation import SEPARATION
from .spur_dynamics import SPUR_DYNAMICS
from .stiffness import STIFFNESS

#: The stages of this build, in execution order.
DEFAULT_STAGES = (
    GEOMETRY,
    STIFFNESS,
    PHASING,
    SPUR_DYNAMICS,
    DYNAMICS,
    RING,
    SEPARATION,
    DIAGNOSTICS,
)

#: Stages of the thesis chain not in this build yet.
PLANNED_STAGES = (
    PlannedStage(
        "fe_stiffness",
        "FE contact mesh stiffness",
        'stiffness.method = "fe": the FE contact solution (thesis Ch. 3, 5) in place of '
        'the analytical curves, through oxgear.mesh_stiffness(method="fe")',
    ),
)

#: Every known stage by name (``oxgear report`` finds a folder's stages here).
STAGES = {s.name: s for s in DEFAULT_STAGES}


def default_pipeline() -> Pipeline:
    return Pipeline(DEFAULT_STAGES, PLANNED_STAGES)


__all__ = ["DEFAULT_STAGES", "PLANNED_STAGES", "STAGES", "default_pipeline"]

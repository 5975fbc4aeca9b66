"""The 2-D finite-element core: meshes of gear bodies, one static load case, VTU
output and matplotlib plots.

The mesh is the mapped, structured quadratic mesh of ``gear-fe`` (8-node quadrilaterals,
6-node quarter-point triangles at a crack tip): per tooth an involute region, a
transition region under the root and the body band down to the bore (external gears)
or out to the rim (internal gears, optionally with pin holes). Teeth meshed "in
detail" use the refinement ``level``; the others are meshed coarsely but exactly on
their outline, which does not change the compliance of the detailed teeth (see
docs/validation.md). Lengths in metres, forces in newtons, stresses in pascals.

Example
-------
>>> import oxgear as ox
>>> from oxgear import fe
>>> mesh = fe.GearMesh(ox.thesis.sun(), level=2)
>>> node, normal = mesh.nearest_flank_node(tooth=0, side="left", radius=mesh.gear.pitch_radius)
>>> sol = mesh.solve([(node, *(-1000.0 * normal))], support="rigid_hub")
>>> bool(sol.von_mises.max() > 0)
True
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from . import _oxgear
from . import _validate as v
from .errors import InputError
from .geometry import Crack, Gear, Material

__all__ = ["GearMesh", "PinHole", "StaticSolution"]

MM = 1e3
SUPPORTS = ("rigid_hub", "clamped", "pins")


@dataclass(frozen=True)
class PinHole:
    """A pin hole of a ring rim: centre (m, gear frame), radius (m), node ids."""

    center: tuple[float, float]
    radius: float
    nodes: np.ndarray


class GearMesh:
    """The FE mesh of one gear body.

    Parameters
    ----------
    gear : Gear
        The gear (external or internal).
    level : int
        Refinement level, 1 (coarse) to 8; divisions grow linearly with it.
    detail : None, "all" or iterable of int
        Teeth meshed at ``level``: None gives the five teeth around tooth 0 (and the
        cracked tooth), "all" every tooth, or explicit tooth indices.
    crack : Crack, optional
        A straight root crack from the 30° fillet tangent point of ``crack_flank``.
    crack_flank : {"left", "right"}
        "left" is the flank at x < 0 in the gear frame (tooth centre line on +y), the
        driving flank of a counter-clockwise driver in :class:`~oxgear.GearPair`.
    quarter_point : bool
        Quarter-point 6-node triangles around the crack tip.
    pins : int or sequence of float, optional
        Pin holes through the rim of an internal gear: a count (equally spaced, the
        first on tooth 0's centre line) or the angles in degrees (counter-clockwise
        from tooth 0's centre line).
    pin_radius : float
        Hole radius (m); the thesis's holes are about 10 mm in diameter.
    pin_circle_radius : float, optional
        Radius of the pin circle; default the rim mid-circle (root + outer) / 2.
    transition_depth : float, optional
        Depth of the transition band below the root circle (m); default automatic.
    """

    def __init__(
        self,
        gear: Gear,
        level: int = 3,
        detail: str | Iterable[int] | None = None,
        crack: Crack | None = None,
        crack_flank: str = "left",
        quarter_point: bool = False,
        pins: int | Sequence[float] | None = None,
        pin_radius: float = 5e-3,
        pin_circle_radius: float | None = None,
        transition_depth: float | None = None,
    ):
        if not isinstance(gear, Gear):
            raise InputError(f"gear = {gear!r}: must be an oxgear.Gear")
        level = v.integer("level", level, lo=1, hi=8)
        v.choice("crack_flank", crack_flank, ("left", "right"))
        all_teeth, teeth = False, None
        if isinstance(detail, str):
            v.choice("detail", detail, ("all",))
            all_teeth = True
        elif detail is not None:
            if isinstance(detail, np.ndarray) and detail.ndim != 1:
                raise InputError(f"detail: must be 1-dimensional, got shape {detail.shape}")
            try:
                items = list(detail)
            except TypeError:
                raise InputError(
                    f"detail = {detail!r}: must be None, 'all' or an iterable of tooth indices"
                ) from None
            teeth = [v.integer("detail tooth", t, lo=0, hi=gear.teeth - 1) for t in items]
        quarter_point = v.flag("quarter_point", quarter_point)
        crack_arg = None
        if crack is not None:
            if not isinstance(crack, Crack):
                raise InputError(f"crack = {crack!r}: must be an oxgear.Crack")
            crack_arg = (crack.length, crack.angle_deg, crack.tooth, crack_flank)
        pins_arg = None
        if pins is not None:
            if isinstance(pins, (int, np.integer)) and not isinstance(pins, bool):
                n = v.integer("pins", pins, lo=1)
                angles = [360.0 * k / n for k in range(n)]
            else:
                angles = [float(a) for a in v.finite_array("pins", pins, ndim=1)]
            pins_arg = (
                angles,
                v.positive("pin_radius", pin_radius),
                v.optional_positive("pin_circle_radius", pin_circle_radius),
            )
        self.gear = gear
        self.crack = crack
        self._core = _oxgear.GearMesh(
            gear._core,
            level,
            all_teeth,
            teeth,
            crack_arg,
            quarter_point,
            pins_arg,
            v.optional_positive("transition_depth", transition_depth),
        )

    level = property(lambda self: self._core.level)
    n_nodes = property(lambda self: self._core.n_nodes)
    n_elements = property(lambda self: self._core.n_elements)
    n_dofs = property(lambda self: self._core.n_dofs, doc="2 x number of nodes.")

    @property
    def nodes(self) -> np.ndarray:
        """Node coordinates (n, 2) in the gear frame (m)."""
        return self._core.nodes

    @property
    def elements(self) -> np.ndarray:
        """Connectivity (e, 8): Q8 corners then mid-sides, counter-clockwise; the rows
        of 6-node triangles end with two -1."""
        return self._core.elements

    @property
    def element_node_counts(self) -> np.ndarray:
        return self._core.element_nodes_count

    @property
    def regions(self) -> np.ndarray:
        """Region per element: 0 tooth, 1 transition, 2 body band, 3 pin-hole ring."""
        return self._core.regions

    @property
    def element_teeth(self) -> np.ndarray:
        """Tooth index per element (-1 in the body)."""
        return self._core.element_teeth

    @property
    def detailed_teeth(self) -> list[int]:
        return self._core.detailed_teeth

    @property
    def support_nodes(self) -> np.ndarray:
        """Bore nodes (external gear) or rim outer-circle nodes (internal gear)."""
        return self._core.support_nodes

    @property
    def pins(self) -> list[PinHole]:
        return [PinHole(c, r, n) for c, r, n in self._core.pins()]

    @property
    def crack_seam(self) -> dict | None:
        """The crack's node pairs (root side, tooth side), tip node, mouth and tip
        positions and unit normal, or None."""
        return self._core.crack()

    def quality(self) -> dict:
        """Element quality: minimum Jacobian ratio (quarter-point elements excluded),
        maximum aspect ratio, corner angles, counts and per-element arrays."""
        return self._core.quality()

    def flank(self, tooth: int, side: str = "left") -> tuple[np.ndarray, np.ndarray]:
        """Node ids of one flank from the root split point to the tip corner and their
        outward unit normals (m, 2)."""
        v.choice("side", side, ("left", "right"))
        return self._core.flank(v.integer("tooth", tooth, lo=0), side)

    def nearest_flank_node(self, tooth: int, side: str, radius: float) -> tuple[int, np.ndarray]:
        """The flank node closest to ``radius`` and its outward normal."""
        nodes, normals = self.flank(tooth, side)
        r = np.hypot(*self.nodes[nodes].T)
        k = int(np.argmin(np.abs(r - v.positive("radius", radius))))
        return int(nodes[k]), normals[k]

    def solve(
        self,
        forces,
        support: str = "rigid_hub",
        material: Material | None = None,
        thickness: float | None = None,
        plane_strain: bool = False,
        pin_stiffness: float | None = None,
    ) -> StaticSolution:
        """Static displacement and stress under nodal forces.

        Parameters
        ----------
        forces : array_like (k, 3)
            Rows (node, fx, fy) in N.
        support : {"rigid_hub", "clamped", "pins"}
            "rigid_hub": the support circle (bore or rim) tied to a clamped rigid pilot;
            "clamped": every support node fixed; "pins": every pin hole tied to a rigid
            pilot, held, or on a spring Kxx = Kyy = ``pin_stiffness`` (N/m).
        material : Material, optional
            Default the gear's material.
        thickness : float, optional
            Default the face width.
        """
        v.choice("support", support, SUPPORTS)
        f = v.finite_array("forces", forces, ndim=2)
        if f.shape[1] != 3:
            raise InputError(f"forces: must have shape (k, 3) (node, fx, fy), got {f.shape}")
        nodes = f[:, 0]
        bad = (nodes < 0) | (nodes >= self.n_nodes) | (nodes != np.round(nodes))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise InputError(
                f"forces[{i}, 0] = {nodes[i]:.6g}: must be a node index, an integer in "
                f"[0, {self.n_nodes})"
            )
        mat = self.gear.material if material is None else material
        if not isinstance(mat, Material):
            raise InputError(f"material = {v.describe(mat)}: must be an oxgear.Material")
        # Thickness range: from a micrometre (thinner is no gear) to 10 m (no gear face
        # is wider); a thickness of 1e300 m overflows the stiffness matrix.
        t = (
            self.gear.face_width
            if thickness is None
            else v.real("thickness", thickness, lo=1e-6, hi=10.0)
        )
        plane_strain = v.flag("plane_strain", plane_strain)
        k = None if pin_stiffness is None else v.positive("pin_stiffness", pin_stiffness)
        out = _oxgear.solve_static(
            self._core, f, mat.youngs_modulus, mat.poisson_ratio, t, plane_strain, support, k
        )
        return StaticSolution(
            mesh=self,
            displacement=out["displacement"],
            von_mises=out["von_mises"],
            stress=out["stress"],
            pilots=out["pilots"],
            timings=dict(out["timings"]),
            crack_openings=out.get("crack_openings"),
            crack_interpenetrating=out.get("crack_interpenetrating", 0),
        )

    def write_vtu(self, path: str | os.PathLike, solution: StaticSolution | None = None) -> None:
        """Write the mesh (and a solution's displacement and von Mises stress) as VTU
        for ParaView."""
        if solution is None:
            _oxgear.write_mesh_vtu(self._core, os.fspath(path))
        else:
            _oxgear.write_mesh_vtu(
                self._core, os.fspath(path), solution.displacement, solution.von_mises
            )

    def plot(self, ax=None, field=None, displacement=None, scale: float | None = None, **kwargs):
        """Draw the element edges (mm) and optionally a nodal ``field`` (n,) in colour,
        on the shape deformed by ``scale`` x ``displacement``; returns the Axes."""
        return _plot_mesh(
            self, ax=ax, field=field, displacement=displacement, scale=scale, **kwargs
        )

    def __repr__(self):
        return (
            f"GearMesh({self.gear.teeth} teeth, level {self.level}, {self.n_nodes} nodes, "
            f"{self.n_elements} elements)"
        )


@dataclass
class StaticSolution:
    """Displacements (n, 2) m, nodal von Mises stress (n,) and stress components
    (n, 3: xx, yy, xy) Pa (extrapolated from the sampling points, averaged over the
    elements at a node), pilot motions (p, 3) (ux, uy, rotz), phase timings (s) and, for
    a cracked mesh, the crack-face openings (m; negative would be interpenetration) and
    the count of overlapping face pairs."""

    mesh: GearMesh
    displacement: np.ndarray
    von_mises: np.ndarray
    stress: np.ndarray
    pilots: np.ndarray
    timings: dict = field(default_factory=dict)
    crack_openings: np.ndarray | None = None
    crack_interpenetrating: int = 0

    def plot(self, ax=None, field: str = "von_mises", scale: float | None = None, **kwargs):
        """Colour plot of "von_mises" or "displacement" (magnitude) on the deformed
        mesh (``scale`` None: deformation shown at 5 % of the gear size)."""
        v.choice("field", field, ("von_mises", "displacement"))
        values = self.von_mises if field == "von_mises" else np.hypot(*self.displacement.T)
        return _plot_mesh(
            self.mesh,
            ax=ax,
            field=values,
            displacement=self.displacement,
            scale=scale,
            label="von Mises stress (MPa)" if field == "von_mises" else "|u| (µm)",
            field_scale=1e-6 if field == "von_mises" else 1e6,
            **kwargs,
        )

    def write_vtu(self, path: str | os.PathLike) -> None:
        self.mesh.write_vtu(path, self)


def _element_polygons(elements: np.ndarray) -> list[np.ndarray]:
    """Boundary node order of each element: corner, mid-side, corner, ..."""
    polys = []
    for row in elements:
        if row[-1] < 0:
            polys.append(row[[0, 3, 1, 4, 2, 5]])
        else:
            polys.append(row[[0, 4, 1, 5, 2, 6, 3, 7]])
    return polys


def _plot_mesh(
    mesh,
    ax=None,
    field=None,
    displacement=None,
    scale=None,
    label=None,
    field_scale=1.0,
    edges=True,
    cmap="viridis",
):
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from matplotlib.tri import Triangulation

    if ax is None:
        _, ax = plt.subplots(figsize=(6.0, 6.0), layout="constrained")
    xy = np.array(mesh.nodes, dtype=float)
    if displacement is not None:
        u = np.asarray(displacement, dtype=float)
        if scale is None:
            umax = float(np.max(np.hypot(*u.T))) or 1.0
            size = float(np.ptp(xy[:, 0]))
            scale = 0.05 * size / umax
        xy = xy + scale * u
    polys = _element_polygons(mesh.elements)
    if field is not None:
        f = np.asarray(field, dtype=float) * field_scale
        tris = [(p[0], p[k], p[k + 1]) for p in polys for k in range(1, len(p) - 1)]
        tri = Triangulation(MM * xy[:, 0], MM * xy[:, 1], np.array(tris))
        pc = ax.tripcolor(tri, f, shading="gouraud", cmap=cmap)
        plt.colorbar(pc, ax=ax, label=label or "field")
    if edges:
        verts = [MM * xy[p] for p in polys]
        edges = PolyCollection(verts, facecolors="none", edgecolors="0.3", linewidths=0.3)
        ax.add_collection(edges)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(
        f"{mesh.gear.teeth}-tooth {'internal' if mesh.gear.internal else 'external'} gear: "
        f"{mesh.n_nodes} nodes, level {mesh.level}"
    )
    return ax

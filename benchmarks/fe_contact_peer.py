"""An independent FE of a spur pair's mesh stiffness, the peer of
bench_mesh_stiffness.py: scikit-fem + SciPy, nothing from oxgear's FE or contact code.

* Mesh: each whole gear body (all teeth, bore at the hub radius) triangulated by
  Delaunay from a graded point set: nested lattices around every theoretical contact
  point, from ``h_contact`` (a fraction of the Hertz half-width, so the contact is
  resolved directly) doubling every few cells up to ``h_far``; the exact outline of
  oxgear's gear geometry sampled to the same size function. Quadratic triangles
  (ElementTriP2).
* Body: plane stress, thickness = face width; the bore nodes held (driven) or held
  with the hub rotation as the rigid unknown of the contact problem (driver), as in
  thesis eq. 3.22.
* Contact: node-to-segment, frictionless, exact: the candidate driver surface nodes in
  the fine regions, their rigid gaps along their own normals to the exact driven
  outline, point loads at the nodes and at their projections on the driven surface
  (P2 edge shape functions); compliances by SuperLU solves; the contact problem by
  NNLS on the Cholesky factor of the compliance for a fixed hub rotation, and a
  bisection on the rotation for the torque.

This is slower than oxgear (a new fine mesh and factorisation per position) but it
resolves the contact with elements of about b/8 instead of matching a half-plane
solution: a genuine check of the values.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.optimize as so
import scipy.sparse.linalg as spla
from scipy.spatial import Delaunay
from skfem import Basis, ElementTriP2, ElementVector, MeshTri
from skfem.models.elasticity import linear_elasticity

import oxgear as ox


def rot(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s], [s, c]])


def size_field(x: np.ndarray, centres: np.ndarray, h_contact: float, h_far: float) -> np.ndarray:
    """Target element size: h_contact at the contact points, growing by 35 % of the
    distance, capped at h_far."""
    d = np.min(np.linalg.norm(x[:, None, :] - centres[None, :, :], axis=2), axis=1)
    return np.minimum(h_far, h_contact + 0.35 * d)


def graded_points(gear: ox.Gear, centres: np.ndarray, h_contact: float, h_far: float):
    """A graded point set of the gear body (gear frame) and its bore radius."""
    r_out = gear.tip_radius
    r_bore = gear.hub_radius
    # Outline: sample finely, keep points spaced by the local size.
    fine = gear.outline(min(h_contact, 0.02 * gear.module))
    keep = [0]
    acc = 0.0
    seg = np.linalg.norm(np.diff(fine, axis=0), axis=1)
    h_line = size_field(fine, centres, h_contact, h_far)
    for i in range(1, len(fine)):
        acc += seg[i - 1]
        if acc >= h_line[i]:
            keep.append(i)
            acc = 0.0
    outline = fine[keep[:-1]] if np.allclose(fine[keep[-1]], fine[0]) else fine[keep]
    n_bore = max(24, int(2 * np.pi * r_bore / h_far))
    a = np.linspace(0, 2 * np.pi, n_bore, endpoint=False)
    bore = np.c_[r_bore * np.cos(a), r_bore * np.sin(a)]
    # Interior: nested lattices. Level L has spacing h_contact 2^L over the disc of radius
    # 8 h_contact 2^L around each contact, outside the previous level's disc; the last
    # level, at h_far, covers the body.
    pts = []
    level = 0
    prev_r = 0.0
    while True:
        s = min(h_contact * 2.0**level, h_far)
        if s >= h_far:
            g = np.arange(-r_out, r_out + s, s)
            xx, yy = np.meshgrid(g, g)
            cand = np.c_[xx.ravel(), yy.ravel()]
            cand[:, 0] += 0.5 * s * (np.round(cand[:, 1] / s) % 2)  # hexagonal-ish
            d = np.min(np.linalg.norm(cand[:, None, :] - centres[None], axis=2), axis=1)
            pts.append(cand[d >= prev_r])
            break
        r = 8.0 * s
        for c in centres:
            g = np.arange(-r, r + s, s)
            xx, yy = np.meshgrid(g, g)
            cand = c + np.c_[xx.ravel(), yy.ravel()]
            d = np.min(np.linalg.norm(cand[:, None, :] - centres[None], axis=2), axis=1)
            pts.append(cand[(d < r) & (d >= prev_r)])
        prev_r = r
        level += 1
    inner = np.vstack(pts)
    # Inside the material, away from the outline and the bore (no slivers).
    depth = gear.material_depth(inner)
    rr = np.hypot(inner[:, 0], inner[:, 1])
    h_in = size_field(inner, centres, h_contact, h_far)
    ok = (depth > 0.4 * h_in) & (rr > r_bore + 0.4 * h_in) & (rr < r_out)
    inner = inner[ok]
    return np.vstack([outline, bore, inner]), r_bore


def body_mesh(gear: ox.Gear, centres: np.ndarray, h_contact: float, h_far: float):
    pts, r_bore = graded_points(gear, centres, h_contact, h_far)
    tri = Delaunay(pts)
    t = tri.simplices

    # Keep triangles whose centroid and edge midpoints lie in the material. A chord of
    # the bore polygon has its midpoint at r_bore cos(pi / n_bore); a chord along a
    # concave part of the outline (the root fillets) lies outside the material by its
    # sagitta, well below h_far / 50 for these sizes, while an edge across a tooth gap
    # is millimetres outside.
    n_bore = max(24, int(2 * np.pi * r_bore / h_far))
    r_chord = r_bore * np.cos(np.pi / n_bore) * (1 - 1e-9)

    def inside(x, tol):
        r = np.hypot(x[:, 0], x[:, 1])
        return (gear.material_depth(x) > -tol) & (r > r_chord)

    keep = inside(pts[t].mean(axis=1), 1e-12)
    for a, b in ((0, 1), (1, 2), (2, 0)):
        keep &= inside(0.5 * (pts[t[:, a]] + pts[t[:, b]]), 0.02 * h_far)
    t = t[keep]
    used = np.unique(t)
    remap = -np.ones(len(pts), dtype=int)
    remap[used] = np.arange(len(used))
    mesh = MeshTri(pts[used].T, remap[t].T)
    return mesh, r_bore


@dataclass
class Body:
    basis: Basis
    lu: object
    free: np.ndarray
    surf_nodes: np.ndarray  # DOF-location index (x DOF) of surface nodes
    surf_xy: np.ndarray
    facets: np.ndarray  # (n, 3): x DOFs of facet end, mid, end nodes
    ndof: int


def build_body(gear: ox.Gear, centres: np.ndarray, h_contact: float, h_far: float) -> Body:
    mesh, r_bore = body_mesh(gear, centres, h_contact, h_far)
    basis = Basis(mesh, ElementVector(ElementTriP2()), intorder=4)
    mat = gear.material
    e, nu, t = mat.youngs_modulus, mat.poisson_ratio, gear.face_width
    mu = e / (2 * (1 + nu))
    lam_ps = e * nu / (1 - nu * nu)  # plane-stress Lame constant
    k = (t * linear_elasticity(lam_ps, mu).assemble(basis)).tocsr()
    bore = basis.get_dofs(lambda x: np.hypot(x[0], x[1]) < r_bore * (1 + 1e-6)).all()
    free = np.setdiff1d(np.arange(basis.N), bore)
    lu = spla.splu(k[free][:, free].tocsc())
    # Boundary facets (outside the bore) and their P2 nodes (x DOFs).
    bf = mesh.boundary_facets()
    fv = mesh.facets[:, bf]
    mid = 0.5 * (mesh.p[:, fv[0]] + mesh.p[:, fv[1]])
    outer = np.hypot(mid[0], mid[1]) > r_bore * (1 + 1e-6)
    bf, fv = bf[outer], fv[:, outer]
    xd_v = basis.nodal_dofs[0]
    xd_f = basis.facet_dofs[0]
    facets = np.c_[xd_v[fv[0]], xd_f[bf], xd_v[fv[1]]]
    nodes = np.unique(facets.ravel())
    return Body(
        basis=basis,
        lu=lu,
        free=free,
        surf_nodes=nodes,
        surf_xy=basis.doflocs[:, nodes].T,
        facets=facets,
        ndof=basis.N,
    )


def compliance(body: Body, loads: list[list[tuple[int, np.ndarray]]]) -> np.ndarray:
    """C[i, j]: displacement work-conjugate to load i under load j; each load is a list
    of (x DOF, force vector)."""
    n = len(loads)
    b = np.zeros((body.ndof, n))
    for j, terms in enumerate(loads):
        for xd, f in terms:
            b[xd, j] += f[0]
            b[xd + 1, j] += f[1]
    x = np.zeros_like(b)
    x[body.free] = body.lu.solve(b[body.free])
    return b.T @ x


def outward_normal(gear: ox.Gear, p: np.ndarray, eps: float = 1e-7) -> np.ndarray:
    ex, ey = np.array([eps, 0.0]), np.array([0.0, eps])
    gx = gear.material_depth(p + ex) - gear.material_depth(p - ex)
    gy = gear.material_depth(p + ey) - gear.material_depth(p - ey)
    g = np.c_[gx, gy]
    return -g / np.linalg.norm(g, axis=1)[:, None]


def ray_gap(gear, to_local, p, n, t_max):
    """Distance along n from pair-frame p to the surface of `gear` (bisection), or inf."""
    f = lambda t: gear.material_depth(to_local(p + t * n)[None])[0]  # noqa: E731
    lo, hi = -t_max, t_max
    flo, fhi = f(lo), f(hi)
    if not (flo < 0 < fhi or fhi < 0 < flo):
        return np.inf
    for _ in range(60):
        m = 0.5 * (lo + hi)
        fm = f(m)
        if (fm < 0) == (flo < 0):
            lo, flo = m, fm
        else:
            hi = m
    return 0.5 * (lo + hi)


def facet_load(body: Body, q: np.ndarray, f: np.ndarray):
    """Point force f at q on the nearest boundary facet (P2 edge shape functions)."""
    xy = body.basis.doflocs
    a, _, b = (xy[:, body.facets[:, k]].T for k in range(3))
    ab = b - a
    s = np.clip(np.einsum("ij,ij->i", q - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
    d = np.linalg.norm(a + s[:, None] * ab - q, axis=1)
    i = int(np.argmin(d))
    xi = 2 * s[i] - 1
    shp = (0.5 * xi * (xi - 1), 1 - xi * xi, 0.5 * xi * (xi + 1))
    return [(int(body.facets[i, k]), shp[k] * f) for k in range(3)]


def solve_contact(c, g0, h, torque):
    """min 1/2 x C x + g0 x, x >= 0, h x = T: NNLS per hub rotation, bisection on it."""
    c = 0.5 * (c + c.T)
    lc = sla.cholesky(c, lower=True)

    def forces(phi):
        b = g0 - h * phi  # gap before elastic deformation
        # 1/2 x C x + b x = 1/2 |L^T x + L^-1 b|^2 + const
        rhs = -sla.solve_triangular(lc, b, lower=True)
        x, _ = so.nnls(lc.T, rhs, maxiter=50 * len(b))
        return x

    ok = h > 0
    lo = np.min(g0[ok] / h[ok])
    hi = lo + 1e-3
    while h @ forces(hi) < torque:
        hi = lo + 2 * (hi - lo)
    for _ in range(100):
        m = 0.5 * (lo + hi)
        if h @ forces(m) < torque:
            lo = m
        else:
            hi = m
        if hi - lo < 1e-13 * abs(hi):
            break
    phi = 0.5 * (lo + hi)
    return phi, forces(phi), np.min(g0[ok] / h[ok])


def peer_stiffness(
    pair: ox.GearPair,
    theta: float,
    torque: float,
    h_contact: float | None = None,
    h_far: float | None = None,
    window: float = 4.0,
) -> dict:
    """Torsional mesh stiffness T / (phi - phi0) at driver rotation theta (rad from the
    pitch point). ``h_contact`` defaults to an eighth of the single-pair Hertz
    half-width, ``h_far`` to m/4; candidate nodes lie within ``window`` half-widths of
    each theoretical contact point."""
    t0 = time.perf_counter()
    g1, g2 = pair.driver, pair.driven
    m = g1.module
    rb = g1.base_radius
    e_star = 1 / ((1 - 0) / g1.material.youngs_modulus + 1 / g2.material.youngs_modulus)
    r1, r2 = (g.base_radius * np.tan(pair.operating_pressure_angle) for g in (g1, g2))
    rr = r1 * r2 / (r1 + r2)
    b_h = np.sqrt(4 * (torque / rb / g1.face_width) * rr / (np.pi * e_star))
    h_contact = b_h / 8 if h_contact is None else h_contact
    h_far = m / 4 if h_far is None else h_far
    # Theoretical contact points of the pairs on the path (pair frame).
    d = np.asarray(pair._core.line_of_action_direction)
    pp = np.array([0.0, pair._core.operating_pitch_radius[0]])
    s_a, s_e = pair.path_of_contact
    pb = g1.base_pitch
    s0 = rb * theta
    ss = [s0 - k * pb for k in range(-3, 4) if s_a - 1e-12 <= s0 - k * pb <= s_e + 1e-12]
    pts = np.array([pp + s * d for s in ss])
    (c1x, c1y, a1), (c2x, c2y, a2) = pair._core.placement(theta)
    c1, c2 = np.array([c1x, c1y]), np.array([c2x, c2y])
    to1 = lambda p: (p - c1) @ rot(a1)  # noqa: E731  pair -> gear frame (row vectors)
    to2 = lambda p: (p - c2) @ rot(a2)  # noqa: E731
    body1 = build_body(g1, to1(pts), h_contact, h_far)
    body2 = build_body(g2, to2(pts), h_contact, h_far)
    t_mesh = time.perf_counter() - t0
    # Candidate driver surface nodes near the contacts.
    xy1 = body1.surf_xy @ rot(a1).T + c1
    near = np.min(np.linalg.norm(xy1[:, None] - pts[None], axis=2), axis=1) < window * b_h
    cand = body1.surf_nodes[near]
    p_c = xy1[near]
    n_loc = outward_normal(g1, to1(p_c))
    n_c = n_loc @ rot(a1).T
    gaps = np.array(
        [ray_gap(g2, to2, p, n, 20 * b_h + 0.05 * m) for p, n in zip(p_c, n_c, strict=True)]
    )
    ok = np.isfinite(gaps)
    cand, p_c, n_c, n_loc, gaps = cand[ok], p_c[ok], n_c[ok], n_loc[ok], gaps[ok]
    q_c = p_c + gaps[:, None] * n_c
    loads1 = [[(int(xd), nl)] for xd, nl in zip(cand, n_loc, strict=True)]
    loads2 = [facet_load(body2, to2(q), nn @ rot(a2)) for q, nn in zip(q_c, n_c, strict=True)]
    c = compliance(body1, loads1) + compliance(body2, loads2)
    lever = p_c[:, 0] * n_c[:, 1] - p_c[:, 1] * n_c[:, 0]
    phi, x, phi0 = solve_contact(c, gaps, lever, torque)
    return {
        "torsional": torque / (phi - phi0),
        "nodes": (body1.basis.mesh.p.shape[1], body2.basis.mesh.p.shape[1]),
        "dofs": (body1.ndof, body2.ndof),
        "candidates": len(cand),
        "loaded": int(np.sum(x > 0)),
        "h_contact": h_contact,
        "seconds_mesh_factorize": t_mesh,
        "seconds": time.perf_counter() - t0,
    }


if __name__ == "__main__":
    p = ox.thesis.sun_planet_pair()
    for th in (0.0, 0.5 * p.mesh_cycle):
        r = peer_stiffness(p, th, 100.0)
        print(f"theta {np.degrees(th):.3f} deg: {r}")

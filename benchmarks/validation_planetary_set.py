"""Thesis Table 3.2 with the FE of the whole set: our FE, our predictive model (eqs.
3.39-3.42 from our FE sub-system curves) and the thesis's FE and analytical values,
at the pitch point and at the double-contact point (half a mesh cycle later).

Run: python benchmarks/validation_planetary_set.py [accuracy]  (writes a Markdown
table to stdout and docs/figures/planetary_set_table32.json)."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

import oxgear as ox
from oxgear import predictive as pr
from oxgear import thesis

ACC = sys.argv[1] if len(sys.argv) > 1 else "default"
P = 8  # positions over one mesh cycle: 0 = pitch point, P/2 = 1.82 deg (double contact)
ps = thesis.planetary_set(face_width=1e-3)  # the thesis's unit plane-stress thickness
r = pr.Ratios.of(ps)
kw = {"positions": P, "cycles": 1, "accuracy": ACC}

t0 = time.perf_counter()
sp = ox.planetary_stiffness(ps, torque=100.0, subsystem="sun_planet", **kw)
rp = ox.planetary_stiffness(ps, torque=100.0 * r.u_sp, subsystem="ring_planet", **kw)
runs = {
    "branch_sun": ox.planetary_stiffness(ps, torque=100.0, subsystem="branch", **kw),
    "overall_sun": ox.planetary_stiffness(ps, torque=300.0, **kw),
    "branch_carrier": ox.planetary_stiffness(
        ps, torque=100.0 * r.u_sc, subsystem="branch", input="carrier", **kw
    ),
    "overall_carrier": ox.planetary_stiffness(ps, torque=300.0 * r.u_sc, input="carrier", **kw),
}
seconds = time.perf_counter() - t0
kc = runs["overall_sun"].meta["carrier"]["arm_stiffness"]
branch_pred = pr.branch_stiffness(sp.torsional, rp.torsional, kc, r)
_, overall_pred = pr.overall_stiffness(
    ps,
    (sp.mesh_angle[:, 0], sp.torsional),
    (rp.mesh_angle[:, 0], rp.torsional),
    kc,
    carrier_angle=runs["overall_sun"].angle,
)
pred = {
    "branch_sun": branch_pred,
    "overall_sun": overall_pred,
    # Same flanks as the reducer: the carrier view is u_sc^2 times the sun view (3.38).
    "branch_carrier": r.u_sc**2 * branch_pred,
    "overall_carrier": r.u_sc**2 * overall_pred,
}
# Thesis Table 3.2 (kN·m/rad): (FE, analytical) at the pitch point and at the
# double-contact point; the thesis's multiplier positions are shifted by 1.8 deg.
THESIS = {
    "branch_sun": ((34.6, 34.4), (39.8, 38.3)),
    "overall_sun": ((103.2, 102.6), (115.0, 118.0)),
    "branch_carrier": ((1130.0, 1120.0), (1300.0, 1250.0)),
    "overall_carrier": ((3330.0, 3370.0), (3710.0, 3750.0)),
}
LABEL = {
    "branch_sun": "Single branch, reducer, flexible arm (100 N·m)",
    "overall_sun": "Three planets, sun input (300 N·m)",
    "branch_carrier": "Single branch, multiplier, flexible arm (571 N·m)",
    "overall_carrier": "Three planets, carrier input (1714 N·m)",
}
rows = []
print(
    "| case | location | our FE | our predictive | FE vs predictive | thesis FE | "
    "thesis analytical | our FE vs thesis FE |"
)
print("|---|---|---|---|---|---|---|---|")
for key, res in runs.items():
    for (loc, i), (t_fe, t_an) in zip(
        (("pitch point", 0), ("double contact", P // 2)), THESIS[key], strict=True
    ):
        fe = res.torsional[i] / 1e3
        pv = pred[key][i] / 1e3
        rows.append(
            {
                "case": key,
                "location": loc,
                "angle_deg": float(np.degrees(res.angle[i])),
                "fe": fe,
                "predictive": pv,
                "thesis_fe": t_fe,
                "thesis_analytical": t_an,
                "pairs": res.mesh_pairs[i].tolist(),
            }
        )
        print(
            f"| {LABEL[key]} | {loc} ({np.degrees(res.angle[i]):.2f}°) | {fe:.4g} | {pv:.4g} | "
            f"{100 * (pv / fe - 1):+.1f} % | {t_fe:.4g} | {t_an:.4g} | "
            f"{100 * (fe / t_fe - 1):+.1f} % |"
        )
print(
    f"\nsub-systems: K_sp {sp.torsional[[0, P // 2]] / 1e3} kN·m/rad (sun hub), "
    f"K_rp {rp.torsional[[0, P // 2]] / 1e3} (planet hub); arm {kc:.4g} N·m/rad"
)
print(f"accuracy {ACC}, {seconds:.0f} s for the six runs of {P} positions")
out = Path(__file__).resolve().parents[1] / "docs" / "figures" / "planetary_set_table32.json"
out.write_text(
    json.dumps(
        {
            "accuracy": ACC,
            "rows": rows,
            "k_sp": (sp.torsional / 1e3).tolist(),
            "k_rp": (rp.torsional / 1e3).tolist(),
            "overall_fe": (runs["overall_sun"].torsional / 1e3).tolist(),
            "overall_pred": (overall_pred / 1e3).tolist(),
            "seconds": seconds,
        },
        indent=1,
    )
)

"""Stage ``geometry``: the gears in mesh, contact ratios, mesh phases (thesis Ch. 3),
the characteristic orders and frequencies at the operating point (Ch. 7) and the
spur pair at increased centre distance (Ch. 4).

One unit, ``set``; output ``summary`` (JSON).
"""

from __future__ import annotations

from .. import model
from ..stage import Stage, StageData, Unit


def plan(cfg, upstream) -> list[Unit]:
    params = cfg.subset("gear_set", "material", "operating", "spur_pair")
    return [Unit("set", params)]


def compute(unit: Unit, inputs) -> dict:
    v = unit.params
    ps = model.planetary_set(v)
    speed = model.carrier_speed(v)
    summary = ps.summary()
    summary["carrier_speed"] = speed
    summary["frequencies_hz"] = ps.frequencies(speed).as_dict()
    spur = []
    if v["spur_pair"]["enabled"]:
        for dd in v["spur_pair"]["center_distance_offsets"]:
            p = model.spur_pair(v, dd)
            spur.append({"offset": dd} | p.summary())
    summary["spur_pair"] = spur
    return {"summary": summary}


def summarize(cfg, data: StageData) -> dict:
    s = data["set"]["summary"]
    out = {
        "carrier_speed": s["carrier_speed"],
        "sun_speed": s["carrier_speed"] * s["ratio_sun_to_carrier"],
        "mesh_frequency_hz": s["frequencies_hz"]["mesh"],
        "contact_ratio.sun_planet": s["sun_planet"]["contact_ratio"],
        "contact_ratio.planet_ring": s["planet_ring"]["contact_ratio"],
        "mesh_phases.sun": s["mesh_phases"]["sun"],
        "mesh_phases.ring": s["mesh_phases"]["ring"],
        "mesh_phases.ring_sun": s["mesh_phases"]["ring_sun"],
    }
    for name in ("sun_fault", "planet_fault", "ring_fault", "planet_pass"):
        out[f"orders.{name}"] = s["orders"][name]
    for sp in s["spur_pair"]:
        out[f"spur_pair.contact_ratio.offset_{sp['offset'] * 1e3:g}mm"] = sp["contact_ratio"]
    return out


def findings(cfg, data: StageData, numbers: dict) -> list[str]:
    s = data["set"]["summary"]
    t, ph = s["teeth"], s["mesh_phases"]
    in_phase = not any(ph["sun"]) and not any(ph["ring"])
    return [
        f"The {t['sun']}/{t['planet']}/{t['ring']} set with {s['n_planets']} planets runs at "
        f"{s['carrier_speed']:.4g} rad/s carrier ({numbers['geometry.sun_speed']:.4g} rad/s sun) "
        f"with {cfg['operating.input_torque']:g} N·m on the sun; mesh frequency "
        f"{s['frequencies_hz']['mesh']:.4g} Hz (carrier order {s['orders']['mesh']:g}); contact "
        f"ratios {s['sun_planet']['contact_ratio']:.4f} (sun–planet) and "
        f"{s['planet_ring']['contact_ratio']:.4f} (planet–ring); "
        + (
            "all meshes in phase."
            if in_phase
            else f"mesh phases γ_sn = {ph['sun']}, γ_rn = {ph['ring']}."
        )
    ]


def render(rep, cfg, data: StageData, numbers: dict) -> None:
    import matplotlib.pyplot as plt

    s = data["set"]["summary"]
    v = cfg.to_dict()
    ps = cfg.planetary_set()
    t = s["teeth"]
    rep.heading("Geometry and kinematics")
    how = (
        "given"
        if cfg["operating.carrier_speed"]
        else f"torque balance with the load T = {cfg['operating.load_coefficient']:g}·ω²"
    )
    angles = ", ".join(f"{a:g}°" for a in s["planet_angles_deg"])
    rep.paragraph(
        f"Planetary set {t['sun']}/{t['planet']}/{t['ring']} with {s['n_planets']} planets at "
        f"{angles}, module {cfg['gear_set.module'] * 1e3:g} mm, face width "
        f"{cfg['gear_set.face_width'] * 1e3:g} mm; ring held, "
        f"{cfg['operating.input_torque']:g} N·m on the sun. Carrier speed "
        f"{s['carrier_speed']:.4g} rad/s ({how}), sun {numbers['geometry.sun_speed']:.4g} rad/s."
    )
    rows = [
        [name, p["center_distance"] * 1e3, p["operating_pressure_angle_deg"], p["contact_ratio"]]
        for name, p in (("sun–planet", s["sun_planet"]), ("planet–ring", s["planet_ring"]))
    ]
    rep.table(
        ["pair", "centre distance (mm)", "α' (°)", "contact ratio"],
        rows,
        caption="Meshes of the set",
    )
    spur = model.spur_pair(v) if cfg["spur_pair.enabled"] else None
    pairs = [("sun–planet mesh", ps.sun_planet), ("planet–ring mesh", ps.planet_ring)]
    if spur is not None:
        pairs.append((f"spur pair {spur.driver.teeth}/{spur.driven.teeth}", spur))
    fig, axes = plt.subplots(1, len(pairs), figsize=(5.3 * len(pairs), 5.3), layout="constrained")
    for ax, (title, pair) in zip(axes, pairs, strict=True):
        pair.plot(ax=ax)
        ax.set_title(title)
    rep.figure(
        fig,
        "pairs_in_mesh",
        "The meshes at the pitch point: line of action, path of "
        "contact (red), pitch (dashed) and base (dotted) circles",
    )
    fig, ax = plt.subplots(figsize=(7.5, 7.5), layout="constrained")
    ps.plot(ax=ax)
    ax.set_title(f"{t['sun']}/{t['planet']}/{t['ring']}, {s['n_planets']} planets")
    rep.figure(fig, "planetary_sets", "The set assembled from its mesh phases")
    ph = s["mesh_phases"]
    rep.table(
        ["γ_sn (cycles)", "γ_rn (cycles)", "γ_rs (cycles)"],
        [
            [
                ", ".join(f"{x:.4f}" for x in ph["sun"]),
                ", ".join(f"{x:.4f}" for x in ph["ring"]),
                ph["ring_sun"],
            ]
        ],
        caption="Mesh phases (thesis eqs. 3.1–3.16; the derivation of γ_rs is in "
        "docs/validation.md)",
    )
    f = s["frequencies_hz"]
    rows = [[k, s["orders"][k], f[k]] for k in s["orders"]]
    rep.table(
        ["quantity", "order per carrier revolution", f"Hz at {s['carrier_speed']:.4g} rad/s"],
        rows,
        caption="Characteristic orders and frequencies, ring held (thesis eqs. 7.1–7.6)",
    )
    if s["spur_pair"]:
        rep.heading("Spur pair (thesis Ch. 4)", level=3)
        rows = []
        for sp in s["spur_pair"]:
            zone = sp["single_contact_zone_deg"]
            rows.append(
                [
                    sp["offset"] * 1e3,
                    sp["operating_pressure_angle_deg"],
                    sp["contact_ratio"],
                    sp["contact_ratio_thesis_code"],
                    sp["backlash"] * 1e3,
                    "-" if zone is None else zone[1] - zone[0],
                ]
            )
        rep.table(
            [
                "Δd (mm)",
                "α' (°)",
                "contact ratio",
                "contact ratio (thesis code)",
                "backlash (mm)",
                "single-contact zone (°)",
            ],
            rows,
            caption=f"{v['spur_pair']['driver_teeth']}/{v['spur_pair']['driven_teeth']} "
            "pair at increased centre distance (thesis: α' = 21.18°, ε = 1.43 at "
            "Δd = 1.07 mm)",
        )


GEOMETRY = Stage(
    name="geometry",
    title="Geometry and kinematics",
    version="1",
    code=("oxgear.geometry", "oxgear.study.model", "oxgear.study.stages.geometry"),
    plan=plan,
    compute=compute,
    summarize=summarize,
    findings=findings,
    render=render,
    description="gears, meshes, phases, characteristic orders",
)

__all__ = ["GEOMETRY"]

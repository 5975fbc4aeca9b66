"""One pair's mesh stiffness from a small TOML definition (``oxgear stiffness``):
the schema (defaults: the thesis's sun–planet pair), its validation and the files
written (npz, CSV, PNG)."""

from __future__ import annotations

import copy
import csv
import io
import tomllib
import warnings
from pathlib import Path

import numpy as np

from ..errors import GeometryError, InputError
from ..geometry import Crack, Gear, GearPair, Material
from ..results import atomic_write_bytes
from ..stiffness import MeshStiffness, mesh_stiffness
from .config import StudyConfigError
from .schema import Field, Issue, Table, drop_none, to_toml, validate

__all__ = ["PAIR_SCHEMA", "pair_stiffness", "write_pair_stiffness"]


def _gear_table(teeth: int, doc: str) -> Table:
    return Table(
        {
            "teeth": Field("int", teeth, "number of teeth", lo=3, hi=2000),
            "module": Field("float", 10e-3, "module", "m", lo=0.0, lo_open=True),
            "pressure_angle_deg": Field(
                "float", 20.0, "pressure angle", "deg", lo=0.0, hi=45.0, lo_open=True
            ),
            "face_width": Field("float", 17e-3, "face width", "m", lo=0.0, lo_open=True),
            "internal": Field("bool", False, "an internal (ring) gear"),
            "addendum_coef": Field("float", 1.0, "addendum / module", lo=0.0, lo_open=True),
            "dedendum_coef": Field("float", 1.25, "dedendum / module", lo=0.0, lo_open=True),
            "profile_shift_coef": Field("float", 0.0, "profile shift x", lo=-1.0, hi=1.0),
            "cutter_tip_radius_coef": Field(
                "float", 0.38, "cutter tip radius / module", lo=0.0, lo_open=True
            ),
            "tip_round_radius": Field("float", 1e-4, "tip round-off radius", "m", lo=0.0),
            "hub_radius": Field(
                "float", None, "bore radius (external)", "m", lo=0.0, lo_open=True, optional=True
            ),
            "rim_outer_radius": Field(
                "float",
                None,
                "outer rim radius (internal)",
                "m",
                lo=0.0,
                lo_open=True,
                optional=True,
            ),
        },
        doc,
    )


PAIR_SCHEMA = Table(
    {
        "center_distance": Field(
            "float",
            None,
            "operating centre distance (default: zero backlash)",
            "m",
            lo=0.0,
            lo_open=True,
            optional=True,
        ),
        "driver": _gear_table(21, "Driving gear (default: the thesis sun)"),
        "driven": _gear_table(39, "Driven gear (default: the thesis planet)"),
        "material": Table(
            {
                "youngs_modulus": Field(
                    "float", 206e9, "Young's modulus", "Pa", lo=0.0, lo_open=True
                ),
                "poisson_ratio": Field(
                    "float", 0.3, "Poisson's ratio", lo=0.0, hi=0.5, hi_open=True
                ),
                "density": Field("float", 7850.0, "density", "kg/m^3", lo=0.0, lo_open=True),
            },
            "Material of both gears",
        ),
        "crack": Table(
            {
                "gear": Field("str", "driver", "cracked gear", choices=("driver", "driven")),
                "length": Field("float", 5e-3, "crack length", "m", lo=0.0, lo_open=True),
                "angle_deg": Field(
                    "float",
                    60.0,
                    "angle to the tooth centre line",
                    "deg",
                    lo=0.0,
                    hi=90.0,
                    lo_open=True,
                ),
                "tooth": Field("int", 1, "cracked tooth in meshing order", lo=0),
            },
            "A root crack from the 30 deg tangent point (optional)",
            optional=True,
        ),
        "stiffness": Table(
            {
                "method": Field("str", "analytic", "method", choices=("analytic", "fe")),
                "torque": Field("float", 100.0, "driver torque", "N*m", lo=0.0, lo_open=True),
                "positions": Field("int", 108, "positions in total", lo=1, hi=10_000_000),
                "cycles": Field("float", 3.0, "mesh cycles covered", lo=0.0, lo_open=True),
            },
            "What to compute",
        ),
    }
)


def load_pair_doc(path: str | Path | None, overrides: dict, flag_names: dict) -> dict:
    """A validated pair document from an optional TOML file and dotted overrides
    (``flag_names`` maps a key to the command-line flag that set it, for messages)."""
    doc: dict = {}
    source = str(path) if path else "command line"
    if path:
        try:
            doc = tomllib.loads(Path(path).read_text(encoding="utf-8"))
        except OSError as e:
            raise InputError(f"{path}: cannot be read ({e.strerror or e})") from None
        except tomllib.TOMLDecodeError as e:
            raise StudyConfigError([Issue("(file)", f"not valid TOML: {e}")], source) from None
    doc = copy.deepcopy(doc)
    for key, value in overrides.items():
        node = doc
        *parents, last = key.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[last] = value
    values, issues = validate(PAIR_SCHEMA, doc)
    if issues:
        named, seen = [], set()
        for issue in issues:
            flag = flag_names.get(issue.key)
            if flag is None:
                named.append(issue)
            elif (flag, issue.message) not in seen:  # one flag may set several keys
                seen.add((flag, issue.message))
                named.append(Issue(f"{issue.key} ({flag})", issue.message))
        raise StudyConfigError(named, source)
    return values


def _gear(g: dict, mat: Material) -> Gear:
    kw = {k: v for k, v in g.items() if v is not None}
    return Gear(material=mat, **kw)


def pair_stiffness(values: dict) -> tuple[GearPair, MeshStiffness]:
    """Builds the pair of a validated document and computes its stiffness (geometry
    errors name the table that caused them)."""
    mat = Material(**values["material"])
    gears = {}
    for role in ("driver", "driven"):
        try:
            gears[role] = _gear(values[role], mat)
        except GeometryError as e:
            raise StudyConfigError([Issue(role, f": impossible geometry: {e}")]) from None
    try:
        pair = GearPair(gears["driver"], gears["driven"], values["center_distance"])
    except GeometryError as e:
        raise StudyConfigError([Issue("(pair)", f"impossible geometry: {e}")]) from None
    s = values["stiffness"]
    cracks = {}
    c = values["crack"]
    if c is not None:
        cracks[f"{c['gear']}_crack"] = Crack(c["length"], c["angle_deg"], c["tooth"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # kept in the result's meta
        try:
            k = mesh_stiffness(
                pair, s["torque"], s["positions"], s["cycles"], method=s["method"], **cracks
            )
        except GeometryError as e:
            raise StudyConfigError([Issue("crack", f": {e}")]) from None
    return pair, k


def write_pair_stiffness(k: MeshStiffness, values: dict, out: str | Path) -> list[Path]:
    """Writes ``out`` (.npz, exact), the same stem .csv, .png and .toml (the complete
    definition); returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    if out.suffix != ".npz":
        out = out.with_suffix(".npz")
    paths = [k.save(out)]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(
        [
            "angle_deg",
            "torsional_Nm_per_rad",
            "linear_N_per_m",
            "pairs_in_contact",
            "transmission_error_rad",
        ]
    )
    for row in zip(
        np.degrees(k.angle),
        k.torsional,
        k.linear,
        k.pairs_in_contact,
        k.transmission_error,
        strict=True,
    ):
        w.writerow([repr(float(x)) for x in row[:3]] + [int(row[3]), repr(float(row[4]))])
    paths.append(atomic_write_bytes(out.with_suffix(".csv"), buf.getvalue().encode()))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), layout="constrained", sharex=True)
    k.plot(a1, label=f"{k.method}" + (" (cracked)" if k.cracks else ""))
    a1.legend(fontsize="small")
    a1.grid(alpha=0.3)
    k.plot_load_sharing(a2)
    a2.grid(alpha=0.3)
    tmp = out.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    paths.append(out.with_suffix(".png"))
    tmp.replace(paths[-1])
    paths.append(
        atomic_write_bytes(
            out.with_suffix(".toml"),
            to_toml(
                PAIR_SCHEMA, drop_none(values), "oxgear stiffness: the pair of " + out.name
            ).encode(),
        )
    )
    return paths

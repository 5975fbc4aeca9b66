"""``oxgear.study.run``: a study from its definition to an output folder, and
:func:`render_folder`, which renders a saved folder's report again.

Output folder::

    report.md, report.html   the report
    figures/*.png            its figures
    study.toml               the complete study definition (every key)
    results.json             key numbers, stages, units, cache keys and timings
    data/<stage>/<unit>/     every unit's outputs (npz/npy/json) and manifest.json

The folder is assembled next to its destination and moved into place only when
complete: an error or an interrupt leaves the previous folder (or none), never a
partial one. The cache keeps every unit computed so far, so the next run resumes.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import uuid
from dataclasses import dataclass, field
from pathlib import Path

from .. import __version__
from ..errors import InputError
from ..results import atomic_write_bytes
from .cache import Cache
from .config import StudyConfig
from .pipeline import Execution, Pipeline, PlannedStage
from .render import render_report
from .stage import StageData, Unit, UnitData
from .store import load_outputs

__all__ = ["StudyResult", "render_folder", "run"]

RESULTS = "results.json"


@dataclass
class StudyResult:
    """What :func:`run` returns: where things are and the key numbers
    (``result["stiffness.sun_planet.sun.max_loss"]``)."""

    out_dir: Path | None
    numbers: dict
    stages: dict[str, dict]
    config: StudyConfig
    execution: Execution | None = field(default=None, repr=False)
    #: The report's figures with their axes labels and legends (legibility checks).
    figures: list[dict] = field(default_factory=list)

    @property
    def report_html(self) -> Path:
        return self.out_dir / "report.html"

    @property
    def report_md(self) -> Path:
        return self.out_dir / "report.md"

    def __getitem__(self, key: str):
        return self.numbers[key]

    def outputs(self, stage: str, unit: str) -> dict:
        """The outputs of one unit (from this run's memory)."""
        return self.execution.stages[stage][unit]


def _cache_of(cache) -> tuple[Cache, tempfile.TemporaryDirectory | None]:
    if cache is False:
        tmp = tempfile.TemporaryDirectory(prefix="oxgear-cache-")
        return Cache(tmp.name), tmp
    if isinstance(cache, Cache):
        return cache, None
    return Cache(cache), None


def _check_out(out: Path) -> None:
    if out.exists() and (not out.is_dir() or (any(out.iterdir()) and not (out / RESULTS).exists())):
        raise InputError(
            f"out = {str(out)!r}: exists and is not an oxgear output folder; choose a new "
            "or empty folder (oxgear replaces only its own output folders)"
        )


def _link_or_copy(src, dst):
    try:
        os.link(src, dst)
    except OSError:
        shutil.copy2(src, dst)


def _stage_record(data: StageData) -> dict:
    return {
        "name": data.stage.name,
        "title": data.stage.title,
        "seconds": data.seconds,
        "units": [
            {
                "id": u.unit.id,
                "key": u.key,
                "status": u.status,
                "seconds": u.seconds,
                "labels": u.unit.labels,
                "signals": list(u.unit.signals),
            }
            for u in data.units
        ],
    }


def _write_folder(staging: Path, ex: Execution, cache: Cache) -> list[dict]:
    for name, data in ex.stages.items():
        for u in data.units:
            dst = staging / "data" / name / u.unit.id
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copytree(cache.folder(name, u.key), dst, copy_function=_link_or_copy)
    atomic_write_bytes(staging / "study.toml", ex.config.to_toml().encode())
    record = {
        "oxgear_version": __version__,
        "title": ex.config["title"],
        "source": ex.config.source,
        "seconds": ex.seconds,
        "stages": [_stage_record(d) for d in ex.stages.values()],
        "planned": [p.__dict__ for p in ex.planned],
        "numbers": ex.numbers,
    }
    body = json.dumps(record, indent=1, sort_keys=True, allow_nan=True)
    atomic_write_bytes(staging / RESULTS, body.encode())
    return render_report(staging, ex.config, ex.stages, ex.planned, ex.numbers).figures


def _swap_in(staging: Path, out: Path) -> None:
    old = None
    if out.exists():
        old = out.parent / f".{out.name}.old-{uuid.uuid4().hex[:8]}"
        os.rename(out, old)
    os.rename(staging, out)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def run(
    config=None,
    out: str | os.PathLike | None = "oxgear-study",
    *,
    cache=None,
    progress: bool = False,
    pipeline: Pipeline | None = None,
) -> StudyResult:
    """Runs a study and writes its output folder.

    Parameters
    ----------
    config : StudyConfig, dict, path of a TOML file, or None
        The study (None: the built-in thesis study).
    out : path or None
        Output folder (replaced if it is a previous oxgear output); None computes
        the key numbers only (what sweeps do).
    cache : path, Cache, None or False
        Stage cache (None: ``$OXGEAR_CACHE`` or ``~/.cache/oxgear``; False: a
        temporary one, removed afterwards).
    progress : bool
        Progress bars on stderr.
    pipeline : Pipeline, optional
        Default :func:`oxgear.study.stages.default_pipeline`.

    Raises
    ------
    StudyConfigError
        An invalid study (nothing is computed or written).
    """
    cfg = StudyConfig.coerce(config)
    if pipeline is None:
        from .stages import default_pipeline

        pipeline = default_pipeline()
    out_path = None if out is None else Path(out).resolve()
    if out_path is not None:
        _check_out(out_path)
    c, tmp = _cache_of(cache)
    figures: list[dict] = []
    try:
        ex = pipeline.execute(cfg, c, show_progress=progress)
        stages = {n: _stage_record(d) for n, d in ex.stages.items()}
        if out_path is not None:
            out_path.parent.mkdir(parents=True, exist_ok=True)
            staging = out_path.parent / f".{out_path.name}.partial-{uuid.uuid4().hex[:8]}"
            try:
                figures = _write_folder(staging, ex, c)
                _swap_in(staging, out_path)
            finally:
                shutil.rmtree(staging, ignore_errors=True)
    finally:
        if tmp is not None:
            tmp.cleanup()
    return StudyResult(out_path, ex.numbers, stages, cfg, ex, figures)


def render_folder(folder: str | os.PathLike) -> Path:
    """Renders the report of a saved output folder again from its study.toml, data/
    and results.json; returns the path of report.html."""
    from .stages import STAGES

    folder = Path(folder)
    try:
        record = json.loads((folder / RESULTS).read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        msg = f"{folder}: not an oxgear output folder (no readable {RESULTS}: {e})"
        raise InputError(msg) from None
    cfg = StudyConfig.from_toml(folder / "study.toml")
    cfg.source = record.get("source", cfg.source)
    stages = {}
    for st in record["stages"]:
        stage = STAGES.get(st["name"])
        if stage is None:
            raise InputError(f"{folder}: stage {st['name']!r} is not known to this oxgear")
        units = []
        for u in st["units"]:
            outputs, manifest = load_outputs(folder / "data" / st["name"] / u["id"])
            unit = Unit(
                u["id"], manifest["params"], labels=u["labels"], signals=tuple(u["signals"])
            )
            units.append(UnitData(unit, u["key"], outputs, u["status"], u["seconds"]))
        stages[st["name"]] = StageData(stage, units, st["seconds"])
    planned = tuple(PlannedStage(**p) for p in record["planned"])
    staging = folder / f".render-{uuid.uuid4().hex[:8]}"
    try:
        render_report(staging, cfg, stages, planned, record["numbers"])
        for name in ("report.md", "report.html"):
            os.replace(staging / name, folder / name)
        if (folder / "figures").exists():
            os.rename(folder / "figures", staging / "figures.old")
        os.rename(staging / "figures", folder / "figures")
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return folder / "report.html"

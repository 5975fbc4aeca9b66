"""Parameter sweeps: one study per value of a dotted study key, run on any
:class:`concurrent.futures.Executor` (a process pool, or a Dask cluster through
``distributed.Client.get_executor()``), sharing one stage cache.

Every case is validated before any is submitted. A case returns its key numbers
only (no report), so what crosses the executor is plain data; the cache makes the
units the cases share (the healthy curves of a crack sweep) computed once, or at
worst by racing workers whose identical copies the cache discards.
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..results import atomic_write_bytes
from .cache import Cache
from .config import StudyConfig

__all__ = ["SweepResult", "sweep"]


def _case(doc: dict, cache_root: str, pipeline) -> dict:
    """One sweep case (runs in a worker: arguments and result are plain data)."""
    from .runner import run

    r = run(
        StudyConfig.from_dict(doc, source="sweep case"), None, cache=cache_root, pipeline=pipeline
    )
    status = {
        name: {
            "computed": sum(u["status"] == "computed" for u in s["units"]),
            "cached": sum(u["status"] == "cached" for u in s["units"]),
        }
        for name, s in r.stages.items()
    }
    return {"numbers": r.numbers, "status": status, "pid": os.getpid()}


@dataclass
class SweepResult:
    """Key numbers per case, in the order of ``values``."""

    parameter: str
    values: list
    numbers: list[dict]
    status: list[dict] = field(default_factory=list)

    def column(self, key: str) -> list:
        """The value of one key number across the cases."""
        return [n.get(key) for n in self.numbers]

    def keys(self) -> list[str]:
        return sorted({k for n in self.numbers for k in n})

    def to_dict(self) -> dict:
        return {"parameter": self.parameter, "values": self.values, "numbers": self.numbers}

    def save(self, folder: str | os.PathLike) -> Path:
        """Writes sweep.json (everything) and sweep.csv (scalar keys, one row per
        case) into ``folder``; returns the CSV path."""
        folder = Path(folder)
        atomic_write_bytes(
            folder / "sweep.json", json.dumps(self.to_dict(), indent=1, sort_keys=True).encode()
        )
        keys = [
            k for k in self.keys() if all(isinstance(n.get(k), (int, float)) for n in self.numbers)
        ]
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow([self.parameter, *keys])
        for v, n in zip(self.values, self.numbers, strict=True):
            w.writerow([repr(v), *(repr(n[k]) for k in keys)])
        return atomic_write_bytes(folder / "sweep.csv", buf.getvalue().encode())

    def plot(self, key: str, ax=None, **kwargs):
        """One key number against the swept value; returns the Axes."""
        from ..plotting import _axes

        ax = _axes(ax, figsize=(6.0, 4.0))
        ax.plot(self.values, self.column(key), "o-", **kwargs)
        ax.set_xlabel(self.parameter)
        ax.set_ylabel(key)
        ax.grid(alpha=0.3)
        return ax


def sweep(
    config,
    parameter: str,
    values: Sequence,
    *,
    executor=None,
    cache=None,
    pipeline=None,
    out: str | os.PathLike | None = None,
) -> SweepResult:
    """Runs ``config`` once per value of ``parameter`` (a dotted study key, e.g.
    ``"cracks.length"``, ``"operating.input_torque"``, ``"supports.pin_stiffness"``,
    ``"sensors.noise"``).

    Parameters
    ----------
    config : StudyConfig, dict, TOML path or None (the thesis study)
    executor : concurrent.futures.Executor, optional
        Where the cases run (default: one after the other here). With Dask:
        ``executor=distributed.Client(address).get_executor()``.
    cache : path or None
        The stage cache shared by the cases: a folder every worker can reach (None:
        the default cache; on a cluster give a shared file system path).
    pipeline : Pipeline, optional
        Default: the default pipeline. It must be importable by the workers.
    out : folder, optional
        Where to write sweep.json and sweep.csv.

    Raises
    ------
    StudyConfigError
        A value that makes an invalid study (names the key; nothing runs).
    """
    base = StudyConfig.coerce(config)
    values = list(values)
    cases = [base.with_value(parameter, v).to_dict() for v in values]
    tmp = tempfile.TemporaryDirectory(prefix="oxgear-sweep-") if cache is False else None
    root = str(Cache(tmp.name if tmp else cache).root)
    try:
        if executor is None:
            results = [_case(doc, root, pipeline) for doc in cases]
        else:
            futures = [executor.submit(_case, doc, root, pipeline) for doc in cases]
            results = [f.result() for f in futures]
    finally:
        if tmp is not None:
            tmp.cleanup()
    res = SweepResult(
        parameter, values, [r["numbers"] for r in results], [r["status"] for r in results]
    )
    if out is not None:
        res.save(out)
    return res

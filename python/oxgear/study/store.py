"""Stage outputs on disk: one folder per unit of work, with a ``manifest.json``
written last that says how to read every output back.

An output is one of

* an :class:`oxgear.results.Result` (``<name>.npz`` through its exact ``save``),
* a NumPy array (``<name>.npy``),
* a JSON value (dicts, lists, strings, numbers, booleans; kept in ``values.json``).

Floats survive exactly (npz bit for bit; JSON through ``repr``).
"""

from __future__ import annotations

import importlib
import json
import re
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from ..results import Result, _jsonable, atomic_write_bytes

__all__ = ["MANIFEST", "load_outputs", "save_outputs"]

MANIFEST = "manifest.json"
_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def _class_path(obj) -> str:
    return f"{type(obj).__module__}:{type(obj).__qualname__}"


def _result_class(path: str) -> type[Result]:
    module, _, name = path.partition(":")
    if not module.startswith("oxgear."):
        raise InputError(f"manifest: result class {path!r} is not an oxgear class")
    cls = getattr(importlib.import_module(module), name, None)
    if not (isinstance(cls, type) and issubclass(cls, Result)):
        raise InputError(f"manifest: {path!r} is not an oxgear result class")
    return cls


def _is_json(x) -> bool:
    if x is None or isinstance(x, (bool, int, float, str)):
        return True
    if isinstance(x, (list, tuple)):
        return all(_is_json(v) for v in x)
    if isinstance(x, dict):
        return all(isinstance(k, str) and _is_json(v) for k, v in x.items())
    return isinstance(x, np.generic)


def save_outputs(folder: Path, outputs: dict[str, Any], manifest: dict) -> None:
    """Writes ``outputs`` into ``folder`` (which must be private to the caller until
    committed) and the manifest last."""
    folder.mkdir(parents=True, exist_ok=True)
    index, values = {}, {}
    for name, value in outputs.items():
        if not _NAME.match(name):
            raise ValueError(f"output name {name!r}: use letters, digits, '_', '.', '-'")
        if isinstance(value, Result):
            value.save(folder / f"{name}.npz")
            index[name] = {"kind": "result", "class": _class_path(value), "file": f"{name}.npz"}
        elif isinstance(value, np.ndarray):
            with open(folder / f"{name}.npy", "wb") as f:
                np.save(f, value, allow_pickle=False)
            index[name] = {"kind": "array", "file": f"{name}.npy"}
        elif _is_json(value):
            values[name] = _jsonable(value)
            index[name] = {"kind": "json"}
        else:
            raise TypeError(
                f"output {name!r} is a {type(value).__name__}: a stage output must be an "
                "oxgear Result, a NumPy array or a JSON value"
            )
    (folder / "values.json").write_text(json.dumps(values, sort_keys=True), encoding="utf-8")
    body = json.dumps(manifest | {"outputs": index}, sort_keys=True, indent=1)
    atomic_write_bytes(folder / MANIFEST, body.encode())


def read_manifest(folder: Path) -> dict:
    try:
        return json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise InputError(f"{folder}: no readable {MANIFEST} ({e})") from None


def load_outputs(folder: Path) -> tuple[dict[str, Any], dict]:
    """The outputs of a unit folder and its manifest."""
    manifest = read_manifest(folder)
    try:
        values = json.loads((folder / "values.json").read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise InputError(f"{folder}: values.json unreadable ({e})") from None
    out = {}
    for name, entry in manifest["outputs"].items():
        kind = entry["kind"]
        if kind == "result":
            out[name] = _result_class(entry["class"]).load(folder / entry["file"])
        elif kind == "array":
            out[name] = np.load(folder / entry["file"], allow_pickle=False)
        else:
            out[name] = values[name]
    return out, manifest

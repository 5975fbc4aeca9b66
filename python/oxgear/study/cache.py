"""The on-disk cache of stage outputs, addressed by content.

Layout: ``<root>/<stage>/<key[:2]>/<key>/`` holds one unit's outputs and its
``manifest.json`` (see :mod:`oxgear.study.store`). ``key`` is the SHA-256 of
everything the unit depends on (:func:`unit_key`): the stage name and version, the
source of the code it runs and the engine binary, the unit's parameters (its subset
of the study) and the keys of the upstream units it reads.

Entries are write-once. A writer fills a private temporary folder next to the entry
and commits it with one ``rename``; a rename onto an existing entry fails, so when
two writers race (two sweep workers computing the same healthy curve) the first
commit wins and the other discards its identical copy. Readers only ever see
complete entries; a crash leaves at most a ``.tmp-*`` folder, never a partial entry.
An entry is trusted only if it reads back exactly as written: its manifest holds the
SHA-256 of every file and :func:`oxgear.study.store.load_outputs` checks them, the
folder's listing (no symbolic links, no unexpected files) and every array. An entry
that fails (files lost in a power cut after the rename, a hand edit, a truncated or
planted file) is moved aside with one line on the ``oxgear.study.cache`` logger
(stderr unless logging is configured) naming the stage, the key and the reason, and
computed again. Output folders get copies of the entries, never links into the cache.
"""

from __future__ import annotations

import errno
import functools
import hashlib
import importlib.util
import json
import logging
import os
import shutil
import uuid
from pathlib import Path
from typing import Any

from .store import MANIFEST, load_outputs, save_outputs

__all__ = ["Cache", "code_fingerprint", "default_cache_dir", "unit_key"]

log = logging.getLogger(__name__)


def default_cache_dir() -> Path:
    """``$OXGEAR_CACHE``, else ``$XDG_CACHE_HOME/oxgear``, else ``~/.cache/oxgear``."""
    if os.environ.get("OXGEAR_CACHE"):
        return Path(os.environ["OXGEAR_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "oxgear"


def _module_files(name: str) -> list[Path]:
    spec = importlib.util.find_spec(name)
    if spec is None or spec.origin is None:
        raise ValueError(f"code module {name!r} not found")
    origin = Path(spec.origin)
    if spec.submodule_search_locations:  # a package: all its Python files
        return sorted(origin.parent.rglob("*.py"))
    return [origin]


@functools.lru_cache(maxsize=64)
def code_fingerprint(modules: tuple[str, ...]) -> str:
    """SHA-256 of the source files of ``modules`` and of the compiled engine: any
    change of the code a stage runs gives new cache keys."""
    h = hashlib.sha256()
    from .. import _oxgear

    for path in [Path(_oxgear.__file__)] + [p for m in modules for p in _module_files(m)]:
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def unit_key(stage: str, version: str, code: str, params: Any, needs: dict[str, str]) -> str:
    """The content hash of a unit of work (see the module docstring)."""
    doc = {"stage": stage, "version": version, "code": code, "params": params, "needs": needs}
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


class Cache:
    """Write-once, content-addressed stage outputs under ``root``."""

    def __init__(self, root: str | os.PathLike | None = None):
        self.root = Path(root) if root is not None else default_cache_dir()

    def folder(self, stage: str, key: str) -> Path:
        return self.root / stage / key[:2] / key

    def load(self, stage: str, key: str) -> dict | None:
        """The outputs of an entry, or None when it is absent (or rejected, in which
        case it is moved aside so that a fresh computation can take its place)."""
        folder = self.folder(stage, key)
        if not (folder / MANIFEST).exists() and not (folder / MANIFEST).is_symlink():
            return None
        try:
            outputs, manifest = load_outputs(folder)
            if manifest.get("key") != key or manifest.get("stage") != stage:
                raise ValueError("its manifest names another entry")
        # Whatever is wrong with an entry (disk error, hand edit, planted file), the
        # cure is the same: recompute it. load_outputs closes what it opened.
        except Exception as e:
            reason = " ".join(str(e).split()) or type(e).__name__
            log.warning(
                "oxgear: cache entry %s/%s rejected and computed again: %s", stage, key, reason
            )
            self._move_aside(folder)
            return None
        return outputs

    def store(self, stage: str, key: str, outputs: dict, manifest: dict) -> Path:
        """Commits outputs as entry ``key`` (a no-op when another writer did first)."""
        final = self.folder(stage, key)
        final.parent.mkdir(parents=True, exist_ok=True)
        tmp = final.parent / f".tmp-{key[:16]}-{os.getpid()}-{uuid.uuid4().hex[:8]}"
        try:
            save_outputs(tmp, outputs, manifest | {"key": key, "stage": stage})
            try:
                os.rename(tmp, final)
            except OSError as e:
                if e.errno not in (errno.EEXIST, errno.ENOTEMPTY) or not final.exists():
                    raise
                shutil.rmtree(tmp, ignore_errors=True)  # another writer committed first
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        return final

    def _move_aside(self, folder: Path) -> None:
        try:
            os.rename(folder, folder.parent / f".broken-{folder.name}-{uuid.uuid4().hex[:8]}")
        except OSError:
            pass

    def clear_temporaries(self) -> int:
        """Removes the ``.tmp-*`` and ``.broken-*`` leftovers of crashed writers (only
        safe while no writer runs); returns how many were removed."""
        n = 0
        for pattern in ("*/*/.tmp-*", "*/*/.broken-*"):
            for p in self.root.glob(pattern):
                shutil.rmtree(p, ignore_errors=True)
                n += 1
        return n

    def __repr__(self):
        return f"Cache({str(self.root)!r})"

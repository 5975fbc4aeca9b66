"""Common machinery of oxgear's result objects: arrays with units and dimensions,
``to_xarray()``, exact ``save``/``load`` round trips and atomic writes.

A result class is a dataclass deriving from :class:`Result` that declares, for each
array field, its dimensions and unit in ``SCHEMA``::

    @dataclass(frozen=True, eq=False)
    class MyResult(Result):
        SCHEMA = {
            "angle": (("position",), "rad", "driver rotation from the pitch point"),
            "torsional": (("position",), "N*m/rad", "torsional mesh stiffness"),
        }
        angle: np.ndarray
        torsional: np.ndarray
        meta: dict = field(default_factory=dict)   # JSON-serialisable description

Fields not in ``SCHEMA`` (other than ``meta``) must be JSON-serialisable scalars,
strings, lists or dicts; they are stored with the metadata. An array field declared
with default ``None`` is optional: when it is None it is left out of ``to_xarray``
and ``save``, and ``load`` gives it back as None.

``load`` trusts nothing in the file: a file that is not a readable result of the
class, an array whose dimensions disagree with ``SCHEMA`` (or with another array
along a shared dimension name) and a non-finite value are all an
:class:`~oxgear.errors.InputError` naming the file. Only the fields a class lists in
``NAN_FIELDS`` may hold NaN (e.g. :attr:`oxgear.MeshStiffness.contact_point`, which
has no point for a tooth pair out of contact); infinities are refused everywhere.
A scalar field of the header must be finite too (``meta`` aside, and the fields a
class lists in ``NAN_SCALAR_FIELDS``), and ``path`` must be a str or os.PathLike.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import uuid
import zipfile
import zlib
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from .errors import InputError

_FORMAT = "oxgear-result-1"


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Writes ``data`` to ``path`` through a temporary file in the same folder and an
    atomic rename: readers never see a partial file, a crash leaves the old one. The
    file gets the permissions of the user's umask (like ``open``), so that the other
    users of a shared cache can read it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / f".{path.name}.{uuid.uuid4().hex[:12]}.tmp"
    # os.open with 0o666 lets the kernel apply the umask; tempfile.mkstemp would force
    # 0o600 whatever the umask.
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    return x


# What a damaged or crafted file can make the zip/npy readers raise.
_READ_ERRORS = (
    OSError,
    EOFError,
    ValueError,
    KeyError,
    TypeError,
    AttributeError,
    MemoryError,
    zipfile.BadZipFile,
    zlib.error,
)


def _bad(path: Path, what: str) -> InputError:
    return InputError(f"path = {str(path)!r}: {what}")


def _npy_size_ok(zf: zipfile.ZipFile, member: str) -> bool:
    """Whether the zip member holds as many bytes as its npy header announces (checked
    before reading, so that a crafted header cannot make NumPy allocate terabytes)."""
    from numpy.lib import format as npy

    info = zf.getinfo(member)
    with zf.open(info) as f:
        version = npy.read_magic(f)
        if version == (1, 0):
            shape, _, dtype = npy.read_array_header_1_0(f)
        elif version == (2, 0):
            shape, _, dtype = npy.read_array_header_2_0(f)
        else:
            return False
        return f.tell() + math.prod(shape) * dtype.itemsize <= info.file_size


def _read_npz(path: Path, names: list[str]) -> tuple[Any, dict[str, np.ndarray]]:
    """The JSON header and the arrays ``names`` (those present) of a result file."""
    try:
        z = np.load(path, allow_pickle=False)
    except FileNotFoundError:
        raise _bad(path, "no such file") from None
    except _READ_ERRORS as e:
        raise _bad(path, f"not a readable oxgear result ({type(e).__name__}: {e})") from None
    if not isinstance(z, np.lib.npyio.NpzFile):
        raise _bad(path, "holds a single NumPy array, not an oxgear result (.npz)")
    with z:
        try:
            if "__header__" not in z.files:
                raise _bad(path, "not an oxgear result (no header)")
            present = [n for n in ["__header__", *names] if n in z.files]
            for name in present:
                if not _npy_size_ok(z.zip, f"{name}.npy"):
                    field = name.removeprefix("a_")
                    raise _bad(path, f"array {field!r} is truncated or malformed")
            arrays = {n: z[n] for n in present}
        except _READ_ERRORS as e:
            raise _bad(path, f"damaged ({type(e).__name__}: {e})") from None
    raw = arrays.pop("__header__")
    if raw.shape != () or raw.dtype.kind != "U":
        raise _bad(path, "not an oxgear result (its header is not a text)")
    try:
        header = json.loads(str(raw))
    except ValueError as e:
        raise _bad(path, f"not an oxgear result (header: {e})") from None
    return header, arrays


def _check_finite(path: Path, name: str, a: np.ndarray, nan_ok: bool) -> None:
    if a.dtype.kind not in "fc":
        return
    bad = ~np.isfinite(a)
    if nan_ok:
        bad &= ~np.isnan(a)
    if bad.any():
        allowed = "inf" if nan_ok else "NaN or inf"
        raise _bad(path, f"array {name!r} holds {int(bad.sum())} non-finite value(s) ({allowed})")


def _has_nonfinite(x: Any) -> bool:
    """Whether a JSON value (nested lists and dicts included) holds a NaN or inf."""
    if isinstance(x, float):
        return not math.isfinite(x)
    if isinstance(x, dict):
        return any(_has_nonfinite(v) for v in x.values())
    if isinstance(x, list):
        return any(_has_nonfinite(v) for v in x)
    return False


def _short(value, limit: int = 60) -> str:
    r = repr(value)
    return r if len(r) <= limit else r[: limit - 3] + "..."


def _same_array(a, b) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=np.asarray(a).dtype.kind == "f")


@dataclasses.dataclass(frozen=True, eq=False)
class Result:
    """Base class of result objects (see the module docstring)."""

    SCHEMA: ClassVar[dict[str, tuple[tuple[str, ...], str, str]]] = {}
    #: Array fields that may hold NaN (say why where they are declared); every other
    #: float array must be finite for ``load`` to accept it.
    NAN_FIELDS: ClassVar[frozenset[str]] = frozenset()
    #: Scalar (header) fields that may hold NaN or inf; every other must be finite.
    NAN_SCALAR_FIELDS: ClassVar[frozenset[str]] = frozenset()

    # -- introspection ----------------------------------------------------------------
    @classmethod
    def _array_fields(cls) -> list[str]:
        return [f.name for f in dataclasses.fields(cls) if f.name in cls.SCHEMA]

    @classmethod
    def _scalar_fields(cls) -> list[str]:
        return [f.name for f in dataclasses.fields(cls) if f.name not in cls.SCHEMA]

    @classmethod
    def _optional_array_fields(cls) -> set[str]:
        return {
            f.name for f in dataclasses.fields(cls) if f.name in cls.SCHEMA and f.default is None
        }

    def _present_array_fields(self) -> list[str]:
        return [n for n in self._array_fields() if getattr(self, n) is not None]

    def units(self) -> dict[str, str]:
        """Unit of every array field."""
        return {k: v[1] for k, v in self.SCHEMA.items()}

    # -- conversion ---------------------------------------------------------------------
    def to_xarray(self):
        """An ``xarray.Dataset`` with one variable per array field (``units`` and
        ``description`` in its attrs) and the other fields in the dataset attrs."""
        import xarray as xr

        data_vars = {}
        for name in self._present_array_fields():
            dims, unit, desc = self.SCHEMA[name]
            arr = np.asarray(getattr(self, name))
            if arr.ndim != len(dims):
                dims = tuple(dims[: arr.ndim]) + tuple(
                    f"{name}_dim{i}" for i in range(len(dims), arr.ndim)
                )
            data_vars[name] = xr.Variable(dims, arr, attrs={"units": unit, "description": desc})
        attrs = {"oxgear_type": type(self).__name__}
        for name in self._scalar_fields():
            attrs[name] = json.dumps(_jsonable(getattr(self, name)))
        return xr.Dataset(data_vars, attrs=attrs)

    # -- persistence ----------------------------------------------------------------------
    def save(self, path: str | os.PathLike) -> Path:
        """Saves to ``path`` (``.npz``; written atomically). ``load`` gives back
        bit-identical arrays."""
        import io

        path = Path(path)
        if path.suffix != ".npz":
            path = (
                path.with_suffix(path.suffix + ".npz") if path.suffix else path.with_suffix(".npz")
            )
        header = {
            "format": _FORMAT,
            "type": type(self).__name__,
            "fields": {n: _jsonable(getattr(self, n)) for n in self._scalar_fields()},
        }
        arrays = {f"a_{n}": np.asarray(getattr(self, n)) for n in self._present_array_fields()}
        buf = io.BytesIO()
        np.savez(buf, __header__=np.array(json.dumps(header)), **arrays)
        return atomic_write_bytes(path, buf.getvalue())

    @classmethod
    def load(cls, path: str | os.PathLike):
        """Loads a result saved by :meth:`save`.

        Raises
        ------
        InputError
            The file is missing, damaged or not a result of this class, or its arrays
            disagree with ``SCHEMA`` or hold non-finite values (see the module
            docstring).
        """
        if not isinstance(path, (str, os.PathLike)):
            raise InputError(f"path = {_short(path)}: must be a str or os.PathLike file path")
        path = Path(path)
        header, stored = _read_npz(path, [f"a_{n}" for n in cls._array_fields()])
        fields = cls._header_fields(path, header)
        arrays = {n[2:]: a for n, a in stored.items()}
        missing = set(cls._array_fields()) - set(arrays) - cls._optional_array_fields()
        if missing:
            raise _bad(path, f"missing arrays {sorted(missing)}")
        cls._check_arrays(path, arrays)
        try:
            return cls(**arrays, **fields)
        except (TypeError, ValueError) as e:
            raise _bad(path, f"not a valid {cls.__name__} ({e})") from None

    @classmethod
    def _header_fields(cls, path: Path, header) -> dict:
        if not isinstance(header, dict) or header.get("format") != _FORMAT:
            raise _bad(path, "not an oxgear result (unknown header format)")
        if header.get("type") != cls.__name__:
            raise _bad(path, f"holds a {header.get('type')!r} result, not {cls.__name__}")
        fields = header.get("fields")
        if not isinstance(fields, dict):
            raise _bad(path, "not an oxgear result (no fields in its header)")
        unknown = set(fields) - set(cls._scalar_fields())
        if unknown:
            raise _bad(path, f"fields {sorted(unknown)} are not fields of {cls.__name__}")
        for name, value in fields.items():
            # JSON lets a file hold NaN and inf; save never writes them in a field (the
            # free-form ``meta`` aside), so they mark a file written by something else.
            if name not in cls.NAN_SCALAR_FIELDS and name != "meta" and _has_nonfinite(value):
                raise _bad(path, f"field {name!r} holds a non-finite value (NaN or inf)")
        return fields

    @classmethod
    def _check_arrays(cls, path: Path, arrays: dict[str, np.ndarray]) -> None:
        """Dimensions as in SCHEMA, one size per dimension name, finite values."""
        sizes: dict[str, tuple[int, str]] = {}
        nan_ok = cls.NAN_FIELDS
        for name, a in arrays.items():
            dims = cls.SCHEMA[name][0]
            if a.dtype.kind not in "biufc":
                raise _bad(path, f"array {name!r} holds {a.dtype} values, not numbers")
            if a.ndim != len(dims):
                raise _bad(
                    path,
                    f"array {name!r} has {a.ndim} dimension(s), not {len(dims)} "
                    f"({', '.join(dims)})",
                )
            for dim, n in zip(dims, a.shape, strict=True):
                m, other = sizes.setdefault(dim, (n, name))
                if m != n:
                    raise _bad(
                        path,
                        f"array {name!r} has {n} along {dim!r} where {other!r} has {m}",
                    )
            _check_finite(path, name, a, nan_ok=name in nan_ok)

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return all(
            _same_array(getattr(self, n), getattr(other, n)) for n in self._array_fields()
        ) and all(
            _jsonable(getattr(self, n)) == _jsonable(getattr(other, n))
            for n in self._scalar_fields()
        )

    __hash__ = None

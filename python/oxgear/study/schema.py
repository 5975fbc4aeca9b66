"""A small declarative schema for TOML documents: typed fields with defaults, units,
ranges and documentation, nested tables, and a validator that names every error by
its dotted key path.

The schema is the single source of truth: it fills defaults, checks types and ranges,
and writes a commented TOML template (:func:`to_toml`) that parses back to the same
values.
"""

from __future__ import annotations

import difflib
import math
import numbers
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Field", "Issue", "Table", "drop_none", "to_toml", "validate"]

KINDS = ("int", "float", "str", "bool", "float_list", "int_list", "str_list")


@dataclass(frozen=True)
class Issue:
    """One validation error: the dotted key path and what is wrong (``message``
    starts with " = value: ..." or ": ..." after the key, or is a plain reason)."""

    key: str
    message: str

    def __str__(self) -> str:
        sep = "" if self.message.startswith((" =", ":")) else ": "
        return f"{self.key}{sep}{self.message}"


@dataclass(frozen=True)
class Field:
    """A scalar or list value.

    ``default`` None with ``optional=True`` means "absent" (TOML has no null); the
    template then shows the key commented out.
    """

    kind: str
    default: Any
    doc: str
    unit: str = ""
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple | None = None
    optional: bool = False
    unique: bool = False
    max_len: int | None = None

    def __post_init__(self):
        assert self.kind in KINDS, self.kind

    # -- checking -------------------------------------------------------------------
    def _range_text(self) -> str:
        parts = []
        if self.lo is not None:
            parts.append(f"{'>' if self.lo_open else '>='} {self.lo:g}")
        if self.hi is not None:
            parts.append(f"{'<' if self.hi_open else '<='} {self.hi:g}")
        return " and ".join(parts)

    def _scalar(self, key: str, value, kind: str) -> tuple[Any, Issue | None]:
        unit = f" ({self.unit})" if self.unit else ""
        if kind == "bool":
            if not isinstance(value, bool):
                return None, Issue(key, f" = {value!r}: must be true or false")
            return value, None
        if kind == "str":
            if not isinstance(value, str):
                return None, Issue(key, f" = {value!r}: must be a string")
            if self.choices is not None and value not in self.choices:
                close = difflib.get_close_matches(value, self.choices, n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                opts = ", ".join(repr(c) for c in self.choices)
                return None, Issue(key, f" = {value!r}: must be one of {opts}{hint}")
            return value, None
        if kind == "int":
            if isinstance(value, bool) or not isinstance(value, numbers.Integral):
                return None, Issue(key, f" = {value!r}: must be an integer{unit}")
            value = int(value)
        else:  # float: an integer is accepted
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                return None, Issue(key, f" = {value!r}: must be a number{unit}")
            value = float(value)
            if not math.isfinite(value):
                return None, Issue(key, f" = {value}: must be finite")
        lo_bad = self.lo is not None and (value < self.lo or (self.lo_open and value == self.lo))
        hi_bad = self.hi is not None and (value > self.hi or (self.hi_open and value == self.hi))
        if lo_bad or hi_bad:
            return None, Issue(key, f" = {value!r}: must be {self._range_text()}{unit}")
        return value, None

    def check(self, key: str, value) -> tuple[Any, Issue | None]:
        """The normalised value, or an issue."""
        if not self.kind.endswith("_list"):
            return self._scalar(key, value, self.kind)
        item_kind = self.kind.removesuffix("_list")
        if not isinstance(value, list):
            noun = {"str": "strings", "float": "numbers", "int": "integers"}[item_kind]
            return None, Issue(key, f" = {value!r}: must be a list of {noun}")
        if self.max_len is not None and len(value) > self.max_len:
            return None, Issue(key, f": holds {len(value)} items, at most {self.max_len} allowed")
        out = []
        for i, item in enumerate(value):
            v, issue = self._scalar(f"{key}[{i}]", item, item_kind)
            if issue:
                return None, issue
            out.append(v)
        if self.unique and len(set(out)) != len(out):
            dup = next(x for x in out if out.count(x) > 1)
            return None, Issue(key, f": lists {dup!r} more than once")
        return out, None


@dataclass(frozen=True)
class Table:
    """A TOML table of named fields and sub-tables."""

    fields: dict[str, Field | Table]
    doc: str = ""
    optional: bool = False
    extra: dict = field(default_factory=dict)

    def defaults(self) -> dict:
        out = {}
        for name, f in self.fields.items():
            if isinstance(f, Table):
                out[name] = None if f.optional else f.defaults()
            else:
                out[name] = _copy(f.default)
        return out

    def lookup(self, path: str) -> Field | Table:
        """The field at a dotted path (KeyError naming the first unknown part)."""
        node: Field | Table = self
        done = []
        for part in path.split("."):
            if not isinstance(node, Table) or part not in node.fields:
                where = ".".join(done) or "the top level"
                valid = ", ".join(node.fields) if isinstance(node, Table) else "none (a value)"
                raise KeyError(f"{path}: no key {part!r} in {where}; valid keys: {valid}")
            node = node.fields[part]
            done.append(part)
        return node


def drop_none(doc):
    """``doc`` without the keys whose value is None (absent optional values)."""
    if isinstance(doc, dict):
        return {k: drop_none(v) for k, v in doc.items() if v is not None}
    return doc


def _copy(x):
    return list(x) if isinstance(x, list) else x


def validate(schema: Table, doc: dict, prefix: str = "") -> tuple[dict, list[Issue]]:
    """Checks ``doc`` against ``schema``; returns the document with defaults filled in
    and the list of issues (empty when valid)."""
    issues: list[Issue] = []
    out = _validate_table(schema, doc, prefix, issues)
    return out, issues


def _validate_table(schema: Table, doc, prefix: str, issues: list[Issue]) -> dict:
    if not isinstance(doc, dict):
        issues.append(Issue(prefix.rstrip("."), f" = {doc!r}: must be a table"))
        return schema.defaults()
    for key in doc:
        if key not in schema.fields:
            close = difflib.get_close_matches(key, list(schema.fields), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            where = f"[{prefix.rstrip('.')}]" if prefix else "the top level"
            issues.append(
                Issue(
                    prefix + key,
                    f"unknown key{hint}; valid keys in {where}: {', '.join(schema.fields)}",
                )
            )
    out = {}
    for name, f in schema.fields.items():
        key = prefix + name
        if name not in doc:
            out[name] = (
                (None if f.optional else f.defaults())
                if isinstance(f, Table)
                else (_copy(f.default))
            )
            continue
        if isinstance(f, Table):
            out[name] = _validate_table(f, doc[name], key + ".", issues)
        else:
            value, issue = f.check(key, doc[name])
            if issue:
                issues.append(issue)
                value = _copy(f.default)
            out[name] = value
    return out


# -- TOML template ---------------------------------------------------------------------
def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        r = repr(v)
        return r if ("." in r or "e" in r or "inf" in r or "nan" in r) else r + ".0"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} as TOML")


def _comment(f: Field) -> str:
    bits = [f.doc]
    if f.unit:
        bits.append(f"[{f.unit}]")
    rng = f._range_text()
    if rng:
        bits.append(f"({rng})")
    if f.choices:
        bits.append("; one of " + ", ".join(f.choices))
    return " ".join(bits)


def to_toml(schema: Table, values: dict, header: str = "") -> str:
    """A commented TOML document of ``values`` (complete: every key of the schema)."""
    lines = [f"# {h}" if h else "#" for h in header.splitlines()] if header else []
    _emit(schema, values, "", lines)
    return "\n".join(lines).rstrip() + "\n"


def _emit(schema: Table, values: dict | None, prefix: str, lines: list[str]) -> None:
    scalars = [(n, f) for n, f in schema.fields.items() if isinstance(f, Field)]
    tables = [(n, f) for n, f in schema.fields.items() if isinstance(f, Table)]
    for name, f in scalars:
        v = None if values is None else values.get(name)
        lines.append(f"# {_comment(f)}")
        if v is None:
            lines.append(f"# {name} = ...")
        else:
            lines.append(f"{name} = {_toml_value(v)}")
    for name, t in tables:
        sub = None if values is None else values.get(name)
        lines.append("")
        if t.doc:
            lines += [f"# {d}" for d in t.doc.splitlines()]
        if sub is None and t.optional:
            lines.append(f"# [{prefix}{name}]  (optional table, absent)")
            continue
        lines.append(f"[{prefix}{name}]")
        _emit(t, sub, f"{prefix}{name}.", lines)

"""Typed stage parameters: a frozen dataclass per implementation, one docstring (``doc``) per field.

YAML values and ``--set`` overrides are checked against the field types and declared ranges before anything
runs; a wrong key, type or value (NaN/inf included) is a :class:`SpecError` naming the YAML path and the fix.
The types supported and the checks are :class:`animallift.typed_data.Reader`'s (shared with the model configs);
this module adds the params' ranges, file fields and plain-name check.
"""
from __future__ import annotations

import dataclasses
import os
import typing
from typing import Any

from animallift.engine.errors import DeclarationError, SpecError, did_you_mean
from animallift.fields import param  # noqa: F401 - the params field, re-exported for stage modules
from animallift.typed_data import Reader
from animallift.typed_data import short as _short


_BOUNDS = (("ge", ">=", lambda v, b: v >= b), ("gt", ">", lambda v, b: v > b),
           ("le", "<=", lambda v, b: v <= b), ("lt", "<", lambda v, b: v < b))


def bounds_of(f: dataclasses.Field) -> dict[str, float]:
    """The declared range of a field: {"ge"|"gt"|"le"|"lt": bound}."""
    return dict(f.metadata.get("bounds") or {})


def describe_bounds(bounds: dict[str, float]) -> str:
    return " and ".join(f"{op} {bounds[k]}" for k, op, _ in _BOUNDS if k in bounds)


def _check_bounds(value: Any, f: dataclasses.Field, path: str) -> None:
    bounds = bounds_of(f)
    if not bounds or value is None:
        return
    for i, v in enumerate(value if isinstance(value, tuple) else (value,)):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            continue
        if not all(ok(v, bounds[k]) for k, _, ok in _BOUNDS if k in bounds):
            where = f"{path}[{i}]" if isinstance(value, tuple) else path
            rng = describe_bounds(bounds)
            raise SpecError(f"{where}: must be {rng}, got {v!r}; set a value {rng} (default {f.default!r})")


_NAME_MAX = 200
_SUFFIXES = (".usdc", ".usda", ".usdz", ".usd")


def check_plain_name(value: Any, path: str) -> None:
    """SpecError unless ``value`` is a plain file stem: a name like ``animal`` that cannot leave the folder it is
    written into (an absolute path or ``../x`` would overwrite a user's file elsewhere)."""
    if not isinstance(value, str):
        return
    fix = "give a plain name such as 'animal' (letters, digits, '-', '_', '.')"
    why = ""
    if not value.strip():
        why = "is empty"
    elif "/" in value or "\\" in value or os.sep in value or (os.altsep and os.altsep in value):
        why = "contains a path separator"
    elif set(value) <= {"."}:
        why = "is only dots"
    elif value.startswith("."):
        why = "starts with '.' (a hidden file)"
    elif any(ord(c) < 32 for c in value):
        why = "contains a control character"
    elif len(value.encode()) > _NAME_MAX:
        why = f"is longer than {_NAME_MAX} bytes"
    elif value.lower().endswith(_SUFFIXES):
        why = "ends with a USD suffix (the format param adds it)"
    if why:
        raise SpecError(f"{path}: must be a plain file name, got {_short(value)} which {why}; {fix}")


def ignored_fields(cls: type) -> dict[str, str]:
    """Field -> the field whose being set makes it unused (``param(..., ignored_if_set=...)``)."""
    return {f.name: f.metadata["ignored_if_set"] for f in dataclasses.fields(cls) if f.metadata.get("ignored_if_set")}


def check_params_class(cls: type) -> None:
    """Raise DeclarationError unless ``cls`` is a frozen dataclass whose every field has a default and a doc."""
    if not (dataclasses.is_dataclass(cls) and isinstance(cls, type)):
        raise DeclarationError(f"{cls!r} is not a dataclass")
    if not cls.__dataclass_params__.frozen:
        raise DeclarationError(f"params class {cls.__name__} must be frozen (@dataclass(frozen=True))")
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if not f.metadata.get("doc"):
            raise DeclarationError(f"{cls.__name__}.{f.name} has no doc; declare it with param(default, doc)")
        if f.default is dataclasses.MISSING:
            raise DeclarationError(f"{cls.__name__}.{f.name} needs a default")
        try:  # the default must fit its own type and range
            _check_bounds(_READER.value(f.default, hints[f.name], f"{cls.__name__}.{f.name}"), f,
                          f"{cls.__name__}.{f.name}")
        except SpecError as exc:
            raise DeclarationError(f"default does not validate: {exc}") from None
        except TypeError as exc:
            raise DeclarationError(f"unsupported param type: {exc}") from None
        other = f.metadata.get("ignored_if_set")
        if other and other not in {g.name for g in dataclasses.fields(cls)}:
            raise DeclarationError(f"{cls.__name__}.{f.name}: ignored_if_set names no field {other!r}")


def file_fields(cls: type) -> list[str]:
    """Names of the fields declared with ``file=True``."""
    return [f.name for f in dataclasses.fields(cls) if f.metadata.get("file")]


def field_docs(cls: type) -> dict[str, str]:
    """Field name -> its one-line doc."""
    return {f.name: f.metadata["doc"] for f in dataclasses.fields(cls)}


def _unknown_param(path: str, key: str, names: list) -> str:
    return f"{path}.{key}: unknown param{did_you_mean(key, names)}; known params: {', '.join(names) or 'none'}"


def _check_field(f: dataclasses.Field, value: Any, path: str) -> None:
    _check_bounds(value, f, path)
    if f.metadata.get("filename"):
        check_plain_name(value, path)


_READER = Reader(SpecError, _unknown_param, _check_field, mapping="a mapping of params")
"""The params validator: :class:`animallift.typed_data.Reader` (shared with the model configs) with the
params' own unknown-key line, ranges and file-name check."""


def build_params(cls: type, raw: Any, path: str) -> Any:
    """Instantiate ``cls`` from a YAML mapping; unknown keys and wrong types raise SpecError at ``path``."""
    return _READER.build(cls, raw, path)


def replace_param(instance: Any, name: str, value: Any, path: str) -> Any:
    """A copy of ``instance`` with ``name`` set to ``value`` (type-checked); SpecError at ``path`` otherwise.

    ``path`` names the param itself, e.g. ``--set texture_flow.cfg_scale``.
    """
    current = {f.name: getattr(instance, f.name) for f in dataclasses.fields(instance)}
    if name not in current:
        raise SpecError(f"{path}: unknown param{did_you_mean(name, current)}; known params: {', '.join(current)}")
    current[name] = value
    return build_params(type(instance), current, path.rsplit(".", 1)[0])


def params_to_data(instance: Any) -> dict:
    """Plain JSON data of a params instance (tuples become lists); the canonical form hashed into keys."""
    return {f.name: _to_data(getattr(instance, f.name)) for f in dataclasses.fields(instance)}


def _to_data(v: Any) -> Any:
    return [_to_data(x) for x in v] if isinstance(v, tuple) else v

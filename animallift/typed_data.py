"""Plain data (YAML, JSON) -> typed dataclass values, checked: the one validator behind the pipeline's stage
params (:mod:`animallift.engine.params`) and the model's configs (``model/config.py``).

Supported field types: ``bool``, ``int``, ``float`` (ints are accepted and widened; NaN and ±inf refused),
``str``, ``Literal[...]``, ``X | None`` and other unions, ``tuple[X, ...]`` / fixed ``tuple[X, Y]``,
``list[X]`` and nested dataclasses. A wrong value raises the caller's error class with one line naming the
path (``stages.texture.params.res``, ``fur.grid``) and what was expected; unknown keys are the caller's own
line (each names its fix in its own words).
"""
from __future__ import annotations

import dataclasses
import difflib
import math
import types
import typing
from typing import Any, Callable


def did_you_mean(name: Any, choices) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``choices`` to ``name``, or ``""`` when none is close."""
    match = difflib.get_close_matches(str(name), [str(c) for c in choices], n=1, cutoff=0.6)
    return f" (did you mean '{match[0]}'?)" if match else ""


def short(value: Any, most: int = 60) -> str:
    """``repr(value)`` cut to ``most`` characters: a message stays one short line whatever the user passed."""
    text = repr(value)
    return text if len(text) <= most else text[:most] + f"... ({len(text)} characters)"


def describe(value: Any) -> str:
    return "null" if value is None else f"{type(value).__name__} {short(value)}"


def type_name(tp: Any) -> str:
    return getattr(tp, "__name__", None) or str(tp).replace("typing.", "")


UnknownKey = Callable[[str, str, list], str]
"""(path of the mapping, the unknown key, the known field names) -> the one-line message."""


class Reader:
    """Reads plain data into typed values, raising ``error`` (an exception class taking one message).

    ``unknown(path, key, names)`` words the line for a key the dataclass has no field for; ``check(field, value,
    path)``, if given, runs on every field value read (e.g. the params' ranges)."""

    def __init__(self, error: type[Exception], unknown: UnknownKey,
                 check: Callable[[dataclasses.Field, Any, str], None] | None = None, mapping: str = "a mapping"):
        self.error, self.unknown, self.check, self.mapping = error, unknown, check, mapping

    def build(self, cls: type, data: Any, path: str = "") -> Any:
        """An instance of dataclass ``cls`` from the mapping ``data`` (absent fields take their defaults)."""
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise self.error(f"{path or 'config'}: expected {self.mapping}, got {type(data).__name__}")
        hints = typing.get_type_hints(cls)
        fields = {f.name: f for f in dataclasses.fields(cls)}
        values = {}
        for key, value in data.items():
            where = f"{path}.{key}" if path else str(key)
            if key not in fields:
                raise self.error(self.unknown(path, str(key), list(fields)))
            values[key] = self.value(value, hints[key], where)
            if self.check is not None:
                self.check(fields[key], values[key], where)
        try:
            return cls(**values)
        except (ValueError, TypeError) as exc:  # __post_init__ checks of the values together
            raise self.error(f"{path or 'config'}: {exc}") from None

    def value(self, value: Any, tp: Any, path: str) -> Any:
        """``value`` checked against the type ``tp`` (and converted: lists to tuples, ints to floats)."""
        origin, args = typing.get_origin(tp), typing.get_args(tp)
        if origin in (typing.Union, types.UnionType):
            if value is None and type(None) in args:
                return None
            errors = []
            for a in (a for a in args if a is not type(None)):
                try:
                    return self.value(value, a, path)
                except self.error as exc:
                    errors.append(exc)
            finite = [e for e in errors if "finite number" in str(e)]  # the right type, a NaN/inf inside: say so
            if finite:
                raise finite[0]
            raise self.error(f"{path}: expected {' or '.join(type_name(a) for a in args)}, got {describe(value)}")
        if origin is typing.Literal:
            if value in args and type(value) in {type(a) for a in args}:
                return value
            choices = ", ".join(repr(a) for a in args)
            raise self.error(f"{path}: expected one of {choices}, got {describe(value)}{did_you_mean(value, args)}")
        if origin in (tuple, list):
            if not isinstance(value, (list, tuple)):
                raise self.error(f"{path}: expected a list, got {describe(value)}")
            if origin is list or (len(args) == 2 and args[1] is Ellipsis):
                items = [self.value(v, args[0], f"{path}[{i}]") for i, v in enumerate(value)]
                return items if origin is list else tuple(items)
            if len(value) != len(args):
                raise self.error(f"{path}: expected a list of {len(args)} values, got {len(value)}")
            return tuple(self.value(v, a, f"{path}[{i}]") for i, (v, a) in enumerate(zip(value, args)))
        if dataclasses.is_dataclass(tp):
            return self.build(tp, value, path)
        if tp is bool:
            if isinstance(value, bool):
                return value
        elif tp is int:
            if isinstance(value, int) and not isinstance(value, bool):
                return value
        elif tp is float:
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                if not math.isfinite(value):
                    raise self.error(f"{path}: must be a finite number, got {value}; give a finite value")
                return float(value)
        elif tp is str:
            if isinstance(value, str):
                return value
        else:
            raise TypeError(f"{path}: unsupported field type {type_name(tp)}")
        raise self.error(f"{path}: expected {type_name(tp)}, got {describe(value)}")

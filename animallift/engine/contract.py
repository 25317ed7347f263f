"""Stage outputs: the frozen dataclass a stage returns, its array fields checked whenever the stage runs.

A stage's return annotation names its output type, e.g. ``-> Geometry``; the type's fields declared with
:func:`animallift.fields.array` (``vertices: np.ndarray = array("float32", "N", 3)``) are its contract: dtype and
shape (ints: that size; names: any size, the same name the same size across the output's fields; ``...`` last:
any further dimensions). An ``optional=True`` field may be None. The dataclass is the whole contract a
downstream stage, evaluation and USD export may rely on, and the codec stores exactly its fields. A violation is
a bug in the stage, not bad input: it raises :class:`StageOutputError` before anything is stored.
"""
from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from animallift.engine.codecs import DirectoryArtifact
from animallift.engine.errors import DeclarationError, StageOutputError
from animallift.fields import ArraySpec, array_specs

Out = ArraySpec


def check_output_type(implementation: str, cls: Any) -> None:
    """DeclarationError unless ``cls`` is a frozen dataclass whose array-typed fields all declare dtype and
    shape (or :class:`DirectoryArtifact`)."""
    if cls is DirectoryArtifact:
        return
    if not (isinstance(cls, type) and dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen):
        raise DeclarationError(f"{implementation}: the return annotation must be a frozen dataclass of arrays "
                               f"or DirectoryArtifact, got {getattr(cls, '__name__', cls)!r}")
    import typing

    hints = typing.get_type_hints(cls)
    specs = array_specs(cls)
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        if f.name not in specs and (tp is np.ndarray or np.ndarray in typing.get_args(tp)):
            raise DeclarationError(f"{implementation}: {cls.__name__}.{f.name} is an array; declare its dtype and "
                                   f"shape with animallift.fields.array(...)")
    if not specs:
        raise DeclarationError(f"{implementation}: {cls.__name__} declares no array fields")


def _check_one(where: str, spec: ArraySpec, value: Any, sizes: dict[str, int], scalar: bool) -> None:
    arr = np.asarray(value, spec.dtype) if scalar else np.asarray(value)
    if str(arr.dtype) != spec.dtype:
        raise StageOutputError(f"{where} is {arr.dtype}, declared {spec.describe()}")
    open_ended = bool(spec.shape) and spec.shape[-1] is Ellipsis
    fixed = spec.shape[:-1] if open_ended else spec.shape
    if len(arr.shape) < len(fixed) or (not open_ended and len(arr.shape) != len(fixed)):
        raise StageOutputError(f"{where} has shape {list(arr.shape)}, declared {spec.describe()}")
    for got, want in zip(arr.shape, fixed):
        if isinstance(want, int) and got != want:
            raise StageOutputError(f"{where} has shape {list(arr.shape)}, declared {spec.describe()}")
        if isinstance(want, str):
            if sizes.setdefault(want, got) != got:
                raise StageOutputError(f"{where} has {want} = {got} but another output of the stage has "
                                       f"{want} = {sizes[want]} (declared {spec.describe()})")


def check_outputs(implementation: str, cls: Any, value: Any) -> None:
    """Raise StageOutputError unless ``value`` is a ``cls`` whose array fields keep their declarations."""
    import typing

    if cls is None:
        return
    if not isinstance(value, cls):
        raise StageOutputError(f"{implementation} returned {type(value).__name__}, declared {cls.__name__}")
    if cls is DirectoryArtifact:
        return
    hints = typing.get_type_hints(cls)
    sizes: dict[str, int] = {}
    for name, spec in array_specs(cls).items():
        v = getattr(value, name)
        if v is None:
            if spec.optional:
                continue
            raise StageOutputError(f"{implementation} did not return its declared output {name!r}")
        _check_one(f"{implementation}'s {name!r}", spec, v, sizes, hints[name] in (float, int, bool))

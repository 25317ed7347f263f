"""Declared stage outputs: the names, dtypes and shapes an artifact must have, checked when it is made.

A stage declares ``outputs={"vertices": out("float32", "N", 3), ...}`` (a dict-valued artifact: npz,
safetensors) or ``outputs=out("uint8", "H", "W", 3)`` (one array: the image codec). Dimensions are ints (that
size), names (any size, but the same name means the same size across the stage's outputs) or ``...`` (any number
of further dimensions). A key marked ``optional=True`` may be absent; an undeclared key is an error, so the
declaration is the whole contract a downstream stage, evaluation and USD export may rely on. A violation is a
bug in the stage, not bad input: it raises :class:`StageOutputError` before anything is stored.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from animallift.engine.errors import DeclarationError, StageOutputError


@dataclass(frozen=True)
class Out:
    dtype: str
    shape: tuple
    optional: bool = False
    doc: str = ""

    def describe(self) -> str:
        dims = ", ".join("..." if d is Ellipsis else str(d) for d in self.shape)
        return f"{self.dtype} [{dims}]"


def out(dtype: str, *shape, optional: bool = False, doc: str = "") -> Out:
    """An output's contract: numpy dtype name and shape (ints, dimension names, ``...``)."""
    try:
        np.dtype(dtype)
    except TypeError:
        raise DeclarationError(f"output dtype {dtype!r} is not a numpy dtype name") from None
    for i, d in enumerate(shape):
        if d is Ellipsis and i != len(shape) - 1:
            raise DeclarationError("... may only end an output shape")
        if not (d is Ellipsis or isinstance(d, str) or (isinstance(d, int) and d >= 0)):
            raise DeclarationError(f"output dimension {d!r} must be an int >= 0, a name or ...")
    return Out(str(np.dtype(dtype)), tuple(shape), optional, doc)


def _check_one(where: str, spec: Out, value: Any, sizes: dict[str, int]) -> None:
    arr = np.asarray(value)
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


def check_outputs(implementation: str, outputs: dict[str, Out] | Out | None, value: Any) -> None:
    """Raise StageOutputError unless ``value`` keeps the declared ``outputs`` (None: nothing declared)."""
    if outputs is None:
        return
    sizes: dict[str, int] = {}
    if isinstance(outputs, Out):
        _check_one(f"{implementation}'s output", outputs, value, sizes)
        return
    if not isinstance(value, dict):
        raise StageOutputError(f"{implementation} returned {type(value).__name__}, declared a dict of arrays")
    extra = sorted(set(value) - set(outputs))
    if extra:
        raise StageOutputError(f"{implementation} returned undeclared output(s) {', '.join(extra)}; declare them")
    for name, spec in outputs.items():
        if name not in value:
            if spec.optional:
                continue
            raise StageOutputError(f"{implementation} did not return its declared output {name!r}")
        _check_one(f"{implementation}'s {name!r}", spec, value[name], sizes)


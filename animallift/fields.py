"""Field declarations shared by domain dataclasses and the pipeline engine: params and arrays.

Domain code never imports the engine, yet its typed config and results are what the stages take and return. So
the two kinds of field metadata the engine reads live here, in plain ``dataclasses.field`` metadata:

- :func:`param` — a config field with its one-line doc and valid range (a stage's params class is the domain's
  config dataclass: ``--set stage.name=value`` is checked against the field's type and range);
- :func:`array` — a result field's numpy dtype and shape (the artifact contract and the npz codec of
  :mod:`animallift.engine.codecs` are read off these).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

_MISSING = dataclasses.MISSING


def param(default: Any, doc: str, *, file: bool = False, ge: float | None = None, gt: float | None = None,
          le: float | None = None, lt: float | None = None, ignored_if_set: str | None = None,
          filename: bool = False) -> Any:
    """A params-dataclass field with its docstring.

    ``file=True`` marks a path to a file or directory (model weights, config) that enters the cache key by the
    digest of its bytes, not by its path string; an empty string means "no file".
    ``ge``/``gt``/``le``/``lt``: the valid range of a number (each element of a tuple of numbers); values
    outside it are a SpecError naming the YAML path, the range and the default. Floats must be finite
    everywhere (NaN and ±inf are refused for every float param, ranged or not).
    ``ignored_if_set="other"``: the stage does not read this param while param ``other`` is set (truthy), so it
    enters the cache key as null then (see :func:`animallift.engine.plan.stage_keys`).
    ``filename=True``: the value becomes a file name inside the stage's output (e.g. the asset's stem), so it
    must be a plain name (:func:`animallift.engine.params.check_plain_name`): no path separator, not empty,
    not ``.``/``..``.
    """
    if isinstance(default, (list, dict, set)):
        raise TypeError(f"param default {default!r} is mutable; use a tuple")
    bounds = {k: v for k, v in (("ge", ge), ("gt", gt), ("le", le), ("lt", lt)) if v is not None}
    return dataclasses.field(default=default, metadata={"doc": doc, "file": file, "bounds": bounds,
                                                        "ignored_if_set": ignored_if_set, "filename": filename})


@dataclass(frozen=True)
class ArraySpec:
    """An array's contract: numpy dtype name and shape (ints: that size; names: any size, the same name the same
    size across one result's fields; ``...`` last: any further dimensions)."""

    dtype: str
    shape: tuple
    optional: bool = False
    doc: str = ""

    def describe(self) -> str:
        dims = ", ".join("..." if d is Ellipsis else str(d) for d in self.shape)
        return f"{self.dtype} [{dims}]"


def array_spec(dtype: str, *shape, optional: bool = False, doc: str = "") -> ArraySpec:
    """Check and build an :class:`ArraySpec` (ValueError on a bad dtype or dimension)."""
    import numpy as np

    try:
        np.dtype(dtype)
    except TypeError:
        raise ValueError(f"output dtype {dtype!r} is not a numpy dtype name") from None
    for i, d in enumerate(shape):
        if d is Ellipsis and i != len(shape) - 1:
            raise ValueError("... may only end an output shape")
        if not (d is Ellipsis or isinstance(d, str) or (isinstance(d, int) and d >= 0)):
            raise ValueError(f"output dimension {d!r} must be an int >= 0, a name or ...")
    return ArraySpec(str(np.dtype(dtype)), tuple(shape), optional, doc)


def array(dtype: str, *shape, optional: bool = False, doc: str = "") -> Any:
    """A result-dataclass field holding one array of ``dtype`` and ``shape`` (a 0-d array for a scalar field
    typed ``float``/``int``/``bool``: stored with this dtype, handed back as that Python type). An optional
    field defaults to None and may stay None."""
    spec = array_spec(dtype, *shape, optional=optional, doc=doc)
    if optional:
        return dataclasses.field(default=None, metadata={"array": spec})
    return dataclasses.field(metadata={"array": spec})


def array_specs(cls: type) -> dict[str, ArraySpec]:
    """Field name -> :class:`ArraySpec` of the fields declared with :func:`array`."""
    return {f.name: f.metadata["array"] for f in dataclasses.fields(cls) if "array" in f.metadata}

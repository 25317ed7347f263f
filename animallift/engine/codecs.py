"""Codecs: how a stage's output value becomes payload files in a cache entry, and back. No pickle anywhere.

=============  ===========================================  ================================
codec          value (what the stage returns / receives)    payload files
=============  ===========================================  ================================
arrays         a frozen dataclass (the stage's return       data.npz (its :func:`animallift.fields.array`
               annotation), e.g. ``Recognition``            fields, deterministic bytes) + data.json (its
                                                            other fields: str, tuples, ...; when it has any)
directory      :class:`DirectoryArtifact`                   asset/... (moved in, not copied)
=============  ===========================================  ================================

The arrays codec is driven by the dataclass's fields alone: an array field is stored with its declared dtype (a
scalar field typed ``float``/``int``/``bool`` as a 0-d array, handed back as that Python type), an optional
field left None is not stored, every other field goes to JSON. Loading needs the class (the stage's
declaration has it); without it the fields come back as a dict (tools that look into a store).
"""
from __future__ import annotations

import dataclasses
import json
import os
import shutil
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from animallift.npz import npz_bytes
from animallift.engine.errors import DeclarationError
from animallift.fields import array_specs

@dataclass(frozen=True)
class DirectoryArtifact:
    """A directory of files (e.g. a USD asset with its textures) plus labelled entry points.

    root: the directory; outputs: label -> path relative to root (``{"usd": "asset.usdc", "preview": ...}``),
    the files ``pipeline run`` reports under ``outputs``.
    """

    root: Path
    outputs: dict[str, str] = field(default_factory=dict)


class Codec:
    name = ""

    def save(self, value: Any, dest: Path) -> dict:
        """Write ``value`` as files into the existing empty directory ``dest``; return extra manifest data."""
        raise NotImplementedError

    def load(self, src: Path, meta: dict, cls: type | None = None) -> Any:
        """Read the value back from ``src`` (``meta``: what :meth:`save` returned; ``cls``: the value's type)."""
        raise NotImplementedError


def _scalar_type(cls: type, name: str) -> type | None:
    """float/int/bool when field ``name`` of ``cls`` is typed as that Python scalar (stored as a 0-d array)."""
    tp = typing.get_type_hints(cls).get(name)
    return tp if tp in (float, int, bool) else None


def normalize(value: Any) -> Any:
    """``value`` as the arrays codec hands it back after a save and load: scalar fields rounded through their
    declared dtype (a float32 ``animal_mass`` is read back as that float32 value). Downstream stages always get
    this form, whether their input was just computed or loaded from the cache, so both give the same bytes."""
    cls = type(value)
    changes = {}
    for name, spec in array_specs(cls).items():
        v = getattr(value, name)
        tp = _scalar_type(cls, name)
        if v is not None and tp is not None:
            changes[name] = tp(np.asarray(v, spec.dtype).reshape(-1)[0])
    return dataclasses.replace(value, **changes) if changes else value


class ArraysCodec(Codec):
    name = "arrays"

    def save(self, value, dest):
        if not (dataclasses.is_dataclass(value) and not isinstance(value, type)):
            raise DeclarationError(f"arrays codec expects a dataclass instance, got {type(value).__name__}")
        specs = array_specs(type(value))
        arrays, other = {}, {}
        for f in dataclasses.fields(value):
            v = getattr(value, f.name)
            if f.name in specs:
                if v is not None:
                    want = specs[f.name].dtype
                    a = np.asarray(v, want) if _scalar_type(type(value), f.name) else np.asarray(v)
                    if a.dtype.kind not in "biuf":
                        raise DeclarationError(f"arrays codec: {f.name!r} has dtype {a.dtype}; only bool/int/float")
                    if str(a.dtype) != want:
                        raise DeclarationError(f"arrays codec: {f.name!r} has dtype {a.dtype}, declared {want}")
                    arrays[f.name] = a
            else:
                other[f.name] = v
        if arrays:
            (dest / "data.npz").write_bytes(npz_bytes(arrays))  # the same arrays, the same bytes
        if other:
            (dest / "data.json").write_text(json.dumps(other, sort_keys=True, indent=1, allow_nan=False) + "\n")
        return {"arrays": {k: [str(a.dtype), list(a.shape)] for k, a in sorted(arrays.items())},
                "json": sorted(other)}

    def load(self, src, meta, cls=None):
        values: dict[str, Any] = {}
        if meta.get("arrays"):
            with np.load(src / "data.npz", allow_pickle=False) as z:
                values.update({k: z[k] for k in z.files})
        if meta.get("json"):
            values.update(json.loads((src / "data.json").read_text()))
        if cls is None:
            return values
        names = {f.name: f for f in dataclasses.fields(cls)}
        hints = typing.get_type_hints(cls)
        for k in list(values):
            if k not in names:
                raise DeclarationError(f"stored field {k!r} is not a field of {cls.__name__}")
            tp = _scalar_type(cls, k) if k in array_specs(cls) else None
            if tp is not None:
                values[k] = tp(values[k].reshape(-1)[0])
            elif typing.get_origin(hints[k]) is tuple and isinstance(values[k], list):
                values[k] = tuple(values[k])  # JSON has lists only
        return cls(**values)


class DirectoryCodec(Codec):
    name = "directory"

    def save(self, value, dest):
        if not isinstance(value, DirectoryArtifact):
            raise DeclarationError(f"directory codec expects a DirectoryArtifact, got {type(value).__name__}")
        root = Path(value.root)
        for label, rel in value.outputs.items():
            if not (root / rel).is_file():
                raise DeclarationError(f"directory artifact output {label!r}: {rel} is not a file in {root}")
        try:
            os.replace(root, dest / "asset")  # scratch dirs live on the cache's filesystem: a rename, no copy
        except OSError:
            shutil.copytree(root, dest / "asset")
        return {"outputs": dict(sorted(value.outputs.items()))}

    def load(self, src, meta, cls=None):
        return DirectoryArtifact(src / "asset", dict(meta.get("outputs", {})))


CODECS: dict[str, Codec] = {c.name: c for c in (ArraysCodec(), DirectoryCodec())}

"""Atomic file writes, for domain code and the pipeline engine alike: a temp file beside the target, then one
``os.replace``; and the deterministic npz bytes both write.

A reader (or a killed process) never sees half a file: the target either keeps its old bytes or gets all the
new ones. The temp name is unique per call and created by the writer itself, so the final file gets the
process's normal permissions (``mkstemp`` would leave 0600). The engine names its temps with its owner token
(``.<name>.<token>.tmp``: a killed run's leftovers are told from a live run's by it, animallift/engine/owner.py).
This module imports nothing of the project, so the engine may use it.
"""
from __future__ import annotations

import contextlib
import io
import json
import os
import uuid
import zipfile
from collections.abc import Iterator, Mapping
from pathlib import Path

import numpy as np


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike, token: str | None = None) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` with the same suffix (so writers that pick a format from the
    name still do); on success it is renamed onto ``path``, on failure it is removed and ``path`` is untouched.
    ``token``: the temp is ``.<name>.<token>.tmp`` instead (the engine's owner token)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / (f".{path.name}.{token}.tmp" if token else
                         f".{path.stem}.{uuid.uuid4().hex[:12]}.tmp{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write_bytes(path: str | os.PathLike, data: bytes, token: str | None = None) -> None:
    with atomic_output(path, token) as tmp:
        with open(tmp, "xb") as fh:  # created here: never someone else's file of that name
            fh.write(data)


def atomic_write_text(path: str | os.PathLike, text: str, token: str | None = None) -> None:
    atomic_write_bytes(path, text.encode("utf-8"), token)


def npz_bytes(arrays: Mapping[str, np.ndarray]) -> bytes:
    """An ``.npz`` (stored, uncompressed) whose bytes depend only on the arrays (sorted by name): ``np.savez``
    stamps the current time into every zip entry, which would break same-seed → same-bytes. No pickle."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_STORED) as zf:
        for name in sorted(arrays):
            arr = np.ascontiguousarray(arrays[name])
            if arr.dtype == object:
                raise TypeError(f"{name}: object arrays cannot be stored without pickle")
            entry = io.BytesIO()
            np.lib.format.write_array(entry, arr, allow_pickle=False)
            zf.writestr(zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0)), entry.getvalue())
    return buf.getvalue()


def atomic_write_json(path: str | os.PathLike, obj) -> None:
    """Sorted-key, 2-space-indented JSON with a trailing newline (the same object gives the same bytes)."""
    atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")


def atomic_savefig(fig, path: str | os.PathLike, dpi: int = 110) -> None:
    """A matplotlib figure saved atomically; the format follows the suffix of ``path`` (png by default)."""
    path = Path(path)
    with atomic_output(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip(".") or "png")

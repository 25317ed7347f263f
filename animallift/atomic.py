"""Atomic file writes for all domain code: a temp file beside the target, then one ``os.replace``.

A reader (or a killed process) never sees half a file: the target either keeps its old bytes or gets all the
new ones. The temp name is unique per call and created by the writer itself, so the final file gets the
process's normal permissions (``mkstemp`` would leave 0600). The pipeline engine keeps its own store writer
(animallift/engine/store.py) because the engine must not import domain code.
"""
from __future__ import annotations

import contextlib
import json
import os
import uuid
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` with the same suffix (so writers that pick a format from the
    name still do); on success it is renamed onto ``path``, on failure it is removed and ``path`` is untouched."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / f".{path.stem}.{uuid.uuid4().hex[:12]}.tmp{path.suffix}"
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> None:
    with atomic_output(path) as tmp:
        tmp.write_bytes(data)


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path: str | os.PathLike, obj) -> None:
    """Sorted-key, 2-space-indented JSON with a trailing newline (the same object gives the same bytes)."""
    atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")


def atomic_savefig(fig, path: str | os.PathLike, dpi: int = 110) -> None:
    """A matplotlib figure saved atomically; the format follows the suffix of ``path`` (png by default)."""
    path = Path(path)
    with atomic_output(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip(".") or "png")

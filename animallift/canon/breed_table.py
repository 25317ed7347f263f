"""Precomputed shape-key coefficients of every breed-table breed, so no run fits them.

:func:`animallift.canon.morphology.breed_coeffs` fits a breed's keys to its figures (Gauss–Newton over ~60 shape
evaluations, 0.3–0.5 s of CPU per breed). The result depends on the breed table, the fitter and the template only,
never on the photo or the seed, yet a cold `pipeline run` fitted its five likeliest breeds (2.5 s of its 11 s of
CPU, issue 25) and every datagen process fitted the breeds it drew. This module keeps all of them in the committed
file ``breed_coeffs.npz`` (float64, exactly what the fit returns) and serves them to ``breed_coeffs``.

Safety, as :mod:`animallift.coat.candidates`: the file records a digest of the canon sources (``canon/*.py``,
``canon/*.yaml``, ``errors.py``, ``atomic.py``) and of the template's arrays; on any mismatch it is ignored and the
breeds are fitted as before (same values). ``pipeline precompute`` regenerates it (morphology.build_breed_table); tests/canon/test_breed_table.py
fails when it is stale and checks stored coefficients against fresh fits.
"""
from __future__ import annotations

import dataclasses
import hashlib
import os
from pathlib import Path

import numpy as np

TABLE = Path(__file__).with_name("breed_coeffs.npz")
_PKG = Path(__file__).resolve().parents[1]
# Everything the fit executes: the canon package (morphology, breeds + breeds.yaml, measure, shape space, template)
# and what it imports (errors; atomic writes of the template cache); tests check this covers the fitter's imports.
SOURCES = ("canon/*.py", "canon/*.yaml", "errors.py", "atomic.py")
_loaded: dict = {}


def source_files() -> list[Path]:
    return sorted({p for pat in SOURCES for p in _PKG.glob(pat)})


def digest(template) -> str:
    """sha256 of the fitter's sources (relative path + bytes) and of every array of the template."""
    h = hashlib.sha256(b"breed_coeffs-v1\n")
    for p in source_files():
        h.update(p.relative_to(_PKG).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
    for f in dataclasses.fields(template):
        a = getattr(template, f.name)
        if isinstance(a, np.ndarray):
            a = np.ascontiguousarray(a)
            h.update(f"{f.name}{a.dtype}{a.shape}".encode() + a.tobytes())
    return h.hexdigest()


def stored(template) -> dict[str, np.ndarray]:
    """{breed id: coeffs float64 [K]} from the committed file; {} when missing or stale."""
    key = id(template)
    if key not in _loaded:
        table: dict = {}
        if TABLE.is_file():
            with np.load(TABLE, allow_pickle=False) as z:
                if str(z["digest"]) == digest(template):
                    table = {str(b): c for b, c in zip(z["breed"], z["coeffs"])}
        _loaded[key] = (template, table)  # the template is kept so id() stays unique
    return _loaded[key][1]


def write(template, table: dict[str, np.ndarray], path: Path = TABLE) -> int:
    """Write ``{breed id: coeffs [K]}`` to ``path`` atomically under the current digest; returns the row count.
    The fitting loop is :func:`animallift.canon.morphology.build_breed_table` (this module imports nothing of
    canon, so morphology can read it without an import cycle)."""
    ids = sorted(table)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(tmp, digest=np.array(digest(template)), breed=np.array(ids),
                        coeffs=np.stack([table[i] for i in ids]))
    os.replace(tmp, path)
    _loaded.clear()
    return len(ids)

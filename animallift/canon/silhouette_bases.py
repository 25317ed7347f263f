"""Per-species shape corrections fitted to real silhouettes (``silhouette_bases.yaml``, issue 22).

``benchmarks/bench_base_fit.py --write`` fits, per species, one correction of the species base's body keys to
side-view photos of standing animals (animallift/fit/base_fit.py: per-photo camera and standing pose, a shared
correction, the anatomy figures as a penalty) and stores it here; :func:`animallift.canon.morphology.fit_coeffs`
adds it to every breed of the species after the figure fit (before the size is set), so every breed inherits it.
Each entry records the photos it was fitted to (file names; the photos themselves are not in the repo when
research-use only).
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Mapping

import numpy as np

from animallift.canon.breeds import BreedTableError
from animallift.canon.shape_space import SHAPE_KEY_NAMES

TABLE_PATH = Path(__file__).with_name("silhouette_bases.yaml")
VERSION = 1
_LIMIT = 3.0  # |β| of one correction: a larger value is a slip, not a fit


def parse(doc, origin: str = "silhouette_bases.yaml") -> dict[str, dict[str, float]]:
    """{species: {key: β}} of a parsed document; BreedTableError names the bad entry."""
    if not isinstance(doc, Mapping) or doc.get("version") != VERSION or not isinstance(doc.get("species"), Mapping):
        raise BreedTableError(f"{origin}: expected version: {VERSION} and a 'species' mapping")
    out = {}
    for sp, entry in doc["species"].items():
        keys = (entry or {}).get("delta") if isinstance(entry, Mapping) else None
        if not isinstance(keys, Mapping):
            raise BreedTableError(f"{origin}: species.{sp} needs a 'delta' mapping of shape keys")
        for k, v in keys.items():
            if k not in SHAPE_KEY_NAMES or k == "size":
                raise BreedTableError(f"{origin}: species.{sp}.delta.{k}: not an additive shape key")
            if isinstance(v, bool) or not isinstance(v, (int, float)) or abs(float(v)) > _LIMIT:
                raise BreedTableError(f"{origin}: species.{sp}.delta.{k} = {v!r} is not a number within ±{_LIMIT}")
        out[str(sp)] = {str(k): float(v) for k, v in keys.items()}
    return out


@lru_cache(maxsize=1)
def corrections() -> dict[str, dict[str, float]]:
    """The shipped corrections ({} when the file is absent)."""
    import yaml

    if not TABLE_PATH.is_file():
        return {}
    return parse(yaml.safe_load(TABLE_PATH.read_text()), TABLE_PATH.name)


def correction(species: str) -> np.ndarray:
    """float64 [K] (order SHAPE_KEY_NAMES): the species' correction, zeros when it has none."""
    c = np.zeros(len(SHAPE_KEY_NAMES))
    for k, v in corrections().get(species, {}).items():
        c[SHAPE_KEY_NAMES.index(k)] = v
    return c


def write_corrections(deltas: Mapping[str, Mapping[str, float]], photos: Mapping[str, list[str]],
                      note: str = "benchmarks/bench_base_fit.py", path: Path = TABLE_PATH) -> Path:
    """Write ``deltas`` {species: {key: β}} (with the photo names each was fitted to) atomically, keeping the
    species not given."""
    import yaml

    from animallift.atomic import atomic_write_text

    doc = {"version": VERSION, "species": {}}
    if path.is_file():
        doc = yaml.safe_load(path.read_text()) or doc
    for sp, d in deltas.items():
        doc["species"][sp] = {"source": f"silhouette fit of {len(photos.get(sp, []))} photos ({note})",
                              "photos": list(photos.get(sp, [])),
                              "delta": {k: round(float(v), 4) for k, v in d.items() if abs(float(v)) >= 1e-4}}
    parse(doc)
    header = "# " + __doc__.splitlines()[0] + "\n# Written by benchmarks/bench_base_fit.py --write; see RESULTS.md (issue 22).\n"
    atomic_write_text(path, header + yaml.safe_dump(doc, sort_keys=True, width=110))
    corrections.cache_clear()
    return path

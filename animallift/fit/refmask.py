"""Hand-traced reference masks: polygons in a JSON file, rasterised onto their photo.

The file (benchmarks/devset_masks/<photo stem>.json) holds the photo's name, sha256 and upright size, and the
animal's outline as ``add`` polygons (united) and ``subtract`` polygons (cut out afterwards: the gap between
legs, a frisbee in the mouth), each a list of [x, y] vertices in pixels of the upright photo (x right, y down,
pixel (row r, col c) covering [c, c+1) × [r, r+1)). The mask is what a person traced, not the project's
pipeline: :func:`load_reference_mask` checks the photo's hash so a mask never scores a different picture.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from animallift.errors import InputError
from animallift.imaging import file_digest


@dataclass(frozen=True)
class ReferenceMask:
    """One photo's traced outline: ``add`` and ``subtract`` polygons (float [V,2] arrays, x/y pixels)."""

    photo: str
    sha256: str
    width: int
    height: int
    add: tuple[np.ndarray, ...]
    subtract: tuple[np.ndarray, ...] = ()

    def raster(self) -> np.ndarray:
        """bool [H, W]: pixels whose centre lies inside an ``add`` polygon and outside every ``subtract`` one."""
        out = np.zeros((self.height, self.width), bool)
        for poly in self.add:
            out |= polygon_raster(poly, self.width, self.height)
        for poly in self.subtract:
            out &= ~polygon_raster(poly, self.width, self.height)
        return out


def polygon_raster(poly: np.ndarray, width: int, height: int) -> np.ndarray:
    """bool [H, W]: pixel centres (c + 0.5, r + 0.5) inside the polygon (even-odd rule, vertices [V,2] x/y)."""
    from skimage.draw import polygon

    p = np.asarray(poly, np.float64)
    rr, cc = polygon(p[:, 1] - 0.5, p[:, 0] - 0.5, shape=(height, width))
    out = np.zeros((height, width), bool)
    out[rr, cc] = True
    return out


def read_reference(path: str | Path) -> ReferenceMask:
    """The :class:`ReferenceMask` in the JSON file ``path``; InputError naming the file if it is malformed."""
    path = Path(path)
    try:
        d = json.loads(path.read_text())
        w, h = (int(v) for v in d["image_size"])
        add = tuple(_poly(p) for p in d["add"])
        sub = tuple(_poly(p) for p in d.get("subtract", []))
        ref = ReferenceMask(photo=str(d["photo"]), sha256=str(d["sha256"]), width=w, height=h, add=add,
                            subtract=sub)
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise InputError(f"{path}: not a reference-mask file ({e}); see benchmarks/devset_masks/README.md") from e
    if not add:
        raise InputError(f"{path}: no 'add' polygon; trace the animal's outline first")
    return ref


def _poly(p) -> np.ndarray:
    a = np.asarray(p, np.float64)
    if a.ndim != 2 or a.shape[1] != 2 or len(a) < 3:
        raise ValueError(f"a polygon needs ≥ 3 [x, y] vertices, got shape {a.shape}")
    return a


def load_reference_mask(folder: str | Path, photo: str | Path) -> np.ndarray | None:
    """bool [H, W]: the traced mask of ``photo`` from ``folder`` (file <stem>.json), or None if it has none.
    InputError if the file's sha256 is not the photo's (a different or edited picture)."""
    photo = Path(photo)
    path = Path(folder) / f"{photo.stem}.json"
    if not path.is_file():
        return None
    ref = read_reference(path)
    digest = file_digest(photo)
    if digest != ref.sha256:
        raise InputError(f"{path}: traced on a photo with sha256 {ref.sha256[:12]}…, but {photo} has "
                         f"{digest[:12]}…; trace this photo again or point at the right one")
    return ref.raster()

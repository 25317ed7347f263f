"""Precomputed quantile curves of the recipe candidates (the texture stage's step 1), so no run paints them.

The candidates of :func:`animallift.coat.photo_coat.pick_recipe` are low-resolution recipe coats whose CIELAB
quantile curves are compared with the photo's. They depend on (species, breed, colourway seed, resolution) only,
never on the photo, yet painting the 15 of one photo took ~0.9 s of a 2-core run (issue 13). This module keeps
every breed-table breed's default candidates (seed 0, ``K_MAX`` colourways, 64² texels) in the committed file
``candidate_curves.npz`` (~0.3 MB) and serves them to ``_candidates``.

Safety: the file records a digest of the source files that paint a coat and of the template's arrays; on any
mismatch it is ignored and the curves are computed as before (same values: the file holds exactly what the code
computes, float64). ``pipeline precompute`` (or ``python -m animallift.coat.candidates``) regenerates it;
tests/coat/test_candidates.py fails when it is stale and checks stored curves against freshly painted ones.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

TABLE = Path(__file__).with_name("candidate_curves.npz")
RES = 64
K_MAX = 3
SEED = 0
_PKG = Path(__file__).resolve().parents[1]
# Everything coat_texture and quantile_curves execute (tests check this covers their animallift imports).
SOURCES = ("canon/*.py", "canon/*.yaml", "synth/texture*.py", "synth/noise.py", "synth/groom_fields.py",
           "photo/colour.py", "coat/curves.py", "errors.py", "atomic.py")
_loaded: dict = {}


def candidate_seed(breed: str, k: int, seed: int = SEED) -> int:
    """The colourway seed of candidate ``k`` of ``breed`` (stable per breed name)."""
    b_i = int.from_bytes(breed.encode()[:4].ljust(4, b"_"), "little") % 997
    return seed * 1000 + b_i * 17 + k


def source_files() -> list[Path]:
    return sorted({p for pat in SOURCES for p in _PKG.glob(pat)})


def digest(template) -> str:
    """sha256 of the coat-painting sources (relative path + bytes) and of the template's arrays."""
    h = hashlib.sha256(f"res={RES};k={K_MAX};seed={SEED}\n".encode())
    for p in source_files():
        h.update(p.relative_to(_PKG).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
    for a in (template.vertices, template.faces, template.uv, template.uv_faces, template.face_part):
        a = np.ascontiguousarray(a)
        h.update(f"{a.dtype}{a.shape}".encode() + a.tobytes())
    return h.hexdigest()


def paint_curves(template, species: str, breed: str, s: int, res: int = RES) -> np.ndarray:
    """float64 [Q,3]: quantile curves of the low-resolution recipe coat (breed, colourway seed s)."""
    from animallift.coat.curves import quantile_curves
    from animallift.photo.colour import srgb_to_lab
    from animallift.synth.texture import coat_texture

    img, _ = coat_texture(template, species, breed, np.random.default_rng(s), res=res, detail=False)
    return quantile_curves(srgb_to_lab(img[template.uv_mask(res)].astype(np.float64)))


def stored(template) -> dict[tuple[str, str, int], np.ndarray]:
    """{(species, breed, seed): curves [Q,3]} from the committed file; {} when missing or stale."""
    key = id(template)
    if key not in _loaded:
        table: dict = {}
        if TABLE.is_file():
            with np.load(TABLE, allow_pickle=False) as z:
                if str(z["digest"]) == digest(template):
                    curves = z["curves"]
                    table = {(str(sp), str(b), int(s)): curves[i]
                             for i, (sp, b, s) in enumerate(zip(z["species"], z["breed"], z["seed"]))}
        _loaded[key] = (template, table)  # the template is kept so id() stays unique
    return _loaded[key][1]


def build(template, path: Path = TABLE) -> int:
    """Paint every breed-table breed's K_MAX default candidates and write ``path`` atomically; returns count."""
    from animallift.canon.morphology import BREEDS

    rows, curves = [], []
    for species in BREEDS:
        for breed in BREEDS[species]:
            for k in range(K_MAX):
                s = candidate_seed(breed, k)
                rows.append((species, breed, s))
                curves.append(paint_curves(template, species, breed, s))
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(tmp, digest=np.array(digest(template)), species=np.array([r[0] for r in rows]),
                        breed=np.array([r[1] for r in rows]), seed=np.array([r[2] for r in rows], dtype=np.int64),
                        curves=np.stack(curves))
    os.replace(tmp, path)
    _loaded.clear()
    return len(rows)


if __name__ == "__main__":
    from animallift.canon.template import load_template

    print(f"{build(load_template())} candidate curves -> {TABLE}")

"""Table-driven coat recipe: paints a breed's coat from breeds.yaml (colours + pattern) for table breeds that
have no hand-written recipe in texture_coats.py / texture_coats_wild.py.

``resolve(breed, handcrafted)`` maps a table id (or old name) to the hand-written recipe name it has, if any.
"""
from __future__ import annotations

import numpy as np

from animallift.synth import texture_layers as L
from animallift.synth.noise import Noise3
from animallift.synth.texture_coat_paint import Coat, _black_and_tan, _tabby, _white_points
from animallift.synth.texture_surface import Surface

_NOSE = {"cat": "pink", "lion": "lion"}
_EYE = {"cat": "green", "fox": "amber", "wolf": "amber", "lion": "amber"}


def resolve(breed: str, handcrafted) -> str | None:
    """The hand-written recipe name for ``breed`` (its id or one of its aliases), or None."""
    if breed in handcrafted:
        return breed
    from animallift.canon.breeds import BreedTableError, get_breed
    try:
        entry = get_breed(breed)
    except BreedTableError:
        return None
    for name in (entry.id, *entry.aliases):
        if name in handcrafted:
            return name
    return None


def table_or(breed: str, handcrafted, s, nz, rng):
    """(name of the hand-written recipe, None) or (None, table-driven Coat) for a table breed."""
    name = resolve(breed, handcrafted)
    if name is not None:
        return name, None
    from animallift.canon.breeds import BreedTableError, get_breed
    try:
        get_breed(breed)
    except BreedTableError:
        return breed, None  # not in the table: the recipe's default branch
    return None, table_coat(breed, s, nz, rng)


def table_coat(breed: str, s: Surface, nz: Noise3, rng: np.random.Generator) -> Coat:
    """Coat of a table breed: colours from the table (jittered), pattern painter chosen by ``coat.pattern``."""
    from animallift.canon.breeds import get_breed

    entry = get_breed(breed)
    cols = [c.srgb for c in entry.coat.colours]
    names = [c.name for c in entry.coat.colours]
    non_white = [c for c, n in zip(cols, names) if n not in ("white", "cream")] or cols
    pattern = entry.coat.pattern
    # the first colour is the most common; others appear as varieties (solid) or as the second pigment
    first = cols[0] if rng.random() < 0.6 or pattern != "solid" else cols[int(rng.integers(len(cols)))]
    if entry.species == "cat" and pattern in ("tabby", "spotted"):  # the listed grounds are varieties of the
        first = non_white[int(rng.integers(len(non_white)))]     # one pattern (silver, bronze, brown tabby)
    second = cols[1] if len(cols) > 1 else (0.06, 0.05, 0.05)
    sp = entry.species
    k = Coat(s, nz, rng, f"table_{pattern}", first, _EYE.get(sp, "brown"), _NOSE.get(sp, "black"))
    if pattern == "solid":
        k.shade(L.underside(s, nz, -0.3, 0.25), 1.1)
    elif pattern in ("bicolour", "tuxedo"):
        if "white" in names:
            k.col[:] = k.swatch("base", non_white[int(rng.integers(len(non_white)))])
        k.paint("white_underside", "white", L.underside(s, nz, -0.35, 0.2))
        _white_points(k, 1.0, 0.9, 0.5 if pattern == "bicolour" else 0.8, 0.4)
    elif pattern == "tricolour":
        k.col[:] = k.swatch("base", cols[0])
        k.paint("saddle", "black", L.dorsal(s, nz, 0.15, 0.2, x_range=(0.05, 0.95), rough=0.5, tail=True))
        k.paint("white_underside", "white", L.underside(s, nz, -0.2, 0.2))
        k.paint("white_socks", "white", L.socks(s, nz, rng.uniform(0.6, 1.3)))
        k.paint("white_chest", "white", L.bib(s, nz, 0.8))
    elif pattern == "tan_points":
        _black_and_tan(k, tan=second)
    elif pattern == "saddle":
        k.paint("saddle", second, L.dorsal(s, nz, 0.05, 0.25, x_range=(-0.1, 1.0), rough=0.4))
    elif pattern == "sable":
        k.shade(L.dorsal(s, nz, 0.3, 0.3), 0.6)
        if "white" in names:
            _white_points(k, 1.0, 0.7, 0.4, 0.5)
    elif pattern == "mask":
        k.paint("mask", (0.06, 0.05, 0.05) if sp != "bear" else cols[-1], L.muzzle_mask(s, nz, 0.9))
        k.shade(L.dorsal(s, nz, 0.5), 0.9)
    elif pattern == "brindle":
        k.col[:] = k.swatch("base", (0.80, 0.62, 0.42))
        k.paint("brindle_stripes", (0.2, 0.13, 0.08), L.stripes(s, nz, 30.0, 0.4, 0.015, 0.12, broken=0.5) * 0.75)
        _white_points(k, 0.6, 0.4, 0.2, 0.1)
    elif pattern == "merle":
        k.col[:] = k.swatch("base", (0.55, 0.53, 0.52))
        k.paint("merle_patches", "black", L.patches(s, nz, 9.0, 0.35, rough=0.8))
        _white_points(k, 0.8, 0.7, 0.4, 0.3)
    elif pattern in ("piebald", "ticked", "spotted"):
        k.col[:] = k.swatch("base", "white")
        if pattern == "piebald":
            k.paint("patches", non_white[0], L.patches(s, nz, 4.0, rng.uniform(0.3, 0.55), bias=0.3 * L.dorsal(s, nz, 0.0, 0.4)))
        elif sp == "cat":
            k.col[:] = k.swatch("base", first)
            _tabby(k, "spotted", (0.16, 0.12, 0.09))
        else:
            size = 0.012 if pattern == "ticked" else 0.03
            k.paint("spots", non_white[0], L.spots(s, rng, size * 1.6, 0.35, nz=nz))
            if pattern == "ticked":
                k.paint("patches", non_white[-1], L.patches(s, nz, 4.0, 0.3) * 0.9)
    elif pattern == "tabby":
        _tabby(k, "mackerel" if rng.random() < 0.85 else "classic", (0.16, 0.12, 0.09))
    elif pattern == "points":
        k.col[:] = k.swatch("base", cols[0])
        k.paint("points", cols[-1], L.colourpoints(s, nz), name="point")
    elif pattern in ("grizzle", "agouti"):
        k.shade(L.dorsal(s, nz, 0.35, 0.3, rough=0.5), 0.7)
        k.paint("pale_underside", "cream", L.underside(s, nz, -0.3, 0.2) * 0.8)
        k.tick = 0.6
    k.streak = 0.05 if entry.coat.length in ("smooth", "hairless") else 0.10
    k.pattern = f"{entry.id}_{pattern}"
    return k

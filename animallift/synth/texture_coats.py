"""Coat recipes: per species and breed, seeded choices of palette, pattern and markings (dogs and cats here;
foxes, wolves, bears and lions in texture_coats_wild.py).

A recipe paints base colours into a ``Coat`` (texture_coat_paint.py; chart texels only); eyes, nose, fur streaks
and padding are added afterwards by texture.coat_texture. Colours are sRGB in [0,1].
"""
from __future__ import annotations

import numpy as np

from animallift.synth import texture_layers as L
from animallift.synth.noise import Noise3
from animallift.synth.texture_coat_paint import Coat, _black_and_tan, _pick, _tabby, _white_points
from animallift.synth.texture_coats_table import table_or as _table_or
from animallift.synth.texture_surface import Surface

# ------------------------------------------------------------------------------------------------ dogs
HANDCRAFTED_DOGS = ("labrador", "greyhound", "dachshund", "bulldog", "husky", "german_shepherd", "beagle", "pug")
HANDCRAFTED_CATS = ("siamese", "british_shorthair", "persian", "maine_coon", "domestic_shorthair")


def dog(breed: str, s: Surface, nz: Noise3, rng: np.random.Generator) -> Coat:
    breed, k = _table_or(breed, HANDCRAFTED_DOGS, s, nz, rng)
    if k is not None:
        return k
    if breed == "labrador":
        color = _pick(rng, {"yellow": 0.45, "black": 0.35, "chocolate": 0.2})
        k = Coat(s, nz, rng, f"solid_{color}", color, "brown" if color != "yellow" else "amber",
                 "black" if color != "chocolate" else "liver")
        k.shade(L.underside(s, nz), 1.12 if color == "yellow" else 1.05)
        if color == "yellow":
            k.shade(L.dorsal(s, nz, 0.4), 0.9)
    elif breed == "greyhound":
        color = _pick(rng, {"fawn": 0.25, "black": 0.25, "brindle": 0.2, "blue": 0.15, "white_pied": 0.15})
        if color == "white_pied":
            k = Coat(s, nz, rng, "piebald", "white", "brown", "black")
            k.paint("patches", _pick(rng, {"black": 1, "fawn": 1, "brindle": 1}),
                    L.patches(s, nz, 4.0, rng.uniform(0.25, 0.5), bias=0.3 * L.dorsal(s, nz, 0.0, 0.4)))
        else:
            k = Coat(s, nz, rng, f"solid_{color}", color, "brown", "black" if color != "blue" else "grey")
            if color == "brindle":
                k.col[:] = k.swatch("base", "fawn")
                k.paint("brindle_stripes", (0.2, 0.13, 0.08), L.stripes(s, nz, 30.0, 0.4, 0.015, 0.12, broken=0.5) * 0.75)
            _white_points(k, 0.5, 0.4, 0.1, 0.1)
        k.streak = 0.05
    elif breed == "dachshund":
        color = _pick(rng, {"red": 0.45, "black_tan": 0.35, "dapple": 0.2})
        if color == "red":
            k = Coat(s, nz, rng, "solid_red", "red", "brown", "black")
            k.shade(L.dorsal(s, nz, 0.5), 0.8)
        elif color == "black_tan":
            k = Coat(s, nz, rng, "black_and_tan", "black", "brown", "black")
            _black_and_tan(k)
        else:  # merle ("dapple"): ragged dark patches on a diluted base
            k = Coat(s, nz, rng, "merle", "silver", "blue", "black")
            k.col[:] = k.swatch("base", (0.55, 0.53, 0.52))
            k.paint("merle_patches", "black", L.patches(s, nz, 9.0, 0.35, rough=0.8))
            _black_and_tan(k)
    elif breed == "bulldog":
        color = _pick(rng, {"pied": 0.5, "fawn": 0.3, "brindle": 0.2})
        if color == "pied":
            k = Coat(s, nz, rng, "piebald", "white", "brown", "black")
            k.paint("patches", _pick(rng, {"fawn": 2, "brindle": 1, "red": 1}),
                    L.patches(s, nz, 3.5, rng.uniform(0.25, 0.5), bias=0.25 * L.dorsal(s, nz, 0.0, 0.5)))
        else:
            k = Coat(s, nz, rng, f"solid_{color}", "fawn", "brown", "black")
            if color == "brindle":
                k.paint("brindle_stripes", (0.2, 0.13, 0.08), L.stripes(s, nz, 30.0, 0.4, 0.015, 0.12, broken=0.5) * 0.7)
            k.paint("mask", "black", L.muzzle_mask(s, nz, 0.8) * 0.9)
            _white_points(k, 0.8, 0.5, 0.4, 0.0)
    elif breed in ("husky", "german_shepherd"):
        k = _husky(s, nz, rng) if breed == "husky" else _shepherd(s, nz, rng)
    elif breed == "beagle":
        k = Coat(s, nz, rng, "tricolour", "tan", "brown", "black")
        k.paint("saddle", "black", L.dorsal(s, nz, 0.15, 0.2, x_range=(0.05, 0.95), rough=0.5, tail=True))
        k.paint("white_underside", "white", L.underside(s, nz, -0.2, 0.2))
        k.paint("white_socks", "white", L.socks(s, nz, rng.uniform(0.8, 1.4)))
        k.paint("white_muzzle", "white", L.blaze(s, nz, 0.25) + L.cheeks(s, nz, 0.6))
        k.paint("white_tail_tip", "white", L.tail_tip(s, nz, 0.25))
    elif breed == "pug":
        color = _pick(rng, {"fawn": 0.75, "black": 0.25})
        k = Coat(s, nz, rng, f"{color}_mask" if color == "fawn" else "solid_black", color, "brown", "black")
        if color == "fawn":
            k.paint("mask", "black", L.muzzle_mask(s, nz, 1.0))
            k.paint("dark_ears", "black", L.ear_backs(s, nz) + 0.8 * s.soft("ear"))
            k.shade(L.dorsal(s, nz, 0.55), 0.85)
        k.streak = 0.05
    else:
        k = Coat(s, nz, rng, "solid", _pick(rng, {"tan": 1, "black": 1, "cream": 1}))
    return k


def _husky(s, nz, rng) -> Coat:
    top = _pick(rng, {"black": 0.4, "grey": 0.35, "red": 0.25})
    k = Coat(s, nz, rng, f"husky_{top}", "white", _pick(rng, {"blue": 0.5, "brown": 0.4, "amber": 0.1}),
             "black" if top != "red" else "liver")
    topc = {"black": (0.13, 0.12, 0.12), "grey": (0.42, 0.41, 0.40), "red": (0.62, 0.36, 0.18)}[top]
    cape = L.dorsal(s, nz, -0.25, 0.2, rough=0.35)
    cape *= 1.0 - L.socks(s, nz, 1.15, 0.2)
    head = s.soft("face", "ear", iterations=2) * L.dorsal(s, nz, 0.2, 0.25, tail=False)
    k.paint("cape", topc, np.maximum(cape, head * (1 - L.blaze(s, nz, 0.18))), name="top")
    k.paint("face_mask_white", "white", L.cheeks(s, nz, 1.0))
    hs = float(s.lm["head_scale"])
    goggles = np.minimum(s.dist(s.lm["eye_l"]), s.dist(s.lm["eye_r"])) / hs
    k.paint("goggles", topc, L.smoothstep(0.3, 0.18, goggles) * (rng.random() < 0.5), name="top")
    k.paint("white_underside", "white", L.underside(s, nz, -0.35, 0.15))
    k.shade(L.dorsal(s, nz, 0.6, 0.2), 0.8)
    k.tip_light = 0.25
    return k


def _shepherd(s, nz, rng) -> Coat:
    k = Coat(s, nz, rng, "black_and_tan_saddle", "tan", "brown", "black")
    k.paint("saddle", "black", L.dorsal(s, nz, 0.0, 0.25, x_range=(-0.1, 1.0), rough=0.4))
    k.paint("mask", "black", L.muzzle_mask(s, nz, 0.85))
    k.paint("dark_ears", "black", L.ear_backs(s, nz))
    k.shade(L.underside(s, nz, -0.3), 1.15)
    k.tick = 0.3
    return k


# ------------------------------------------------------------------------------------------------ cats
def cat(breed: str, s: Surface, nz: Noise3, rng: np.random.Generator) -> Coat:
    breed, k = _table_or(breed, HANDCRAFTED_CATS, s, nz, rng)
    if k is not None:
        return k
    eye = _pick(rng, {"green": 0.4, "yellow": 0.35, "amber": 0.2, "copper": 0.05})
    if breed == "siamese":
        k = Coat(s, nz, rng, "colourpoint", "cream", "blue", "brown")
        k.paint("points", _pick(rng, {"seal": 0.7, (0.45, 0.44, 0.47): 0.3}), L.colourpoints(s, nz), name="point")
        k.streak = 0.05
        return k
    if breed == "british_shorthair":
        color = _pick(rng, {"blue": 0.75, "black": 0.1, "cream": 0.15})
        k = Coat(s, nz, rng, f"solid_{color}", color, "copper", "grey" if color == "blue" else "pink")
        k.streak = 0.05
        return k
    # the table's "tabby" entry (ImageNet's tabby cat) aliases domestic_shorthair: tabbies dominate
    options = {"tabby": 0.65, "tortoiseshell": 0.07, "calico": 0.06, "black": 0.07, "white": 0.04,
               "tuxedo": 0.07, "grey": 0.04}
    if breed == "persian":
        options = {"white": 0.3, "cream": 0.15, "grey": 0.2, "calico": 0.15, "tabby": 0.2}
    if breed == "maine_coon":
        options = {"tabby": 0.7, "black": 0.1, "tortoiseshell": 0.1, "white_tabby": 0.1}
    color = _pick(rng, options)
    if color in ("tabby", "white_tabby"):
        kind = _pick(rng, {"mackerel": 0.65, "classic": 0.15, "spotted": 0.15, "rosetted": 0.05}) \
            if breed == "domestic_shorthair" else _pick(rng, {"mackerel": 0.8, "classic": 0.2})
        tone = _pick(rng, {"brown": 0.5, "silver": 0.2, "red": 0.3})
        base, stripe = {"brown": ("brown_tabby", (0.16, 0.12, 0.09)), "silver": ("silver", (0.12, 0.12, 0.12)),
                        "red": ((0.90, 0.62, 0.34), (0.70, 0.34, 0.12))}[tone]
        k = Coat(s, nz, rng, f"{kind}_tabby_{tone}", base, eye, "pink" if tone == "red" else "brown")
        _tabby(k, kind, stripe)
        if color == "white_tabby" or rng.random() < 0.25:
            k.paint("white_bib", "white", L.bib(s, nz, 0.9))
            k.paint("white_socks", "white", L.socks(s, nz, rng.uniform(0.1, 0.6)))
        return k
    if color in ("tortoiseshell", "calico"):
        k = Coat(s, nz, rng, color, "black", eye, "pink")
        orange = L.patches(s, nz, rng.uniform(7, 12) if color == "tortoiseshell" else rng.uniform(4, 6), 0.45, rough=0.9)
        k.paint("orange_patches", "ginger", orange)
        k.paint("cream_mottle", "cream", L.patches(s, nz, 20.0, 0.12, rough=1.0, salt=9.0) * 0.7)
        if color == "calico":
            k.paint("white_patches", "white", L.patches(s, nz, 3.0, 0.45, bias=0.6 * L.underside(s, nz), salt=13.0))
        return k
    if color == "tuxedo":
        k = Coat(s, nz, rng, "tuxedo", "black", eye, "pink")
        k.paint("white_bib", "white", L.bib(s, nz, 1.0))
        k.paint("white_socks", "white", L.socks(s, nz, rng.uniform(0.2, 0.7)))
        k.paint("white_muzzle", "white", L.blaze(s, nz, 0.2) * rng.integers(0, 2) + L.cheeks(s, nz, 0.5) * 0.9)
        k.paint("white_belly", "white", L.underside(s, nz, -0.4, 0.2))
        return k
    base = {"black": "black", "white": "white", "grey": "blue", "cream": "cream"}[color]
    k = Coat(s, nz, rng, f"solid_{color}", base, eye if color != "white" else _pick(rng, {"blue": 1, "green": 1}),
             "pink" if color in ("white", "cream") else "grey")
    return k

"""Coat recipes for foxes, wolves, bears and lions (see texture_coat_paint.py for the Coat painter)."""
from __future__ import annotations

import numpy as np

from animallift.synth import groom_fields as gf
from animallift.synth import texture_layers as L
from animallift.synth.noise import Noise3
from animallift.synth.texture_coat_paint import Coat, _pick
from animallift.synth.texture_coats_table import table_or as _table_or
from animallift.synth.texture_surface import Surface


def fox(breed: str, s: Surface, nz: Noise3, rng: np.random.Generator) -> Coat:
    breed, k = _table_or(breed, ("arctic_fox", "fennec_fox", "grey_fox", "red_fox"), s, nz, rng)
    if k is not None:
        return k
    if breed == "arctic_fox":
        morph = _pick(rng, {"white": 0.75, "blue": 0.25})
        k = Coat(s, nz, rng, f"arctic_{morph}", "white" if morph == "white" else (0.42, 0.38, 0.36), "amber", "black")
        if morph == "white":
            k.shade(L.dorsal(s, nz, 0.5), 0.95)
        k.tip_light = 0.1
        return k
    if breed == "fennec_fox":
        k = Coat(s, nz, rng, "fennec_sand", (0.90, 0.76, 0.56), "brown", "black")
        k.paint("pale_underside", "cream", L.underside(s, nz, -0.2, 0.3))
        k.paint("pale_face", "cream", L.cheeks(s, nz, 1.2))
        k.paint("dark_tail_tip", (0.25, 0.17, 0.12), L.tail_tip(s, nz, 0.1))
        k.streak = 0.06
        return k
    if breed == "grey_fox":
        k = Coat(s, nz, rng, "grizzled_grey_fox", (0.55, 0.54, 0.52), "amber", "black")
        k.paint("rusty_sides", (0.70, 0.42, 0.20), (1 - L.dorsal(s, nz, -0.1, 0.25)) * (1 - L.underside(s, nz, -0.5, 0.2))
                * (1 - s.soft("muzzle", "face", "jaw")))
        k.paint("white_throat", "white", L.bib(s, nz, 1.0))
        k.paint("white_cheeks", "white", L.cheeks(s, nz, 0.8))
        k.paint("dark_tail_stripe", "black", L.dorsal(s, nz, 0.6, 0.2) * s.soft("tail", "tail_tip"))
        k.paint("dark_tail_tip", "black", L.tail_tip(s, nz, 0.15))
        k.tick = 0.6
        return k
    # red fox (and default): orange coat, white bib and tail tip, black stockings and ear backs
    color = _pick(rng, {"red": 0.8, "cross": 0.15, "silver": 0.05})
    base = {"red": (0.80, 0.40, 0.13), "cross": (0.66, 0.36, 0.16), "silver": (0.20, 0.19, 0.19)}[color]
    k = Coat(s, nz, rng, f"red_fox_{color}", base, "amber", "black")
    k.shade(L.dorsal(s, nz, 0.5, 0.3), 0.82)
    if color == "cross":
        k.paint("cross_stripe", (0.18, 0.12, 0.09), L.dorsal(s, nz, 0.75, 0.15, x_range=(0.6, 1.1)))
    k.paint("white_bib", "white", L.bib(s, nz, 1.1))
    k.paint("white_cheeks", "white", L.cheeks(s, nz, 0.9))
    k.paint("pale_belly", "cream", L.underside(s, nz, -0.45, 0.2) * 0.8)
    k.paint("black_stockings", "black", L.socks(s, nz, rng.uniform(0.9, 1.4), 0.2))
    k.paint("black_ear_backs", "black", L.ear_backs(s, nz))
    k.paint("white_tail_tip", "white", L.tail_tip(s, nz, rng.uniform(0.12, 0.2)))
    k.tip_light = 0.2
    return k


def wolf(breed: str, s: Surface, nz: Noise3, rng: np.random.Generator) -> Coat:
    breed, k = _table_or(breed, ("arctic_wolf", "coyote", "timber_wolf", "grey_wolf"), s, nz, rng)
    if k is not None:
        return k
    if breed == "arctic_wolf":
        k = Coat(s, nz, rng, "arctic_white", (0.93, 0.91, 0.86), "amber", "black")
        k.shade(L.dorsal(s, nz, 0.4, 0.3), 0.92)
        return k
    if breed == "coyote":
        k = Coat(s, nz, rng, "coyote_agouti", (0.66, 0.55, 0.42), "amber", "black")
        k.paint("dark_saddle", (0.33, 0.28, 0.23), L.dorsal(s, nz, 0.45, 0.25, rough=0.5) * 0.8)
        k.paint("rusty_legs", (0.72, 0.48, 0.26), L.socks(s, nz, 1.8, 0.2) * 0.8)
        k.paint("rusty_ears", (0.72, 0.46, 0.24), s.soft("ear"))
        k.paint("pale_underside", "cream", L.underside(s, nz, -0.3, 0.2))
        k.paint("pale_muzzle", "cream", L.cheeks(s, nz, 0.9) + L.bib(s, nz, 0.8))
        k.paint("dark_tail_tip", "black", L.tail_tip(s, nz, 0.12))
        k.tick = 0.7
        return k
    phase = _pick(rng, {"grey": 0.75, "black": 0.15, "cream": 0.1}) if breed == "timber_wolf" else \
        _pick(rng, {"grey": 0.85, "cream": 0.15})
    if phase == "black":
        k = Coat(s, nz, rng, "black_phase", (0.09, 0.085, 0.08), "amber", "black")
        k.shade(L.underside(s, nz), 1.4)
        k.tip_light = 0.3
        return k
    base = (0.58, 0.54, 0.48) if phase == "grey" else (0.82, 0.76, 0.64)
    k = Coat(s, nz, rng, f"agouti_{phase}", base, "amber", "black")
    k.paint("dark_saddle", (0.24, 0.22, 0.20), L.dorsal(s, nz, 0.35, 0.3, x_range=(-0.05, 1.05), rough=0.6) * 0.85)
    k.paint("tawny_legs", (0.72, 0.62, 0.48), L.socks(s, nz, 1.6, 0.2) * 0.7)
    k.paint("pale_underside", (0.88, 0.85, 0.78), L.underside(s, nz, -0.3, 0.2))
    k.paint("pale_muzzle", (0.90, 0.87, 0.80), L.cheeks(s, nz, 1.0) + L.bib(s, nz, 0.7))
    k.paint("dark_ear_backs", (0.30, 0.26, 0.22), L.ear_backs(s, nz) * 0.7)
    k.paint("dark_tail_tip", "black", L.tail_tip(s, nz, 0.1))
    k.tick = 0.8
    k.tip_light = 0.25
    return k


def bear(breed: str, s: Surface, nz: Noise3, rng: np.random.Generator) -> Coat:
    breed, k = _table_or(breed, ("polar_bear", "black_bear", "sloth_bear", "spectacled_bear", "grizzly_bear",
                                 "brown_bear"), s, nz, rng)
    if k is not None:
        return k
    legs = L.socks(s, nz, 2.0, 0.3)
    if breed == "polar_bear":
        k = Coat(s, nz, rng, "polar_cream", (0.93, 0.90, 0.80), "brown", "black")
        k.shade(L.patches(s, nz, 2.0, 0.5, salt=21.0), 0.94)
        k.tip_light = 0.08
        return k
    if breed == "black_bear":
        color = _pick(rng, {"black": 0.75, "cinnamon": 0.25})
        k = Coat(s, nz, rng, f"black_bear_{color}", "black" if color == "black" else (0.45, 0.27, 0.14), "brown",
                 "black")
        k.paint("tan_muzzle", (0.60, 0.45, 0.30), L.muzzle_mask(s, nz, 0.8))
        if rng.random() < 0.3:
            k.paint("chest_blaze", "cream", L.bib(s, nz, 0.5) * 0.8)
        k.tip_light = 0.12
        return k
    if breed == "sloth_bear":
        # black with a small cream chest "V" and a pale, greyish muzzle; the table's bicolour painter (white
        # belly, legs and face) made badgers and skunks of it for the ImageNet classifier (RESULTS.md)
        k = Coat(s, nz, rng, "sloth_black", (0.13, 0.10, 0.08), "brown", "black")
        k.paint("pale_muzzle", (0.50, 0.44, 0.38), L.muzzle_mask(s, nz, 0.4) * 0.7)
        k.paint("chest_v", "cream", L.bib(s, nz, 0.3) * 0.6)
        k.tip_light = 0.2
        return k
    if breed == "spectacled_bear":
        k = Coat(s, nz, rng, "spectacled", "black", "brown", "black")
        hs = float(s.lm["head_scale"])
        ring = np.minimum(s.dist(s.lm["eye_l"]), s.dist(s.lm["eye_r"])) / hs
        e = L.edge_noise(s, nz, 50.0, 2, 3.0) * 0.15
        k.paint("spectacles", "cream", L.smoothstep(0.55, 0.4, ring + e) * s.soft("face", "muzzle"))
        k.paint("cream_muzzle", "cream", L.cheeks(s, nz, 1.0) + 0.7 * L.blaze(s, nz, 0.2))
        k.paint("cream_bib", "cream", L.bib(s, nz, 0.8))
        return k
    grizzly = breed == "grizzly_bear"
    k = Coat(s, nz, rng, "grizzly" if grizzly else "brown", (0.45, 0.31, 0.18) if grizzly else (0.36, 0.23, 0.13),
             "brown", "black")
    k.shade(legs, 0.55)
    k.shade(L.patches(s, nz, 3.0, 0.5, salt=31.0), 1.15)
    if grizzly:
        k.paint("silver_tips", (0.72, 0.62, 0.50), L.dorsal(s, nz, 0.1, 0.4) * 0.45)
        k.tip_light = 0.45
    k.paint("pale_muzzle", (0.55, 0.42, 0.30), L.muzzle_mask(s, nz, 0.6) * 0.6)
    return k


def lion(breed: str, s: Surface, nz: Noise3, rng: np.random.Generator) -> Coat:
    breed, k = _table_or(breed, ("white_lion", "lion_male", "asiatic_lion", "lioness", "lion"), s, nz, rng)
    if k is not None:
        return k
    white = breed == "white_lion"
    base = (0.93, 0.88, 0.76) if white else (0.80, 0.62, 0.38)
    k = Coat(s, nz, rng, "white_lion" if white else "tawny", base, "amber", "lion")
    k.paint("pale_underside", (0.95, 0.91, 0.80), L.underside(s, nz, -0.3, 0.25) * (0.6 if white else 0.9))
    k.paint("white_muzzle", "white", L.cheeks(s, nz, 0.8) * 0.9)
    k.paint("white_chin", "white", L.bib(s, nz, 0.35) * s.soft("jaw", "throat"))
    if not white:
        k.shade(L.dorsal(s, nz, 0.5, 0.3), 0.9)
        k.paint("dark_ear_backs", (0.15, 0.11, 0.08), L.ear_backs(s, nz))
    k.paint("tail_tuft", (0.12, 0.08, 0.06) if not white else (0.75, 0.62, 0.45), L.tail_tip(s, nz, 0.12))
    maned = breed in ("lion_male", "lion") or breed == "white_lion" or (breed == "asiatic_lion" and rng.random() < 0.6)
    if maned:
        w = s.from_vertices(gf.mane_weight(s.t))
        e = L.edge_noise(s, nz, 20.0, 3, 15.0)
        w = L.smoothstep(0.25, 0.75, w + 0.4 * e)
        if white:
            mane = (0.90, 0.80, 0.62)
        else:
            mane = _pick(rng, {(0.55, 0.36, 0.18): 0.5, (0.32, 0.2, 0.11): 0.3, (0.72, 0.52, 0.28): 0.2})
        k.paint("mane", mane, w)
        k.paint("mane_dark_fringe", np.asarray(mane) * 0.5, w * L.smoothstep(0.2, 1.0, -s.n[:, 2] + 0.3 * e) * 0.6,
                name="mane_fringe")
    else:
        k.pattern = "lioness" if breed != "white_lion" else k.pattern
    k.streak = 0.07
    return k

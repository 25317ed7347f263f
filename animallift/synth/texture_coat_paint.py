"""The coat painter every recipe shares: base swatches, ``Coat`` (chart-texel colours + the info dict) and the
markings more than one recipe module paints (white points, black-and-tan, tabby stripes).

Its own module so that the recipe modules (texture_coats, texture_coats_wild) and the table-driven recipe
(texture_coats_table) all import it and none imports back into another.
"""
from __future__ import annotations

import numpy as np

from animallift.synth import texture_layers as L
from animallift.synth.noise import Noise3
from animallift.synth.texture_surface import Surface

C = {  # base swatches (sRGB), jittered per instance
    "black": (0.055, 0.05, 0.048), "chocolate": (0.30, 0.18, 0.11), "liver": (0.40, 0.22, 0.14),
    "yellow": (0.86, 0.70, 0.45), "cream": (0.93, 0.87, 0.74), "white": (0.94, 0.93, 0.90),
    "red": (0.78, 0.42, 0.17), "ginger": (0.86, 0.52, 0.22), "fawn": (0.80, 0.62, 0.42),
    "tan": (0.72, 0.45, 0.22), "blue": (0.44, 0.46, 0.49), "grey": (0.55, 0.55, 0.54),
    "brown_tabby": (0.60, 0.48, 0.33), "silver": (0.76, 0.76, 0.74), "seal": (0.22, 0.15, 0.11),
    "brindle": (0.42, 0.28, 0.16), "sable": (0.58, 0.40, 0.22),
}
NOSE = {"black": (0.045, 0.04, 0.04), "pink": (0.84, 0.56, 0.54), "brown": (0.36, 0.22, 0.16),
        "liver": (0.48, 0.28, 0.22), "grey": (0.30, 0.28, 0.29), "lion": (0.68, 0.42, 0.34)}
EYES = {"brown": (0.36, 0.20, 0.07), "amber": (0.80, 0.54, 0.14), "blue": (0.48, 0.68, 0.88),
        "green": (0.50, 0.64, 0.22), "yellow": (0.82, 0.72, 0.22), "copper": (0.82, 0.46, 0.12),
        "hazel": (0.58, 0.44, 0.18)}


def jitter(color, rng: np.random.Generator, amount: float = 0.08) -> np.ndarray:
    """A colour with per-instance brightness (log-normal) and small per-channel variation, clipped to [0,1]."""
    c = np.asarray(color, dtype=np.float64) * np.exp(rng.normal(0.0, amount))
    c = c * np.exp(rng.normal(0.0, amount * 0.35, 3))
    return np.clip(c, 0.0, 1.0).astype(np.float32)


class Coat:
    """Accumulates the coat colour of the chart texels and the info dict (pattern, palette, markings)."""

    def __init__(self, s: Surface, nz: Noise3, rng: np.random.Generator, pattern: str, base, eye="brown",
                 nose="black"):
        self.s, self.nz, self.rng = s, nz, rng
        self.pattern = pattern
        self.palette: dict[str, list] = {}
        self.markings: list[str] = []
        self.col = np.empty((s.m, 3), dtype=np.float32)
        self.col[:] = self.swatch("base", base)
        self.eye = self.swatch("eye", EYES.get(eye, eye), 0.05)
        self.nose = self.swatch("nose", NOSE.get(nose, nose), 0.05)
        self.streak = 0.10  # amplitude of the fine fur-direction streaks
        self.tick = 0.0  # agouti ticking: dark hair tips (0..1)
        self.tip_light = 0.15  # strand tips lighten by this fraction (groom colours)
        self.mottle = 0.06

    def swatch(self, name: str, color, amount: float = 0.08) -> np.ndarray:
        c = jitter(C.get(color, color) if isinstance(color, str) else color, self.rng, amount)
        self.palette[name] = [round(float(x), 4) for x in c]
        return c

    def paint(self, marking: str, color, weight: np.ndarray, name: str | None = None) -> None:
        c = self.swatch(name or marking, color)
        L.lerp(self.col, c, weight)
        self.markings.append(marking)

    def shade(self, weight: np.ndarray, factor: float) -> None:
        """Multiply the colour by ``factor`` where weight = 1 (darker/lighter zones of the same pigment)."""
        self.col *= (1.0 + (factor - 1.0) * np.clip(weight, 0, 1))[:, None]

    def info(self) -> dict:
        return {"pattern": self.pattern, "palette": self.palette, "markings": list(self.markings)}


def _pick(rng: np.random.Generator, options: dict):
    names = list(options)
    p = np.asarray([options[n] for n in names], dtype=np.float64)
    return names[int(rng.choice(len(names), p=p / p.sum()))]


def _white_points(k: Coat, chest=0.8, feet=0.8, blaze=0.3, tail=0.3) -> None:
    s, nz, r = k.s, k.nz, k.rng
    if r.random() < chest:
        k.paint("white_chest", "white", L.bib(s, nz, r.uniform(0.5, 1.0)))
    if r.random() < feet:
        k.paint("white_socks", "white", L.socks(s, nz, r.uniform(0.15, 0.8)))
    if r.random() < blaze:
        k.paint("blaze", "white", L.blaze(s, nz, r.uniform(0.15, 0.35)))
    if r.random() < tail:
        k.paint("white_tail_tip", "white", L.tail_tip(s, nz, r.uniform(0.08, 0.2)))


def _black_and_tan(k: Coat, tan="tan") -> None:
    s, nz = k.s, k.nz
    k.paint("tan_cheeks", tan, L.cheeks(s, nz), name="tan")
    k.paint("tan_brows", tan, L.brows(s, nz))
    k.paint("tan_legs", tan, L.socks(s, nz, k.rng.uniform(0.6, 1.1), 0.15))
    k.paint("tan_chest", tan, L.bib(s, nz, 0.6) * 0.9)
    k.paint("tan_underside", tan, L.underside(s, nz, -0.6, 0.15) * 0.8)


def _tabby(k: Coat, kind: str, stripe) -> None:
    s, nz, r = k.s, k.nz, k.rng
    if kind == "mackerel":
        w = L.stripes(s, nz, r.uniform(9, 13), r.uniform(0.3, 0.42), 0.025, 0.09)
    elif kind == "classic":
        w = L.marble(s, nz, r.uniform(2.5, 4.0), 3.0, 0.35)
    elif kind == "spotted":
        # a spotted tabby is a broken mackerel: dashes in stripe rows, rings on legs and tail (isolated round
        # spots read as a dalmatian to the ImageNet classifier: 0 of 9 cat renders named cat, see RESULTS.md)
        w = L.stripes(s, nz, r.uniform(9, 13), r.uniform(0.3, 0.42), 0.03, 0.09, broken=r.uniform(0.05, 0.2))
    else:  # rosetted (Bengal-like)
        w = L.spots(s, r, r.uniform(0.05, 0.07), 0.5, ring=True, stretch=1.3, nz=nz)
    w = np.maximum(w, L.dorsal(s, nz, 0.8, 0.1, rough=0.2) * 0.8)  # dorsal stripe
    # agouti ground: the ticked hairs between the stripes are darker than the pale belly (a near-white silver
    # ground with black stripes reads as a dalmatian)
    k.shade(1 - L.underside(s, nz, -0.4, 0.3), 0.78)
    k.paint(f"{kind}_tabby", stripe, w * (1 - 0.7 * L.underside(s, nz, -0.4, 0.2)), name="stripe")
    k.shade(L.underside(s, nz, -0.3, 0.25), 1.2)
    k.tick = 0.35

"""Procedural coat textures in the canonical UV layout.

``coat_texture(template, species, breed, rng, res)`` paints a species/breed coat (palette, pattern, markings),
eyes, nose, mouth line, paw pads and fine fur-direction streaks. Every value is a function of the 3-D canonical
surface point (lattice noise, landmark distances, soft part masks), so the texture is continuous across UV
seams; the charts are then padded (nearest-texel dilation) so bilinear lookups at seams never read background.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy import ndimage

from animallift.canon.morphology import BREEDS
from animallift.canon.parts import PART_ID
from animallift.errors import AnimalLiftError
from animallift.synth import texture_coats as coats
from animallift.synth import texture_coats_wild as wild
from animallift.synth import texture_layers as L
from animallift.synth.noise import Noise3, smoothstep
from animallift.synth.texture_coat_paint import Coat
from animallift.synth.texture_surface import Surface

_RECIPES = {"dog": coats.dog, "cat": coats.cat, "fox": wild.fox, "wolf": wild.wolf, "bear": wild.bear,
            "lion": wild.lion}
_EYE_SIZE = {"cat": 1.3, "fox": 1.0, "dog": 1.0, "wolf": 0.9, "bear": 0.65, "lion": 0.95}
_SLIT_PUPIL = {"cat", "fox"}


class CoatError(AnimalLiftError):
    """A coat was requested for an unknown species/breed or at an unusable resolution."""


@lru_cache(maxsize=4)
def _mean_surface(template, res: int) -> Surface:
    return Surface(template, res)


def check_request(species: str, breed: str, res: int) -> None:
    if species not in BREEDS:
        raise CoatError(f"unknown species {species!r}; choose one of {', '.join(BREEDS)}")
    if breed not in BREEDS[species]:
        raise CoatError(f"unknown breed {breed!r} for {species}; choose one of {', '.join(BREEDS[species])}")
    if res < 16 or res & (res - 1):
        raise CoatError(f"texture resolution {res} is not a power of two ≥ 16; use e.g. 512 or 1024")


def coat_texture(template, species: str, breed: str, rng: np.random.Generator, res: int = 1024,
                 vertices=None, detail: bool = True) -> tuple[np.ndarray, dict]:
    """A coat texture for one animal.

    Args: template (CanonicalTemplate); species/breed names from animallift.canon.morphology.BREEDS; rng a
    numpy Generator (the only source of randomness); res a power of two; vertices float [N,3] to evaluate the
    patterns on an instance's rest shape (default: the mean shape, so the texture is shape-independent);
    detail=False leaves out the fine fur streaks / ticking (≈ 2.6 mm period; used by tests and previews).
    Returns (rgb float32 [res,res,3] sRGB in [0,1], row 0 = v 1; info dict: species, breed, pattern,
    palette {name: [r,g,b]}, markings [names], streak, tick, tip_light, pad_texels). Texels farther than
    ``pad_texels`` outside the charts hold the coat's mean colour; ``template.uv_mask(res)`` is the occupancy.
    """
    check_request(species, breed, int(res))
    s = _mean_surface(template, int(res)) if vertices is None else Surface(template, int(res), vertices)
    nz = Noise3(int(rng.integers(0, 2**31 - 1)))
    k = _RECIPES[species](breed, s, nz, rng)
    col = k.col
    col *= (1.0 + k.mottle * 2.5 * L.edge_noise(s, nz, 6.0, 3, 40.0))[:, None]
    _paint_pads_and_inner_ears(k, species)
    if detail:
        _fur_streaks(k, s, nz)
    _paint_face(k, species)
    col = np.clip(col, 0.0, 1.0)
    pad = max(4, int(res) // 128)
    img = _scatter_and_pad(s.inside, col, pad)
    info = {"species": species, "breed": breed, **k.info(), "streak": k.streak, "tick": k.tick,
            "tip_light": k.tip_light, "pad_texels": pad}
    return img, info


def _fur_streaks(k: Coat, s: Surface, nz: Noise3) -> None:
    """Fine streaks elongated along the comb direction (full resolution; ≈ 2–3 mm across, 2 cm along)."""
    d = s.comb
    hi, lo = 380.0, 40.0
    q = s.p * np.float32(hi) - np.float32(hi - lo) * np.einsum("mc,mc->m", s.p, d)[:, None] * d
    v = nz.value(q, 1.0, 5)
    k.col *= (1.0 + 2.2 * k.streak * v)[:, None]
    if k.tick > 0:  # agouti ticking: dark-tipped guard hairs in streaks
        k.col *= (1.0 - 0.45 * k.tick * smoothstep(0.05, 0.45, v))[:, None]


def _paint_pads_and_inner_ears(k: Coat, species: str) -> None:
    s = k.s
    pads = smoothstep(-0.55, -0.8, s.n[:, 2]) * s.soft("paw_front", "paw_hind", iterations=0)
    pad_col = (0.12, 0.1, 0.1) if species != "cat" or k.nose[0] < 0.5 else (0.75, 0.5, 0.5)
    L.lerp(k.col, pad_col, pads)
    inner = s.soft("ear", iterations=0) * smoothstep(0.1, 0.6, s.n[:, 0])
    inner_col = (0.80, 0.62, 0.58) if species in ("cat", "fox", "lion") else k.col.mean(axis=0) * 1.15
    L.lerp(k.col, np.clip(inner_col, 0, 1), inner * 0.55)


def _paint_face(k: Coat, species: str) -> None:
    """Nose leather with nostrils, a mouth line, and eyes (lid rim, iris, pupil, catch light)."""
    s, col = k.s, k.col
    hs = float(s.lm["head_scale"])
    nose_w = s.from_vertices(np.isin(_vertex_parts(s.t), [PART_ID["nose"]]).astype(np.float32))
    reach = (0.3 if species == "cat" else 0.5) * hs  # cats have a small nose leather, dogs a big one
    nose_w = smoothstep(0.15, 0.6, nose_w) * smoothstep(reach * 1.1, reach * 0.9, s.dist(s.lm["nose"]))
    on = nose_w > 0
    grain = 0.85 + 0.3 * k.nz.value(s.p[on], 900.0, 7)  # leathery grain, full resolution (nose texels only)
    c = col[on]
    L.lerp(c, k.nose[None, :] * grain[:, None], nose_w[on])
    col[on] = c
    side = np.array([0.0, 1.0, 0.0], dtype=np.float32) * 0.11 * hs
    down = np.array([0.0, 0.0, -0.12 * hs], dtype=np.float32)
    nostril = np.minimum(s.dist(s.lm["nose"] + side + down), s.dist(s.lm["nose"] - side + down)) / hs
    L.lerp(col, k.nose * 0.35, smoothstep(0.09, 0.05, nostril) * nose_w)
    jaw = s.from_vertices(np.isin(_vertex_parts(s.t), [PART_ID["jaw"]]).astype(np.float32))
    lip = 1.0 - np.abs(2.0 * jaw - 1.0)
    front = smoothstep(s.lm["eye_l"][0] - 0.1 * hs, s.lm["eye_l"][0] + 0.3 * hs, s.p[:, 0])
    L.lerp(col, (0.08, 0.06, 0.06), smoothstep(0.55, 0.9, lip) * front * 0.8)
    r = 0.13 * hs * _EYE_SIZE[species]
    for key in ("eye_l", "eye_r"):
        _paint_eye(col, s, s.lm[key], r, k.eye, species in _SLIT_PUPIL)


def _paint_eye(col, s: Surface, centre: np.ndarray, r: float, iris, slit: bool) -> None:
    vn = s.t.vertex_normals(s.v)
    n = vn[np.argmin(np.linalg.norm(s.v - centre, axis=1))]
    f = np.array([1.0, 0.0, 0.0], dtype=np.float32)
    f = f - (f @ n) * n
    f /= np.linalg.norm(f)
    u = np.cross(n, f)
    u *= np.sign(u[2]) if u[2] != 0 else 1.0
    d = s.p - centre
    near = (np.abs(d @ n) < r) & (np.linalg.norm(d, axis=1) < 2 * r)
    a, b = (d[near] @ f) / (1.3 * r), (d[near] @ u) / (0.9 * r)
    e = np.sqrt(a * a + b * b)
    c = col[near]
    L.lerp(c, (0.05, 0.035, 0.03), smoothstep(1.25, 1.05, e))  # lids / dark rim
    irc = np.asarray(iris, dtype=np.float32)[None, :] * (1.05 - 0.45 * np.clip(e, 0, 1))[:, None]
    L.lerp(c, irc, smoothstep(1.0, 0.9, e))
    pe = np.sqrt((a / 0.22) ** 2 + (b / 0.8) ** 2) if slit else e / 0.45
    L.lerp(c, (0.02, 0.015, 0.015), smoothstep(1.05, 0.85, pe))
    hl = np.sqrt((a - 0.3) ** 2 + (b - 0.35) ** 2)
    L.lerp(c, (0.95, 0.95, 0.95), smoothstep(0.2, 0.1, hl) * 0.9)
    col[near] = c


@lru_cache(maxsize=4)
def _vertex_parts(template) -> np.ndarray:
    from animallift.synth.groom_fields import vertex_parts
    return vertex_parts(template)


def _scatter_and_pad(inside: np.ndarray, col: np.ndarray, pad: int) -> np.ndarray:
    """Chart texels → image; texels within ``pad`` of a chart copy the nearest chart texel; others = mean."""
    res = inside.shape[0]
    img = np.empty((res, res, 3), dtype=np.float32)
    img[:] = col.mean(axis=0)
    img[inside] = col
    dist, (ri, ci) = ndimage.distance_transform_edt(~inside, return_indices=True)
    grow = (~inside) & (dist <= pad)
    img[grow] = img[ri[grow], ci[grow]]
    return img


def sample_uv(texture: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Bilinear lookup of ``texture`` [H,W,C] at uv float [M,2] (contract texel convention) → float32 [M,C]."""
    h, w = texture.shape[:2]
    x = np.clip(uv[:, 0] * w - 0.5, 0, w - 1)
    y = np.clip((1.0 - uv[:, 1]) * h - 0.5, 0, h - 1)
    x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    t = texture.astype(np.float32)
    top = t[y0, x0] * (1 - fx) + t[y0, x1] * fx
    bot = t[y1, x0] * (1 - fx) + t[y1, x1] * fx
    return (top * (1 - fy) + bot * fy).astype(np.float32)

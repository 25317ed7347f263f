"""Coat marking layers: each returns a weight float32 [M] in [0,1] over the chart texels of a Surface.

Weights are functions of the 3-D surface point (lattice fields, distances to landmarks, soft part masks), so
they are continuous across UV seams. Composition (which colour goes where) lives in texture_coats.py.
Lengths are metres on the canonical surface; frequencies are cycles per metre.
"""
from __future__ import annotations

import numpy as np

from animallift.synth.noise import Cells, Noise3, smoothstep, surface_samples
from animallift.synth.texture_surface import Surface

_LEGS = ("upper_leg_front", "lower_leg_front", "paw_front", "upper_leg_hind", "lower_leg_hind", "paw_hind")


def lerp(col: np.ndarray, color, w: np.ndarray) -> np.ndarray:
    """col [M,3] blended towards ``color`` ([3] or [M,3]) with weight w [M] (in place, returned)."""
    c = np.asarray(color, dtype=np.float32)
    col += (c - col) * np.clip(w, 0.0, 1.0)[:, None]
    return col


_BANDS = (6.0, 20.0, 45.0)


def edge_noise(s: Surface, nz: Noise3, freq: float = 40.0, octaves: int = 3, salt: float = 0.0) -> np.ndarray:
    """float32 [M] ≈ N(0, 0.3): a lattice fBm used to roughen marking boundaries (seam-free).

    For speed, requests share a small per-coat bank: the band nearest ``freq`` (log scale) and one of two
    decorrelated variants chosen by ``salt``; ``octaves`` is fixed per band (3).
    """
    band = min(_BANDS, key=lambda b: abs(np.log(b / freq)))
    key = (id(s), band, int(salt) % 2)
    bank = nz.__dict__.setdefault("_bank", {})
    if key not in bank:
        bank[key] = s.field(lambda q: nz.fbm(q + np.float32(13.0 * key[2]), band, 3))
    return bank[key]


def underside(s: Surface, nz: Noise3, level: float = -0.25, width: float = 0.25, rough: float = 0.25) -> np.ndarray:
    """Countershading: 1 on the ventral surfaces (belly, throat, under the jaw and tail, inner legs)."""
    e = edge_noise(s, nz, 25.0, 3, 1.0) * rough
    body = smoothstep(level + width, level - width, s.n[:, 2] + e)
    legs = s.soft(*_LEGS)
    lateral = np.sign(s.p[:, 1]) * s.n[:, 1]  # > 0 on the outer side of a leg
    inner = smoothstep(0.1, -0.5, lateral + e) * smoothstep(1.6, 0.6, s.height())
    return np.maximum(body * (1 - 0.6 * legs), inner * legs)


def dorsal(s: Surface, nz: Noise3, level: float = 0.2, width: float = 0.2, x_range=None, rough: float = 0.3,
           tail: bool = True) -> np.ndarray:
    """A saddle/cape over the back: n_z above ``level``, optionally limited along x (fractions of the torso)."""
    e = edge_noise(s, nz, 18.0, 3, 2.0) * rough
    w = smoothstep(level - width, level + width, s.n[:, 2] + e)
    w *= 1.0 - s.soft("face", "muzzle", "nose", "jaw", "ear", *_LEGS[2::3], iterations=2)
    if x_range is not None:
        x0, x1 = s.joints["root"][0], s.joints["Neck"][0]
        u = (s.p[:, 0] - x0) / max(float(x1 - x0), 1e-3) + 0.1 * e
        w *= smoothstep(x_range[0] - 0.1, x_range[0] + 0.1, u) * smoothstep(x_range[1] + 0.1, x_range[1] - 0.1, u)
    if not tail:
        w *= 1.0 - s.soft("tail", "tail_tip")
    return w


def stripes(s: Surface, nz: Noise3, freq: float = 9.0, width: float = 0.35, warp: float = 0.03,
            sharp: float = 0.08, broken: float = 0.0) -> np.ndarray:
    """Mackerel/tiger/brindle stripes: rings around the body, legs and tail, warped by noise.

    The stripe coordinate is x on the torso/head/tail (stripes run dorso-ventrally) and z on the legs (rings).
    ``width`` = dark fraction of a period, ``broken`` ∈ [0,1] breaks stripes into dashes.
    """
    legs = s.soft(*_LEGS, iterations=4)

    def fn(q):
        w = nz.warp(q, 6.0, warp)
        return np.stack([w[:, 0], w[:, 2], nz.fbm(q, 30.0, 2)], axis=1)

    f = s.field(fn)
    coord = f[:, 0] * (1 - legs) + f[:, 1] * legs * 1.3
    wave = 0.5 + 0.5 * np.cos(2 * np.pi * freq * coord)
    w = smoothstep(1 - width - sharp, 1 - width + sharp, wave)
    if broken > 0:
        w *= smoothstep(-0.1, 0.1, f[:, 2] + 0.3 - broken * 0.6)
    return w


def marble(s: Surface, nz: Noise3, freq: float = 3.5, bands: float = 3.0, width: float = 0.3) -> np.ndarray:
    """Classic (blotched) tabby swirls: contour bands of a low-frequency fBm."""
    f = s.field(lambda q: nz.fbm(nz.warp(q, 4.0, 0.05), freq, 3))
    wave = 0.5 + 0.5 * np.cos(2 * np.pi * bands * f * 3.0)
    return smoothstep(1 - width - 0.07, 1 - width + 0.07, wave)


def patches(s: Surface, nz: Noise3, freq: float = 5.0, cover: float = 0.5, rough: float = 0.25,
            bias: np.ndarray | None = None, salt: float = 3.0) -> np.ndarray:
    """Irregular patches (piebald, tortoiseshell, pinto): threshold of a warped fBm; ``cover`` ≈ area fraction."""
    f = s.field(lambda q: nz.fbm(q + np.float32(salt), freq, 4))
    f = f + rough * s.field(lambda q: nz.fbm(q + np.float32(salt + 5), freq * 6, 2)) * 0.5
    if bias is not None:
        f = f + bias
    t = float(np.quantile(f, 1.0 - cover)) if 0 < cover < 1 else (f.min() - 1 if cover >= 1 else f.max() + 1)
    return smoothstep(t - 0.02, t + 0.02, f)


def spots(s: Surface, rng: np.random.Generator, spacing: float = 0.05, radius: float = 0.4,
          ring: bool = False, stretch: float = 1.0, nz: Noise3 | None = None) -> np.ndarray:
    """Spots (or rosettes with ``ring``) around surface feature points about ``spacing`` metres apart.

    ``radius`` = spot radius / spacing; per-spot sizes vary ±40 %. ``stretch`` > 1 elongates along x.
    """
    t = s.t
    area = 0.5 * np.linalg.norm(np.cross(*(s.v[t.faces[:, k]] - s.v[t.faces[:, 0]] for k in (1, 2))), axis=1).sum()
    count = max(8, int(area / spacing ** 2))
    feats = surface_samples(s.v, t.faces, count, rng)
    scale = np.array([1.0 / stretch, 1.0, 1.0], dtype=np.float32)
    cells = Cells(feats * scale)
    jit = 0.0 if nz is None else 0.25 * spacing * edge_noise(s, nz, 60.0, 2, 7.0)
    f1, _, ident = cells.query(s.p * scale)
    size = (0.6 + 0.8 * rng.random(count).astype(np.float32))[ident] * radius * spacing
    d = f1 + jit
    if ring:
        return smoothstep(0.55 * size - 0.004, 0.55 * size + 0.004, d) * smoothstep(size + 0.004, size - 0.004, d)
    return smoothstep(size + 0.004, size - 0.004, d)


def socks(s: Surface, nz: Noise3, height: float = 0.5, rough: float = 0.1, front=True, hind=True) -> np.ndarray:
    """Socks/stockings on the legs up to ``height`` × elbow height, with a ragged top edge."""
    e = edge_noise(s, nz, 30.0, 3, 4.0) * rough
    names = (_LEGS[:3] if front else ()) + (_LEGS[3:] if hind else ())
    return smoothstep(height + 0.05, height - 0.05, s.height() + e) * s.soft(*names, iterations=1)


def tail_tip(s: Surface, nz: Noise3, fraction: float = 0.2) -> np.ndarray:
    """The last ``fraction`` of the tail (by x distance from the tail's base)."""
    x0 = s.joints["Tail1"][0]
    x1 = float(s.p[s.is_part("tail_tip"), 0].min()) if s.is_part("tail_tip").any() else x0 - 0.3
    span = x0 - x1
    u = (x0 - s.p[:, 0]) / max(float(span), 1e-3)
    e = edge_noise(s, nz, 40.0, 2, 5.0) * 0.05
    return smoothstep(1 - fraction * 1.3 - 0.03, 1 - fraction * 1.3 + 0.03, u + e) * s.soft("tail", "tail_tip", iterations=0)


def muzzle_mask(s: Surface, nz: Noise3, reach: float = 1.0) -> np.ndarray:
    """Dark facial mask: muzzle, nose bridge and around the eyes, fading back by ``reach`` × eye distance."""
    hs = float(s.lm["head_scale"])
    d_nose = s.dist(s.lm["nose"]) / hs
    d_eye = np.minimum(s.dist(s.lm["eye_l"]), s.dist(s.lm["eye_r"])) / hs
    e = edge_noise(s, nz, 60.0, 2, 6.0) * 0.15
    w = np.maximum(smoothstep(1.1 * reach + 0.15, 1.1 * reach - 0.15, d_nose + e),
                   smoothstep(0.45 * reach + 0.1, 0.45 * reach - 0.1, d_eye + e))
    return w * s.soft("face", "muzzle", "nose", "jaw", iterations=1)


def blaze(s: Surface, nz: Noise3, width: float = 0.25, up_to_eyes: bool = True) -> np.ndarray:
    """White stripe on the midline of the muzzle and forehead (width in eye distances)."""
    hs = float(s.lm["head_scale"])
    e = edge_noise(s, nz, 50.0, 2, 8.0) * 0.1
    mid = smoothstep(width + 0.05, width - 0.05, np.abs(s.p[:, 1]) / hs + e)
    top = smoothstep(-0.2, 0.3, s.n[:, 2])
    reach = s.lm["eye_l"][0] - (0.6 if up_to_eyes else 0.0) * hs
    front = smoothstep(reach - 0.02, reach + 0.02, s.p[:, 0])
    return mid * top * front * s.soft("face", "muzzle", "nose", iterations=1)


def bib(s: Surface, nz: Noise3, reach: float = 1.0, rough: float = 0.2) -> np.ndarray:
    """White chin/throat/chest bib (narrower as ``reach`` shrinks)."""
    e = edge_noise(s, nz, 30.0, 3, 9.0) * rough
    zone = s.soft("throat", "chest", "jaw", iterations=3)
    low = smoothstep(0.2 * reach, -0.3 * reach, s.n[:, 2] + e)
    mid = smoothstep(0.12 * reach + 0.03, 0.12 * reach - 0.03, np.abs(s.p[:, 1]) * 0.5 + 0.1 * e)
    return np.clip(zone * np.maximum(low, mid * zone), 0.0, 1.0)


def cheeks(s: Surface, nz: Noise3, spread: float = 1.0) -> np.ndarray:
    """Pale cheeks / upper lip: lower sides of the muzzle and the jaw."""
    e = edge_noise(s, nz, 40.0, 2, 10.0) * 0.2
    zone = s.soft("muzzle", "jaw", "face", iterations=1)
    low = smoothstep(0.3 * spread, -0.3 * spread, s.n[:, 2] + e)
    front = smoothstep(s.lm["eye_l"][0] - 0.2 * float(s.lm["head_scale"]), s.lm["eye_l"][0], s.p[:, 0])
    return zone * low * front


def ear_backs(s: Surface, nz: Noise3) -> np.ndarray:
    """Backs (outer surfaces) of the ears, and their tips."""
    ear = s.soft("ear", iterations=0)
    back = smoothstep(0.1, -0.4, s.n[:, 0])
    tip = smoothstep(s.lm["eye_l"][2] + 0.5 * float(s.lm["head_scale"]), s.lm["eye_l"][2] + float(s.lm["head_scale"]), s.p[:, 2])
    return ear * np.maximum(back, tip)


def brows(s: Surface, nz: Noise3, size: float = 0.22) -> np.ndarray:
    """Tan 'eyebrow' spots above the eyes (black-and-tan points)."""
    hs = float(s.lm["head_scale"])
    up = np.array([-0.2, 0.0, 1.0], dtype=np.float32) * 0.35 * hs
    d = np.minimum(s.dist(s.lm["eye_l"] + up), s.dist(s.lm["eye_r"] + up)) / hs
    return smoothstep(size + 0.04, size - 0.04, d)


def colourpoints(s: Surface, nz: Noise3, strength: float = 1.0) -> np.ndarray:
    """Siamese-style points: face mask, ears, lower legs and tail, darkening towards the extremities."""
    face = muzzle_mask(s, nz, 1.25)
    ears = s.soft("ear", iterations=2)
    legs = smoothstep(2.0, 0.3, s.height()) * s.soft(*_LEGS, iterations=2)
    x0 = s.joints["Tail1"][0]
    tail = smoothstep(x0 + 0.02, x0 - 0.15, s.p[:, 0]) * s.soft("tail", "tail_tip", iterations=2)
    return np.clip(np.maximum.reduce([face, ears, legs, tail]) * strength, 0.0, 1.0)

"""Procedural and photo backgrounds (linear RGB), seeded.

Kinds:
  ground    a ground plane z = 0 seen through the camera, textured with a CC0 texture photo bundled in
            scikit-image (grass, gravel, brick, moon surface), tinted and rotated, fading into a sky gradient
            or a blurred far backdrop at the horizon; aerial fog hides texture aliasing in the distance.
  studio    seamless studio sweep: vertical gradient + vignette + grain.
  photo     a full-frame crop of a texture photo (or a user photo), rotated, scaled, tinted, defocused.
  noise     multi-octave coloured value noise (clutter-like).
User photos (`photo_dir`) are read with :func:`animallift.imaging.read_pixels` (any format OpenImageIO reads;
8-bit sRGB assumed).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from animallift.blur import gaussian_blur

from ...errors import InputError
from .camera import Camera
from .shading import srgb_to_linear

KINDS = ("ground", "studio", "photo", "noise")
_SKIMAGE_TEXTURES = ("grass", "gravel", "brick", "moon")
# (dark, light) sRGB tints for the greyscale texture photos
_TINTS = {
    "grass": [((0.08, 0.14, 0.04), (0.45, 0.62, 0.25)), ((0.12, 0.12, 0.05), (0.62, 0.6, 0.3)),
              ((0.05, 0.1, 0.05), (0.32, 0.48, 0.2))],
    "gravel": [((0.12, 0.11, 0.1), (0.7, 0.66, 0.6)), ((0.15, 0.12, 0.08), (0.75, 0.65, 0.5))],
    "brick": [((0.2, 0.07, 0.05), (0.75, 0.45, 0.35)), ((0.15, 0.13, 0.12), (0.7, 0.68, 0.65))],
    "moon": [((0.2, 0.15, 0.1), (0.85, 0.75, 0.6)), ((0.18, 0.16, 0.14), (0.75, 0.72, 0.68))],
}
_IMAGE_EXTS = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".bmp", ".webp")


@dataclass(frozen=True)
class BackgroundConfig:
    """Background sampler settings. kinds/weights: which kinds to draw and how often; photo_dir: optional folder
    of user photos (used by the "photo" kind with probability user_photo_prob)."""

    kinds: tuple[str, ...] = KINDS
    weights: tuple[float, ...] = (0.7, 0.1, 0.2, 0.0)
    """ground scenes dominate (animals are photographed outdoors and on floors); the abstract noise kind is off"""
    photo_dir: str | None = None
    user_photo_prob: float = 0.7


@dataclass
class Background:
    """image: linear RGB float32 [R,R,3]; ground: float32 [R,R] in [0,1], how much each pixel shows the ground
    plane z = 0 (receives the animal's shadow); kind: which generator made it (for meta.json)."""

    image: torch.Tensor
    ground: torch.Tensor
    kind: str


@functools.lru_cache(maxsize=None)
def _skimage_texture(name: str) -> torch.Tensor:
    import skimage.data

    img = np.asarray(getattr(skimage.data, name)(), dtype=np.float32) / 255.0
    if img.ndim == 3:
        img = img[..., :3].mean(-1)
    return torch.from_numpy(img)


@functools.lru_cache(maxsize=8)
def _list_photos(photo_dir: str) -> tuple[str, ...]:
    p = Path(photo_dir)
    if not p.is_dir():
        raise InputError(f"background photo folder {photo_dir!r} does not exist; pass an existing folder")
    files = tuple(sorted(str(f) for f in p.rglob("*") if f.suffix.lower() in _IMAGE_EXTS))
    if not files:
        raise InputError(f"no images ({', '.join(_IMAGE_EXTS)}) in {photo_dir!r}; add photos or drop the option")
    return files


def read_photo(path: str) -> torch.Tensor:
    """Read an image (:func:`animallift.imaging.read_pixels`) → sRGB float32 [H,W,3] in [0,1]."""
    from animallift.imaging import read_pixels

    try:
        px = read_pixels(path, "float")
    except OSError as exc:
        raise InputError(f"cannot read background photo {path!r}: {exc}") from None
    if px.shape[2] == 1:
        px = np.repeat(px, 3, axis=2)
    return torch.from_numpy(np.ascontiguousarray(px[..., :3])).clamp(0, 1)


def value_noise(res: int, rng: np.random.Generator, octaves: int = 5, base: int = 4, channels: int = 1,
                persistence: float = 0.55) -> torch.Tensor:
    """Fractal value noise [res,res,channels], roughly zero-mean, unit-ish amplitude."""
    out = torch.zeros((channels, res, res))
    amp, total = 1.0, 0.0
    for o in range(octaves):
        g = base * 2 ** o
        grid = torch.from_numpy(rng.standard_normal((1, channels, g + 3, g + 3)).astype(np.float32))
        up = F.interpolate(grid, size=(res + res // g * 3, res + res // g * 3), mode="bicubic", align_corners=False)
        out += amp * up[0, :, res // g: res // g + res, res // g: res // g + res]
        total += amp
        amp *= persistence
    return (out / total).permute(1, 2, 0)


def _tinted(name: str, rng: np.random.Generator) -> torch.Tensor:
    """A texture photo as sRGB [H,W,3]: tinted greyscale with a little chroma noise."""
    g = _skimage_texture(name)
    lo, hi = _TINTS[name][rng.integers(len(_TINTS[name]))]
    jit = rng.uniform(0.85, 1.15, size=3)
    lo_t = torch.tensor(lo, dtype=torch.float32) * torch.from_numpy(jit.astype(np.float32))
    hi_t = torch.tensor(hi, dtype=torch.float32) * torch.from_numpy(jit.astype(np.float32))
    contrast = rng.uniform(0.7, 1.3)
    g = ((g - g.mean()) * contrast + 0.5).clamp(0, 1)
    return (lo_t + (hi_t - lo_t) * g[..., None]).clamp(0, 1)


def _sample_image(img: torch.Tensor, uv: torch.Tensor) -> torch.Tensor:
    """Mirror-repeat bilinear lookup of img [H,W,3] at uv [...,2] (1 unit = one image width) → [...,3]."""
    shp = uv.shape[:-1]
    u = uv.reshape(-1, 2)
    u = 1 - torch.abs(torch.remainder(u, 2) - 1)  # mirror repeat into [0,1]
    grid = (u * 2 - 1)[None, None]
    out = F.grid_sample(img.permute(2, 0, 1)[None], grid, mode="bilinear", padding_mode="border",
                        align_corners=False)
    return out[0, :, 0].T.reshape(*shp, 3)


def _sky(dirs: torch.Tensor, rng: np.random.Generator) -> torch.Tensor:
    """sRGB sky gradient for unit ray directions [...,3]: horizon haze → zenith blue (or overcast grey)."""
    overcast = rng.uniform()
    zen = torch.tensor([0.25, 0.45, 0.85]) * (1 - overcast) + torch.tensor([0.7, 0.72, 0.75]) * overcast
    hor = torch.tensor([0.78, 0.84, 0.9]) * rng.uniform(0.85, 1.05)
    k = dirs[..., 2:3].clamp(0, 1) ** 0.5
    return hor * (1 - k) + zen * k


def _ground(camera: Camera, res: int, rng: np.random.Generator) -> tuple[torch.Tensor, torch.Tensor]:
    eye, d = camera.rays(res)
    eye_t = torch.tensor(eye, dtype=torch.float32)
    d = torch.tensor(d, dtype=torch.float32)
    name = _SKIMAGE_TEXTURES[rng.integers(len(_SKIMAGE_TEXTURES))]
    tex = _tinted(name, rng)
    tile = rng.uniform(1.5, 4.0)  # metres per texture image (large: mirror-repeat seams stay rare)
    ang = rng.uniform(0, 2 * math.pi)
    rot = torch.tensor([[math.cos(ang), -math.sin(ang)], [math.sin(ang), math.cos(ang)]], dtype=torch.float32)
    hit_t = -eye_t[2] / torch.where(d[..., 2] < -1e-6, d[..., 2], torch.full_like(d[..., 2], -1e-6))
    hits = (d[..., 2] < -1e-4) & (hit_t > 0) & (hit_t < 200)
    hit_t = torch.where(hits, hit_t, torch.zeros_like(hit_t))  # misses: finite, masked out by `soft` below
    p = eye_t[:2] + d[..., :2] * hit_t[..., None]
    uv = (p @ rot.T) / tile + torch.from_numpy(rng.uniform(0, 2, size=2).astype(np.float32))
    # Poor man's mip-mapping: blend towards blurred copies / the mean colour as the pixel footprint on the
    # ground grows (grazing angles, far away), otherwise the texture aliases into moire near the horizon.
    texels = hit_t / camera.focal_px(res) / d[..., 2].abs().clamp(min=0.05) / tile * tex.shape[1]
    g = _sample_image(tex, uv)
    gb = _sample_image(blur(tex, 3.0), uv)
    w_blur = ((texels - 1.0) / 3.0).clamp(0, 1)[..., None]
    w_mean = ((texels - 6.0) / 30.0).clamp(0, 1)[..., None]
    g = (g * (1 - w_blur) + gb * w_blur) * (1 - w_mean) + tex.mean((0, 1)) * w_mean
    fog = (1 - torch.exp(-hit_t / rng.uniform(20, 80)))[..., None]
    g = g * (1 - fog) + torch.tensor([0.75, 0.8, 0.85]) * fog
    if rng.uniform() < 0.5:
        far = _sky(d, rng)
    else:  # a blurred far backdrop (treeline / wall) from another texture photo
        name2 = _SKIMAGE_TEXTURES[rng.integers(len(_SKIMAGE_TEXTURES))]
        back = _tinted(name2, rng) * rng.uniform(0.5, 0.9)
        az = torch.atan2(d[..., 1], d[..., 0]) / math.pi
        far = _sample_image(back, torch.stack([az * 2, -d[..., 2] * 3 + 0.5], -1))
    # Soft horizon: blend over a band of a few pixels in elevation.
    soft = (torch.sigmoid(-d[..., 2] / 0.01)[..., None]) * hits[..., None]
    img = g * soft + far * (1 - soft)
    return img, soft[..., 0]


def _studio(res: int, rng: np.random.Generator) -> torch.Tensor:
    hue = torch.from_numpy(rng.uniform(0.3, 0.95, size=3).astype(np.float32))
    grey = rng.uniform(0.2, 0.9)
    base = hue * (1 - rng.uniform(0.5, 0.9)) + grey * rng.uniform(0.5, 0.9)
    y = torch.linspace(0, 1, res)[:, None, None]
    x = torch.linspace(-1, 1, res)[None, :, None]
    img = base * (1.1 - 0.35 * y) * (1 - 0.25 * (x ** 2 + (y * 2 - 1) ** 2))
    return img + 0.02 * value_noise(res, rng, octaves=3, base=8)


def _photo(res: int, rng: np.random.Generator, cfg: BackgroundConfig) -> torch.Tensor:
    if cfg.photo_dir and rng.uniform() < cfg.user_photo_prob:
        files = _list_photos(cfg.photo_dir)
        img = read_photo(files[rng.integers(len(files))])
    else:
        img = _tinted(_SKIMAGE_TEXTURES[rng.integers(len(_SKIMAGE_TEXTURES))], rng)
    h, w = img.shape[:2]
    ang = rng.uniform(-0.4, 0.4)
    scale = rng.uniform(0.4, 1.0)
    c = torch.linspace(-0.5, 0.5, res)
    yy, xx = torch.meshgrid(c, c, indexing="ij")
    ca, sa = math.cos(ang), math.sin(ang)
    u = (ca * xx - sa * yy) * scale * min(h, w) / w + rng.uniform(0.3, 0.7)
    v = (sa * xx + ca * yy) * scale * min(h, w) / h + rng.uniform(0.3, 0.7)
    out = _sample_image(img, torch.stack([u, v], -1))
    gain = torch.from_numpy(rng.uniform(0.8, 1.2, size=3).astype(np.float32))
    return (out * gain * rng.uniform(0.7, 1.1)).clamp(0, 1)


def _noise(res: int, rng: np.random.Generator) -> torch.Tensor:
    n = value_noise(res, rng, octaves=6, base=3, channels=3)
    base = torch.from_numpy(rng.uniform(0.15, 0.7, size=3).astype(np.float32))
    lum = value_noise(res, rng, octaves=6, base=2)
    return (base + 0.12 * n + 0.2 * lum).clamp(0, 1)


def blur(img: torch.Tensor, sigma: float) -> torch.Tensor:
    """Separable Gaussian blur of [H,W,C] (reflect padding)."""
    if sigma < 0.3:
        return img
    return gaussian_blur(img.permute(2, 0, 1), sigma, "reflect").permute(1, 2, 0)


def make_background(camera: Camera, res: int, seed: int, cfg: BackgroundConfig = BackgroundConfig(),
                    kind: str | None = None) -> Background:
    """Random background at res×res for this camera (the ground kind needs it); seeded. kind forces a kind."""
    rng = np.random.default_rng(seed)
    w = np.asarray(cfg.weights, dtype=np.float64)
    kind = kind or cfg.kinds[rng.choice(len(cfg.kinds), p=w / w.sum())]
    if kind not in KINDS:
        raise InputError(f"unknown background kind {kind!r}; choose one of {', '.join(KINDS)}")
    ground = torch.zeros((res, res))
    if kind == "ground":
        img, ground = _ground(camera, res, rng)
    elif kind == "studio":
        img = _studio(res, rng)
        ground = torch.linspace(0, 1, res)[:, None].expand(res, res).clamp(0, 1) * 0.8
    elif kind == "photo":
        img = _photo(res, rng, cfg)
        ground = torch.full((res, res), 0.5)
    else:
        img = _noise(res, rng)
        ground = torch.full((res, res), 0.4)
    # Defocus: photos of animals usually have the background slightly out of focus.
    img = blur(img.clamp(0, 1), rng.uniform(0.0, 2.0) * res / 256)
    return Background(srgb_to_linear(img).contiguous(), ground.contiguous(), kind)

"""Lighting model: hemisphere ambient + a directional key light with a shadow map, Kajiya–Kay hair shading,
soft ground shadows on the plane z = 0 (canonical frame, +Z up), sRGB ↔ linear conversion.

All shading happens in linear RGB; colours in and out of the renderer are sRGB in [0, 1].
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import torch
import torch.nn.functional as F

from animallift.blur import gaussian_blur

from .raster import rasterize


@dataclass(frozen=True)
class Lighting:
    """Scene lighting (linear RGB).

    key_dir: unit vector [3] from the scene towards the key light (canonical frame; z > 0 = above the ground).
    key_color / sky_color / ground_color: linear RGB [3]; key_intensity / ambient: scalar multipliers.
    shadow_softness: penumbra radius of the key-light shadow in shadow-map texels.
    ground_shadow: darkness (0–1) of the cast shadow on the ground; contact: darkness of the contact shadow.
    exposure: multiplier applied before tone mapping.
    """

    key_dir: tuple[float, float, float] = (0.4, 0.3, 0.866)
    key_color: tuple[float, float, float] = (1.0, 0.95, 0.88)
    key_intensity: float = 2.4
    sky_color: tuple[float, float, float] = (0.55, 0.65, 0.85)
    ground_color: tuple[float, float, float] = (0.3, 0.26, 0.2)
    ambient: float = 0.55
    shadow_softness: float = 2.0
    ground_shadow: float = 0.65
    contact: float = 0.6
    exposure: float = 1.0

    def to_dict(self) -> dict:
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self).items()}


def sample_lighting(seed: int) -> Lighting:
    """Random outdoor/studio-like lighting; seeded. The key light is above the horizon (10°–75° elevation)."""
    rng = np.random.default_rng(seed)
    az = rng.uniform(0, 2 * math.pi)
    el = math.radians(rng.uniform(10, 75))
    key_dir = (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))
    warm = rng.uniform(-0.12, 0.18)  # > 0: warm sun, < 0: cool overcast
    key_color = tuple(float(c) for c in np.clip([1.0 + warm * 0.4, 1.0, 1.0 - warm], 0.6, 1.3))
    overcast = rng.uniform()  # 0: hard sun, 1: overcast (weak key, strong sky)
    key_int = float(rng.uniform(1.6, 3.2) * (1.0 - 0.6 * overcast))
    sky = np.array([0.5, 0.62, 0.9]) * (1 - overcast) + np.array([0.75, 0.77, 0.8]) * overcast
    sky = sky * rng.uniform(0.85, 1.15, size=3)
    ground = np.array([0.32, 0.27, 0.2]) * rng.uniform(0.6, 1.3, size=3)
    return Lighting(
        key_dir=tuple(float(v) for v in key_dir), key_color=key_color, key_intensity=key_int,
        sky_color=tuple(float(v) for v in sky), ground_color=tuple(float(v) for v in ground),
        ambient=float(rng.uniform(0.4, 0.7) * (1 + 0.6 * overcast)),
        shadow_softness=float(1.0 + 5.0 * overcast + rng.uniform(0, 1.5)),
        ground_shadow=float(rng.uniform(0.45, 0.8) * (1 - 0.5 * overcast)),
        contact=float(rng.uniform(0.45, 0.75)), exposure=float(np.exp(rng.uniform(-0.35, 0.3))))


# ---- colour -----------------------------------------------------------------------------------------------------
def srgb_to_linear(c: torch.Tensor) -> torch.Tensor:
    c = c.clamp(0, 1)
    return torch.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: torch.Tensor) -> torch.Tensor:
    c = c.clamp(0, 1)
    return torch.where(c <= 0.0031308, c * 12.92, 1.055 * c.clamp(min=1e-12) ** (1 / 2.4) - 0.055)


def tonemap(c: torch.Tensor, exposure: float) -> torch.Tensor:
    """Soft shoulder (Reinhard on the excess over 0.8) so bright highlights roll off instead of clipping."""
    c = c * exposure
    knee = 0.8
    over = (c - knee).clamp(min=0)
    return torch.where(c > knee, knee + over / (1 + over / (1 - knee)), c)


def _t(v) -> torch.Tensor:
    return torch.tensor(v, dtype=torch.float32)


def hemisphere(normals: torch.Tensor, light: Lighting) -> torch.Tensor:
    """Sky/ground hemisphere irradiance for unit normals [...,3] → linear RGB [...,3]."""
    k = (0.5 * (1 + normals[..., 2:3])).clamp(0, 1)
    return light.ambient * (_t(light.ground_color) * (1 - k) + _t(light.sky_color) * k)


# ---- orthographic light views (shadow map, top-down contact map) ------------------------------------------------
class LightView:
    """Orthographic view along `direction` (unit [3], pointing from the scene towards the light) framing the
    bounding sphere (centre [3], radius) of the scene: a depth map of the mesh plus an occupancy map
    (mesh ∪ strand points) for soft ground shadows."""

    def __init__(self, direction, centre, radius: float, res: int = 256):
        d = np.asarray(direction, dtype=np.float64)
        d /= np.linalg.norm(d)
        up = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.99 else np.array([1.0, 0.0, 0.0])
        u = np.cross(up, d)
        u /= np.linalg.norm(u)
        v = np.cross(d, u)
        self.axes = torch.tensor(np.stack([u, v, -d]), dtype=torch.float32)  # rows: map x, map y, depth
        self.centre = torch.tensor(centre, dtype=torch.float32)
        self.radius = float(radius) * 1.05
        self.res = res
        self.scale = res / (2 * self.radius)  # texels per metre

    def to_map(self, points: torch.Tensor) -> torch.Tensor:
        """Points [...,3] → (map x, map y in texels, depth in metres ≥ 0 from the light-side plane) [...,3]."""
        q = (points - self.centre) @ self.axes.T
        return torch.stack([q[..., 0] * self.scale + 0.5 * self.res, q[..., 1] * self.scale + 0.5 * self.res,
                            q[..., 2] + 2 * self.radius], dim=-1)

    def build(self, vertices: torch.Tensor, faces: torch.Tensor, strand_points: torch.Tensor | None = None):
        s = self.to_map(vertices)
        fr = rasterize(s, faces, self.res, self.res, perspective=False)
        self.depth = fr.depth
        occ = fr.mask.to(torch.float32).reshape(-1)
        if strand_points is not None and strand_points.numel():
            q = self.to_map(strand_points.reshape(-1, 3))
            c = q[:, 0].floor().to(torch.int64)
            r = q[:, 1].floor().to(torch.int64)
            ok = (c >= 0) & (c < self.res) & (r >= 0) & (r < self.res)
            occ.index_fill_(0, (r * self.res + c)[ok], 1.0)  # index_fill: order-independent, deterministic
        self.occupancy = occ.view(self.res, self.res)
        return self

    def visibility(self, points: torch.Tensor, softness: float, bias: float = 0.01, taps: int = 5) -> torch.Tensor:
        """Fraction [...] of a taps×taps PCF kernel (radius `softness` texels) for which points [...,3] are lit."""
        q = self.to_map(points.reshape(-1, 3))
        offs = torch.linspace(-softness, softness, taps) if taps > 1 else torch.zeros(1)
        depth = self.depth.reshape(-1)
        lit = torch.zeros(q.shape[0])
        cols = [(q[:, 0] + dx).floor().to(torch.int64).clamp(0, self.res - 1) for dx in offs]
        qz = q[:, 2] - bias
        for dy in offs:
            r = (q[:, 1] + dy).floor().to(torch.int64).clamp(0, self.res - 1) * self.res
            for c in cols:
                lit += (qz <= depth[r + c]).to(torch.float32)
        return (lit / offs.numel() ** 2).view(points.shape[:-1])

    def blurred_occupancy(self, points: torch.Tensor, sigma_texels: float) -> torch.Tensor:
        """Gaussian-blurred occupancy sampled (bilinearly) at points [...,3] → [...] in [0,1]."""
        occ = _gaussian_blur(self.occupancy, sigma_texels)
        q = self.to_map(points.reshape(-1, 3))
        grid = torch.stack([q[:, 0] / self.res * 2 - 1, q[:, 1] / self.res * 2 - 1], dim=-1)
        val = F.grid_sample(occ[None, None], grid[None, None], mode="bilinear", padding_mode="zeros",
                            align_corners=False)
        return val.reshape(points.shape[:-1])


def _gaussian_blur(img: torch.Tensor, sigma: float) -> torch.Tensor:
    """Separable Gaussian blur of a [H,W] map."""
    if sigma <= 0.3:
        return img
    return gaussian_blur(img[None], sigma, "constant")[0]


# ---- surface and hair shading -----------------------------------------------------------------------------------
def shade_lambert(albedo: torch.Tensor, normals: torch.Tensor, key_vis: torch.Tensor, light: Lighting,
                  wrap: float = 0.2) -> torch.Tensor:
    """Diffuse surface: albedo (linear) [...,3], unit normals [...,3], key visibility [...] → linear RGB.

    A little wrap lighting softens the terminator the way a fur coat scatters light."""
    ndl = ((normals @ _t(light.key_dir)) + wrap) / (1 + wrap)
    key = light.key_intensity * _t(light.key_color) * (ndl.clamp(min=0) * key_vis)[..., None]
    return albedo * (hemisphere(normals, light) + key)


def _shift(t: torch.Tensor, n: torch.Tensor, amount: float) -> torch.Tensor:
    v = t + amount * n
    return v / v.norm(dim=-1, keepdim=True).clamp(min=1e-9)


def _strand_spec(t: torch.Tensor, h: torch.Tensor, exponent: float) -> torch.Tensor:
    th = (t * h).sum(-1)
    sin_th = (1 - th * th).clamp(min=0).sqrt()
    return sin_th ** exponent


@dataclass(frozen=True)
class HairShading:
    """Kajiya–Kay ("Marschner-lite") parameters: primary lobe white, shifted towards the root; secondary lobe
    tinted by the hair colour, shifted towards the tip; root-to-tip darkening fakes self-shadowing."""

    primary_shift: float = -0.12
    secondary_shift: float = 0.2
    primary_exponent: float = 60.0
    secondary_exponent: float = 12.0
    primary_strength: float = 0.18
    secondary_strength: float = 0.35
    root_darkening: float = 0.55
    """hair colour multiplier at the root (1 = none)"""


def shade_hair(color: torch.Tensor, tangent: torch.Tensor, normal: torch.Tensor, view: torch.Tensor,
               s: torch.Tensor, key_vis: torch.Tensor, light: Lighting,
               params: HairShading = HairShading()) -> torch.Tensor:
    """Hair fragments → linear RGB [K,3].

    color: linear albedo [K,3]; tangent: unit strand direction root→tip [K,3]; normal: unit surface normal at
    the root [K,3]; view: unit direction fragment→eye [K,3]; s: arc parameter 0 (root) … 1 (tip) [K];
    key_vis: key-light visibility [K].
    """
    l = _t(light.key_dir)
    tl = tangent @ l
    sin_tl = (1 - tl * tl).clamp(min=0).sqrt()
    # Hair on the side of the body facing away from the light is in the body's shadow.
    side = ((normal @ l) * 0.7 + 0.3).clamp(min=0)
    h = view + l
    h = h / h.norm(dim=-1, keepdim=True).clamp(min=1e-9)
    spec1 = _strand_spec(_shift(tangent, normal, params.primary_shift), h, params.primary_exponent)
    spec2 = _strand_spec(_shift(tangent, normal, params.secondary_shift), h, params.secondary_exponent)
    key = light.key_intensity * _t(light.key_color) * (key_vis * side)[:, None]
    depth_dark = params.root_darkening + (1 - params.root_darkening) * s.clamp(0, 1).pow(0.8)
    diffuse = color * (hemisphere(normal, light) + key * sin_tl[:, None]) * depth_dark[:, None]
    specular = key * (params.primary_strength * spec1[:, None] +
                      params.secondary_strength * spec2[:, None] * color) * depth_dark[:, None]
    return diffuse + specular

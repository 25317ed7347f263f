"""The coat colour at each guide strand's root: one sampler for USD ``displayColor``, the CPU renderer's
previews and the Blender hair material, so the fur has the coat's colour everywhere.

UV convention (docs/contracts.md): texel (r, c) of an H×W image has its centre at uv = ((c + 0.5)/W,
1 − (r + 0.5)/H). Sampling is bilinear between texel centres with the lookup clamped at the image border.
"""
from __future__ import annotations

import numpy as np


def sample_texture(texture: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Bilinear lookup of ``texture`` float/uint8 [H,W,C] at ``uv`` float [M,2] → float32 [M,C] in the
    texture's own encoding (uint8 → [0, 1]; no colour-space conversion)."""
    tex = np.asarray(texture)
    tex = tex.astype(np.float32) / 255.0 if tex.dtype == np.uint8 else tex.astype(np.float32)
    if tex.ndim == 2:
        tex = tex[..., None]
    h, w = tex.shape[:2]
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    x = np.clip(uv[:, 0] * w - 0.5, 0.0, w - 1.0)
    y = np.clip((1.0 - uv[:, 1]) * h - 0.5, 0.0, h - 1.0)
    x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[:, None].astype(np.float32), (y - y0)[:, None].astype(np.float32)
    top = tex[y0, x0] * (1 - fx) + tex[y0, x1] * fx
    bottom = tex[y1, x0] * (1 - fx) + tex[y1, x1] * fx
    return (top * (1 - fy) + bottom * fy).astype(np.float32)


def root_colors(texture: np.ndarray, root_uv: np.ndarray) -> np.ndarray:
    """Display-referred (sRGB-encoded) RGB float32 [M,3] in [0,1] of the albedo ``texture`` [H,W,3] at each
    strand's ``root_uv`` [M,2]: what the CPU renderer shades the strands with (it treats the texture the same)."""
    return np.clip(sample_texture(texture, root_uv)[:, :3], 0.0, 1.0)


def root_colors_linear(texture: np.ndarray, root_uv: np.ndarray) -> np.ndarray:
    """The same colours decoded to linear RGB float32 [M,3]: USD ``primvars:displayColor`` and Blender shader
    colours are scene-linear, while the albedo PNG is sRGB-encoded."""
    from animallift.imaging import srgb_decode

    return srgb_decode(root_colors(texture, root_uv))

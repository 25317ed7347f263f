"""Bring stored targets to the resolution a model config asks for: textures, fur grids and strand points.

All functions are pure numpy/torch, deterministic, and leave inputs untouched.

UV convention (contracts): texel (r, c) of an H×W map sits at uv = ((c + 0.5)/W, 1 − (r + 0.5)/H), so a
resampled grid keeps row 0 at v = 1.
"""
from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F

from animallift.synth.groom_io import dequantize_int8 as dequantise_offsets  # noqa: F401  (the format's one owner)


def resize_texture(texture: torch.Tensor, res: int) -> torch.Tensor:
    """float [3,H,W] in [0,1] -> [3,res,res]. Downsampling averages (antialiased bilinear); upsampling is
    bilinear. Returns the input itself when it already has the size."""
    if texture.shape[-2:] == (res, res):
        return texture
    out = F.interpolate(texture[None], size=(res, res), mode="bilinear", align_corners=False,
                        antialias=bool(texture.shape[-1] > res))
    return out[0].clamp_(0.0, 1.0)


def _nearest_rows(src: int, dst: int) -> np.ndarray:
    """Source index of each destination cell centre: floor((i + 0.5) · src / dst)."""
    return np.minimum(((np.arange(dst) + 0.5) * src / dst).astype(np.int64), src - 1)


def resample_fur_grid(offsets: np.ndarray, density: np.ndarray, mask: np.ndarray, res: tuple[int, int]):
    """Resample a fur map to ``res`` = (Hf', Wf') cells by nearest cell centre.

    offsets float32 [Hf,Wf,P,3], density float32 [Hf,Wf] (child strands per guide), mask bool [Hf,Wf].
    Nearest sampling (not interpolation) because neighbouring strands must not be blended into a strand no
    groom contains, and a mask cell must stay a whole strand or none. Density is rescaled so the total strand
    count (guides + children) per unit UV area stays the same: (1 + d') = (1 + d) · (Hf·Wf)/(Hf'·Wf'),
    clamped at 0 when upsampling would ask for fewer than one strand per guide.
    Returns (offsets [Hf',Wf',P,3], density [Hf',Wf'], mask [Hf',Wf']).
    """
    height, width = mask.shape
    dst_h, dst_w = res
    if (height, width) == (dst_h, dst_w):
        return offsets, density, mask
    rows, cols = _nearest_rows(height, dst_h), _nearest_rows(width, dst_w)
    offsets = offsets[rows][:, cols]
    mask = mask[rows][:, cols]
    ratio = (height * width) / float(dst_h * dst_w)
    density = np.maximum((1.0 + density[rows][:, cols]) * ratio - 1.0, 0.0).astype(np.float32)
    density = np.where(mask, density, 0.0).astype(np.float32)
    offsets = np.where(mask[:, :, None, None], offsets, 0.0).astype(np.float32)
    return np.ascontiguousarray(offsets), density, mask


def resample_strand_points(offsets: np.ndarray, points: int) -> np.ndarray:
    """Resample root-relative strands to ``points`` points (root included) uniformly by arc length.

    offsets float32 [..., P, 3] (the root itself, offset 0, is implicit) -> float32 [..., points − 1, 3].
    Strands of zero length (empty cells) stay zero. The tip is kept exactly.
    """
    src_p = offsets.shape[-2]
    if src_p == points - 1:
        return offsets
    if points < 2:
        raise ValueError(f"a strand needs at least 2 points, got {points}")
    lead = offsets.shape[:-2]
    flat = offsets.reshape(-1, src_p, 3)
    # chunks bound the [chunk, points, P+1] comparison table (512² cells × 64 × 64 would be 1 GB at once)
    out = [_resample_chunk(flat[i:i + 4096], points) for i in range(0, flat.shape[0], 4096)]
    out = np.concatenate(out, axis=0) if out else np.zeros((0, points - 1, 3), np.float32)
    return out.reshape(lead + (points - 1, 3)).astype(np.float32)


def _resample_chunk(flat: np.ndarray, points: int) -> np.ndarray:
    src_p = flat.shape[1]
    flat = flat.astype(np.float64)
    poly = np.concatenate([np.zeros((flat.shape[0], 1, 3)), flat], axis=1)          # [M, P+1, 3]
    seg = np.linalg.norm(np.diff(poly, axis=1), axis=-1)                             # [M, P]
    cum = np.concatenate([np.zeros((flat.shape[0], 1)), np.cumsum(seg, axis=1)], axis=1)  # [M, P+1]
    total = cum[:, -1:]
    safe = np.where(total > 0, total, 1.0)
    targets = np.linspace(0.0, 1.0, points)[None, 1:] * safe                        # [M, points-1]
    # index of the segment holding each target arc length (a vectorised searchsorted per strand)
    idx = np.clip((cum[:, None, :] <= targets[:, :, None]).sum(-1) - 1, 0, src_p - 1)  # [M, points-1]
    c0 = np.take_along_axis(cum, idx, axis=1)
    c1 = np.take_along_axis(cum, idx + 1, axis=1)
    w = np.clip((targets - c0) / np.where(c1 > c0, c1 - c0, 1.0), 0.0, 1.0)[..., None]
    p0 = np.take_along_axis(poly, idx[..., None].repeat(3, -1), axis=1)
    p1 = np.take_along_axis(poly, (idx + 1)[..., None].repeat(3, -1), axis=1)
    out = p0 + w * (p1 - p0)
    out[:, -1] = poly[:, -1]
    return np.where(total[..., None] > 0, out, 0.0)

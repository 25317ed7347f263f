"""Separable Gaussian (and box) blurs of torch images: the one implementation behind the renderer's soft shadows
and backgrounds and the training augmentations."""
from __future__ import annotations

import math

import torch
import torch.nn.functional as F


def gaussian_kernel(sigma: float, radius: int | None = None) -> torch.Tensor:
    """float32 [2r+1] normalised Gaussian taps; r = ``radius``, default ⌈3σ⌉ (the tails past 3σ hold 0.3 %)."""
    rad = int(math.ceil(3 * sigma)) if radius is None else int(radius)
    x = torch.arange(-rad, rad + 1, dtype=torch.float32)
    k = torch.exp(-0.5 * (x / sigma) ** 2)
    return k / k.sum()


def separable_blur(image: torch.Tensor, kx: torch.Tensor, ky: torch.Tensor, padding: str = "reflect") -> torch.Tensor:
    """[C,H,W] convolved per channel with the row taps ``kx`` then the column taps ``ky`` (1-D tensors; an even
    length puts its extra tap before the centre), the border padded by ``padding`` ("reflect" or "constant": 0)."""
    c = image.shape[0]
    x = image[None]
    x = F.conv2d(F.pad(x, (len(kx) // 2, (len(kx) - 1) // 2, 0, 0), mode=padding),
                 kx.view(1, 1, 1, -1).repeat(c, 1, 1, 1), groups=c)
    x = F.conv2d(F.pad(x, (0, 0, len(ky) // 2, (len(ky) - 1) // 2), mode=padding),
                 ky.view(1, 1, -1, 1).repeat(c, 1, 1, 1), groups=c)
    return x[0]


def gaussian_blur(image: torch.Tensor, sigma: float, padding: str = "reflect") -> torch.Tensor:
    """[C,H,W] blurred by a Gaussian of ``sigma`` pixels (:func:`gaussian_kernel`) along both axes."""
    k = gaussian_kernel(sigma)
    return separable_blur(image, k, k, padding)

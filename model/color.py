"""Color token: differentiable per-channel RGB statistics of the photo -> 2-layer MLP -> one D-dim token.

Statistics per channel c of the image in [0,1] (computed on the raw image, before ImageNet normalisation):
  * a `bins`-bin histogram with triangular kernels: bin k (centre (k+0.5)/bins) receives max(0, 1 - |x - c_k|*bins)
    from every pixel, normalised by the pixel count (differentiable in x, sums to ~1),
  * mean, standard deviation,
  * quantiles (default 0.05, 0.25, 0.5, 0.75, 0.95) via sorting (sub-differentiable).
Feature size 3 * (bins + 2 + len(quantiles)) (= 69 at the paper's settings).
"""

from __future__ import annotations

import torch
from torch import nn


def color_statistics(images: torch.Tensor, bins: int = 16,
                     quantiles: tuple[float, ...] = (0.05, 0.25, 0.5, 0.75, 0.95)) -> torch.Tensor:
    """images [B,3,H,W] in [0,1] -> features [B, 3*(bins+2+Q)] float32 (order: hist, mean, std, quantiles)."""
    x = images.float().clamp(0.0, 1.0).flatten(2)  # [B,3,P]
    centres = (torch.arange(bins, dtype=x.dtype, device=x.device) + 0.5) / bins
    kern = (1.0 - (x[..., None] - centres).abs() * bins).clamp_min(0.0)  # [B,3,P,bins]
    hist = kern.mean(dim=2)  # [B,3,bins]
    mean = x.mean(dim=2, keepdim=True)
    std = x.std(dim=2, keepdim=True, unbiased=False)
    q = torch.tensor(quantiles, dtype=x.dtype, device=x.device)
    qs = torch.quantile(x, q, dim=2).permute(1, 2, 0)  # [B,3,Q]
    return torch.cat([hist, mean, std, qs], dim=2).flatten(1)


class ColorEncoder(nn.Module):
    """[B,3,H,W] in [0,1] -> color token [B,1,D]. Images larger than `stat_size` are area-downsampled first
    (statistics barely change; the histogram kernel costs P*bins)."""

    def __init__(self, dim: int, bins: int = 16, quantiles=(0.05, 0.25, 0.5, 0.75, 0.95), hidden: int = 256,
                 stat_size: int = 128):
        super().__init__()
        self.bins = bins
        self.quantiles = tuple(float(q) for q in quantiles)
        self.stat_size = stat_size
        n = 3 * (bins + 2 + len(self.quantiles))
        self.mlp = nn.Sequential(nn.Linear(n, hidden), nn.GELU(), nn.Linear(hidden, dim))

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        if images.shape[-1] > self.stat_size or images.shape[-2] > self.stat_size:
            images = nn.functional.adaptive_avg_pool2d(images.float(), self.stat_size)
        return self.mlp(color_statistics(images, self.bins, self.quantiles))[:, None, :]


# The coat descriptor (animallift.photo.coat_colour.CoatDescriptor.to_array: CIELAB palette 5x3, palette weights 5,
# median L*a*b* 3, median sRGB 3, dorsal / ventral / head L*a*b* 3 each = 35 values) as the texture flow's
# conditioning vector: CIELAB divided by 100 so every entry is O(1), then a constant 1 that marks "present" (the
# all-zero vector is the unconditional input of classifier-free guidance).
DESCRIPTOR_LENGTH = 35
DESCRIPTOR_FEATURES = DESCRIPTOR_LENGTH + 1
_DESCRIPTOR_SCALE = torch.tensor([0.01] * 15 + [1.0] * 5 + [0.01] * 3 + [1.0] * 3 + [0.01] * 9)


def descriptor_features(descriptor: torch.Tensor) -> torch.Tensor:
    """Coat descriptors [B,35] (CoatDescriptor.to_array rows) -> flow conditioning [B,36] float32."""
    d = torch.as_tensor(descriptor, dtype=torch.float32)
    if d.ndim != 2 or d.shape[1] != DESCRIPTOR_LENGTH:
        raise ValueError(f"coat descriptors are [B,{DESCRIPTOR_LENGTH}], got {tuple(d.shape)}")
    return torch.cat([d * _DESCRIPTOR_SCALE.to(d.device), d.new_ones(d.shape[0], 1)], dim=1)

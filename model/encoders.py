"""The image-encoder interface every backbone implements, and the output it hands to the heads.

An encoder takes photos [B,3,R,R] float RGB in [0,1] (any R: it resizes to its own `input_size`, then applies
ImageNet mean/std) and returns
  tokens        [B,L,D]   final tokens H (L = h*w, a square grid, row-major), D = cfg.encoder.dim
  intermediate  [B,Li,D]  tokens from earlier layers: per layer linear + LayerNorm, pooled to grid x grid
Which backbone parameters train is fixed by `cfg.encoder.trainable_blocks`; the frozen part stays in eval mode
(no BatchNorm statistics drift, no dropout) even while the model trains.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F
from torch import nn

IMAGENET_MEAN = (0.485, 0.456, 0.406)
IMAGENET_STD = (0.229, 0.224, 0.225)


def normalize_imagenet(x: torch.Tensor) -> torch.Tensor:
    """[B,3,H,W] RGB in [0,1] -> ImageNet mean/std normalised."""
    mean = torch.tensor(IMAGENET_MEAN, dtype=x.dtype, device=x.device).view(1, 3, 1, 1)
    std = torch.tensor(IMAGENET_STD, dtype=x.dtype, device=x.device).view(1, 3, 1, 1)
    return (x - mean) / std


@dataclass
class EncoderOutput:
    """What the heads read. Shapes: tokens [B,L,D], intermediate [B,Li,D], color [B,1,D] or None
    (None when the color token is ablated). L is a perfect square (the token grid is row-major)."""
    tokens: torch.Tensor
    intermediate: torch.Tensor
    color: torch.Tensor | None

    def context(self) -> torch.Tensor:
        """Texture context C = [color token, intermediate tokens, final tokens] -> [B,1+Li+L,D]."""
        parts = ([self.color] if self.color is not None else []) + [self.intermediate, self.tokens]
        return torch.cat(parts, dim=1)

    def detach(self) -> "EncoderOutput":
        return EncoderOutput(self.tokens.detach(), self.intermediate.detach(),
                             None if self.color is None else self.color.detach())


class TokenProjector(nn.Module):
    """Feature map [B,C,h,w] -> tokens [B,grid*grid,D]: per-position linear C->D, LayerNorm, adaptive avg pool."""

    def __init__(self, cin: int, dim: int, grid: int | None):
        super().__init__()
        self.proj = nn.Linear(cin, dim)
        self.norm = nn.LayerNorm(dim)
        self.grid = grid

    def forward(self, fmap: torch.Tensor) -> torch.Tensor:
        b, c, h, w = fmap.shape
        t = self.norm(self.proj(fmap.flatten(2).transpose(1, 2)))  # [B,hw,D]
        if self.grid is None or (h, w) == (self.grid, self.grid):
            return t
        t = t.transpose(1, 2).reshape(b, -1, h, w)
        return F.adaptive_avg_pool2d(t, self.grid).flatten(2).transpose(1, 2)


class Encoder(nn.Module):
    """Base class. Subclasses set `self.backbone`, fill `self.frozen_modules` / `self.trainable_backbone`
    and implement `_features(x) -> (final fmap [B,C,h,w], [intermediate fmaps])`."""

    input_size: int
    dim: int

    def __init__(self, input_size: int, dim: int, lr_scale: float):
        super().__init__()
        self.input_size = input_size
        self.dim = dim
        self.lr_scale = lr_scale
        self.frozen_modules: list[nn.Module] = []

    # -- preprocessing -------------------------------------------------------------------------
    def preprocess(self, images: torch.Tensor) -> torch.Tensor:
        """[B,3,R,R] RGB in [0,1] -> [B,3,S,S] ImageNet-normalised, S = input_size (bilinear, antialiased)."""
        if images.ndim != 4 or images.shape[1] != 3:
            raise ValueError(f"images must be [B,3,R,R], got {tuple(images.shape)}")
        x = images.float()
        if x.shape[-2:] != (self.input_size, self.input_size):
            x = F.interpolate(x, size=(self.input_size, self.input_size), mode="bilinear",
                              align_corners=False, antialias=True)
        return normalize_imagenet(x)

    def forward(self, images: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """images [B,3,R,R] in [0,1] -> (tokens [B,L,D], intermediate [B,Li,D])."""
        final, inter = self._features(self.preprocess(images))
        tokens = self.final_proj(final)
        intermediate = torch.cat([p(f) for p, f in zip(self.inter_proj, inter)], dim=1)
        return tokens, intermediate

    def _features(self, x: torch.Tensor) -> tuple[torch.Tensor, list[torch.Tensor]]:  # pragma: no cover
        raise NotImplementedError

    # -- which parameters train ----------------------------------------------------------------
    def freeze(self) -> None:
        """requires_grad off for every frozen module (call after loading weights)."""
        for m in self.frozen_modules:
            for p in m.parameters():
                p.requires_grad_(False)
        for m in self.frozen_modules:
            m.eval()

    def train(self, mode: bool = True) -> "Encoder":
        super().train(mode)
        for m in self.frozen_modules:  # frozen layers never update BN statistics nor use dropout
            m.eval()
        return self

    def backbone_trainable_parameters(self) -> list[nn.Parameter]:
        """Unfrozen backbone parameters (trained at lr * lr_scale)."""
        frozen = {id(p) for m in self.frozen_modules for p in m.parameters()}
        return [p for p in self.backbone.parameters() if id(p) not in frozen and p.requires_grad]

    def head_parameters(self) -> list[nn.Parameter]:
        """Projection layers added on top of the backbone (trained at the base lr)."""
        return [p for n, p in self.named_parameters() if not n.startswith("backbone.")]

    def frozen_state_prefixes(self) -> list[str]:
        """State-dict key prefixes (relative to this encoder) of the frozen backbone modules."""
        names = {id(m): n for n, m in self.named_modules()}
        return [names[id(m)] + "." for m in self.frozen_modules]

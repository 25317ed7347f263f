"""Fur head: final tokens H [B,L,D] -> guide-strand offsets and density on the Hf x Wf fur UV grid.

2 token-mixing blocks -> reshape to a sqrt(L) x sqrt(L) map -> bilinear resample to Hf/2^n -> n upsampling stages
(x2 nearest, [conv3x3, GN, SiLU] x 2; widths `channels`, paper 256,192,128,96,64) -> 1x1 conv to 3(S-1)+1 channels.
Outputs (UV grid rows follow the texture convention: row 0 is v = 1):
  offsets [B,Hf,Wf,S-1,3] float32, root-relative strand points, canonical frame, metres: raw * exp(log_scale), a
          learned output scale initialised to `init_offset_scale_m`,
  density [B,Hf,Wf] float32 >= 0 (softplus), child strands per guide.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from .layers import TokenBlock, group_norm


def tokens_to_map(tokens: torch.Tensor) -> torch.Tensor:
    """[B,L,D] (row-major square grid) -> [B,D,sqrt L,sqrt L]."""
    b, n, d = tokens.shape
    g = math.isqrt(n)
    if g * g != n:
        raise ValueError(f"token count {n} is not a square grid")
    return tokens.transpose(1, 2).reshape(b, d, g, g)


class UpStage(nn.Module):
    """[B,Cin,h,w] -> [B,Cout,2h,2w]: nearest x2, then (conv3x3, GN, SiLU) twice."""

    def __init__(self, cin: int, cout: int):
        super().__init__()
        self.net = nn.Sequential(
            nn.Upsample(scale_factor=2, mode="nearest"),
            nn.Conv2d(cin, cout, 3, padding=1), group_norm(cout), nn.SiLU(),
            nn.Conv2d(cout, cout, 3, padding=1), group_norm(cout), nn.SiLU())

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(x)


class FurDecoder(nn.Module):
    """Feature map [B,Cin,g,g] -> [B,Cout,grid,grid] (the convolutional part, shared with the fur-flow ablation)."""

    def __init__(self, cin: int, cout: int, grid: int, channels: list[int]):
        super().__init__()
        self.start = grid // 2 ** len(channels)
        widths = [cin] + list(channels)
        self.stages = nn.Sequential(*(UpStage(a, b) for a, b in zip(widths[:-1], widths[1:])))
        self.out = nn.Conv2d(widths[-1], cout, 1)

    def forward(self, fmap: torch.Tensor) -> torch.Tensor:
        if fmap.shape[-1] != self.start:
            fmap = F.interpolate(fmap, size=(self.start, self.start), mode="bilinear", align_corners=False)
        return self.out(self.stages(fmap))


class FurHead(nn.Module):
    """tokens [B,L,D] -> (offsets [B,Hf,Wf,S-1,3] metres, density [B,Hf,Wf])."""

    def __init__(self, dim: int, grid: int, strand_points: int, channels: list[int], blocks: int = 2,
                 heads: int = 6, init_offset_scale_m: float = 0.01, density_scale: float = 1.0,
                 mean_prior: bool = False):
        super().__init__()
        self.mean_prior = bool(mean_prior)
        if self.mean_prior:
            # the mean groom: offsets [Hf,Wf,S-1,3] metres, and the density as a pre-softplus logit [Hf,Wf]
            self.register_buffer("mean_offsets", torch.zeros(grid, grid, strand_points - 1, 3))
            self.register_buffer("mean_density_logit", torch.zeros(grid, grid))
            # one length gain per photo on the mean groom (exp of a zero-initialised linear map of the pooled
            # tokens): fur length is what a photo shows best, and a global gain generalises to unseen breeds
            self.length_gain = nn.Linear(dim, 1)
            nn.init.zeros_(self.length_gain.weight)
            nn.init.zeros_(self.length_gain.bias)
        self.grid = grid
        # child counts are O(10): a fixed output scale lets a unit-scale network reach them in few steps
        self.density_scale = float(density_scale)
        self.strand_points = strand_points
        self.blocks = nn.ModuleList(TokenBlock(dim, heads) for _ in range(blocks))
        self.norm = nn.LayerNorm(dim)
        self.decoder = FurDecoder(dim, 3 * (strand_points - 1) + 1, grid, channels)
        self.log_scale = nn.Parameter(torch.tensor(math.log(init_offset_scale_m)))

    def raw(self, tokens: torch.Tensor) -> torch.Tensor:
        """tokens [B,L,D] -> raw map [B,3(S-1)+1,Hf,Wf] (offset channels ordered point-major: p0.xyz, p1.xyz, ...)."""
        return self._raw_and_gain(tokens)[0]

    def _raw_and_gain(self, tokens: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        x = tokens
        for blk in self.blocks:
            x = blk(x)
        x = self.norm(x)
        gain = self.length_gain(x.mean(dim=1)).exp() if self.mean_prior else None  # [B,1]
        return self.decoder(tokens_to_map(x)), gain

    def split(self, raw: torch.Tensor, gain: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """raw [B,3(S-1)+1,Hf,Wf] -> (offsets [B,Hf,Wf,S-1,3] metres, density [B,Hf,Wf] >= 0); ``gain`` [B,1]
        scales the mean groom (mean_prior only; None = 1)."""
        if self.mean_prior:
            raw = torch.cat([raw[:, :-1], raw[:, -1:] + self.mean_density_logit[None, None]], dim=1)
        off, dens = split_fur_map(raw, self.strand_points, self.log_scale.exp(), density_softplus=True)
        if self.mean_prior:
            g = torch.ones(raw.shape[0], 1, device=raw.device, dtype=raw.dtype) if gain is None else gain
            off = off + g.view(-1, 1, 1, 1, 1) * self.mean_offsets[None]
        return off, dens * self.density_scale

    @torch.no_grad()
    def set_mean_prior(self, offsets: torch.Tensor, density: torch.Tensor) -> None:
        """Store the mean groom (offsets [Hf,Wf,S-1,3] metres, density [Hf,Wf] child strands per guide) and zero
        the output convolution, so the head outputs exactly that groom until it is trained further."""
        if not self.mean_prior:
            raise ValueError("this fur head was built without mean_prior (config fur.mean_prior: false)")
        self.mean_offsets.copy_(offsets.to(self.mean_offsets))
        # inverse softplus of density / scale; floor 1e-3 keeps the logit finite in furless cells
        d = (density.to(self.mean_density_logit) / self.density_scale).clamp_min(1e-3)
        self.mean_density_logit.copy_(d + torch.log(-torch.expm1(-d)))
        nn.init.zeros_(self.decoder.out.weight)
        nn.init.zeros_(self.decoder.out.bias)

    def forward(self, tokens: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return self.split(*self._raw_and_gain(tokens))


def split_fur_map(raw: torch.Tensor, strand_points: int, scale: torch.Tensor | float,
                  density_softplus: bool) -> tuple[torch.Tensor, torch.Tensor]:
    """Channel map [B,3(S-1)+1,H,W] -> (offsets [B,H,W,S-1,3] = raw * scale, density [B,H,W] >= 0)."""
    b, _, h, w = raw.shape
    off = raw[:, :-1].reshape(b, strand_points - 1, 3, h, w).permute(0, 3, 4, 1, 2) * scale
    dens = raw[:, -1]
    dens = F.softplus(dens) if density_softplus else dens.clamp_min(0.0)
    return off, dens


def fur_to_map(offsets: torch.Tensor, density: torch.Tensor, unit_m: float) -> torch.Tensor:
    """Inverse of split_fur_map for targets: offsets [B,H,W,S-1,3] metres, density [B,H,W] ->
    [B,3(S-1)+1,H,W] with offsets in units of `unit_m` metres (used by the fur-flow ablation)."""
    b, h, w, s1, _ = offsets.shape
    off = (offsets / unit_m).permute(0, 3, 4, 1, 2).reshape(b, 3 * s1, h, w)
    return torch.cat([off, density[:, None]], dim=1)

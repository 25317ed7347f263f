"""Texture autoencoder: UV texture [B,3,Ht,Wt] in [0,1] <-> latent z [B,C,Ht/f,Wt/f], f = 2**(len(channels)-1).

Mirrored residual encoder/decoder (GroupNorm + SiLU):
  encoder: conv_in -> per level [res_blocks x ResBlock(c_i)] -> stride-2 conv to c_{i+1} ... -> ResBlock -> GN,
           SiLU, conv3x3 -> C latent channels
  decoder: conv_in -> ResBlock -> per level (deepest first) nearest x2 + conv3x3 to c_i -> [res_blocks x ResBlock]
           -> GN, SiLU, conv3x3 -> RGB
`channels` lists widths from full resolution to the latent (paper-sized nets: 1024^2 <-> 8 x 64^2; the CPU
config's (16,32,64,128,128) decoder is perf-facts' AE-S). The decoder output is unbounded during training (the
loss sees raw values); `decode` clamps to [0,1].
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from .layers import ResBlock, group_norm


class TextureEncoder(nn.Module):
    def __init__(self, channels: list[int], latent_channels: int, res_blocks: int = 1):
        super().__init__()
        self.conv_in = nn.Conv2d(3, channels[0], 3, padding=1)
        layers: list[nn.Module] = []
        for i, c in enumerate(channels):
            layers += [ResBlock(c, c) for _ in range(res_blocks)]
            if i + 1 < len(channels):
                layers.append(nn.Conv2d(c, channels[i + 1], 3, stride=2, padding=1))
        layers += [ResBlock(channels[-1], channels[-1]), group_norm(channels[-1]), nn.SiLU(),
                   nn.Conv2d(channels[-1], latent_channels, 3, padding=1)]
        self.body = nn.Sequential(*layers)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.body(self.conv_in(x * 2.0 - 1.0))


class TextureDecoder(nn.Module):
    def __init__(self, channels: list[int], latent_channels: int, res_blocks: int = 1):
        super().__init__()
        rev = list(reversed(channels))
        self.conv_in = nn.Conv2d(latent_channels, rev[0], 3, padding=1)
        layers: list[nn.Module] = [ResBlock(rev[0], rev[0])]
        for i, c in enumerate(rev):
            if i > 0:
                layers += [nn.Upsample(scale_factor=2, mode="nearest"), nn.Conv2d(rev[i - 1], c, 3, padding=1)]
            layers += [ResBlock(c, c) for _ in range(res_blocks)]
        layers += [group_norm(rev[-1]), nn.SiLU(), nn.Conv2d(rev[-1], 3, 3, padding=1)]
        self.body = nn.Sequential(*layers)

    def forward(self, z: torch.Tensor) -> torch.Tensor:
        return self.body(self.conv_in(z)) * 0.5 + 0.5


class TextureAutoencoder(nn.Module):
    """encode: [B,3,Ht,Wt] in [0,1] -> z [B,C,Ht/f,Wt/f]; decode_raw: z -> RGB (unbounded); decode: clamped [0,1]."""

    def __init__(self, resolution: int, latent_channels: int, channels: list[int], res_blocks: int = 1):
        super().__init__()
        self.resolution = resolution
        self.latent_channels = latent_channels
        self.factor = 2 ** (len(channels) - 1)
        self.encoder = TextureEncoder(channels, latent_channels, res_blocks)
        self.decoder = TextureDecoder(channels, latent_channels, res_blocks)

    @property
    def latent_size(self) -> int:
        return self.resolution // self.factor

    def encode(self, texture: torch.Tensor) -> torch.Tensor:
        if texture.shape[-1] != self.resolution or texture.shape[-2] != self.resolution:
            texture = F.interpolate(texture.float(), size=(self.resolution, self.resolution), mode="bilinear",
                                    align_corners=False, antialias=True)
        return self.encoder(texture.float())

    def decode_raw(self, z: torch.Tensor) -> torch.Tensor:
        return self.decoder(z)

    def decode(self, z: torch.Tensor) -> torch.Tensor:
        return self.decoder(z).clamp(0.0, 1.0)

    def forward(self, texture: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """texture -> (reconstruction raw [B,3,Ht,Wt], z). A smaller input whose sides are multiples of the
        compression factor is a training crop: the nets are fully convolutional, so it is coded as it is."""
        h, w = texture.shape[-2:]
        if h < self.resolution and w < self.resolution and h % self.factor == 0 and w % self.factor == 0:
            z = self.encoder(texture.float())
        else:
            z = self.encode(texture)
        return self.decode_raw(z), z

"""Flow UNet: velocity v(z_t, t, C) for flow matching on the texture latent (and the fur-flow ablation).

Symmetric levels with widths `channels` (CPU 32,64,128; deeper = coarser by 2x each): conv_in -> per level
`res_blocks` ResBlocks (time-conditioned, GN+SiLU) -> stride-2 conv; middle ResBlock + attention + ResBlock; up
path mirrors it with `res_blocks + 1` ResBlocks per level on [x, skip] concatenations and nearest x2 + conv.
At the two deepest levels (and the middle) every ResBlock is followed by a SpatialTransformer: self-attention,
cross-attention to the context C [B,Lc,Dc], FFN. Time: sinusoidal features of t in [0,1] -> 2-layer MLP.
The output conv is zero-initialised (v = 0 at start).

Optional vector conditioning (``cond_dim`` > 0; the texture flow's coat descriptor): cond [B,cond_dim] -> 2-layer
MLP, added to the time embedding, so with ``scale_shift`` (adaptive group norm) it scales and shifts every
ResBlock. cond all zeros is "no conditioning" (classifier-free guidance drops it with the context).

Shapes: z [B,Cz,h,w] (h, w divisible by 2**(len(channels)-1)), t [B] float in [0,1], ctx [B,Lc,Dc],
cond [B,cond_dim] (only with cond_dim > 0) -> v [B,Cz,h,w].
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from .layers import ResBlock, SpatialTransformer, group_norm, sinusoidal_embedding


class FlowUNet(nn.Module):
    def __init__(self, in_channels: int, ctx_dim: int, channels: list[int], res_blocks: int = 2, heads: int = 4,
                 time_dim: int = 128, groups: int = 8, self_attention: bool = True, attn_levels: int = 2,
                 cond_dim: int = 0, scale_shift: bool = False):
        super().__init__()
        self.channels = list(channels)
        n = len(channels)
        self.attn_from = max(0, n - attn_levels)  # levels >= attn_from get attention
        tdim = 4 * channels[0]
        self.time_dim = time_dim
        self.time_mlp = nn.Sequential(nn.Linear(time_dim, tdim), nn.SiLU(), nn.Linear(tdim, tdim))
        self.cond_dim = int(cond_dim)
        self.cond_mlp = (nn.Sequential(nn.Linear(cond_dim, tdim), nn.SiLU(), nn.Linear(tdim, tdim))
                         if cond_dim else None)
        self.conv_in = nn.Conv2d(in_channels, channels[0], 3, padding=1)

        def attn(c):
            return SpatialTransformer(c, ctx_dim, heads, self_attention, groups)

        self.down = nn.ModuleList()
        skips = [channels[0]]
        cin = channels[0]
        for lvl, c in enumerate(channels):
            for _ in range(res_blocks):
                self.down.append(nn.ModuleList([ResBlock(cin, c, tdim, groups, scale_shift)] +
                                               ([attn(c)] if lvl >= self.attn_from else [])))
                cin = c
                skips.append(c)
            if lvl + 1 < n:
                self.down.append(nn.Conv2d(c, c, 3, stride=2, padding=1))
                skips.append(c)
        cm = channels[-1]
        self.mid1 = ResBlock(cm, cm, tdim, groups, scale_shift)
        self.mid_attn = attn(cm)
        self.mid2 = ResBlock(cm, cm, tdim, groups, scale_shift)

        self.up = nn.ModuleList()
        for lvl in reversed(range(n)):
            c = channels[lvl]
            for _ in range(res_blocks + 1):
                self.up.append(nn.ModuleList([ResBlock(cin + skips.pop(), c, tdim, groups, scale_shift)] +
                                             ([attn(c)] if lvl >= self.attn_from else [])))
                cin = c
            if lvl > 0:
                self.up.append(nn.Sequential(nn.Upsample(scale_factor=2, mode="nearest"),
                                             nn.Conv2d(c, c, 3, padding=1)))
        self.norm_out = group_norm(channels[0], groups)
        self.conv_out = nn.Conv2d(channels[0], in_channels, 3, padding=1)
        nn.init.zeros_(self.conv_out.weight)
        nn.init.zeros_(self.conv_out.bias)

    supports_kv_cache = True

    @staticmethod
    def _block(mods: nn.ModuleList, x, temb, ctx, cache):
        x = mods[0](x, temb)
        return mods[1](x, ctx, cache) if len(mods) > 1 else x

    def forward(self, z: torch.Tensor, t: torch.Tensor, ctx: torch.Tensor, cache: dict | None = None,
                cond: torch.Tensor | None = None) -> torch.Tensor:
        """`cache`: optional dict owned by one sampling call; holds the context K/V projections across steps
        (pass the same ctx tensor every step, and never across different contexts or weights). `cond`: the
        conditioning vector of a net built with cond_dim > 0 (required there, ignored otherwise)."""
        temb = self.time_mlp(sinusoidal_embedding(t.reshape(-1).expand(z.shape[0]), self.time_dim))
        if self.cond_mlp is not None:
            if cond is None or cond.shape != (z.shape[0], self.cond_dim):
                raise ValueError(f"this flow is conditioned on a [B,{self.cond_dim}] vector; got "
                                 f"{None if cond is None else tuple(cond.shape)}")
            temb = temb + self.cond_mlp(cond.to(temb.dtype))
        x = self.conv_in(z)
        hs = [x]
        for m in self.down:
            x = self._block(m, x, temb, ctx, cache) if isinstance(m, nn.ModuleList) else m(x)
            hs.append(x)
        x = self.mid2(self.mid_attn(self.mid1(x, temb), ctx, cache), temb)
        for m in self.up:
            if isinstance(m, nn.ModuleList):
                x = self._block(m, torch.cat([x, hs.pop()], dim=1), temb, ctx, cache)
            else:
                x = m(x)
        return self.conv_out(F.silu(self.norm_out(x)))

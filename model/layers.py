"""Small building blocks shared by the heads, the texture autoencoder and the flow UNet."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn


def group_norm(channels: int, groups: int = 8) -> nn.GroupNorm:
    """GroupNorm with gcd(groups, channels) groups, so narrow test widths stay valid."""
    return nn.GroupNorm(math.gcd(groups, channels), channels, eps=1e-6)


class TokenBlock(nn.Module):
    """Pre-norm transformer block on tokens [B,L,D]: x + MHSA(LN x); x + FFN(LN x)."""

    def __init__(self, dim: int, heads: int, mlp_ratio: float = 4.0, dropout: float = 0.0):
        super().__init__()
        self.norm1 = nn.LayerNorm(dim)
        self.attn = nn.MultiheadAttention(dim, heads, dropout=dropout, batch_first=True)
        self.norm2 = nn.LayerNorm(dim)
        hidden = int(dim * mlp_ratio)
        self.ffn = nn.Sequential(nn.Linear(dim, hidden), nn.GELU(), nn.Dropout(dropout), nn.Linear(hidden, dim))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        h = self.norm1(x)
        x = x + self.attn(h, h, h, need_weights=False)[0]
        return x + self.ffn(self.norm2(x))


class ResBlock(nn.Module):
    """Conv residual block [B,Cin,H,W] -> [B,Cout,H,W]: (GN, SiLU, conv3x3) x 2 with an optional time shift.

    ``scale_shift`` (adaptive group norm, FiLM): the embedding gives a scale and a shift of the second norm,
    h = GN(h) (1 + s) + b, instead of a shift added before it. A shift alone is washed out by the norm's own
    centring for a constant-per-sample input; a scale is not, so a conditioning vector added to the time
    embedding reaches every block (the coat descriptor of the texture flow)."""

    def __init__(self, cin: int, cout: int, time_dim: int = 0, groups: int = 8, scale_shift: bool = False):
        super().__init__()
        self.norm1 = group_norm(cin, groups)
        self.conv1 = nn.Conv2d(cin, cout, 3, padding=1)
        self.scale_shift = bool(scale_shift and time_dim)
        self.time = nn.Linear(time_dim, cout * (2 if self.scale_shift else 1)) if time_dim else None
        self.norm2 = group_norm(cout, groups)
        self.conv2 = nn.Conv2d(cout, cout, 3, padding=1)
        self.skip = nn.Conv2d(cin, cout, 1) if cin != cout else nn.Identity()

    def forward(self, x: torch.Tensor, temb: torch.Tensor | None = None) -> torch.Tensor:
        h = self.conv1(F.silu(self.norm1(x)))
        if self.time is not None and temb is not None:
            e = self.time(F.silu(temb))[:, :, None, None]
            if self.scale_shift:
                scale, shift = e.chunk(2, dim=1)
                return self.skip(x) + self.conv2(F.silu(self.norm2(h) * (1.0 + scale) + shift))
            h = h + e
        h = self.conv2(F.silu(self.norm2(h)))
        return self.skip(x) + h


def sinusoidal_embedding(t: torch.Tensor, dim: int, max_period: float = 10000.0) -> torch.Tensor:
    """t [B] in [0,1] -> [B,dim] sin/cos features (t is scaled by 1000 so the low frequencies matter)."""
    half = dim // 2
    freqs = torch.exp(-math.log(max_period) * torch.arange(half, dtype=torch.float32, device=t.device) / half)
    args = (t.float() * 1000.0)[:, None] * freqs[None]
    emb = torch.cat([torch.cos(args), torch.sin(args)], dim=-1)
    return F.pad(emb, (0, dim % 2))


class CrossAttention(nn.Module):
    """Multi-head attention from x [B,N,C] to ctx [B,Lc,Dc]. The K/V projections of ctx can be kept in a
    caller-owned dict `cache` (one per sampling call): the context is the same at every sampler step, so its
    projections are computed once instead of `steps` times."""

    def __init__(self, dim: int, ctx_dim: int, heads: int):
        super().__init__()
        self.heads = heads
        self.q = nn.Linear(dim, dim)
        self.kv = nn.Linear(ctx_dim, 2 * dim)
        self.out = nn.Linear(dim, dim)

    def forward(self, x: torch.Tensor, ctx: torch.Tensor, cache: dict | None = None) -> torch.Tensor:
        b, n, c = x.shape
        h = self.heads
        kv = cache.get(id(self)) if cache is not None else None
        if kv is None:
            kv = self.kv(ctx).view(b, -1, 2, h, c // h).permute(2, 0, 3, 1, 4)  # [2,B,h,Lc,c/h]
            if cache is not None:
                cache[id(self)] = kv
        q = self.q(x).view(b, n, h, c // h).transpose(1, 2)
        o = F.scaled_dot_product_attention(q, kv[0], kv[1])
        return self.out(o.transpose(1, 2).reshape(b, n, c))


class SpatialTransformer(nn.Module):
    """SD-style attention on a feature map [B,C,H,W]: self-attention, cross-attention to ctx [B,Lc,Dc], FFN."""

    def __init__(self, channels: int, ctx_dim: int, heads: int, self_attention: bool = True, groups: int = 8):
        super().__init__()
        heads = math.gcd(heads, channels)
        self.norm = group_norm(channels, groups)
        self.proj_in = nn.Conv2d(channels, channels, 1)
        self.self_attn = nn.MultiheadAttention(channels, heads, batch_first=True) if self_attention else None
        self.n1 = nn.LayerNorm(channels) if self_attention else None
        self.n2 = nn.LayerNorm(channels)
        self.cross = CrossAttention(channels, ctx_dim, heads)
        self.n3 = nn.LayerNorm(channels)
        self.ffn = nn.Sequential(nn.Linear(channels, 4 * channels), nn.GELU(), nn.Linear(4 * channels, channels))
        self.proj_out = nn.Conv2d(channels, channels, 1)
        nn.init.zeros_(self.proj_out.weight)  # starts as identity: the UNet works before attention has learnt
        nn.init.zeros_(self.proj_out.bias)

    def forward(self, x: torch.Tensor, ctx: torch.Tensor, cache: dict | None = None) -> torch.Tensor:
        b, c, h, w = x.shape
        t = self.proj_in(self.norm(x)).flatten(2).transpose(1, 2)  # [B,HW,C]
        if self.self_attn is not None:
            n = self.n1(t)
            t = t + self.self_attn(n, n, n, need_weights=False)[0]
        t = t + self.cross(self.n2(t), ctx, cache)
        t = t + self.ffn(self.n3(t))
        return x + self.proj_out(t.transpose(1, 2).reshape(b, c, h, w))

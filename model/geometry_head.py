"""Geometry head: final tokens H [B,L,D] -> canonical vertices V = V_mean + dV [B,N,3] (metres, canonical frame).

2 token-mixing blocks (MHSA + FFN, residual) -> attentive pooling (2-layer scoring MLP, softmax over the L tokens,
weighted sum) -> 3-layer MLP (GELU, dropout) whose last layer is zero-initialised, so an untrained head outputs
exactly the mean template.
"""

from __future__ import annotations

import torch
from torch import nn

from .layers import TokenBlock


class AttentivePool(nn.Module):
    """[B,L,D] -> [B,D]: softmax over tokens of a 2-layer scoring MLP, then the weighted sum of the tokens."""

    def __init__(self, dim: int, hidden: int):
        super().__init__()
        self.score = nn.Sequential(nn.Linear(dim, hidden), nn.GELU(), nn.Linear(hidden, 1))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        w = self.score(x).softmax(dim=1)  # [B,L,1]
        return (w * x).sum(dim=1)


class GeometryHead(nn.Module):
    """tokens [B,L,D] -> vertices [B,N,3]. `mean_vertices` [N,3] float32 (metres) is a persistent buffer, so a
    checkpoint carries the V_mean it was trained with."""

    def __init__(self, dim: int, mean_vertices: torch.Tensor, blocks: int = 2, heads: int = 6,
                 mlp_ratio: float = 4.0, score_hidden: int = 256, hidden: int = 1024, dropout: float = 0.1,
                 species: int = 0):
        super().__init__()
        n = mean_vertices.shape[0]
        self.register_buffer("mean_vertices", mean_vertices.detach().float().clone())
        self.species = int(species)
        if self.species:
            # mean shape of each species minus V_mean [K,N,3]; the classifier's softmax mixes them
            self.register_buffer("species_offsets", torch.zeros(self.species, n, 3))
            self.species_logits = nn.Linear(dim, self.species)
        self.blocks = nn.ModuleList(TokenBlock(dim, heads, mlp_ratio, dropout) for _ in range(blocks))
        self.norm = nn.LayerNorm(dim)
        self.pool = AttentivePool(dim, score_hidden)
        self.mlp = nn.Sequential(
            nn.Linear(dim, hidden), nn.GELU(), nn.Dropout(dropout),
            nn.Linear(hidden, hidden), nn.GELU(), nn.Dropout(dropout),
            nn.Linear(hidden, 3 * n))
        nn.init.zeros_(self.mlp[-1].weight)
        nn.init.zeros_(self.mlp[-1].bias)

    def pooled(self, tokens: torch.Tensor) -> torch.Tensor:
        """tokens [B,L,D] -> the pooled feature [B,D] that the shape MLP and the species classifier read (the
        prior-first head of model/prior_geometry.py reads it too).

        At inference the result for the latest tokens tensor is kept: the geometry stage asks for the species,
        the shape and the residual of one photo, and the token blocks then run once instead of three times (the
        same tensor object, unmodified since: its version counter is checked)."""
        # inference-mode tensors keep no version counter: those are pooled every time
        caching = not self.training and not torch.is_grad_enabled() and not tokens.is_inference()
        last = getattr(self, "_last_pooled", None)
        if caching and last is not None and last[0] is tokens and last[1] == tokens._version:
            return last[2]
        x = tokens
        for blk in self.blocks:
            x = blk(x)
        h = self.pool(self.norm(x))
        self._last_pooled = (tokens, tokens._version, h) if caching else None
        return h

    def offsets_and_logits(self, tokens: torch.Tensor, species_probs: torch.Tensor | None = None
                           ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """tokens [B,L,D] -> (dV [B,N,3] metres, species logits [B,K] or None without a species prior).

        ``species_probs`` [B,K] (the config's species order, rows summing to 1) replaces the head's own classifier
        in mixing the species mean shapes: a recognizer trained on real photos knows the species better than a
        classifier trained on our renders (MODEL.md)."""
        h = self.pooled(tokens)
        dv = self.mlp(h).view(tokens.shape[0], -1, 3)
        if not self.species:
            return dv, None
        logits = self.species_logits(h)
        mix = logits.softmax(-1) if species_probs is None else species_probs.to(dv)
        return dv + torch.einsum("bk,knc->bnc", mix, self.species_offsets), logits

    def offsets(self, tokens: torch.Tensor) -> torch.Tensor:
        """tokens [B,L,D] -> dV [B,N,3] (metres)."""
        return self.offsets_and_logits(tokens)[0]

    def forward(self, tokens: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """tokens [B,L,D] -> (vertices [B,N,3], dV [B,N,3])."""
        dv = self.offsets(tokens)
        return self.mean_vertices[None] + dv, dv

    @torch.no_grad()
    def set_species_prior(self, species_vertices: torch.Tensor) -> None:
        """Store each species' mean shape [K,N,3] (metres, canonical frame, the config's species order)."""
        if not self.species:
            raise ValueError("this geometry head was built without a species prior (config geometry.species)")
        self.species_offsets.copy_(species_vertices.to(self.species_offsets) - self.mean_vertices[None])

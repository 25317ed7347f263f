"""Prior-first geometry head: shape coefficients from what the recognizer read plus what the v1 head saw.

Issue 10's architecture: the shape is a prior plus a learned residual conditioned on that prior. Inputs
(animallift.recognize.shape_prior.PRIOR_INPUTS, one row per photo): the breed-table coefficients of the
recognizer's likeliest breeds, the recognizer's species probabilities, confidence and animal mass, and the v1
geometry head's pooled feature, species probabilities and own shape (as coefficients). Output:

    β = g · β_breed + (1 − g) · β_head + r

with the gate g ∈ (0, 1) and the residual r both read from all inputs by one MLP, so the head learns when the
recognizer's prior can be trusted (on real photos it is sure and right; on our renders it is often unsure or
wrong) instead of a fixed rule. Coefficients are normalised by the training set's per-key mean and spread
(buffers, so a checkpoint carries them). The residual's last layer starts at zero and the gate at the
recognizer's confidence, so an untrained head is the v2 ``confident_breeds`` mix in coefficient space.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

import torch
from torch import nn

SCALAR_INPUTS = ("head_probs", "rec_probs", "confidence", "animal_mass")


@dataclass(frozen=True)
class PriorGeometryConfig:
    feature_dim: int
    """width of the v1 head's pooled feature"""
    keys: int
    """shape coefficients (the template's shape_key_names, size last)"""
    species: int = 6
    hidden: int = 256
    dropout: float = 0.1
    feature_dropout: float = 0.2
    """dropout on the pooled feature alone: it is the input that overfits the training breeds"""
    use_feature: bool = True
    """read the pooled feature at all (False: only the low-dimensional readings and shapes)"""
    use_head: bool = True
    """read the v1 head's species and shape at all (False: the recognizer's reading alone, and β_head is the
    training mean: on real photos the v1 head's outputs are off the renders' distribution, MODEL.md)"""

    def to_dict(self) -> dict:
        return asdict(self)


class PriorGeometryHead(nn.Module):
    """{input name: [B, ·]} -> shape coefficients [B, keys] (and the gate [B, 1])."""

    def __init__(self, cfg: PriorGeometryConfig):
        super().__init__()
        self.cfg = cfg
        self.register_buffer("coeff_mean", torch.zeros(cfg.keys))
        self.register_buffer("coeff_std", torch.ones(cfg.keys))
        # 1 for keys the training data varies; the others (e.g. anatomy keys an older dataset never moved) are
        # not learned and follow the confidence rule c · β_breed + (1 − c) · β_head
        self.register_buffer("learned", torch.ones(cfg.keys))
        self.feature_norm = nn.LayerNorm(cfg.feature_dim)
        self.feature_drop = nn.Dropout(cfg.feature_dropout)
        width = cfg.feature_dim * cfg.use_feature + 2 * cfg.species + 2 + 2 * cfg.keys + cfg.keys
        self.trunk = nn.Sequential(
            nn.Linear(width, cfg.hidden), nn.GELU(), nn.Dropout(cfg.dropout),
            nn.Linear(cfg.hidden, cfg.hidden), nn.GELU(), nn.Dropout(cfg.dropout))
        self.gate = nn.Linear(cfg.hidden, 1)
        self.residual = nn.Linear(cfg.hidden, cfg.keys)
        for layer in (self.gate, self.residual):
            nn.init.zeros_(layer.weight)
            nn.init.zeros_(layer.bias)

    @torch.no_grad()
    def set_coefficient_stats(self, mean: torch.Tensor, std: torch.Tensor, learned: torch.Tensor) -> None:
        self.coeff_mean.copy_(mean)
        self.coeff_std.copy_(std.clamp_min(1e-3))
        self.learned.copy_(learned.to(self.learned))

    def normalise(self, coeffs: torch.Tensor) -> torch.Tensor:
        return (coeffs - self.coeff_mean) / self.coeff_std

    def forward(self, x: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        x = dict(x)
        if not self.cfg.use_head:  # the recognizer alone: no v1 species, and the training mean for its shape
            x["head_probs"] = torch.zeros_like(x["head_probs"])
            x["head_coeffs"] = self.coeff_mean.expand_as(x["breed_coeffs"])
        breed, head = self.normalise(x["breed_coeffs"]), self.normalise(x["head_coeffs"])
        feats = [self.feature_drop(self.feature_norm(x["pooled"]))] if self.cfg.use_feature else []
        h = self.trunk(torch.cat([*feats, *(x[k] for k in SCALAR_INPUTS), breed, head, breed - head], dim=-1))
        c = x["confidence"].clamp(1e-3, 1 - 1e-3)
        gate = torch.sigmoid(self.gate(h) + torch.log(c / (1 - c)))
        z = gate * breed + (1 - gate) * head + self.residual(h)
        learned = z * self.coeff_std + self.coeff_mean
        rule = c * x["breed_coeffs"] + (1 - c) * x["head_coeffs"]
        return torch.where(self.learned > 0, learned, rule), gate


def scale_free_vertices(coeffs: torch.Tensor, mean_vertices: torch.Tensor, dirs: torch.Tensor) -> torch.Tensor:
    """[B,K] coefficients -> [B,N,3] vertices of the template's linear shape space (size last), centred on their
    bounding box and divided by its longest side: the metric's own normalisation (evaluate/geometry.py), so a
    loss on them ignores scale and placement as CD-L1 does."""
    v = mean_vertices[None] + torch.einsum("bk,knc->bnc", coeffs[:, :-1], dirs)
    v = v * (1.0 + coeffs[:, -1:, None])
    lo, hi = v.amin(dim=1, keepdim=True), v.amax(dim=1, keepdim=True)
    return (v - (lo + hi) / 2) / (hi - lo).amax(dim=-1, keepdim=True)


def load_prior_head(folder: str | Path, keys: int | None = None) -> PriorGeometryHead:
    """The head saved by ``pipeline train-prior`` (final/model.safetensors + config.json), in eval mode;
    ``keys``: the template's shape-coefficient count it must predict. InputError (one line) otherwise."""
    import json

    from safetensors import SafetensorError
    from safetensors.torch import load_file

    from animallift.errors import InputError

    folder = Path(folder)
    fix = "give the final/ folder of a `pipeline train-prior` run"
    if not (folder / "config.json").is_file() or not (folder / "model.safetensors").is_file():
        raise InputError(f"prior head '{folder}' has no config.json + model.safetensors; {fix}")
    try:
        cfg = PriorGeometryConfig(**json.loads((folder / "config.json").read_text()))
        head = PriorGeometryHead(cfg)
        head.load_state_dict(load_file(str(folder / "model.safetensors")))
    except (SafetensorError, ValueError, TypeError, KeyError, RuntimeError, OSError) as exc:
        why = str(exc).splitlines()[0][:160] if str(exc) else type(exc).__name__
        raise InputError(f"prior head '{folder}' cannot be loaded ({why}); {fix}") from None
    if keys is not None and cfg.keys != keys:
        raise InputError(f"prior head '{folder}' predicts {cfg.keys} shape coefficients but the template has "
                         f"{keys}; retrain it with `pipeline train-prior`")
    return head.eval()

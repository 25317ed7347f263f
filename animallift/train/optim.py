"""Optimiser, learning-rate schedule and the two training phases.

Phase 1 ("ae") trains the texture autoencoder alone; phase 2 ("joint") trains the geometry, fur and texture-flow
heads (and the unfrozen encoder blocks at ``lr · encoder.lr_scale``) with the autoencoder frozen. Each phase has
its own AdamW and its own schedule: linear warm-up then cosine decay to 0 over the phase.

The schedule is a pure function of the step, so resuming needs only the step (no scheduler object to save).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import torch
from torch import nn

PHASES = ("ae", "joint")
_AE_ATTRS = ("autoencoder", "texture_ae", "ae")


@dataclass(frozen=True)
class StagePlan:
    """Step ranges of the two phases: global steps [0, ae_steps) are "ae", [ae_steps, total) are "joint"."""

    ae_steps: int
    joint_steps: int
    warmup_steps: int

    @property
    def total(self) -> int:
        return self.ae_steps + self.joint_steps

    def phase_at(self, step: int) -> str:
        return "ae" if step < self.ae_steps else "joint"

    def phase_range(self, phase: str) -> tuple[int, int]:
        return (0, self.ae_steps) if phase == "ae" else (self.ae_steps, self.total)

    def lr_factor(self, step: int) -> float:
        """Multiplier of the base lr at global ``step``: warm-up (step+1)/w, then cosine from 1 to 0."""
        start, end = self.phase_range(self.phase_at(step))
        length, local = max(1, end - start), step - start
        warm = min(self.warmup_steps, max(1, length // 2))
        if local < warm:
            return (local + 1) / warm
        progress = (local - warm) / max(1, length - warm)
        return 0.5 * (1.0 + math.cos(math.pi * min(1.0, progress)))


def plan_from_config(train_cfg, steps: int | None = None) -> StagePlan:
    """From ``cfg.train`` (ae_steps, joint_steps, warmup_steps). ``steps`` (the CLI's --steps) replaces the total,
    keeping the configured ratio of the phases and of the warm-up; a phase configured with 0 steps stays at 0."""
    ae, joint, warm = int(train_cfg.ae_steps), int(train_cfg.joint_steps), int(train_cfg.warmup_steps)
    if steps is not None:
        total = max(1, ae + joint)
        ae_new = round(steps * ae / total) if joint else steps
        joint_new = steps - ae_new
        warm = max(1, round(warm * steps / total))
        ae, joint = ae_new, joint_new
    return StagePlan(ae_steps=ae, joint_steps=joint, warmup_steps=warm)


def _ae_module(model: nn.Module) -> nn.Module | None:
    for name in _AE_ATTRS:
        if isinstance(getattr(model, name, None), nn.Module):
            return getattr(model, name)
    return None


def param_groups(model: nn.Module, phase: str, lr: float, weight_decay: float) -> list[dict]:
    """AdamW parameter groups for ``phase``, each with a ``name``, its ``lr`` and a ``base_lr``.

    Uses ``model.param_groups(phase, lr)`` when the model defines it (``animallift.model``: dicts with ``name``,
    ``params``, ``lr``; it also sets requires_grad for the phase); otherwise: "ae" -> the autoencoder's parameters; "joint" -> every trainable parameter outside
    the autoencoder, with the encoder backbone's unfrozen blocks (``encoder.backbone_trainable_parameters()``)
    in their own group at ``encoder.lr_scale``.
    """
    if phase not in PHASES:
        raise ValueError(f"unknown phase {phase!r}")
    if hasattr(model, "param_groups") and callable(model.param_groups):
        groups = [dict(g) for g in model.param_groups(phase, lr)]
        for g in groups:
            g.setdefault("lr_scale", float(g.get("lr", lr)) / lr if lr else 1.0)
    else:
        ae = _ae_module(model)
        ae_ids = {id(p) for p in ae.parameters()} if ae is not None else set()
        if phase == "ae":
            groups = [{"name": "autoencoder", "params": [p for p in ae.parameters()] if ae is not None else []}]
        else:
            enc = getattr(model, "encoder", None)
            backbone = list(enc.backbone_trainable_parameters()) if hasattr(enc, "backbone_trainable_parameters") else []
            bb_ids = {id(p) for p in backbone}
            rest = [p for p in model.parameters() if p.requires_grad and id(p) not in ae_ids and id(p) not in bb_ids]
            groups = [{"name": "heads", "params": rest}]
            if backbone:
                groups.append({"name": "encoder_backbone", "params": backbone,
                               "lr_scale": float(getattr(enc, "lr_scale", 0.1))})
    out = []
    for i, g in enumerate(groups):
        params = [p for p in g["params"] if p.requires_grad]
        if not params:
            continue
        scale = float(g.get("lr_scale", 1.0))
        out.append({"params": params, "name": str(g.get("name", f"group{i}")), "lr": lr * scale,
                    "base_lr": lr * scale, "weight_decay": float(g.get("weight_decay", weight_decay))})
    if not out:
        raise ValueError(f"model has no trainable parameters for phase {phase!r}")
    return out


def set_phase_trainable(model: nn.Module, phase: str, groups: list[dict]) -> None:
    """requires_grad on exactly the parameters the phase optimises (the frozen AE gets no gradients in "joint";
    the heads get none in "ae"), so backward does no wasted work."""
    keep = {id(p) for g in groups for p in g["params"]}
    for p in model.parameters():
        p.requires_grad_(id(p) in keep)


def trainable_mask(model: nn.Module) -> dict[str, bool]:
    """The model's own choice of trainable parameters (frozen backbone blocks off), taken once after building:
    phases toggle requires_grad, so the second phase must start again from this mask."""
    return {name: p.requires_grad for name, p in model.named_parameters()}


def make_optimizer(model: nn.Module, phase: str, train_cfg, mask: dict[str, bool]) -> torch.optim.AdamW:
    """AdamW over the phase's groups; first restores ``mask`` (from :func:`trainable_mask`)."""
    for name, p in model.named_parameters():
        p.requires_grad_(mask.get(name, False))
    groups = param_groups(model, phase, float(train_cfg.lr), float(train_cfg.weight_decay))
    set_phase_trainable(model, phase, groups)
    return torch.optim.AdamW(groups, lr=float(train_cfg.lr), betas=(0.9, 0.999), eps=1e-8,
                             weight_decay=float(train_cfg.weight_decay))


def apply_lr(optimizer: torch.optim.Optimizer, plan: StagePlan, step: int) -> float:
    """Set every group's lr for global ``step``; returns the base-group lr."""
    factor = plan.lr_factor(step)
    for g in optimizer.param_groups:
        g["lr"] = g["base_lr"] * factor
    return optimizer.param_groups[0]["lr"]

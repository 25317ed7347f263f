"""DINOv2 ViT-S/14 encoder (the paper's), built on timm's `vit_small_patch14_dinov2`, weights from a LOCAL file.

Tokens: the (input_size/14)^2 patch tokens after the final LayerNorm (CLS dropped), projected to D with a linear
+ LayerNorm (always present, also when D = 384, so every encoder has the same trainable adapter). Intermediate
tokens: the patch tokens after 1-based blocks `intermediate_layers` (paper 3 and 7), each linear + LayerNorm,
pooled to grid x grid (paper 16 -> 512 tokens). Trainable: the last `trainable_blocks` blocks and the final norm
(at lr * lr_scale); patch embedding, positional embedding and every earlier block are frozen.

Checkpoint formats accepted by `load_dinov2_weights` (.pth/.pt via torch.load(weights_only=True), or .safetensors):
  * timm (`cls_token`, `pos_embed`, `blocks.N.*`, `norm.*`; e.g. timm/vit_small_patch14_dinov2.lvd142m),
  * torch-hub / facebookresearch release (`dinov2_vits14_pretrain.pth`: the same names plus `mask_token`,
    positional embedding for 518 px = 37x37 + 1),
  * facebookresearch training checkpoints (wrapped in `model`/`teacher`/`student`/`state_dict`, keys prefixed
    `backbone.` or `module.`, blocks chunked as `blocks.<chunk>.<i>.*`).
The positional embedding is resampled (bicubic) to this model's grid by timm's filter.
"""

from __future__ import annotations

import re
from pathlib import Path

import torch
from torch import nn

from animallift.errors import AnimalLiftError

from .encoders import Encoder, TokenProjector


class WeightsError(AnimalLiftError):
    """An encoder weight file is missing, unreadable or does not fit the architecture."""


def _read_state_dict(path: Path) -> dict[str, torch.Tensor]:
    if not path.is_file():
        raise WeightsError(f"DINOv2 weight file {path} not found; set encoder.weights to a local "
                           "dinov2_vits14 checkpoint (timm, torch-hub or facebookresearch format)")
    if path.suffix == ".safetensors":
        from safetensors.torch import load_file
        return load_file(str(path))
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:  # noqa: BLE001 - any unpickling failure means the same to the user
        raise WeightsError(f"cannot read DINOv2 weights {path} with torch.load(weights_only=True): "
                           f"{type(e).__name__}; convert it to a plain state dict or .safetensors") from e


def normalize_dinov2_keys(sd: dict) -> dict[str, torch.Tensor]:
    """Any supported DINOv2 checkpoint layout -> flat state dict with timm/facebookresearch key names."""
    for wrapper in ("teacher", "model", "student", "state_dict", "model_state_dict"):
        if isinstance(sd.get(wrapper), dict):
            sd = sd[wrapper]
            break
    if not isinstance(sd, dict) or not all(isinstance(v, torch.Tensor) for v in sd.values()):
        raise WeightsError("DINOv2 checkpoint is not a state dict of tensors")
    out = {}
    for k, v in sd.items():
        for prefix in ("module.", "backbone.", "_orig_mod."):
            if k.startswith(prefix):
                k = k[len(prefix):]
        if k.startswith(("dino_head.", "ibot_head.", "head.")):
            continue  # self-supervised projection heads are not part of the backbone
        k = re.sub(r"^blocks\.\d+\.(\d+)\.", r"blocks.\1.", k)  # chunked blocks (FSDP training layout)
        out[k] = v
    return out


def load_dinov2_weights(vit: nn.Module, path: str | Path) -> None:
    """Load a local DINOv2 ViT-S/14 checkpoint into timm `vit` (strict: every backbone tensor must be present)."""
    from timm.models.vision_transformer import checkpoint_filter_fn

    sd = normalize_dinov2_keys(_read_state_dict(Path(path)))
    sd = checkpoint_filter_fn(sd, vit)  # drops mask_token, resamples pos_embed to vit's grid
    sd.pop("mask_token", None)
    expected = vit.state_dict()
    missing = [k for k in expected if k not in sd and not k.startswith("head.")]
    unexpected = [k for k in sd if k not in expected]
    bad = [k for k in expected if k in sd and sd[k].shape != expected[k].shape]
    if missing or unexpected or bad:
        first = (missing or unexpected or bad)[0]
        raise WeightsError(f"{path} is not a ViT-S/14 DINOv2 checkpoint: {len(missing)} missing, "
                           f"{len(unexpected)} unexpected, {len(bad)} mis-shaped keys (first: {first})")
    vit.load_state_dict(sd, strict=False)


class DINOv2Encoder(Encoder):
    """timm ViT-S/14 DINOv2 behind the Encoder interface (see the module docstring)."""

    def __init__(self, cfg):
        super().__init__(cfg.input_size, cfg.dim, cfg.lr_scale)
        import timm

        if cfg.weights == "package":
            raise WeightsError("no pip package ships DINOv2 weights; set encoder.weights to a local "
                               "dinov2_vits14 checkpoint (or use encoder.name efficientnet_lite0)")
        if cfg.weights is None and not cfg.allow_random_init:
            raise WeightsError("encoder dinov2_vits14 needs local weights: set encoder.weights to the path of "
                               "dinov2_vits14_pretrain.pth (torch-hub/facebookresearch) or a timm checkpoint")
        self.backbone = timm.create_model("vit_small_patch14_dinov2", pretrained=False,
                                          img_size=cfg.input_size, num_classes=0)
        if cfg.weights is not None:
            load_dinov2_weights(self.backbone, cfg.weights)
        depth = len(self.backbone.blocks)
        self.layers = sorted(cfg.intermediate_layers)
        if not all(1 <= i <= depth for i in self.layers):
            raise AnimalLiftError(f"encoder.intermediate_layers {cfg.intermediate_layers}: ViT blocks are 1..{depth}")
        width = self.backbone.embed_dim
        self.final_proj = TokenProjector(width, cfg.dim, None)
        self.inter_proj = nn.ModuleList(TokenProjector(width, cfg.dim, cfg.intermediate_grid) for _ in self.layers)
        bb = self.backbone
        n_train = max(0, min(depth, cfg.trainable_blocks))
        self.frozen_modules = [bb.patch_embed] + list(bb.blocks[: depth - n_train])
        if cfg.trainable_blocks < 0:
            self.frozen_modules.append(bb.norm)
        self.freeze()
        # cls_token / pos_embed are bare Parameters, not modules: freeze them explicitly.
        for p in (bb.cls_token, bb.pos_embed, getattr(bb, "reg_token", None)):
            if p is not None:
                p.requires_grad_(False)
        self.weights_path = cfg.weights

    def frozen_state_prefixes(self) -> list[str]:
        return super().frozen_state_prefixes() + ["backbone.cls_token", "backbone.pos_embed"]

    def _features(self, x: torch.Tensor) -> tuple[torch.Tensor, list[torch.Tensor]]:
        bb = self.backbone
        x = bb.norm_pre(bb.patch_drop(bb._pos_embed(bb.patch_embed(x))))
        g = self.input_size // 14
        npt = bb.num_prefix_tokens

        def fmap(t):  # patch tokens [B,1+g*g,C] -> [B,C,g,g]
            return t[:, npt:].transpose(1, 2).reshape(t.shape[0], -1, g, g)

        inter = []
        for i, blk in enumerate(bb.blocks, start=1):
            x = blk(x)
            if i in self.layers:
                inter.append(fmap(x))
        return fmap(bb.norm(x)), inter

"""Name -> implementation registries (yaml names implementations by these keys, never by class path)."""

from __future__ import annotations

from typing import Callable

from torch import nn

from animallift.errors import AnimalLiftError

from .config import EncoderConfig


def _lite0(cfg: EncoderConfig) -> nn.Module:
    from .efficientnet import EfficientNetLite0Encoder
    return EfficientNetLite0Encoder(cfg)


def _dinov2(cfg: EncoderConfig) -> nn.Module:
    from .dinov2 import DINOv2Encoder
    return DINOv2Encoder(cfg)


ENCODERS: dict[str, Callable[[EncoderConfig], nn.Module]] = {
    "efficientnet_lite0": _lite0,
    "dinov2_vits14": _dinov2,
}


def build_encoder(cfg: EncoderConfig) -> nn.Module:
    """EncoderConfig -> an `model.encoders.Encoder` (raises AnimalLiftError for an unknown name)."""
    if cfg.name not in ENCODERS:
        raise AnimalLiftError(f"unknown encoder '{cfg.name}'; registered: {', '.join(sorted(ENCODERS))}")
    return ENCODERS[cfg.name](cfg)

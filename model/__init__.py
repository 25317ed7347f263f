"""AnimalLift networks (PyTorch): encoders, color token, geometry/fur heads, texture AE, flow UNet, losses.

Contract (docs/contracts.md §3):
    from animallift.model import build_model, load_checkpoint, save_checkpoint, ModelConfig, load_config
"""

from .animallift_model import AnimalLiftModel, TemplateArrays, build_model
from .checkpoint import CheckpointError, load_checkpoint, read_checkpoint_meta, save_checkpoint
from .config import ConfigError, ModelConfig, config_from_dict, config_to_dict, load_config
from .efficientnet import load_efficientnet_lite0_imagenet
from .encoders import EncoderOutput

__all__ = [
    "AnimalLiftModel", "CheckpointError", "ConfigError", "EncoderOutput", "ModelConfig", "TemplateArrays",
    "build_model", "config_from_dict", "config_to_dict", "load_checkpoint", "load_config",
    "load_efficientnet_lite0_imagenet", "read_checkpoint_meta", "save_checkpoint",
]

"""Encoders: real ImageNet weights for EfficientNet-Lite0 (cat photo), DINOv2 structure and weight formats."""

import numpy as np
import pytest
import torch

from animallift.errors import AnimalLiftError
from animallift.model.config import EncoderConfig
from animallift.model.dinov2 import DINOv2Encoder, WeightsError
from animallift.model.efficientnet import (EfficientNetLite0Encoder, imagenet_classify_preprocess,
                                           load_efficientnet_lite0_imagenet)


def test_lite0_imagenet_weights_classify_the_cat():
    from skimage import data
    model = load_efficientnet_lite0_imagenet()
    img = torch.from_numpy(np.ascontiguousarray(data.chelsea())).permute(2, 0, 1).float() / 255.0
    with torch.no_grad():
        logits = model(imagenet_classify_preprocess(img))
    assert logits.shape == (1, 1000)
    top = int(logits.argmax())
    assert 281 <= top <= 285, f"top-1 ImageNet class {top} is not a cat"
    assert logits.softmax(-1)[0, 281:286].sum() > 0.5


def test_lite0_random_init_does_not_classify_the_cat():
    # guards the test above: it must depend on the loaded weights
    from animallift.model.efficientnet import create_lite0
    torch.manual_seed(0)
    m = create_lite0(pretrained=False).eval()
    from skimage import data
    img = torch.from_numpy(np.ascontiguousarray(data.chelsea())).permute(2, 0, 1).float() / 255.0
    with torch.no_grad():
        p = m(imagenet_classify_preprocess(img)).softmax(-1)
    assert p[0, 281:286].sum() < 0.5


def test_lite0_encoder_tokens_and_frozen_parts():
    enc = EfficientNetLite0Encoder(EncoderConfig(input_size=64, dim=32, intermediate_layers=[3, 5],
                                                 intermediate_grid=2))
    tokens, inter = enc(torch.rand(2, 3, 80, 80))
    assert tokens.shape == (2, 4, 32) and inter.shape == (2, 8, 32)
    trainable = {id(p) for p in enc.backbone_trainable_parameters()}
    assert all(not p.requires_grad for p in enc.backbone.conv_stem.parameters())
    assert all(id(p) in trainable for p in enc.backbone.blocks[6].parameters())
    assert all(not p.requires_grad for p in enc.backbone.blocks[4].parameters())
    enc.train()
    assert not enc.backbone.blocks[0].training and enc.backbone.blocks[6].training


def _dino_cfg(**kw):
    base = dict(name="dinov2_vits14", input_size=28, dim=48, weights=None, allow_random_init=True,
                intermediate_layers=[3, 7], intermediate_grid=2)
    base.update(kw)
    return EncoderConfig(**base)


def test_dinov2_shapes_and_trainable_blocks():
    torch.manual_seed(0)
    enc = DINOv2Encoder(_dino_cfg())
    tokens, inter = enc(torch.rand(2, 3, 64, 64))
    assert tokens.shape == (2, 4, 48)        # (28/14)^2 patch tokens, CLS dropped
    assert inter.shape == (2, 8, 48)         # layers 3 and 7 pooled to 2x2 each
    names = {n for n, p in enc.backbone.named_parameters() if p.requires_grad}
    assert names and all(n.startswith(("blocks.10.", "blocks.11.", "norm.")) for n in names)
    assert any(n.startswith("norm.") for n in names)
    assert not enc.backbone.pos_embed.requires_grad


def test_dinov2_requires_weights():
    with pytest.raises(WeightsError, match="needs local weights"):
        DINOv2Encoder(_dino_cfg(allow_random_init=False))
    with pytest.raises(WeightsError, match="not found"):
        DINOv2Encoder(_dino_cfg(weights="/nonexistent/dinov2.pth"))


@pytest.mark.parametrize("layout", ["timm", "hub", "training"])
def test_dinov2_loads_checkpoint_formats(tmp_path, layout):
    import timm
    torch.manual_seed(1)
    src = timm.create_model("vit_small_patch14_dinov2", pretrained=False, img_size=518, num_classes=0)
    sd = {k: v.clone() for k, v in src.state_dict().items()}
    if layout in ("hub", "training"):
        sd["mask_token"] = torch.zeros(1, 384)
    if layout == "training":  # facebookresearch training checkpoint: teacher/backbone., chunked blocks
        sd = {"teacher": {("backbone." + (f"blocks.{int(k.split('.')[1]) // 4}." + k[len("blocks."):]
                                          if k.startswith("blocks.") else k)): v for k, v in sd.items()}}
        sd["teacher"]["dino_head.mlp.0.weight"] = torch.zeros(2, 2)
    path = tmp_path / "w.pth"
    torch.save(sd, path)
    enc = DINOv2Encoder(_dino_cfg(weights=str(path), allow_random_init=False))
    got = enc.backbone.state_dict()
    for k in ("blocks.0.attn.qkv.weight", "blocks.11.mlp.fc2.bias", "norm.weight", "patch_embed.proj.weight"):
        assert torch.equal(got[k], src.state_dict()[k]), k
    assert got["pos_embed"].shape == (1, 1 + 4, 384)  # resampled from 37x37 to 2x2


def test_dinov2_rejects_wrong_checkpoint(tmp_path):
    path = tmp_path / "bad.pth"
    torch.save({"blocks.0.norm1.weight": torch.zeros(3)}, path)
    with pytest.raises(WeightsError, match="not a ViT-S/14 DINOv2 checkpoint"):
        DINOv2Encoder(_dino_cfg(weights=str(path), allow_random_init=False))


def test_unknown_lite0_weights_value():
    with pytest.raises(AnimalLiftError, match="not supported"):
        EfficientNetLite0Encoder(EncoderConfig(weights="imagenet21k"))

"""The FID Inception-v3 (pytorch-fid's port of the TF 2015-12-05 graph) on top of torchvision's Inception3.

It differs from torchvision's ImageNet model only in four pooling details (average pools exclude padding;
the last block max-pools) and in its 1008-way classifier. Weights: ``pt_inception-2015-12-05-6726825d.pth``
(a plain state dict, loaded with ``weights_only=True``). Output: pool3 features float32 [B,2048].
"""
from __future__ import annotations

import torch
import torch.nn.functional as F
from torchvision.models import inception as tvi


class _FIDInceptionA(tvi.InceptionA):
    def _forward(self, x):
        b1 = self.branch1x1(x)
        b5 = self.branch5x5_2(self.branch5x5_1(x))
        b3 = self.branch3x3dbl_3(self.branch3x3dbl_2(self.branch3x3dbl_1(x)))
        bp = self.branch_pool(F.avg_pool2d(x, 3, stride=1, padding=1, count_include_pad=False))
        return [b1, b5, b3, bp]


class _FIDInceptionC(tvi.InceptionC):
    def _forward(self, x):
        b1 = self.branch1x1(x)
        b7 = self.branch7x7_3(self.branch7x7_2(self.branch7x7_1(x)))
        bd = self.branch7x7dbl_1(x)
        bd = self.branch7x7dbl_5(self.branch7x7dbl_4(self.branch7x7dbl_3(self.branch7x7dbl_2(bd))))
        bp = self.branch_pool(F.avg_pool2d(x, 3, stride=1, padding=1, count_include_pad=False))
        return [b1, b7, bd, bp]


class _FIDInceptionE(tvi.InceptionE):
    def __init__(self, in_channels: int, max_pool: bool):
        super().__init__(in_channels)
        self.max_pool = max_pool

    def _forward(self, x):
        b1 = self.branch1x1(x)
        b3 = self.branch3x3_1(x)
        b3 = torch.cat([self.branch3x3_2a(b3), self.branch3x3_2b(b3)], 1)
        bd = self.branch3x3dbl_2(self.branch3x3dbl_1(x))
        bd = torch.cat([self.branch3x3dbl_3a(bd), self.branch3x3dbl_3b(bd)], 1)
        if self.max_pool:  # pytorch-fid: the TF graph's last block uses max pooling here
            pooled = F.max_pool2d(x, 3, stride=1, padding=1)
        else:
            pooled = F.avg_pool2d(x, 3, stride=1, padding=1, count_include_pad=False)
        return [b1, b3, bd, self.branch_pool(pooled)]


def build_fid_inception(state_dict: dict[str, torch.Tensor]) -> torch.nn.Module:
    """Inception3 with the FID blocks and the given pytorch-fid state dict, eval mode."""
    net = fid_inception_architecture()
    net.load_state_dict(state_dict, strict=True)
    net.fc = torch.nn.Identity()
    return net.eval()


def fid_inception_architecture() -> torch.nn.Module:
    """The FID Inception-v3 layout (random weights; its state-dict keys are pytorch-fid's)."""
    net = tvi.Inception3(num_classes=1008, aux_logits=False, init_weights=False)
    net.Mixed_5b = _FIDInceptionA(192, pool_features=32)
    net.Mixed_5c = _FIDInceptionA(256, pool_features=64)
    net.Mixed_5d = _FIDInceptionA(288, pool_features=64)
    net.Mixed_6b = _FIDInceptionC(768, channels_7x7=128)
    net.Mixed_6c = _FIDInceptionC(768, channels_7x7=160)
    net.Mixed_6d = _FIDInceptionC(768, channels_7x7=160)
    net.Mixed_6e = _FIDInceptionC(768, channels_7x7=192)
    net.Mixed_7b = _FIDInceptionE(1280, max_pool=False)
    net.Mixed_7c = _FIDInceptionE(2048, max_pool=True)
    return net


@torch.inference_mode()
def pool3(net: torch.nn.Module, images: torch.Tensor) -> torch.Tensor:
    """images float [B,3,H,W] in [0,1] -> pool3 features [B,2048] (bilinear resize to 299, scaled to [-1,1])."""
    x = F.interpolate(images.float(), size=(299, 299), mode="bilinear", align_corners=False)
    return net(2.0 * x - 1.0)

"""EfficientNet-Lite0 in plain torch: the same modules, names, order and arithmetic as timm's `efficientnet_lite0`.

Why not timm: `import timm` imports torchvision and torch._dynamo (~3.4 s on the 2-core machine, issue 13), for
a network of 4 module types. This file rebuilds timm's module tree exactly — state-dict keys (``conv_stem``,
``bn1``, ``blocks.S.B.{conv_pw,bn1,conv_dw,bn2,conv_pwl,bn3}``, ``conv_head``, ``bn2``, ``classifier``), their
order (so the package's weights still load by position) and the forward pass (ReLU6; symmetric padding k//2; a
residual where stride 1 and channels match) — so the trained checkpoints in animallift/weights/ load unchanged.
tests/model/test_lite0.py checks the keys, shapes and outputs against timm when timm is installed.

Public: ``EfficientNetLite0(num_classes=1000, drop_rate=0.2)`` with ``forward_features`` ([B,3,H,W] ImageNet-
normalised → [B,1280,H/32,W/32]), ``forward_head(x, pre_logits=False)`` and ``forward`` (logits [B,1000]).
"""
from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

# (block type, repeats, kernel, first stride, expansion, out channels): timm's arch_def for efficientnet_lite
# ('ds_r1_k3_s1_e1_c16', 'ir_r2_k3_s2_e6_c24', ...), channel and depth multipliers 1.0, stem/head fixed.
ARCH = (("ds", 1, 3, 1, 1, 16), ("ir", 2, 3, 2, 6, 24), ("ir", 2, 5, 2, 6, 40), ("ir", 3, 3, 2, 6, 80),
        ("ir", 3, 5, 1, 6, 112), ("ir", 4, 5, 2, 6, 192), ("ir", 1, 3, 1, 6, 320))
STEM, HEAD = 32, 1280


class BatchNormAct2d(nn.BatchNorm2d):
    """BatchNorm2d followed by ReLU6 (or nothing): timm's BatchNormAct2d with the same parameter names."""

    def __init__(self, channels: int, act: bool):
        super().__init__(channels)
        self.drop = nn.Identity()
        self.act = nn.ReLU6(inplace=True) if act else nn.Identity()

    def forward(self, x):
        return self.act(self.drop(super().forward(x)))


def _conv(cin: int, cout: int, k: int, stride: int = 1, groups: int = 1) -> nn.Conv2d:
    return nn.Conv2d(cin, cout, k, stride, padding=((stride - 1) + (k - 1)) // 2, groups=groups, bias=False)


class DepthwiseSeparableConv(nn.Module):
    """dw k×k conv + BN + ReLU6, 1×1 conv + BN (no activation); residual when stride 1 and cin == cout."""

    def __init__(self, cin: int, cout: int, k: int, stride: int):
        super().__init__()
        self.has_skip = stride == 1 and cin == cout
        self.conv_dw = _conv(cin, cin, k, stride, groups=cin)
        self.bn1 = BatchNormAct2d(cin, act=True)
        self.aa = nn.Identity()
        self.se = nn.Identity()
        self.conv_pw = _conv(cin, cout, 1)
        self.bn2 = BatchNormAct2d(cout, act=False)
        self.drop_path = nn.Identity()

    def forward(self, x):
        y = self.bn2(self.conv_pw(self.se(self.aa(self.bn1(self.conv_dw(x))))))
        return self.drop_path(y) + x if self.has_skip else y


class InvertedResidual(nn.Module):
    """1×1 expand + BN + ReLU6, dw k×k + BN + ReLU6, 1×1 project + BN; residual when stride 1 and cin == cout."""

    def __init__(self, cin: int, cout: int, k: int, stride: int, expand: int):
        super().__init__()
        mid = cin * expand
        self.has_skip = stride == 1 and cin == cout
        self.conv_pw = _conv(cin, mid, 1)
        self.bn1 = BatchNormAct2d(mid, act=True)
        self.conv_dw = _conv(mid, mid, k, stride, groups=mid)
        self.bn2 = BatchNormAct2d(mid, act=True)
        self.aa = nn.Identity()
        self.se = nn.Identity()
        self.conv_pwl = _conv(mid, cout, 1)
        self.bn3 = BatchNormAct2d(cout, act=False)
        self.drop_path = nn.Identity()

    def forward(self, x):
        y = self.bn2(self.conv_dw(self.bn1(self.conv_pw(x))))
        y = self.bn3(self.conv_pwl(self.se(self.aa(y))))
        return self.drop_path(y) + x if self.has_skip else y


class _GlobalPool(nn.Module):
    """Global average pool + flatten ([B,C,h,w] → [B,C]); named like timm's SelectAdaptivePool2d (no params)."""

    def forward(self, x):
        return F.adaptive_avg_pool2d(x, 1).flatten(1)


class EfficientNetLite0(nn.Module):
    """The EfficientNet-Lite0 classifier; module tree identical to timm's ``efficientnet_lite0``."""

    def __init__(self, num_classes: int = 1000, drop_rate: float = 0.2):
        super().__init__()
        self.drop_rate = drop_rate
        self.conv_stem = _conv(3, STEM, 3, 2)
        self.bn1 = BatchNormAct2d(STEM, act=True)
        stages, cin = [], STEM
        for kind, reps, k, stride, expand, cout in ARCH:
            blocks = []
            for r in range(reps):
                s = stride if r == 0 else 1
                blocks.append(DepthwiseSeparableConv(cin, cout, k, s) if kind == "ds"
                              else InvertedResidual(cin, cout, k, s, expand))
                cin = cout
            stages.append(nn.Sequential(*blocks))
        self.blocks = nn.Sequential(*stages)
        self.conv_head = _conv(cin, HEAD, 1)
        self.bn2 = BatchNormAct2d(HEAD, act=True)
        self.num_features = HEAD
        self.global_pool = _GlobalPool()
        self.classifier = nn.Linear(HEAD, num_classes)
        self._init_weights()

    def _init_weights(self) -> None:
        # timm's _init_weight_goog: fan-out normal convs, unit BN, uniform(±1/sqrt(fan_out)) classifier.
        for m in self.modules():
            if isinstance(m, nn.Conv2d):
                fan_out = m.kernel_size[0] * m.kernel_size[1] * m.out_channels // m.groups
                nn.init.normal_(m.weight, 0.0, (2.0 / fan_out) ** 0.5)
            elif isinstance(m, nn.BatchNorm2d):
                nn.init.ones_(m.weight)
                nn.init.zeros_(m.bias)
            elif isinstance(m, nn.Linear):
                r = 1.0 / m.weight.size(0) ** 0.5
                nn.init.uniform_(m.weight, -r, r)
                nn.init.zeros_(m.bias)

    def forward_features(self, x: torch.Tensor) -> torch.Tensor:
        x = self.bn1(self.conv_stem(x))
        x = self.blocks(x)
        return self.bn2(self.conv_head(x))

    def forward_head(self, x: torch.Tensor, pre_logits: bool = False) -> torch.Tensor:
        x = self.global_pool(x)
        if self.drop_rate > 0.0:
            x = F.dropout(x, p=self.drop_rate, training=self.training)
        return x if pre_logits else self.classifier(x)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.forward_head(self.forward_features(x))

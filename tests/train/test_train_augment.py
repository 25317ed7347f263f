"""Augmentations: same seed -> same bytes, seeds differ, each operation changes the image, off = identity."""
from __future__ import annotations

import numpy as np
import pytest
import torch

from animallift.train.augment import AugmentConfig, Augmenter, blur, jpeg, occlude, random_crop

OFF = dict(p_crop=0.0, p_color=0.0, p_occluder=0.0, p_blur=0.0, p_noise=0.0, p_jpeg=0.0)


@pytest.fixture
def photo():
    g = torch.Generator().manual_seed(0)
    yy, xx = torch.meshgrid(torch.linspace(0, 1, 48), torch.linspace(0, 1, 48), indexing="ij")
    img = torch.stack([xx, yy, 0.5 * (xx + yy)]) * 0.8 + 0.1 * torch.rand(3, 48, 48, generator=g)
    mask = torch.zeros(1, 48, 48)
    mask[:, 12:36, 8:40] = 1.0
    return img, mask


def test_same_seed_same_bytes_and_global_rng_untouched(photo):
    img, mask = photo
    aug = Augmenter(AugmentConfig(**{k: 1.0 for k in OFF}))
    torch.manual_seed(1)
    np.random.seed(1)
    before = (torch.rand(1), np.random.rand())
    torch.manual_seed(1)
    np.random.seed(1)
    a, ma = aug(img, mask, 123)
    after = (torch.rand(1), np.random.rand())
    b, mb = aug(img, mask, 123)
    assert torch.equal(a, b) and torch.equal(ma, mb)
    assert before == after                                  # augmentation draws from its own seeded RNG
    c, _ = aug(img, mask, 124)
    assert not torch.equal(a, c)
    assert a.shape == img.shape and a.dtype == torch.float32 and 0 <= float(a.min()) and float(a.max()) <= 1


def test_disabled_is_identity(photo):
    img, mask = photo
    out, m = Augmenter(AugmentConfig(enabled=False))(img, mask, 5)
    assert out is img and m is mask
    out, _ = Augmenter(AugmentConfig(**OFF))(img, mask, 5)
    assert torch.equal(out, img)


@pytest.mark.parametrize("which", list(OFF))
def test_each_operation_changes_the_image(photo, which):
    img, mask = photo
    cfg = AugmentConfig(**{**OFF, which: 1.0})
    outs = [Augmenter(cfg)(img, mask, s)[0] for s in range(3)]
    assert all((o - img).abs().mean() > 1e-3 for o in outs), which


def test_operations_do_what_they_say(photo):
    img, mask = photo
    rng = np.random.default_rng(0)
    cropped, cmask = random_crop(img, mask, rng, 0.5)
    assert cropped.shape == img.shape and cmask.shape == mask.shape
    blurred = blur(img, np.random.default_rng(1), AugmentConfig(blur_sigma=(2.0, 2.0)), 48)
    grad = lambda x: (x[:, :, 1:] - x[:, :, :-1]).abs().mean()
    assert grad(blurred) < grad(img)
    q10, q95 = jpeg(img, 10), jpeg(img, 95)
    assert (q10 - img).abs().mean() > (q95 - img).abs().mean()
    occ = occlude(img, mask, np.random.default_rng(2), 1, (0.3, 0.3))
    changed = (occ != img).any(0)
    assert changed.any() and (changed & (mask[0] > 0)).any()   # the occluder lands on the animal

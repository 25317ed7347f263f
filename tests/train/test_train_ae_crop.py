import torch

from animallift.train.loop import ae_crop


def test_ae_crop_is_seeded_aligned_and_shared_with_the_mask():
    batch = {"texture": torch.rand(2, 3, 64, 64), "uv_mask": torch.rand(1, 1, 64, 64) > 0.5, "image": torch.rand(2, 3, 8, 8)}
    a, b = ae_crop(batch, 32, seed=1, index=5), ae_crop(batch, 32, seed=1, index=5)
    assert a["texture"].shape == (2, 3, 32, 32) and a["uv_mask"].shape == (1, 1, 32, 32)
    assert torch.equal(a["texture"], b["texture"]) and a["image"] is batch["image"]
    # the window is 16-px aligned and the mask is cut from the same place
    hits = [(y, x) for y in range(0, 33, 16) for x in range(0, 33, 16)
            if torch.equal(batch["texture"][..., y:y + 32, x:x + 32], a["texture"])]
    assert len(hits) == 1
    y, x = hits[0]
    assert torch.equal(batch["uv_mask"][..., y:y + 32, x:x + 32], a["uv_mask"])
    assert ae_crop(batch, 64, seed=1, index=5) is batch  # no crop at full size

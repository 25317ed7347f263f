"""AnimalDataset over the contracts §2 layout: splits, dtypes/shapes, dequantisation, resampling, errors."""
from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
import torch

from _train_data import tiny_template, write_tiny_dataset
from animallift.errors import InputError, TopologyMismatchError
from animallift.train.augment import AugmentConfig, Augmenter
from animallift.train.dataset import AnimalDataset
from animallift.train.spec import TargetSpec


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    tpl = tiny_template()
    root = write_tiny_dataset(tmp_path_factory.mktemp("ds"), tpl, n=12)
    return root, tpl


def test_splits_and_batch_dict(data):
    root, tpl = data
    train = AnimalDataset(root, "train", template=tpl)
    val = AnimalDataset(root, "val", template=tpl)
    everything = AnimalDataset(root, None, template=tpl)
    assert (len(train), len(val), len(everything)) == (8, 2, 12)
    assert not set(train.ids) & set(val.ids)
    s = train[0]
    assert s["image"].shape == (3, 32, 32) and s["image"].dtype == torch.float32
    assert 0.0 <= float(s["image"].min()) and float(s["image"].max()) <= 1.0
    assert s["image_mask"].shape == (1, 32, 32)
    assert s["vertices"].shape == (len(tpl.vertices), 3) and s["joints"].shape == (35, 3)
    assert s["texture"].shape == (3, 32, 32)
    assert s["fur_offsets"].shape == (8, 8, 3, 3) and s["fur_offsets"].dtype == torch.float32
    assert s["fur_density"].shape == (8, 8) and s["fur_mask"].dtype == torch.bool
    batch = torch.utils.data.default_collate([train[0], train[1]])
    assert batch["fur_offsets"].shape == (2, 8, 8, 3, 3)


def test_offsets_are_dequantised_metres(data):
    root, tpl = data
    ds = AnimalDataset(root, None, template=tpl)
    sample = ds[0]
    meta = json.loads((root / "samples" / ds.ids[0] / "meta.json").read_text())
    length = 0.01 * (1.0 + meta["latent"][1])               # the fixture's strands: straight up, this long
    tip = sample["fur_offsets"][sample["fur_mask"]][:, -1]
    assert torch.allclose(tip[:, 2], torch.full_like(tip[:, 2], length), atol=length / 100)
    assert float(sample["fur_offsets"][~sample["fur_mask"]].abs().max()) == 0.0


def test_resampling_to_model_resolutions(data):
    root, tpl = data
    native = AnimalDataset(root, None, template=tpl)[0]
    spec = TargetSpec(image_res=16, texture_res=64, fur_res=4, strand_points=7)
    s = AnimalDataset(root, None, spec=spec, template=tpl)[0]
    assert s["image"].shape == (3, 16, 16) and s["texture"].shape == (3, 64, 64)
    assert s["fur_offsets"].shape == (4, 4, 6, 3) and s["fur_mask"].shape == (4, 4)
    # straight strands keep their tip and stay straight; density keeps strands per area (4 source cells each)
    m = s["fur_mask"]
    tip_native = native["fur_offsets"][native["fur_mask"]][0, -1]
    assert torch.allclose(s["fur_offsets"][m][:, -1], tip_native.expand(int(m.sum()), 3), atol=1e-6)
    d_native = float(native["fur_density"][native["fur_mask"]][0])
    assert torch.allclose(s["fur_density"][m], torch.tensor((1 + d_native) * 4 - 1))


def test_template_mismatch_is_a_clear_error(data):
    root, tpl = data
    other = tiny_template(seed=1)
    other.digest = "another-digest"
    with pytest.raises(TopologyMismatchError, match="regenerate the data"):
        AnimalDataset(root, "train", template=other)


def test_not_a_dataset_and_bad_split(tmp_path, data):
    with pytest.raises(InputError, match="no dataset.json"):
        AnimalDataset(tmp_path, "train", template=data[1])
    with pytest.raises(InputError, match="unknown split 'tran'"):
        AnimalDataset(data[0], "tran", template=data[1])


def test_partial_samples_and_missing_manifest(tmp_path, data):
    root, tpl = data
    copy = tmp_path / "copy"
    shutil.copytree(root, copy)
    (copy / "manifest.jsonl").unlink()
    shutil.copytree(copy / "samples" / "000000", copy / "samples" / ".tmp-000099")  # a datagen temp folder
    ds = AnimalDataset(copy, None, template=tpl)
    assert ds.ids == [f"{i:06d}" for i in range(12)]


def test_pickled_npz_is_refused(tmp_path, data):
    root, tpl = data
    copy = tmp_path / "copy"
    shutil.copytree(root, copy)
    np.savez(copy / "samples" / "000000" / "geometry.npz", vertices=np.array([object()]), joints=np.zeros(3))
    with pytest.raises(InputError, match="without pickle"):
        AnimalDataset(copy, None, template=tpl)[0]


def test_augmented_load_is_seeded(data):
    root, tpl = data
    ds = AnimalDataset(root, "train", template=tpl, augmenter=Augmenter(AugmentConfig(p_color=1.0, p_noise=1.0)))
    a, b, c = ds.load(0, 5), ds.load(0, 5), ds.load(0, 6)
    assert torch.equal(a["image"], b["image"]) and not torch.equal(a["image"], c["image"])
    assert torch.equal(a["texture"], ds[0]["texture"])         # targets never augmented
    assert not torch.equal(a["image"], ds[0]["image"])

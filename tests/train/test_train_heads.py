"""Phase 3, head training on cached frozen-encoder tokens (train/heads.py, train/feature_cache.py), at the tiny
config on a generated dataset."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

from _train_data import write_tiny_dataset
from animallift.cli import main
from animallift.errors import InputError
from animallift.train import feature_cache
from animallift.train.heads import HeadTrainOptions, train_heads
from animallift.train.loop import TrainOptions, train

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _tiny_cfg(**fur) -> dict:
    cfg = yaml.safe_load((CONFIGS / "tiny.yaml").read_text())
    cfg["fur"].update(fur)
    return cfg


@pytest.fixture(scope="module")
def data(tmp_path_factory, template):
    cfg = _tiny_cfg()
    return write_tiny_dataset(tmp_path_factory.mktemp("data"), template, n=18, image_res=cfg["image_size"],
                              texture_res=cfg["autoencoder"]["resolution"], fur_res=cfg["fur"]["grid"],
                              points=cfg["fur"]["strand_points"])


@pytest.fixture(scope="module")
def init_ckpt(tmp_path_factory, data, template) -> Path:
    """A 4-step `pipeline train` run of the tiny config (phase 2 output that phase 3 starts from)."""
    tmp = tmp_path_factory.mktemp("init")
    cfg = tmp / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(_tiny_cfg()))
    train(TrainOptions(cfg, data, tmp / "run", steps=4, progress=False), template)
    return tmp / "run" / "final"


def _weights(folder: Path) -> dict[str, torch.Tensor]:
    from safetensors.torch import load_file

    return load_file(str(folder / "model.safetensors"))


def _opts(init, data, out, **kw) -> HeadTrainOptions:
    base = dict(steps=30, batch_size=4, views=2, val_every=10, log_every=5, lr=1e-3, warmup_steps=2,
                progress=False)
    base.update(kw)
    return HeadTrainOptions(init=init, data=data, out=out, **base)


def test_heads_train_and_everything_else_stays_frozen(tmp_path, data, init_ckpt, template):
    s = train_heads(_opts(init_ckpt, data, tmp_path / "h"), template)
    final = Path(s["final"])
    assert (final / "model.safetensors").is_file() and (tmp_path / "h" / "loss_curve.png").is_file()
    rows = [json.loads(x) for x in (tmp_path / "h" / "losses.jsonl").read_text().splitlines()]
    val = [r for r in rows if r["split"] == "val"]
    assert [r["step"] for r in val] == [0, 10, 20, 30]
    # model selection on val, per head: each head is published at the step of its lowest val loss
    steps = s["selected_steps"]
    for head, key in (("geometry", "mesh"), ("fur", "fur")):
        chosen = next(r for r in val if r["step"] == steps[head])
        assert chosen[key] == min(r[key] for r in val)
    assert s["best_val"]["mesh"] == pytest.approx(min(r["mesh"] for r in val), rel=1e-5)
    assert s["best_val"]["total"] < val[0]["total"]  # the assembled model beats the start
    assert s["train_views"] == 2 * s["train_samples"]
    a, b = _weights(init_ckpt), _weights(final)
    frozen = [k for k in a if not k.startswith(("geometry.", "fur."))]
    assert frozen and all(torch.equal(a[k], b[k]) for k in frozen)
    if steps["geometry"] > 0:
        assert any(not torch.equal(a[k], b[k]) for k in a if k.startswith("geometry."))
    from animallift.model import load_checkpoint

    load_checkpoint(final, template)  # the result is a complete checkpoint


def test_token_cache_is_reused_only_under_the_same_key(tmp_path, data, init_ckpt, template, monkeypatch):
    out = tmp_path / "h"
    train_heads(_opts(init_ckpt, data, out, steps=2), template)
    cache = out / "feature_cache" / "train.safetensors"
    assert cache.is_file()
    (out / "final").rename(tmp_path / "first_final")

    def no_encoding(*a, **k):
        raise AssertionError("the cached tokens should have been reused")

    monkeypatch.setattr("animallift.train.heads.encode_split", no_encoding)
    train_heads(_opts(init_ckpt, data, out, steps=2), template)  # same key: reused
    (out / "final").rename(tmp_path / "second_final")
    with pytest.raises(AssertionError, match="reused"):
        train_heads(_opts(init_ckpt, data, out, steps=2, views=3), template)  # another view count: rebuilt


def test_geometry_only_run_from_a_head_run_reuses_its_cache(tmp_path, data, init_ckpt, template, monkeypatch):
    first = train_heads(_opts(init_ckpt, data, tmp_path / "a", steps=2), template)
    (tmp_path / "b" / "feature_cache").mkdir(parents=True)
    # b is an earlier train-heads folder: its marker (only our marker claims a folder) and its token cache
    (tmp_path / "b" / ".animallift-folder").write_bytes((tmp_path / "a" / ".animallift-folder").read_bytes())
    for name in ("train", "val"):
        (tmp_path / "b" / "feature_cache" / f"{name}.safetensors").write_bytes(
            (tmp_path / "a" / "feature_cache" / f"{name}.safetensors").read_bytes())

    def no_encoding(*a, **k):
        raise AssertionError("the same encoder: the cached tokens should have been reused")

    monkeypatch.setattr("animallift.train.heads.encode_split", no_encoding)
    s = train_heads(_opts(Path(first["final"]), data, tmp_path / "b", steps=6, val_every=3, heads=("geometry",),
                          select={"geometry": "vert"}), template)
    assert set(s["selected_steps"]) == {"geometry"} and "fur" not in s["best_val"]
    a, b = _weights(Path(first["final"])), _weights(Path(s["final"]))
    assert all(torch.equal(a[k], b[k]) for k in a if k.startswith("fur."))  # the untrained head is kept
    monkeypatch.undo()
    with pytest.raises(InputError, match="selection loss"):
        train_heads(_opts(Path(first["final"]), data, tmp_path / "c", steps=2, select={"geometry": "nope"}), template)


def test_token_cache_notices_a_regenerated_image(tmp_path, data, template):
    from animallift.train.dataset import AnimalDataset

    import shutil

    copy = tmp_path / "data"
    shutil.copytree(data, copy)
    ds = AnimalDataset(copy, "train", template=template)
    before = feature_cache.images_digest(ds)
    img = copy / "samples" / ds.ids[0] / "image.png"
    img.write_bytes(img.read_bytes() + b"\0")  # any byte change, as a regenerated render makes
    assert feature_cache.images_digest(ds) != before


def test_same_seed_same_tokens_and_views_differ(data, init_ckpt, template):
    from animallift.model import load_checkpoint
    from animallift.train.augment import Augmenter, config_from_model
    from animallift.train.dataset import AnimalDataset
    from animallift.train.spec import TargetSpec

    model = load_checkpoint(init_ckpt, template)
    spec = TargetSpec.from_model_config(model.cfg)
    ds = AnimalDataset(data, "train", spec=spec, template=template,
                       augmenter=Augmenter(config_from_model(model.cfg.train.augment)))
    t1, s1 = feature_cache.encode_split(model, ds, 2, seed=5)
    t2, s2 = feature_cache.encode_split(model, ds, 2, seed=5)
    assert torch.equal(t1, t2) and torch.equal(s1, s2)
    assert t1.dtype == torch.float16 and s1.tolist() == [i for i in range(len(ds)) for _ in range(2)]
    assert not torch.equal(t1[0], t1[1])  # two augmented views of one sample


def test_fur_mean_prior_outputs_the_mean_groom_until_trained():
    from animallift.model.fur_head import FurHead

    torch.manual_seed(0)
    head = FurHead(32, grid=16, strand_points=4, channels=[16, 8], blocks=1, heads=2, density_scale=4.0,
                   mean_prior=True)
    mean_off = torch.randn(16, 16, 3, 3) * 0.01
    mean_den = torch.rand(16, 16) * 10.0 + 0.5
    head.set_mean_prior(mean_off, mean_den)
    off, den = head(torch.randn(2, 4, 32))
    assert torch.allclose(off, mean_off.expand_as(off), atol=1e-7)
    assert torch.allclose(den, mean_den.expand_as(den), rtol=1e-4)
    with pytest.raises(ValueError, match="mean_prior"):
        FurHead(32, 16, 4, [16, 8], 1, 2).set_mean_prior(mean_off, mean_den)


def test_config_change_rebuilds_heads_and_sets_the_mean_prior(tmp_path, data, init_ckpt, template):
    cfg = _tiny_cfg(mean_prior=True)
    cfg["geometry"]["hidden"] = 48  # the shape bottleneck changes: those layers start fresh
    path = tmp_path / "new.yaml"
    path.write_text(yaml.safe_dump(cfg))
    s = train_heads(_opts(init_ckpt, data, tmp_path / "h", config=path, steps=4), template)
    assert "fur.mean_offsets" in s["fresh_tensors"] and "geometry.mlp.6.weight" in s["fresh_tensors"]
    assert not any(k.startswith("encoder.") for k in s["fresh_tensors"])
    w = _weights(Path(s["final"]))
    # the tiny dataset's grooms are straight strands along +z, so their mean is too
    mean = w["fur.mean_offsets"].float()
    assert mean.shape == (16, 16, 3, 3) and float(mean[..., 2].max()) > 0.005 and float(mean[..., :2].abs().max()) < 1e-6

    bad = _tiny_cfg()
    bad["encoder"]["dim"] = 48
    bad_path = tmp_path / "bad.yaml"
    bad_path.write_text(yaml.safe_dump(bad))
    with pytest.raises(InputError, match="encoder"):
        train_heads(_opts(init_ckpt, data, tmp_path / "bad", config=bad_path, steps=2), template)


def test_species_prior_mixes_species_means_and_learns_the_classifier(tmp_path, data, init_ckpt, template):
    import json as _json

    from animallift.model import load_checkpoint

    names = sorted({_json.loads(x)["species"] for x in (data / "manifest.jsonl").read_text().splitlines()})
    cfg = _tiny_cfg()
    cfg["geometry"]["species"] = names
    cfg["loss"] = {**cfg.get("loss", {}), "species_weight": 1.0, "lambda_shape": 0.3}
    path = tmp_path / "species.yaml"
    path.write_text(yaml.safe_dump(cfg))
    s = train_heads(_opts(init_ckpt, data, tmp_path / "h", config=path, steps=20), template)
    assert "geometry.species" in s["priors"] and 0.0 <= s["best_val"]["species_acc"] <= 1.0
    model = load_checkpoint(Path(s["final"]), template)
    prior = model.geometry.species_offsets
    assert prior.shape[0] == len(names) and bool(prior.any())
    with torch.no_grad():
        enc = model.encode(torch.rand(2, 3, 64, 64))
        probs = model.predict_species(enc)
    assert sorted(probs) == names and torch.allclose(sum(probs.values()), torch.ones(2), atol=1e-5)


def test_stage_two_sets_the_mean_prior_from_the_training_split(tmp_path, data, template):
    cfg = tmp_path / "prior.yaml"
    cfg.write_text(yaml.safe_dump(_tiny_cfg(mean_prior=True)))
    train(TrainOptions(cfg, data, tmp_path / "run", steps=2, progress=False), template)
    mean = _weights(tmp_path / "run" / "final")["fur.mean_offsets"].float()
    assert float(mean[..., 2].max()) > 0.005


def test_cli_train_heads_and_refusals(tmp_path, data, init_ckpt, capsys):
    out = tmp_path / "cli"
    assert main(["train-heads", "--init", str(init_ckpt), "--data", str(data), "--out", str(out), "--steps", "3",
                 "--batch-size", "4", "--views", "1", "--val-every", "3", "--no-progress"]) == 0
    assert "selected step" in capsys.readouterr().out
    assert main(["train-heads", "--init", str(init_ckpt), "--data", str(data), "--out", str(out), "--steps", "3",
                 "--no-progress"]) != 0  # finished run: pick a new --out
    assert "new --out" in capsys.readouterr().err
    assert main(["train-heads", "--init", str(tmp_path), "--data", str(data), "--out", str(tmp_path / "x"),
                 "--no-progress"]) != 0
    assert "model.safetensors" in capsys.readouterr().err
    assert np.isfinite(json.loads((out / "summary.json").read_text())["train_seconds"])

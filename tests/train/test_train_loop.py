"""The training loop at the tiny config on a generated dataset: smoke run with every artefact, exact resume,
the CLI, and (slow) a longer run that lowers every data loss."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch
import yaml

from _train_data import write_tiny_dataset
from animallift.cli import main
from animallift.errors import InputError
from animallift.train.loop import TrainOptions, train

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


@pytest.fixture(scope="module")
def data(tmp_path_factory, template):
    cfg = yaml.safe_load((CONFIGS / "tiny.yaml").read_text())
    return write_tiny_dataset(tmp_path_factory.mktemp("data"), template, n=18, image_res=cfg["image_size"],
                              texture_res=cfg["autoencoder"]["resolution"], fur_res=cfg["fur"]["grid"],
                              points=cfg["fur"]["strand_points"])


def tiny_config(tmp_path: Path, **train) -> Path:
    cfg = yaml.safe_load((CONFIGS / "tiny.yaml").read_text())
    cfg["train"].update(train)
    path = tmp_path / "tiny_train.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def weights(folder: Path) -> dict[str, torch.Tensor]:
    from safetensors.torch import load_file

    return load_file(str(folder / "model.safetensors"))


def test_smoke_run_writes_every_artefact(tmp_path, data, template):
    cfg = tiny_config(tmp_path, log_every=2, val_every=4, ckpt_every=4, grad_accum=2)
    out = tmp_path / "run"
    summary = train(TrainOptions(cfg, data, out, steps=8, progress=False), template)
    assert summary["plan"] == {"ae_steps": 4, "joint_steps": 4, "warmup_steps": 1}
    for name in ("losses.jsonl", "losses.csv", "loss_curve.png", "summary.json", "latest.json",
                 "final/model.safetensors", "final/config.json", "val/step_0000004.png", "val/step_0000008.png"):
        assert (out / name).is_file(), name
    rows = [json.loads(line) for line in (out / "losses.jsonl").read_text().splitlines()]
    train_rows = [r for r in rows if r["split"] == "train"]
    assert [r["step"] for r in train_rows] == [2, 4, 6, 8]
    assert {r["phase"] for r in train_rows[:2]} == {"ae"} and {r["phase"] for r in train_rows[2:]} == {"joint"}
    assert all(torch.isfinite(torch.tensor(r["total"])) for r in rows)
    assert {"vert", "fur", "tex"} <= set(train_rows[-1]) and "ae_recon" in train_rows[0]
    assert json.loads((out / "final/config.json").read_text())["template_digest"] == template.digest
    header = (out / "losses.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["step", "phase", "split", "lr"] and "ae_recon" in header and "vert" in header
    # the AE is frozen in phase 2: its weights at step 8 equal those at the end of phase 1 (step 4 checkpoint)
    w_final = weights(out / "final")
    state4 = json.loads((out / "checkpoints/step_0000004/train_state.json").read_text())
    assert state4["phase"] == "ae"
    w4 = weights(out / "checkpoints/step_0000004")
    ae_keys = [k for k in w4 if k.startswith("ae.")]
    assert ae_keys and all(torch.equal(w4[k], w_final[k]) for k in ae_keys)
    assert not all(torch.equal(w4[k], w_final[k]) for k in w4 if k.startswith("geometry."))
    with pytest.raises(InputError, match="already holds a run"):
        train(TrainOptions(cfg, data, out, steps=8, progress=False), template)


def test_exact_resume(tmp_path, data, template):
    cfg = tiny_config(tmp_path, log_every=1, val_every=100, ckpt_every=100)
    full, part = tmp_path / "full", tmp_path / "part"
    train(TrainOptions(cfg, data, full, steps=6, progress=False), template)
    train(TrainOptions(cfg, data, part, steps=6, progress=False, stop_after=4), template)   # AE 3, joint 1
    assert not (part / "final").exists()
    train(TrainOptions(cfg, data, part, steps=6, progress=False, resume=True), template)
    a, b = weights(full / "final"), weights(part / "final")
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    strip = lambda p: [{k: v for k, v in json.loads(x).items() if k != "time_s"}
                       for x in (p / "losses.jsonl").read_text().splitlines()]
    assert strip(full) == strip(part)
    with pytest.raises(InputError, match="changes the phase split"):
        train(TrainOptions(cfg, data, part, steps=20, progress=False, resume=True), template)


def test_cli_errors_are_one_line(tmp_path, data, capsys):
    cfg = tiny_config(tmp_path)
    assert main(["train", "--config", str(cfg), "--data", str(tmp_path / "nothing"), "--out",
                 str(tmp_path / "r"), "--steps", "2", "--no-progress"]) == 2
    assert "error:" in capsys.readouterr().err
    assert main(["train", "--config", str(cfg), "--data", str(data), "--out", str(tmp_path / "r2"),
                 "--resume", "--no-progress"]) == 2
    assert "no checkpoint to resume" in capsys.readouterr().err


@pytest.mark.slow
def test_training_lowers_every_data_loss(tmp_path, data, template):
    """~2 minutes: 120 AE steps + 120 joint steps at the tiny config. Regularisers that start at zero by
    construction (ae_latent = |z|², reg = |ΔV| of the zero-initialised head) must grow and are not asserted."""
    cfg = tiny_config(tmp_path, log_every=20, val_every=1000, ckpt_every=1000, lr=2e-3, warmup_steps=10)
    summary = train(TrainOptions(cfg, data, tmp_path / "run", steps=240, progress=False), template)
    first, last = summary["first"], summary["last"]
    for key in ("ae/ae_recon", "ae/total", "joint/vert", "joint/mesh", "joint/fur_offsets", "joint/fur_density",
                "joint/fur", "joint/tex", "joint/total"):
        assert last[key] < first[key], (key, first[key], last[key])

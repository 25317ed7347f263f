"""pipeline train-texture: AE, cached context + coat descriptor, descriptor-conditioned flow; resumable."""
import json
from pathlib import Path

import pytest
import torch
import yaml

from tests.train._train_data import write_tiny_dataset

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def setup(tmp_path_factory, template):
    from animallift.model import build_model, load_config, save_checkpoint

    base = tmp_path_factory.mktemp("texflow")
    data = write_tiny_dataset(base / "data", template, n=8, image_res=64, texture_res=32, fur_res=8, points=4)
    torch.manual_seed(0)
    init = save_checkpoint(base / "init", build_model(load_config(ROOT / "configs" / "tiny.yaml"), template))
    cfg = yaml.safe_load((ROOT / "configs" / "tiny.yaml").read_text())
    cfg["flow"]["descriptor"] = True
    (base / "tiny_desc.yaml").write_text(yaml.safe_dump(cfg))
    return {"data": data, "init": init, "config": base / "tiny_desc.yaml"}


def _args(setup, run, *extra):
    return ["train-texture", "--init", str(setup["init"]), "--config", str(setup["config"]), "--data",
            str(setup["data"]), "--out", str(run), "--ae-steps", "3", "--flow-steps", "4", "--val-every", "2",
            "--val-textures", "2", "--batch-size", "2", "--no-progress", *extra]


def test_train_texture_end_to_end_resumes_and_the_flow_reads_the_descriptor(setup, tmp_path, template, capsys):
    from animallift.cli import main
    from animallift.model import load_checkpoint

    run = tmp_path / "run"
    assert main(_args(setup, run)) == 0
    assert "best val UV L1" in capsys.readouterr().out
    summary = json.loads((run / "summary.json").read_text())
    assert summary["ae"]["steps"] == 3 and summary["ae"]["val_psnr"] > 0
    assert [c["step"] for c in summary["flow"]["curve"]] == [0, 2, 4]
    final = load_checkpoint(run / "final", template)
    assert final.cfg.flow.descriptor and any(k.startswith("ae.encoder") for k in final.state_dict())
    init = load_checkpoint(setup["init"], template)
    for name, t in init.state_dict().items():  # everything outside the AE and the flow is the init's
        if not name.startswith(("ae.", "flow.")):
            assert torch.equal(t, final.state_dict()[name]), name
    for name in ("context.train", "context.val", "latent.train", "latent.val"):
        assert (run / "cache" / f"{name}.safetensors").is_file()
    assert (run / "flow" / "val_sheet.png").is_file() and (run / "flow" / "loss_curve.png").is_file()

    # the descriptor moves the sample: the UNet cannot ignore it
    final.eval()
    with torch.no_grad():
        enc = final.encode(torch.rand(1, 3, 64, 64, generator=torch.Generator().manual_seed(1)))
        d1 = torch.zeros(1, 35)
        d1[0, 20:23] = torch.tensor([80.0, 0.0, 10.0])
        d2 = d1.clone()
        d2[0, 20:23] = torch.tensor([20.0, 30.0, 40.0])
        z1 = final.sample_texture_latent(enc, steps=2, seed=0, descriptor=d1)
        z2 = final.sample_texture_latent(enc, steps=2, seed=0, descriptor=d2)
    assert (z1 - z2).abs().mean() > 0
    with pytest.raises(Exception, match="coat descriptor"):
        final.sample_texture_latent(enc, steps=2, seed=0)

    # a rerun finds every phase done: nothing trains again, the caches are reused
    mtimes = {p: p.stat().st_mtime_ns for p in (run / "cache").iterdir()}
    rows = (run / "flow" / "losses.jsonl").read_text()
    assert main(_args(setup, run)) == 0
    assert (run / "flow" / "losses.jsonl").read_text() == rows
    assert {p: p.stat().st_mtime_ns for p in (run / "cache").iterdir()} == mtimes


def test_a_config_that_changes_the_encoder_is_one_clear_error(setup, tmp_path, capsys):
    from animallift.cli import main

    cfg = yaml.safe_load(Path(setup["config"]).read_text())
    cfg["encoder"]["dim"] = 48
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    args = _args(setup, tmp_path / "run")
    args[args.index("--config") + 1] = str(bad)
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "changes encoder" in err[0]
    assert not (tmp_path / "run").exists()  # bad input leaves no run folder behind
    assert main(_args(setup, tmp_path / "run2", "--phases", "flow")) == 2  # no AE yet: say so
    assert "run the ae phase first" in capsys.readouterr().err and not (tmp_path / "run2").exists()

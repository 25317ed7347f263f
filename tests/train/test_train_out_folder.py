"""Every trainer claims its --out before it writes: a folder of the user's is refused in one line and left as it
was (a run replaces final/, prunes checkpoints/ and rewrites its logs there)."""
from __future__ import annotations

from pathlib import Path

import pytest

from animallift.cli import main
from animallift.folders import FOLDER_MARKER


def _tree(d: Path) -> dict[str, bytes]:
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def inputs(tmp_path_factory, template):
    """A dataset of six tiny renders, a tiny-config checkpoint and that config with the coat descriptor on."""
    import torch
    import yaml

    from _train_data import write_tiny_dataset
    from animallift.model import build_model, load_config, save_checkpoint

    base = tmp_path_factory.mktemp("claim")
    tiny = Path(__file__).resolve().parents[2] / "configs" / "tiny.yaml"
    torch.manual_seed(0)
    init = save_checkpoint(base / "init", build_model(load_config(tiny), template))
    cfg = yaml.safe_load(tiny.read_text())
    cfg["flow"]["descriptor"] = True
    (base / "tiny_desc.yaml").write_text(yaml.safe_dump(cfg))
    data = write_tiny_dataset(base / "data", template, n=6, image_res=64, texture_res=32, fur_res=8, points=4)
    return {"data": str(data), "init": str(init), "tiny": str(tiny), "desc": str(base / "tiny_desc.yaml")}


@pytest.mark.parametrize("command", [
    ["train", "--config", "{tiny}"],
    ["train-prior"],
    ["train-texture", "--init", "{init}", "--config", "{desc}"],
    ["train-heads", "--init", "{init}"],
])
def test_trainers_refuse_a_users_folder_in_one_line(tmp_path, capsys, inputs, command):
    """Each trainer's CLI with good inputs and --out a folder of the user's: exit 2, one line naming the folder
    and the fix, the folder untouched."""
    d = tmp_path / "project"
    (d / "final").mkdir(parents=True)
    (d / "final" / "shot_010.exr").write_bytes(b"the user's render")
    (d / "notes.txt").write_text("mine")
    before = _tree(d)
    args = [a.format(**inputs) for a in command]
    assert main([*args, "--data", inputs["data"], "--out", str(d), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(d) in err[0] and "new or empty folder" in err[0], err
    assert _tree(d) == before and not (d / FOLDER_MARKER).exists()

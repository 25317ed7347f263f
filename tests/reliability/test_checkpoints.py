"""Broken checkpoints give one line naming the checkpoint and the fix (no traceback); the per-process model
cache is keyed on the model's digest, so one network serves a whole batch and a checkpoint retrained in place
is reloaded; two stages on different models are refused in one line."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from reliability_support import ROOT, assert_one_line_error, run_cli, write_photo

torch = pytest.importorskip("torch")  # third-party: the model stages need it


@pytest.fixture(scope="module")
def template():
    from animallift.canon.template import load_template

    return load_template()


@pytest.fixture(scope="module")
def good_ckpt(tmp_path_factory, template):
    from animallift.model import build_model, load_config, save_checkpoint

    torch.set_num_threads(1)
    torch.manual_seed(0)
    model = build_model(load_config(ROOT / "configs" / "tiny.yaml"), template)
    return save_checkpoint(tmp_path_factory.mktemp("ckpt") / "good", model)


def _copy(good: Path, tmp: Path) -> Path:
    return Path(shutil.copytree(good, tmp / "ckpt"))


def _resave(d: Path, state: dict) -> None:
    """Rewrite model.safetensors and keep config.json's sha256 in step (a consistent but wrong pair)."""
    from safetensors.torch import save_file

    from animallift.imaging import file_digest

    save_file(state, str(d / "model.safetensors"))
    meta = json.loads((d / "config.json").read_text())
    meta["weights_sha256"] = file_digest(d / "model.safetensors")
    (d / "config.json").write_text(json.dumps(meta))


def _state(d: Path) -> dict:
    from safetensors.torch import load_file

    return load_file(str(d / "model.safetensors"))


def _truncate(d: Path, fix_sha: bool) -> None:
    w = d / "model.safetensors"
    w.write_bytes(w.read_bytes()[: w.stat().st_size // 2])
    if fix_sha:
        from animallift.imaging import file_digest

        meta = json.loads((d / "config.json").read_text())
        meta["weights_sha256"] = file_digest(w)
        (d / "config.json").write_text(json.dumps(meta))


def _edit_meta(d: Path, **changes) -> None:
    meta = json.loads((d / "config.json").read_text())
    for k, v in changes.items():
        if v is None:
            meta.pop(k)
        else:
            meta[k] = v
    (d / "config.json").write_text(json.dumps(meta))


def _wrong_shape(d: Path) -> None:
    state = _state(d)
    k = next(k for k, v in state.items() if v.ndim == 2)
    state[k] = torch.zeros(state[k].shape[0] + 1, state[k].shape[1])
    _resave(d, state)


def _missing_tensor(d: Path) -> None:
    state = _state(d)
    state.pop(next(k for k in state if k.startswith("geometry") or "head" in k))
    _resave(d, state)


BROKEN = [
    ("empty-folder", lambda d: [p.unlink() for p in d.iterdir()],
     r"is empty: config\.json missing; point checkpoint at a directory"),
    ("config-missing", lambda d: (d / "config.json").unlink(), r"ckpt config\.json missing; point checkpoint"),
    ("config-garbled", lambda d: (d / "config.json").write_text('{"format": "animallift-chec'),
     r"config\.json is unreadable \(JSONDecodeError\); re-save it"),
    ("config-binary", lambda d: (d / "config.json").write_bytes(b"\xff\xfe\x00garbage"), r"is unreadable"),
    ("config-not-ours", lambda d: (d / "config.json").write_text("[1, 2]"), r"not an AnimalLift checkpoint config"),
    ("config-lacks-keys", lambda d: _edit_meta(d, template_digest=None), r"lacks template_digest"),
    ("config-invalid-model", lambda d: _edit_meta(d, config={"bogus": 1}), r"model config in config\.json is invalid"),
    ("wrong-template", lambda d: _edit_meta(d, template_digest="0" * 64), r"trained for template digest 000000000000"),
    ("weights-missing", lambda d: (d / "model.safetensors").unlink(), r"model\.safetensors missing"),
    ("truncated-sha-differs", lambda d: _truncate(d, fix_sha=False), r"does not match config\.json \(sha256 differs\)"),
    ("truncated-sha-matches", lambda d: _truncate(d, fix_sha=True), r"model\.safetensors does not decode"),
    ("wrong-shape", _wrong_shape, r"tensor .* has shape .*, the config builds"),
    ("missing-tensors", _missing_tensor, r"does not fit its own config: 1 missing"),
]


@pytest.mark.parametrize("case", BROKEN, ids=[c[0] for c in BROKEN])
def test_broken_checkpoint_one_line(case, good_ckpt, template, tmp_path):
    from animallift.errors import AnimalLiftError
    from animallift.model import load_checkpoint

    _, breakit, match = case
    d = _copy(good_ckpt, tmp_path)
    breakit(d)
    with pytest.raises(AnimalLiftError, match=match) as info:
        load_checkpoint(d, template)
    msg = str(info.value)
    assert "\n" not in msg and str(d) in msg


def test_checkpoint_is_a_file(tmp_path, template):
    from animallift.errors import AnimalLiftError
    from animallift.model import load_checkpoint

    f = tmp_path / "model.safetensors"
    f.write_bytes(b"x")
    with pytest.raises(AnimalLiftError, match="is not a directory"):
        load_checkpoint(f, template)


def test_good_checkpoint_loads_and_files_are_not_0600(good_ckpt, template):
    from animallift.engine.owner import normal_file_mode
    from animallift.model import load_checkpoint

    load_checkpoint(good_ckpt, template)
    for f in good_ckpt.iterdir():
        assert f.stat().st_mode & 0o777 == normal_file_mode(), f


# -- through the CLI and the model cache ------------------------------------------------------------------
def _model_stages(pipe: Path) -> list[str]:
    from animallift.engine.spec import load_spec

    return [n for n, st in load_spec(pipe).stages.items() if hasattr(st.params, "checkpoint")]


def test_cli_broken_checkpoint_and_model_mismatch_are_one_line(good_ckpt, tiny_yaml, sandbox, capfd):
    img = write_photo(sandbox / "cat.png")
    base = ["run", img, "-o", sandbox / "out", "--artifacts", sandbox / "art", "--pipeline", tiny_yaml]
    stages = _model_stages(tiny_yaml)
    empty = sandbox / "empty-ckpt"
    empty.mkdir()
    sets = [x for s in stages for x in ("--set", f"{s}.checkpoint={empty}")]
    rc, out, err = run_cli(capfd, base + sets + ["--until", "encode"])
    assert_one_line_error(rc, err, rf"stage encode failed: checkpoint {empty} is empty: config\.json missing; "
                                   r"point checkpoint")
    geometry_other = ["--set", "geometry.init_seed=1", "--until", "geometry"]
    rc, out, err = run_cli(capfd, base + geometry_other)
    assert_one_line_error(rc, err, r"stage geometry failed: geometry uses another model than encode")
    assert not (sandbox / "out" / "cat").exists()


def test_one_network_per_process_keyed_on_the_model_id(good_ckpt, tmp_path, template):
    from animallift.model import build_model, load_config, save_checkpoint
    from animallift.stages import _model

    d = _copy(good_ckpt, tmp_path)
    p = _model.ModelParams(checkpoint=str(d))
    n0 = _model.LOADS["count"]
    m1, _ = _model.load_model(p)
    assert _model.load_model(_model.ModelParams(checkpoint=str(d), config="ignored.yaml"))[0] is m1
    assert _model.LOADS["count"] == n0 + 1
    torch.manual_seed(1)  # retrain into the same folder: same path, other bytes -> other network
    save_checkpoint(d, build_model(load_config(ROOT / "configs" / "tiny.yaml"), template))
    import os
    import time

    t = time.time() + 5
    for f in d.iterdir():
        os.utime(f, (t, t))
    m2, _ = _model.load_model(p)
    assert m2 is not m1 and _model.LOADS["count"] == n0 + 2
    assert any(not torch.equal(a, b) for a, b in zip(m1.state_dict().values(), m2.state_dict().values()))


def test_a_batch_loads_the_network_once(tiny_yaml, sandbox):
    from animallift.engine import runner
    from animallift.engine.plan import Selection
    from animallift.engine.spec import load_spec
    from animallift.engine.store import Store
    from animallift.stages import _model

    imgs = [str(write_photo(sandbox / f"{n}.png", seed=i)) for i, n in enumerate(("a", "b"))]
    spec = load_spec(tiny_yaml, overrides=["encode.init_seed=11", "geometry.init_seed=11", "fur.init_seed=11"])
    n0 = _model.LOADS["count"]
    res = runner.run(spec, imgs, Store(sandbox / "art"), selection=Selection(until="geometry"), sequential=True)
    assert all(r.ok for r in res), [(r.error, [(x.name, x.reason) for x in r.failed]) for r in res]
    assert _model.LOADS["count"] == n0 + 1  # encode and geometry, both photos: one network

"""The real stages: every registered declaration is well-formed (cheap), and the whole pipeline runs on a
tiny randomly initialised model through the real code path (configs/tiny.yaml)."""
import sys
from pathlib import Path

import numpy as np
import pytest

from animallift.engine.keys import code_digest
from animallift.engine.params import field_docs
from animallift.engine.stage import default_registry
from animallift.stages import IMPLEMENTATIONS

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("impl", sorted(IMPLEMENTATIONS))
def test_declaration_contract(impl):
    reg = default_registry()
    decl = reg.get(impl)
    assert decl.stage == IMPLEMENTATIONS[impl][0]
    assert all(field_docs(decl.params).values())
    code_digest(decl.code)  # every declared code module exists
    decl.params()  # defaults construct
    if decl.files:
        assert all(Path(p).is_file() for p in decl.files(decl.params()).values())


def test_stage_modules_do_not_import_torch_at_import():
    import subprocess

    code = ("import sys; from animallift.engine.stage import default_registry; r = default_registry(); "
            "[r.get(n) for n in r.names()]; assert 'torch' not in sys.modules, 'torch imported'; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


@pytest.fixture(scope="module")
def real_run(tmp_path_factory):
    from animallift.engine import runner
    from animallift.engine.spec import load_spec
    from animallift.engine.store import Store
    from animallift.imaging import write_png

    tmp = tmp_path_factory.mktemp("real")
    rng = np.random.default_rng(0)
    img = np.zeros((80, 96, 4), np.float32)
    img[10:70, 15:85, :3] = rng.random((60, 70, 3))
    img[10:70, 15:85, 3] = 1.0  # alpha = the animal: encode crops to it
    write_png(tmp / "cat.png", img)
    tiny = str(ROOT / "configs" / "tiny.yaml")
    model_stages = ("encode", "geometry", "fur")
    overrides = [f"{s}.config={tiny}" for s in model_stages] + [f"{s}.checkpoint=" for s in model_stages]
    overrides += ["texture.res=64", "texture.candidates_per_breed=1", "usd_export.preview_res=32",
                  "photo_fit.res=48", "photo_fit.steps=10", "photo_fit.camera_steps=5", "photo_fit.keep=1"]
    store = Store(tmp / "artifacts")

    def go(extra=()):
        spec = load_spec(ROOT / "pipeline.yaml", overrides=overrides + list(extra))
        return runner.run(spec, [str(tmp / "cat.png")], store, out_dir=tmp / "out")[0]
    return go


def test_real_pipeline_tiny_model(real_run):
    first = real_run()
    assert not first.failed, [(r.name, r.reason, r.error) for r in first.failed]
    assert {r.status for r in first.records.values()} == {"computed"}
    out = first.outputs
    assert {"usd", "texture", "preview", "report"} <= set(out)
    from pxr import Usd, UsdGeom, UsdSkel

    stage = Usd.Stage.Open(out["usd"])
    prims = list(stage.Traverse())
    assert any(p.IsA(UsdSkel.Skeleton) for p in prims) and any(p.IsA(UsdGeom.BasisCurves) for p in prims)
    second = real_run()
    assert {r.status for r in second.records.values()} == {"cached"}
    third = real_run(["texture.chroma_keep=0.25"])
    assert [n for n, r in third.records.items() if r.status == "computed"] == ["texture", "usd_export"]
    fourth = real_run(["recognize.species=bear"])  # the recognizer and everything downstream of it rerun
    assert {n for n, r in fourth.records.items() if r.status == "computed"} == set(fourth.records)


def test_learned_texture_pipeline_runs(tmp_path):
    """The alternative pipeline file (texture flow + AE decoder bound to usd_export's texture input) still runs."""
    from animallift.engine import runner
    from animallift.engine.spec import load_spec
    from animallift.engine.store import Store
    from animallift.imaging import write_png

    img = np.zeros((64, 64, 4), np.float32)
    img[8:56, 8:56, :3] = 0.6
    img[8:56, 8:56, 3] = 1.0
    write_png(tmp_path / "a.png", img)
    tiny = str(ROOT / "configs" / "tiny.yaml")
    stages = ("encode", "geometry", "fur", "texture_flow", "ae_decode")
    overrides = [f"{s}.config={tiny}" for s in stages] + [f"{s}.checkpoint=" for s in stages]
    overrides += ["texture_flow.steps=2", "usd_export.preview=false"]
    spec = load_spec(ROOT / "configs" / "pipeline_flow_texture.yaml", overrides=overrides)
    res = runner.run(spec, [str(tmp_path / "a.png")], Store(tmp_path / "artifacts"), out_dir=tmp_path / "out")[0]
    assert not res.failed, [(r.name, r.reason, r.error) for r in res.failed]
    assert res.records["ae_decode"].status == "computed" and "texture" not in res.records


def test_a_descriptor_flow_reads_the_coat_under_the_mask(tmp_path):
    """With flow.descriptor the texture_flow stage computes the photo's coat descriptor (the code that read the
    training renders) for the flow: a red and a blue animal give their own descriptors (a random-init flow's
    output layer is zero, so that the flow reads them is tested on trained weights in tests/train)."""
    import yaml

    from animallift.evaluate.pipeline_predictor import PipelinePredictor
    from animallift.imaging import write_png

    cfg = yaml.safe_load((ROOT / "configs" / "tiny.yaml").read_text())
    cfg["flow"]["descriptor"] = True
    (tmp_path / "desc.yaml").write_text(yaml.safe_dump(cfg))
    stages = ("encode", "geometry", "fur", "texture_flow", "ae_decode")
    overrides = tuple(f"{s}.config={tmp_path / 'desc.yaml'}" for s in stages) + tuple(
        f"{s}.checkpoint=" for s in stages) + ("texture_flow.steps=2",)
    flows = []
    for name, colour in (("red", (0.8, 0.1, 0.1)), ("blue", (0.1, 0.2, 0.8))):
        img = np.zeros((64, 64, 4), np.float32)
        img[8:56, 8:56, :3] = colour
        img[8:56, 8:56, 3] = 1.0
        write_png(tmp_path / f"{name}.png", img)
        pred = PipelinePredictor(ROOT / "configs" / "pipeline_flow_texture.yaml", overrides=overrides,
                                 outputs=("texture_flow",))
        flows.append(pred.run_stages(tmp_path / f"{name}.png")["texture_flow"])
    red, blue = flows
    assert red.descriptor[21] > 20 and blue.descriptor[22] < -20   # median a* (red), b* (blue)
    assert red.z.shape == blue.z.shape == (4, 8, 8)


def test_recognition_reaches_usd_and_asset_json(real_run):
    """What the recognizer read lands in asset.json and the SkelRoot customData; a user override wins."""
    import json

    from pxr import Usd

    from animallift.canon.morphology import SPECIES

    res = real_run(["recognize.species=fox"])
    assert not res.failed, [(r.name, r.reason, r.error) for r in res.failed]
    info = json.loads(Path(res.outputs["metadata"]).read_text())
    assert info["species"] == "fox" and info["species_source"] == "user" and info["confidence"] == 1.0
    assert set(info["species_probabilities"]) == set(SPECIES)
    assert all(b["breed"] for b in info["breeds"]) and len(info["breeds"]) <= 3
    stage = Usd.Stage.Open(res.outputs["usd"])
    root = stage.GetDefaultPrim()
    assert root.GetCustomDataByKey("animallift:species") == "fox"
    assert root.GetCustomDataByKey("animallift:species_probabilities")["fox"] == pytest.approx(1.0)
    # the photo fit: its block in asset.json, its pose as the bound `photo` clip (no other clip was asked for)
    assert set(info["photo_fit"]) == {"image_size", "K", "world_to_camera", "iou"}
    vset = root.GetVariantSets().GetVariantSet("clip")
    assert vset.GetVariantNames() == ["photo"] and vset.GetVariantSelection() == "photo"
    noise = json.loads(Path(real_run().outputs["metadata"]).read_text())
    # random noise is no animal: the closest species, with a warning (never a crash)
    assert noise["species_source"] == "recognised" and "warning" in noise and noise["species"] in SPECIES


def test_run_prints_the_no_animal_warning(tmp_path, capsys):
    """A photo without any of our species: exit 0, an asset of the closest species, one warning line."""
    from animallift.cli import main
    from animallift.imaging import write_png

    sky = np.zeros((96, 128, 3), np.uint8)
    sky[:48] = (110, 160, 230)
    sky[48:] = 120
    write_png(tmp_path / "road.png", sky)
    tiny = str(ROOT / "configs" / "tiny.yaml")
    sets = []
    for s in ("encode", "geometry", "fur"):
        sets += ["--set", f"{s}.config={tiny}", "--set", f"{s}.checkpoint="]
    sets += ["--set", "texture.res=64", "--set", "usd_export.preview=false"]
    rc = main(["run", str(tmp_path / "road.png"), "-o", str(tmp_path / "out"), "--artifacts",
               str(tmp_path / "art"), "--pipeline", str(ROOT / "pipeline.yaml"), *sets])
    err = capsys.readouterr().err
    assert rc == 0, err
    warnings = [ln for ln in err.splitlines() if ln.startswith("warning:")]
    assert len(warnings) == 1 and "no dog, cat, fox, wolf, bear or lion" in warnings[0], err

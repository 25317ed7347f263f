"""Every validation message of pipeline.yaml / --set, with its YAML path and "did you mean"."""
import copy

import pytest
from engine_toy import toy_pipeline

from animallift.engine.errors import PipelineError, SpecError
from animallift.engine.spec import load_spec, parse_spec
from animallift.errors import AnimalLiftError


def _bad(registry, mutate, overrides=()):
    data = copy.deepcopy(toy_pipeline())
    mutate(data)
    return lambda: parse_spec(data, registry=registry, overrides=overrides)


def test_hierarchy():
    assert issubclass(SpecError, PipelineError) and issubclass(PipelineError, AnimalLiftError)


def test_valid_spec_is_topological(make_spec):
    spec = make_spec()
    order = spec.order()
    for name, st in spec.stages.items():
        for src in st.inputs.values():
            assert src == "image" or order.index(src) < order.index(name)
    assert spec.downstream("texture_flow") == {"ae_decode", "usd_export"}


CASES = [
    ("unknown stage", lambda d: d["stages"].__setitem__("texure_flow", d["stages"].pop("texture_flow")),
     r"stages\.texure_flow: unknown stage \(did you mean 'texture_flow'\?\)"),
    ("unknown implementation", lambda d: d["stages"]["texture_flow"].__setitem__("implementation", "toy_flw"),
     r"stages\.texture_flow\.implementation: unknown implementation 'toy_flw' \(did you mean 'toy_flow'\?\)"),
    ("implementation of another stage", lambda d: d["stages"]["geometry"].__setitem__("implementation", "toy_fur"),
     r"stages\.geometry\.implementation: 'toy_fur' implements stage 'fur', not 'geometry'"),
    ("missing input", lambda d: d["stages"]["usd_export"].__setitem__("inputs", ["geometry", "ae_decode"]),
     r"stages\.usd_export\.inputs: missing input 'strand_rebuild' required by implementation 'toy_usd'"),
    ("unknown input source", lambda d: d["stages"]["ae_decode"].__setitem__("inputs", ["texure_flow"]),
     r"stages\.ae_decode\.inputs\[0\]: unknown stage 'texure_flow' \(did you mean 'texture_flow'\?\)"),
    ("input the implementation does not take", lambda d: d["stages"]["ae_decode"].__setitem__(
        "inputs", {"texture_flow": "texture_flow", "geometri": "geometry"}),
     r"stages\.ae_decode\.inputs\.geometri: 'geometri' is not an input of implementation 'toy_decode'"),
    ("unknown param", lambda d: d["stages"]["texture_flow"]["params"].__setitem__("cfg_scal", 2.0),
     r"stages\.texture_flow\.params\.cfg_scal: unknown param \(did you mean 'cfg_scale'\?\)"),
    ("mistyped param", lambda d: d["stages"]["texture_flow"]["params"].__setitem__("cfg_scale", "high"),
     r"stages\.texture_flow\.params\.cfg_scale: expected float, got str 'high'"),
    ("bool is not an int", lambda d: d["stages"]["texture_flow"]["params"].__setitem__("steps", True),
     r"stages\.texture_flow\.params\.steps: expected int, got bool True"),
    ("unknown stage key", lambda d: d["stages"]["fur"].__setitem__("param", {}),
     r"stages\.fur\.param: unknown key \(did you mean 'params'\?\)"),
    ("missing implementation", lambda d: d["stages"]["fur"].pop("implementation"),
     r"stages\.fur\.implementation: required \(a registry name; for fur: toy_fur\)"),
    ("unknown top-level key", lambda d: d.__setitem__("stage", {}),
     r"stage: unknown top-level key \(did you mean 'stages'\?\)"),
    ("schema version", lambda d: d.__setitem__("version", 2), r"version: expected 1, got 2"),
    ("self input", lambda d: d["stages"]["encode"].__setitem__("inputs", {"image": "encode"}),
     r"stages\.encode\.inputs\.image: stage cannot be its own input \(cycle encode → encode\)"),
    ("input of another type", lambda d: d["stages"]["usd_export"].__setitem__(
        "inputs", {"geometry": "geometry", "ae_decode": "geometry", "strand_rebuild": "strand_rebuild"}),
     r"stages\.usd_export\.inputs\.ae_decode: stage 'geometry' gives Mesh, but 'toy_usd' takes Image there; "
     r"bind ae_decode to a stage that gives Image"),
]


@pytest.mark.parametrize("what,mutate,message", CASES, ids=[c[0] for c in CASES])
def test_spec_error_messages(registry, what, mutate, message):
    with pytest.raises(SpecError, match=message):
        _bad(registry, mutate)()


def test_cycle(registry):
    from engine_toy import DECLS

    from animallift.engine.stage import Registry, declare

    reg = Registry()
    for d in DECLS:
        reg.add(d)
    # an encode that consumes geometry: encode -> geometry -> encode
    e = DECLS[0]
    from engine_toy import EncodeP, Features, Mesh

    def encode2(p: EncodeP, *, geometry: Mesh) -> Features:
        return Features(geometry.vertices[:, 0])

    reg.add(declare(stage="encode", implementation="toy_encode2", version="1", code=e.code, fn=encode2))
    data = copy.deepcopy(toy_pipeline())
    data["stages"]["encode"] = {"implementation": "toy_encode2", "inputs": ["geometry"]}
    with pytest.raises(SpecError, match=r"stages: cycle (encode → geometry → encode|geometry → encode → geometry)"):
        parse_spec(data, registry=reg)


@pytest.mark.parametrize("override,message", [
    ("texture_flow.cfg_scale=high", r"--set texture_flow\.cfg_scale: expected float, got str 'high'"),
    ("texture_flow.cfg_scal=2", r"--set texture_flow\.cfg_scal: unknown param \(did you mean 'cfg_scale'\?\)"),
    ("texure_flow.cfg_scale=2", r"--set texure_flow\.cfg_scale=2: unknown stage 'texure_flow' \(did you mean"),
    ("cfg_scale=2", r"--set cfg_scale=2: expected stage\.param=value"),
])
def test_override_errors(make_spec, override, message):
    with pytest.raises(SpecError, match=message):
        make_spec(overrides=[override])


def test_override_applies_and_widens_int(make_spec):
    assert make_spec(overrides=["texture_flow.cfg_scale=2"]).stages["texture_flow"].params.cfg_scale == 2.0


def test_selection_errors(make_spec, store, image):
    from animallift.engine.plan import Selection, image_input, plan_image

    spec = make_spec()
    with pytest.raises(SpecError, match=r"--only texure_flow: unknown stage \(did you mean 'texture_flow'\?\)"):
        plan_image(spec, image_input(image), store, Selection(only=("texure_flow",)))
    with pytest.raises(PipelineError, match=r"stage ae_decode needs texture_flow, which has no cache entry"):
        plan_image(spec, image_input(image), store, Selection(only=("ae_decode",)))


def test_yaml_file_errors(tmp_path, registry):
    with pytest.raises(SpecError, match=r"cannot read pipeline file"):
        load_spec(tmp_path / "nope.yaml", registry=registry)
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: [1\n")
    with pytest.raises(SpecError, match=r"bad\.yaml: not valid YAML"):
        load_spec(bad, registry=registry)


def test_real_pipeline_yaml_validates_without_torch():
    import subprocess
    import sys

    code = ("import sys, importlib, pkgutil, animallift.engine as e; "
            "[importlib.import_module('animallift.engine.' + m.name) for m in pkgutil.iter_modules(e.__path__)]; "
            "from animallift.engine.spec import load_spec; s = load_spec('pipeline.yaml'); "
            "assert {'encode', 'geometry', 'usd_export'} <= set(s.stages), list(s.stages); assert 'torch' not in sys.modules; print('ok')")
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    out = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True)
    assert out.returncode == 0 and "ok" in out.stdout, out.stderr

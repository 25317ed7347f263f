"""Golden cache keys (a change of the key recipe must be a deliberate diff) and codec round-trips."""
import dataclasses
from dataclasses import dataclass

import numpy as np
import pytest

from animallift.engine.codecs import CODECS, DirectoryArtifact, normalize
from animallift.engine.errors import DeclarationError
from animallift.engine.keys import KEY_SCHEMA, canonical_json, code_digest, key_ingredients, key_of
from animallift.fields import array

GOLDEN_INGREDIENTS = dict(stage="texture_flow", implementation="model_texture_flow", version="1",
                          code="c0de" * 16, params={"steps": 50, "cfg_scale": 3.0, "seed": 0},
                          upstream={"encode": "ab" * 32}, files={"checkpoint": "", "weights": "cd" * 32})


def test_golden_key():
    ing = key_ingredients(**GOLDEN_INGREDIENTS)
    assert KEY_SCHEMA == 4
    assert canonical_json(ing) == (
        '{"code":"' + "c0de" * 16 + '","files":{"checkpoint":"","weights":"' + "cd" * 32 + '"},'
        '"implementation":"model_texture_flow","params":{"cfg_scale":3.0,"seed":0,"steps":50},'
        '"schema":4,"stage":"texture_flow","upstream":{"encode":"' + "ab" * 32 + '"},"version":"1"}')
    assert key_of(ing) == "a0c30e1af1400b9eaaa58ea86349094912593ea83455dbc4b2634572a72f0919"


def test_key_is_order_independent_and_sensitive():
    a = key_of(key_ingredients(**GOLDEN_INGREDIENTS))
    shuffled = dict(GOLDEN_INGREDIENTS, params={"seed": 0, "cfg_scale": 3.0, "steps": 50})
    assert key_of(key_ingredients(**shuffled)) == a
    for change in ({"version": "2"}, {"params": {"steps": 50, "cfg_scale": 2.0, "seed": 0}},
                   {"upstream": {"encode": "ac" * 32}}, {"files": {"checkpoint": "x", "weights": "cd" * 32}}):
        assert key_of(key_ingredients(**dict(GOLDEN_INGREDIENTS, **change))) != a


def test_toy_stage_key_ingredients(make_spec, image):
    """What enters the toy keys: params without file fields, upstream keys, the image by its bytes digest."""
    from animallift.engine.plan import image_input, stage_keys

    keys = stage_keys(make_spec(), image_input(image))
    ing = keys["texture_flow"][1]
    assert ing["params"] == {"steps": 50, "cfg_scale": 3.0, "seed": 0}
    assert ing["upstream"] == {"encode": keys["encode"][0]}
    assert keys["encode"][1]["upstream"] == {"image": "image:" + image_input(image).digest}
    assert keys["encode"][1]["files"] == {"weights": ""} and "weights" not in keys["encode"][1]["params"]


def test_code_digest_does_not_import():
    d1, files = code_digest(("animallift.engine.keys", "animallift.stages"))
    assert "animallift.engine.keys" in files and any(k.startswith("animallift.stages/") for k in files)
    assert d1 == code_digest(("animallift.engine.keys", "animallift.stages"))[0]
    with pytest.raises(DeclarationError, match=r"code module 'animallift\.nope' not found|'animallift\.nope' not found"):
        code_digest(("animallift.nope",))


@dataclass(frozen=True)
class Sample:
    a: np.ndarray = array("float32", 2, 3)
    b: np.ndarray = array("bool", "N")
    mass: float = array("float32")
    flag: bool = array("bool")
    gate: np.ndarray | None = array("float32", 1, optional=True)
    name: str = "x"
    sizes: tuple[int, ...] = (1, 2)


def _sample(**changes) -> Sample:
    base = Sample(np.arange(6, dtype=np.float32).reshape(2, 3), np.array([True, False]), 0.1, True)
    return dataclasses.replace(base, **changes)


def test_arrays_codec_round_trip_and_determinism(tmp_path):
    c = CODECS["arrays"]
    value = _sample(gate=np.array([0.5], np.float32))
    outs = []
    for i in range(2):
        d = tmp_path / f"e{i}"
        d.mkdir()
        meta = c.save(value, d)
        back = c.load(d, meta, Sample)
        assert isinstance(back, Sample) and back.name == "x" and back.sizes == (1, 2)
        for k in ("a", "b", "gate"):
            assert getattr(back, k).dtype == getattr(value, k).dtype and np.array_equal(getattr(back, k),
                                                                                        getattr(value, k))
        assert back.mass == float(np.float32(0.1)) and isinstance(back.mass, float) and back.flag is True
        assert c.load(d, meta)["mass"].dtype == np.float32  # without the class: the stored fields as a dict
        outs.append(sorted((f.name, f.read_bytes()) for f in d.iterdir()))
    assert outs[0] == outs[1]  # same value -> same bytes
    assert sorted(n for n, _ in outs[0]) == ["data.json", "data.npz"]


def test_arrays_codec_leaves_out_an_absent_optional_field(tmp_path):
    c = CODECS["arrays"]
    back = c.load(tmp_path, c.save(_sample(), tmp_path), Sample)
    assert back.gate is None
    assert normalize(_sample()).mass == back.mass  # a computed value reads as the stored one


def test_arrays_codec_rejects_object_arrays(tmp_path):
    with pytest.raises(DeclarationError, match=r"dtype object; only bool/int/float"):
        CODECS["arrays"].save(_sample(b=np.array([{"x": 1}], dtype=object)), tmp_path)


def test_directory_codec_moves_tree(tmp_path):
    src = tmp_path / "scratch"
    (src / "tex").mkdir(parents=True)
    (src / "a.usda").write_text("#usda 1.0\n")
    (src / "tex" / "t.png").write_bytes(b"png")
    dest = tmp_path / "entry"
    dest.mkdir()
    meta = CODECS["directory"].save(DirectoryArtifact(src, {"usd": "a.usda"}), dest)
    art = CODECS["directory"].load(dest, meta)
    assert (art.root / "tex" / "t.png").read_bytes() == b"png" and art.outputs == {"usd": "a.usda"}
    with pytest.raises(DeclarationError, match=r"output 'usd': missing\.usda is not a file"):
        CODECS["directory"].save(DirectoryArtifact(tmp_path, {"usd": "missing.usda"}), dest)

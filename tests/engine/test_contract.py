"""Stage outputs are typed: the return annotation's dataclass fields are the contract, checked on every call."""
import re
from dataclasses import dataclass

import numpy as np
import pytest

from animallift.engine.contract import check_outputs
from animallift.engine.errors import DeclarationError, StageOutputError
from animallift.engine.stage import StageContext, declare, default_registry
from animallift.fields import array, array_spec


@dataclass(frozen=True)
class Out:
    vertices: np.ndarray = array("float32", "N", 3)
    joints: np.ndarray = array("float32", 35, 3)
    maps: np.ndarray = array("float32", "N", ...)
    gate: np.ndarray | None = array("float32", 1, optional=True)


def _ok(**changes):
    v = {"vertices": np.zeros((10, 3), np.float32), "joints": np.zeros((35, 3), np.float32),
         "maps": np.zeros((10, 4, 2), np.float32)}
    return Out(**{**v, **changes})


@pytest.mark.parametrize("changes, words", [
    ({"vertices": np.zeros((10, 3), np.float64)}, "float64"),
    ({"joints": np.zeros((34, 3), np.float32)}, "[34, 3]"),
    ({"maps": np.zeros((11, 4), np.float32)}, "N = 11"),
    ({"joints": None}, "'joints'"),
    ({"vertices": np.zeros((10,), np.float32)}, "shape [10]"),
])
def test_a_broken_output_is_named(changes, words):
    check_outputs("g", Out, _ok())  # optional field absent, ... takes any trailing dims
    with pytest.raises(StageOutputError, match=re.escape(words)):
        check_outputs("g", Out, _ok(**changes))
    with pytest.raises(StageOutputError, match="returned dict, declared Out"):
        check_outputs("g", Out, {"vertices": 1})


@dataclass(frozen=True)
class P:
    pass


def test_declaration_reads_the_signature_and_checks_every_call(tmp_path):
    def fn(p: P, *, encode: Out) -> Out:
        return encode

    decl = declare(stage="geometry", implementation="toy", version="1", fn=fn)
    assert decl.params is P and decl.inputs == ("encode",) and decl.output is Out and decl.codec == "arrays"
    ctx = StageContext("geometry", "k", tmp_path)
    assert decl(P(), {"encode": _ok()}, ctx).joints.shape == (35, 3)
    with pytest.raises(StageOutputError):
        decl(P(), {"encode": _ok(joints=np.zeros(3, np.float32))}, ctx)


def test_a_declaration_without_types_is_refused():
    def untyped(p: P, *, encode):
        return encode

    def dict_out(p: P, *, encode) -> dict:
        return encode

    def no_params(p, *, encode) -> Out:
        return encode

    @dataclass(frozen=True)
    class Loose:
        v: np.ndarray = None

    def loose(p: P, *, encode) -> Loose:
        return encode

    for fn, words in ((untyped, "annotate fn's return type"), (dict_out, "frozen dataclass of arrays"),
                      (no_params, "params class"), (loose, "declare its dtype and shape")):
        with pytest.raises(DeclarationError, match=re.escape(words)):
            declare(stage="geometry", implementation="toy", version="1", fn=fn)
    with pytest.raises(ValueError, match="not a numpy dtype"):
        array_spec("floaty", 3)


def test_every_stage_returns_a_typed_output():
    reg = default_registry()
    for name in reg.names():
        decl = reg.get(name)
        assert isinstance(decl.output, type), f"{name} has no typed output"
        assert all(isinstance(t, type) for t in decl.input_types), f"{name} has an untyped input"

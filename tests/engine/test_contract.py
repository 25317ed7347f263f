"""Declared stage outputs: checked on every call, before anything is stored."""
import re
from dataclasses import dataclass

import numpy as np
import pytest

from animallift.engine.contract import check_outputs, out
from animallift.engine.errors import DeclarationError, StageOutputError
from animallift.engine.stage import StageContext, declare, default_registry

CONTRACT = {"vertices": out("float32", "N", 3), "joints": out("float32", 35, 3),
            "gate": out("float32", 1, optional=True), "maps": out("float32", "N", ...)}


def _ok():
    return {"vertices": np.zeros((10, 3), np.float32), "joints": np.zeros((35, 3), np.float32),
            "maps": np.zeros((10, 4, 2), np.float32)}


@pytest.mark.parametrize("change, words", [
    (lambda v: v.update(vertices=v["vertices"].astype(np.float64)), "float64"),
    (lambda v: v.update(joints=np.zeros((34, 3), np.float32)), "[34, 3]"),
    (lambda v: v.update(maps=np.zeros((11, 4), np.float32)), "N = 11"),
    (lambda v: v.pop("joints"), "'joints'"),
    (lambda v: v.update(extra=np.zeros(1)), "undeclared output(s) extra"),
    (lambda v: v.update(vertices=np.zeros((10,), np.float32)), "shape [10]"),
])
def test_a_broken_output_is_named(change, words):
    check_outputs("g", CONTRACT, _ok())  # optional key absent, ... takes any trailing dims
    value = _ok()
    change(value)
    with pytest.raises(StageOutputError, match=re.escape(words)):
        check_outputs("g", CONTRACT, value)


def test_declaration_checks_every_call_and_the_contract_kind(tmp_path):
    @dataclass(frozen=True)
    class P:
        pass

    def fn(p, *, encode):
        return encode

    decl = declare(stage="geometry", implementation="toy", version="1", inputs=("encode",), params=P,
                   codec="npz", fn=fn, outputs=CONTRACT)
    ctx = StageContext("geometry", "k", tmp_path)
    assert decl(P(), {"encode": _ok()}, ctx)["joints"].shape == (35, 3)
    with pytest.raises(StageOutputError):
        decl(P(), {"encode": {**_ok(), "joints": np.zeros(3, np.float32)}}, ctx)
    with pytest.raises(DeclarationError, match="one out"):
        declare(stage="texture", implementation="toy2", version="1", inputs=("encode",), params=P,
                codec="image", fn=fn, outputs=CONTRACT)
    with pytest.raises(DeclarationError, match="not a numpy dtype"):
        out("floaty", 3)


def test_every_array_stage_declares_its_outputs():
    reg = default_registry()
    for name in reg.names():
        decl = reg.get(name)
        if decl.codec != "directory":
            assert decl.outputs is not None, f"{name} declares no outputs"

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # engine_toy importable here and in dask worker processes
os.environ["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).parent), os.environ.get("PYTHONPATH", "")])

from engine_toy import toy_pipeline, toy_registry  # noqa: E402

from animallift.engine.spec import parse_spec  # noqa: E402
from animallift.engine.store import Store  # noqa: E402


@pytest.fixture
def registry():
    return toy_registry()


@pytest.fixture
def make_spec(registry):
    def make(overrides=(), data=None):
        return parse_spec(data or toy_pipeline(), registry=registry, source="pipeline.yaml", overrides=overrides)
    return make


@pytest.fixture
def store(tmp_path):
    return Store(tmp_path / "artifacts")


@pytest.fixture
def image(tmp_path):
    """A real (random) 64x48 PNG: the CLI checks that photos decode before it runs anything."""
    import numpy as np

    from animallift.imaging import write_png

    return write_png(tmp_path / "cat.png", np.random.default_rng(7).integers(0, 256, (48, 64, 3), dtype=np.uint8))


@pytest.fixture
def toy_log(tmp_path, monkeypatch):
    """Reads the stages the toy functions actually ran (their own account, independent of engine records)."""
    path = tmp_path / "toy.log"
    monkeypatch.setenv("TOY_LOG", str(path))

    def ran():
        out = path.read_text().split() if path.exists() else []
        path.write_text("")
        return out
    return ran

"""Fixtures for the model tests: the tiny config, a synthetic icosphere template and a matching batch."""


import pytest
import torch

from animallift.model import TemplateArrays, load_config

from model_fixtures import CONFIGS, icosphere_template


@pytest.fixture(autouse=True)
def _one_thread():
    torch.set_num_threads(1)
    yield


@pytest.fixture
def template() -> TemplateArrays:
    return icosphere_template()


@pytest.fixture
def tiny_cfg():
    return load_config(CONFIGS / "tiny.yaml")

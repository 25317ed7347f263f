"""Shared fixtures of the training tests."""
import pytest
import torch


@pytest.fixture(autouse=True)
def _one_thread():
    torch.set_num_threads(1)
    yield


@pytest.fixture(scope="module")
def template():
    from animallift.canon.template import load_template

    return load_template()

import pytest


@pytest.fixture(scope="session")
def template():
    from animallift.canon.template import load_template
    return load_template()

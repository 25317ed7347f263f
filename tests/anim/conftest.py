"""Fixtures of the anim tests: asset dirs (asset_fixtures.make_asset_dir) and the in-process CLI."""
import pytest

from asset_fixtures import make_asset_dir


@pytest.fixture(scope="session")
def asset_dir(tmp_path_factory):
    return make_asset_dir(tmp_path_factory.mktemp("assets") / "dog", species="dog", seed=0, fur_seed=0)


@pytest.fixture(scope="session")
def donor_dir(tmp_path_factory):
    return make_asset_dir(tmp_path_factory.mktemp("assets") / "cat", species="cat", seed=3, fur_seed=5)


@pytest.fixture
def cli(capsys):
    """Run the `pipeline` CLI in-process: returns (exit code, stdout, stderr)."""
    from animallift.cli import main

    def run(*argv):
        code = main([str(a) for a in argv])
        out = capsys.readouterr()
        return code, out.out, out.err
    return run

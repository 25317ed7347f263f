"""Misuse that argparse catches is one line on stderr with exit code 2, like every other bad input."""
import subprocess
import sys

import pytest


@pytest.mark.parametrize("argv, needle", [(["run"], "IMAGE"), (["nope"], "invalid choice"),
                                          (["run", "a.jpg", "--scheduler"], "--scheduler"),
                                          (["graph", "--bogus-flag"], "unrecognized arguments")])
def test_usage_error_is_one_line(argv, needle):
    out = subprocess.run([sys.executable, "-m", "animallift.cli", *argv], capture_output=True, text=True)
    lines = out.stderr.strip().splitlines()
    assert out.returncode == 2 and len(lines) == 1 and needle in lines[0] and "--help" in lines[0], out.stderr

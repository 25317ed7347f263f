"""Load a script of benchmarks/ as a module (they are scripts, not a package), for the benchmark tests."""
import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def load_bench(name: str):
    """The module benchmarks/<name>.py, freshly executed (a test may monkeypatch it freely)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod

"""Cold run vs fully cached rerun vs a texture_flow.cfg_scale change, as ratios measured in one invocation.

    .venv/bin/python benchmarks/bench_pipeline.py [--stages toy|real|both] [--config configs/tiny.yaml]
                                                  [--repeats 3] [--json benchmarks/out/bench_pipeline.json]

toy:  the numpy toy stages of tests/engine/engine_toy.py, enlarged (20k vertices, 128² × 16-point fur), run
      in-process: measures the engine itself (planning, hashing, store, dask).
real: the real stages (pipeline.yaml) with a randomly initialised model from --config, each run a separate
      `pipeline run` process, so a number includes Python start, torch import and model construction: what a
      user waits for. No trained checkpoint is involved (none exists yet). Runs from a snapshot copy of the
      source (PYTHONPATH), so concurrent edits of the working tree cannot change keys mid-benchmark.
Each repeat uses a fresh cache directory. Reported: median seconds of each scenario and cold/cached,
cold/cfg ratios.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODEL_STAGES = ("encode", "geometry", "fur", "texture_flow", "ae_decode")


def _image(path: Path) -> Path:
    import numpy as np

    from animallift.imaging import write_png

    rng = np.random.default_rng(0)
    write_png(path, (rng.random((192, 256, 3)) * 255).astype(np.uint8))
    return path


def bench_toy(repeats: int) -> dict:
    sys.path.insert(0, str(ROOT / "tests" / "engine"))
    from engine_toy import toy_pipeline, toy_registry

    from animallift.engine import runner
    from animallift.engine.spec import parse_spec
    from animallift.engine.store import Store

    size = ["geometry.vertices=20000", "fur.res=128", "fur.points=16"]
    base = parse_spec(toy_pipeline(), registry=toy_registry(), overrides=size)
    cfg = parse_spec(toy_pipeline(), registry=toy_registry(), overrides=size + ["texture_flow.cfg_scale=2.0"])
    times = {"cold": [], "cached": [], "cfg_change": []}
    with tempfile.TemporaryDirectory() as tmp:
        img = _image(Path(tmp) / "cat.png")
        for r in range(repeats):
            store = Store(Path(tmp) / f"art{r}")
            for name, spec in (("cold", base), ("cached", base), ("cfg_change", cfg)):
                t0 = time.perf_counter()
                res = runner.run(spec, [str(img)], store, out_dir=Path(tmp) / "out")
                times[name].append(time.perf_counter() - t0)
                assert not res[0].failed
    return _summary(times, "toy numpy stages, in-process (engine overhead)")


def _snapshot(dest: Path) -> Path:
    """Copy of the importable source (animallift + stages/ + model/ in place), so that edits to the working
    tree during the benchmark cannot change code digests (and keys) between the runs being compared."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "animallift", dest / "animallift", ignore=ignore)
    shutil.copytree(ROOT / "stages", dest / "animallift" / "stages", ignore=ignore, dirs_exist_ok=True)
    shutil.copytree(ROOT / "model", dest / "animallift" / "model", ignore=ignore, dirs_exist_ok=True)
    shutil.copytree(ROOT / "configs", dest / "configs")
    shutil.copy(ROOT / "pipeline.yaml", dest / "pipeline.yaml")
    return dest


def bench_real(repeats: int, config: str) -> dict:
    times = {"cold": [], "cached": [], "cfg_change": []}
    statuses = {}
    with tempfile.TemporaryDirectory() as tmp:
        snap = _snapshot(Path(tmp) / "src")
        cfg = snap / "configs" / Path(config).name
        overrides = [a for s in MODEL_STAGES for a in ("--set", f"{s}.config={cfg}")]
        env = dict(os.environ, PYTHONPATH=str(snap))
        img = _image(Path(tmp) / "cat.png")
        for r in range(repeats):
            common = [sys.executable, "-m", "animallift.cli", "run", str(img), "-o", f"{tmp}/out", "--json",
                      "--artifacts", f"{tmp}/art{r}", "--pipeline", str(snap / "pipeline.yaml"), *overrides]
            for name, extra in (("cold", []), ("cached", []), ("cfg_change", ["--set", "texture_flow.cfg_scale=2.0"])):
                t0 = time.perf_counter()
                out = subprocess.run(common + extra, capture_output=True, text=True, cwd=tmp, env=env)
                times[name].append(time.perf_counter() - t0)
                if out.returncode != 0:
                    raise SystemExit(f"pipeline run failed:\n{out.stderr}")
                statuses[name] = {s["name"]: s["status"] for s in json.loads(out.stdout)["stages"]}
    summary = _summary(times, f"real stages, random-init model from {config}, one `pipeline run` process each")
    summary["statuses"] = statuses
    expected = {"cold": set(), "cached": set(), "cfg_change": {"texture_flow", "ae_decode", "usd_export"}}
    wrong = {k: sorted(n for n, st in statuses[k].items() if st == "computed") for k in ("cached", "cfg_change")
             if {n for n, st in statuses[k].items() if st == "computed"} != expected[k]}
    # Source edits during the run (a shared working tree) change code digests and so keys: then it is invalid.
    summary["valid"] = not wrong
    if wrong:
        summary["invalid_because_recomputed"] = wrong
    return summary


def _summary(times: dict, what: str) -> dict:
    med = {k: statistics.median(v) for k, v in times.items()}
    return {"what": what, "median_s": {k: round(v, 4) for k, v in med.items()},
            "runs_s": {k: [round(x, 4) for x in v] for k, v in times.items()},
            "cold_over_cached": round(med["cold"] / med["cached"], 1),
            "cold_over_cfg_change": round(med["cold"] / med["cfg_change"], 2)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stages", choices=("toy", "real", "both"), default="both")
    ap.add_argument("--config", default=str(ROOT / "configs" / "tiny.yaml"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", default=str(ROOT / "benchmarks" / "out" / "bench_pipeline.json"))
    args = ap.parse_args()
    results = {"cpus": os.cpu_count()}
    if args.stages in ("toy", "both"):
        results["toy"] = bench_toy(args.repeats)
    if args.stages in ("real", "both"):
        results["real"] = bench_real(args.repeats, args.config)
    text = json.dumps(results, indent=1)
    print(text)
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(args.json).with_suffix(".tmp")
    tmp.write_text(text + "\n")
    os.replace(tmp, args.json)


if __name__ == "__main__":
    main()

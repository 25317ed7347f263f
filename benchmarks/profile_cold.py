"""Where one cold `pipeline run` spends its CPU (issue 25): process_time per phase, in one process.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/profile_cold.py [IMG] [--json out.json]

The run is the CLI's own (`animallift.cli.main(["run", IMG, ...])`) on a fresh artifacts store. The heavy
libraries are imported first, each timed alone, so the rows below them exclude their import. Every other row is
the CPU seconds (all threads of this process: ``time.process_time``) spent inside one function, inclusive: the
recognize stage row contains its CAM, saliency, GrabCut and classifier rows. ``stage:*`` rows are the engine's
call of each stage's function; "engine + rest" is the run's total minus the stage calls and the plan.
"""
from __future__ import annotations

import argparse
import importlib
import io
import json
import contextlib
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IMPORTS = ("numpy", "scipy.ndimage", "cv2", "torch", "onnxruntime", "pxr.Usd", "dask", "OpenImageIO")
PHASES = (
    ("plan: stage keys (code digests)", "animallift.engine.plan", "stage_keys"),
    ("recognize: species CAM (Lite0 build + whole-photo pass)", "animallift.photo.cam", "species_cam"),
    ("recognize: salient mask (U²-Net-p, onnxruntime)", "animallift.photo.salient", "saliency"),
    ("recognize: GrabCut", "animallift.photo.mask", "_grabcut"),
    ("recognize: classifier views", "animallift.recognize.classifier", "imagenet_probabilities"),
    ("usd_export: preview renders", "animallift.synth.render.render", "render_turntable"),
    ("usd_export: USD write", "animallift.usd.animal", "AnimalAsset.write"),
    ("usd_export: PNG writes", "animallift.imaging", "write_png"),
)


def _wrap(acc: dict, label: str, fn):
    def timed(*args, **kwargs):
        c0 = time.process_time()
        try:
            return fn(*args, **kwargs)
        finally:
            acc[label] += time.process_time() - c0
    return timed


def profile(image: Path) -> dict:
    acc: dict = defaultdict(float)
    c_start = time.process_time()
    for mod in IMPORTS:
        c0 = time.process_time()
        try:
            importlib.import_module(mod)
        except ImportError:
            continue
        acc[f"import {mod}"] = time.process_time() - c0
    for label, mod, attr in PHASES:
        owner = importlib.import_module(mod)
        *path, name = attr.split(".")
        for part in path:
            owner = getattr(owner, part)
        setattr(owner, name, _wrap(acc, label, getattr(owner, name)))
    from animallift.engine.stage import StageDecl

    call = StageDecl.__call__

    def stage_call(self, params, inputs, ctx):
        c0 = time.process_time()
        try:
            return call(self, params, inputs, ctx)
        finally:
            acc[f"stage: {self.stage}"] += time.process_time() - c0
    StageDecl.__call__ = stage_call
    from animallift.cli import main

    with tempfile.TemporaryDirectory() as tmp:
        c0, t0 = time.process_time(), time.perf_counter()
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            rc = main(["run", str(image), "-o", f"{tmp}/out", "--artifacts", f"{tmp}/art", "--json"])
        run_cpu, run_wall = time.process_time() - c0, time.perf_counter() - t0
    stages = sum(v for k, v in acc.items() if k.startswith("stage: "))
    acc["engine + rest (run total - stages - plan)"] = run_cpu - stages - acc[PHASES[0][0]]
    return {"rc": rc, "run_cpu_s": round(run_cpu, 2), "run_wall_s": round(run_wall, 2),
            "process_cpu_s": round(time.process_time() - c_start, 2),
            "phases_cpu_s": {k: round(v, 3) for k, v in acc.items()}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("image", nargs="?", type=Path, default=ROOT / "examples" / "chelsea_cat.png")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    res = profile(args.image)
    text = json.dumps(res, indent=1, ensure_ascii=False)
    print(text)
    if args.json:
        from animallift.atomic import atomic_write_text

        atomic_write_text(args.json, text + "\n")


if __name__ == "__main__":
    sys.exit(main())

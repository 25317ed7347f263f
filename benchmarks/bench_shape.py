"""Shape benchmark (issue 10): CD-L1 of the default pipeline against the v1 geometry head, on one synthetic split,
in one run.

    pipeline datagen --n 4000 --seed 0 --out data/newgen --only test:240 --only train:276
    .venv/bin/python benchmarks/bench_shape.py --data data/newgen [--split test --limit 240 --train-limit 276]
                                               [--prior-head RUN/final] [--json benchmarks/out/shape.json]

Each configuration is one ``pipeline eval --no-render --no-robustness`` over the same samples (the code
``pipeline run`` executes, MODEL.md): the default pipeline file as it is, and v1 — the head's own species mixing
its species mean shapes, on the full render (no crop), which is what v1's numbers measured. ``--prior-head`` adds
the prior-first head of ``pipeline train-prior``. Prints CD-L1 per configuration and per species, the mean-template
and per-species-mean baselines, and the ratio default / v1 (below 1: the pipeline's shapes are better). About 3 s
per sample and configuration on one core.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

# v1: the head's own classifier mixes its species mean shapes, on the full render (box = the frame, fill 1)
V1 = ("geometry.shape_prior=species_means", "geometry.species_from=head", "recognize.margin=0", "encode.fill=1.0")


def configurations(res: int, prior_head: str = "") -> dict[str, tuple[str, ...]]:
    """{name: --set overrides}; ``res``: the renders' size (the v1 box is the whole frame)."""
    cfgs = {"default": (), "v1": V1 + (f"recognize.bbox=[0,0,{res},{res}]",)}
    if prior_head:
        cfgs["learned"] = ("geometry.shape_prior=learned", f"geometry.prior_head={prior_head}")
    return cfgs


def eval_argv(data: Path, split: str, limit: int, train_limit: int, out: Path, overrides: tuple[str, ...]) -> list[str]:
    argv = [sys.executable, "-m", "animallift.cli", "eval", "--data", str(data), "--split", split,
            "--limit", str(limit), "--train-limit", str(train_limit), "--no-render", "--no-robustness", "--quiet",
            "--json", "--out", str(out)]
    for o in overrides:
        argv += ["--set", o]
    return argv


def read_results(out: Path) -> dict:
    """{"rows": {method: cd_l1}, "species": {method: {species: cd_l1}}, "n": samples} of one eval --out folder
    (clean condition)."""
    rows = json.loads((out / "results.json").read_text())["rows"]
    overall = {r["method"]: float(r["cd_l1"]) for r in rows if r["condition"] == "clean"}
    per: dict[str, dict[str, list[float]]] = {}
    with open(out / "per_sample.csv", newline="") as fh:
        for r in csv.DictReader(fh):
            if r["condition"] == "clean":
                per.setdefault(r["method"], {}).setdefault(r["species"], []).append(float(r["cd_l1"]))
    n = max((sum(len(v) for v in sp.values()) for sp in per.values()), default=0)
    return {"rows": overall, "n": n,
            "species": {m: {s: float(np.mean(v)) for s, v in sorted(sp.items())} for m, sp in per.items()}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True, type=Path)
    ap.add_argument("--split", default="test", choices=("train", "val", "test"))
    ap.add_argument("--limit", type=int, default=240)
    ap.add_argument("--train-limit", type=int, default=276)
    ap.add_argument("--prior-head", default="")
    ap.add_argument("--json", default=str(ROOT / "benchmarks/out/shape.json"))
    a = ap.parse_args(argv)

    from animallift.errors import InputError
    from animallift.evaluate.data import EvalDataset

    try:
        ds = EvalDataset(a.data)
        ids = ds.sample_ids(a.split)
        if not ids:
            raise InputError(f"{a.data} has no {a.split} samples; build them with `pipeline datagen --only "
                             f"{a.split}`")
    except InputError as exc:
        print(f"bench_shape: {exc}", file=sys.stderr)
        return 2
    res = int(ds.load(ids[0]).image.shape[0])
    report: dict = {"data": str(a.data), "split": a.split, "limit": a.limit, "configurations": {}}
    with tempfile.TemporaryDirectory(prefix="bench-shape-") as tmp:
        for name, overrides in configurations(res, a.prior_head).items():
            out = Path(tmp) / name
            subprocess.run(eval_argv(a.data, a.split, a.limit, a.train_limit, out, overrides), check=True,
                           stdout=subprocess.DEVNULL, env={**os.environ, "OMP_NUM_THREADS": "1"})
            r = read_results(out)
            report["configurations"][name] = {"overrides": list(overrides), "cd_l1": r["rows"]["model"],
                                              "per_species": r["species"]["model"], "n": r["n"]}
            report.setdefault("baselines", {k: v for k, v in r["rows"].items() if k != "model"})
    cfg = report["configurations"]
    report["default_over_v1"] = cfg["default"]["cd_l1"] / cfg["v1"]["cd_l1"]
    for name, c in cfg.items():
        sp = "  ".join(f"{s} {v:.4f}" for s, v in c["per_species"].items())
        print(f"{name:8s} CD-L1 {c['cd_l1']:.5f} (n={c['n']})  {sp}")
    for name, v in report["baselines"].items():
        print(f"{name:8s} CD-L1 {v:.5f}")
    print(f"default / v1 = {report['default_over_v1']:.3f}")
    if a.json:
        Path(a.json).parent.mkdir(parents=True, exist_ok=True)
        tmp_json = Path(a.json).with_suffix(".tmp")
        tmp_json.write_text(json.dumps(report, indent=1))
        os.replace(tmp_json, a.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())

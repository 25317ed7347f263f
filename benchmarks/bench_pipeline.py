"""Photo → USD speed on this machine (issue 13): the before (a git revision) and after (the working tree) measured
in one invocation, beside a fixed GEMM workload timed in the same run (the scale for a noisy, shared machine).

    .venv/bin/python benchmarks/bench_pipeline.py --photos ../shared/photos [--n 8] [--before HEAD]
        [--repeats 1] [--json benchmarks/out/bench_pipeline.json]

Reported, for each of ``before`` and ``after`` (each a source snapshot run through PYTHONPATH, so edits of the
working tree during the benchmark cannot change it; ``before`` is the working tree with ISSUE13_FILES taken from
the --before revision):
  gemm_s       median wall of a fixed float32 GEMM workload (numpy 1024³ × 8), timed before, between and after;
  cli_s        wall of `pipeline --help`, `pipeline status`, `pipeline explain IMG` and whether each imported torch;
  cold_s       wall of one fresh `pipeline run examples/chelsea_cat.png` process (fresh artifacts dir), per-stage
               seconds from its --json;
  batch_s_per_photo  one `pipeline run` process over the first --n photos of --photos (fresh artifacts dir);
  warm_stages  (after only) each stage recomputed alone (`--only S --force S`) in a process that has already
               run the photo once (imports and models warm): seconds and the cProfile top functions by own time.
The photos are read in place (research-only data: never copied into the repository).
Everything runs with the machine's default thread count (both cores), as a user would.
"""
from __future__ import annotations

import argparse
import cProfile
import io
import json
import os
import pstats
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CAT = ROOT / "examples" / "chelsea_cat.png"


def gemm_seconds(rounds: int = 3) -> float:
    """Median wall of 8 float32 1024³ GEMMs (numpy's BLAS), the run's speed scale."""
    import numpy as np

    a = np.random.default_rng(0).standard_normal((1024, 1024), dtype=np.float32)
    b = a.T.copy()
    a @ b  # warm
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(8):
            a @ b
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


# The files issue 13 changed: "before" is the working tree with these as they are at --before (absent there:
# removed), so the comparison isolates this work from others' uncommitted changes in the same tree.
ISSUE13_FILES = ("model/efficientnet.py", "model/lite0.py", "model/flow.py", "model/animallift_model.py",
                 "stages/texture_flow.py", "animallift/canon/uv_raster.py", "animallift/coat/photo_coat.py",
                 "animallift/coat/candidates.py", "animallift/coat/candidate_curves.npz",
                 "animallift/photo/mask.py", "animallift/synth/render/render.py", "animallift/synth/render/strands.py",
                 "animallift/synth/render/shading.py", "animallift/synth/noise.py", "animallift/synth/texture.py",
                 "animallift/canon/morphology.py", "configs/pipeline_flow_texture.yaml")


def snapshot(dest: Path, rev: str | None, revert: tuple[str, ...] = ISSUE13_FILES) -> Path:
    """Importable copy of the working tree (animallift + stages/ + model/ in place, configs, pipeline.yaml); with
    ``rev``, the ``revert`` files are taken from git ``rev`` (`git show`, the index untouched) or removed."""
    src = dest / "src"
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for d in ("animallift", "stages", "model", "configs"):
        shutil.copytree(ROOT / d, src / d, ignore=ignore)
    shutil.copy(ROOT / "pipeline.yaml", src / "pipeline.yaml")
    if rev is not None:
        for rel in revert:
            old = subprocess.run(["git", "-C", str(ROOT), "show", f"{rev}:{rel}"], capture_output=True)
            if old.returncode == 0:
                (src / rel).write_bytes(old.stdout)
            else:
                (src / rel).unlink(missing_ok=True)
    shutil.move(str(src / "stages"), str(src / "animallift" / "stages"))
    shutil.move(str(src / "model"), str(src / "animallift" / "model"))
    # byte-compile now: a user's second and later runs do not pay for compiling the sources
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(src / "animallift")], check=True)
    return src


def _env(src: Path) -> dict:
    return dict(os.environ, PYTHONPATH=str(src), PIPELINE_ARTIFACTS=str(src.parent / "art_default"))


def _cli(src: Path, args: list[str], cwd: Path, check: bool = True, importtime: bool = False):
    cmd = [sys.executable] + (["-X", "importtime"] if importtime else []) + ["-m", "animallift.cli", *args]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=_env(src))
    wall = time.perf_counter() - t0
    if check and out.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed ({out.returncode}):\n{out.stderr[-3000:]}")
    return wall, out


def _check_imports_from(src: Path) -> None:
    out = subprocess.run([sys.executable, "-c", "import animallift.stages, animallift.model, animallift;"
                          "print(animallift.__file__)"], capture_output=True, text=True, env=_env(src),
                         cwd=src.parent)
    if not out.stdout.strip().startswith(str(src)):
        raise SystemExit(f"snapshot {src} is not what Python imports: {out.stdout} {out.stderr}")


def bench_cli(src: Path, work: Path) -> dict:
    res = {}
    for name, args in (("help", ["--help"]), ("status", ["status"]), ("explain", ["explain", str(CAT)])):
        wall, out = _cli(src, args, work, check=False, importtime=True)
        res[name] = {"wall_s": round(wall, 3), "imports_torch": " torch\n" in out.stderr.replace("| torch", " torch"),
                     "rc": out.returncode}
    return res


def bench_cold(src: Path, work: Path, tag: str) -> dict:
    art = work / f"art_cold_{tag}"
    wall, out = _cli(src, ["run", str(CAT), "-o", str(work / f"out_{tag}"), "--artifacts", str(art), "--json",
                           "--pipeline", str(src / "pipeline.yaml")], work)
    shutil.rmtree(art, ignore_errors=True)
    stages = json.loads(out.stdout)["stages"]
    return {"wall_s": round(wall, 2), "stages_s": {s["name"]: s["seconds"] for s in stages},
            "computed": sorted(s["name"] for s in stages if s["status"] == "computed")}


def bench_batch(src: Path, work: Path, photos: list[Path], tag: str) -> dict:
    art = work / f"art_batch_{tag}"
    wall, out = _cli(src, ["run", *map(str, photos), "-o", str(work / f"outb_{tag}"), "--artifacts", str(art),
                           "--json", "--pipeline", str(src / "pipeline.yaml")], work, check=False)
    shutil.rmtree(art, ignore_errors=True)
    try:
        res = json.loads(out.stdout)
        res = res if isinstance(res, list) else [res]
        failed = sum(1 for r in res if any(s.get("status") == "failed" for s in r.get("stages", [])))
    except json.JSONDecodeError:
        failed = None
    return {"photos": len(photos), "wall_s": round(wall, 2), "s_per_photo": round(wall / len(photos), 2),
            "rc": out.returncode, "failed_photos": failed}


_WARM = r"""
import cProfile, io, json, pstats, sys, time, contextlib
from animallift.cli import main
cat, art, out, pipe = sys.argv[1:5]
with contextlib.redirect_stdout(io.StringIO()):
    main(["run", cat, "-o", out, "--artifacts", art, "--pipeline", pipe])
res = {}
for stage in sys.argv[5:]:
    pr = cProfile.Profile()
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        pr.enable(); t0 = time.perf_counter()
        main(["run", cat, "-o", out, "--artifacts", art, "--pipeline", pipe, "--only", stage, "--force", stage,
              "--json"])
        wall = time.perf_counter() - t0; pr.disable()
    st = json.loads(buf.getvalue())["stages"]
    s = io.StringIO(); pstats.Stats(pr, stream=s).sort_stats("tottime").print_stats(8)
    top = [l.strip() for l in s.getvalue().splitlines() if l.strip() and l.strip()[0].isdigit()][:8]
    res[stage] = {"stage_s": next(x["seconds"] for x in st if x["name"] == stage), "process_call_s": round(wall, 3),
                  "top_tottime": [" ".join(l.split()[1:2] + l.split()[5:]) for l in top]}
print(json.dumps(res))
"""


def bench_warm(src: Path, work: Path) -> dict:
    stages = ["recognize", "encode", "geometry", "fur", "texture", "strand_rebuild", "usd_export"]
    out = subprocess.run([sys.executable, "-c", _WARM, str(CAT), str(work / "art_warm"), str(work / "out_warm"),
                          str(src / "pipeline.yaml"), *stages], capture_output=True, text=True, cwd=work,
                         env=_env(src))
    if out.returncode != 0:
        raise SystemExit(f"warm profile failed:\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--photos", type=Path, required=True, help="folder of devset photos (read in place)")
    ap.add_argument("--n", type=int, default=8)
    ap.add_argument("--before", default="HEAD", help="git revision measured as 'before' ('' to skip)")
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--json", type=Path, default=ROOT / "benchmarks" / "out" / "bench_pipeline.json")
    args = ap.parse_args()
    photos = sorted(p for p in args.photos.resolve().iterdir() if p.suffix.lower() in (".jpg", ".jpeg", ".png"))[:args.n]
    results: dict = {"cpus": os.cpu_count(), "photos": [p.name for p in photos], "gemm_s": []}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        trees = {"after": snapshot(tmp / "after", None)}
        if args.before:
            trees["before"] = snapshot(tmp / "before", args.before)
        for src in trees.values():
            _check_imports_from(src)
        results["gemm_s"].append(round(gemm_seconds(), 4))
        for tag, src in trees.items():
            results[tag] = {"cli": bench_cli(src, tmp), "cold": [], "batch": []}
        for r in range(args.repeats):  # interleaved, so a disturbed stretch of the machine hits both
            for tag, src in trees.items():
                results[tag]["cold"].append(bench_cold(src, tmp, f"{tag}{r}"))
            results["gemm_s"].append(round(gemm_seconds(), 4))
            for tag, src in trees.items():
                results[tag]["batch"].append(bench_batch(src, tmp, photos, f"{tag}{r}"))
            results["gemm_s"].append(round(gemm_seconds(), 4))
        results["after"]["warm_stages"] = bench_warm(trees["after"], tmp)
        results["gemm_s"].append(round(gemm_seconds(), 4))
    g = statistics.median(results["gemm_s"])
    results["gemm_median_s"] = g
    for tag in trees:
        cold = statistics.median(c["wall_s"] for c in results[tag]["cold"])
        batch = statistics.median(b["s_per_photo"] for b in results[tag]["batch"])
        results[tag]["summary"] = {"cold_wall_s": cold, "batch_s_per_photo": batch,
                                   "cold_over_gemm": round(cold / g, 1), "batch_over_gemm": round(batch / g, 1)}
    text = json.dumps(results, indent=1)
    print(text)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    tmpf = args.json.with_suffix(".tmp")
    tmpf.write_text(text + "\n")
    os.replace(tmpf, args.json)


if __name__ == "__main__":
    main()

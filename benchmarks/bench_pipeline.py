"""Photo → USD speed on this machine (issues 13, 25): the before (a git revision) and after (the working tree)
measured in one invocation, beside fixed GEMM workloads timed in the same run (the scale for a noisy, shared machine).

    .venv/bin/python benchmarks/bench_pipeline.py --photos ../shared/photos [--n 8] [--before HEAD] [--whole-tree]
        [--repeats 1] [--threads N] [--workers 2,1] [--fresh-cache] [--no-batch] [--no-warm]
        [--json benchmarks/out/bench_pipeline.json]

Reported, for each of ``before`` and ``after`` (each a source snapshot run through PYTHONPATH, so edits of the
working tree during the benchmark cannot change it; ``before`` is the working tree with ISSUE13_FILES taken from
the --before revision, or with --whole-tree the revision's animallift/, stages/, model/, configs/ and pipeline.yaml):
  gemm_s       median wall of a fixed float32 GEMM workload (numpy 1024³ × 8), timed before, between and after;
  gemm25       issue 25's scale: 60 float32 1024³ matrix products (torch.mm) on 2 threads, wall and CPU seconds
               (reference machine: 1.08 s wall), timed at the same points;
  cli_s        wall of `pipeline --help`, `pipeline status`, `pipeline explain IMG` and whether each imported torch;
  cold_s       wall and CPU seconds (user + system of the child process, all its threads) of one fresh
               `pipeline run examples/chelsea_cat.png` process (fresh artifacts dir), per-stage seconds from its --json;
  cold_fresh_cache  (--fresh-cache) the same with a fresh ANIMALLIFT_CACHE: the first run of this code on a machine
               (the code digests' parse facts are kept there across stores, engine/keys.py);
  batch        one `pipeline run` process over the first --n photos of --photos (fresh artifacts dir), once per
               --workers value: wall and CPU seconds per photo;
  *_outputs_identical  every output file (animal.usdc, asset.json, preview.png, textures) compared by sha256
               across trees and runs (cold) and across trees and --workers values (batch);
  load_*       the 1-minute load average at the start and end of each run (a shared machine: wall measures it);
  warm_stages  (after only) each stage recomputed alone (`--only S --force S`) in a process that has already
               run the photo once (imports and models warm): seconds and the cProfile top functions by own time.
The photos are read in place (research-only data: never copied into the repository).
Everything runs with the machine's default thread count (both cores), as a user would, unless --threads N sets
OMP_NUM_THREADS for the pipeline processes. On a shared, loaded machine use --threads 1 and read the CPU seconds:
idle OpenMP threads spin, so with 2 threads a loaded machine books several times the work as CPU time.
"""
from __future__ import annotations

import argparse
import cProfile
import io
import json
import os
import pstats
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CAT = ROOT / "examples" / "chelsea_cat.png"
GEMM25_REFERENCE_S = 1.08
"""Issue 25's reference machine: its 60 × 1024³ float32 GEMMs on 2 threads took 1.08 s."""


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


def gemm25() -> dict:
    """Issue 25's speed scale: wall and CPU seconds of 60 float32 1024³ products on 2 torch threads."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(2)
    try:
        g = torch.Generator().manual_seed(0)
        a, b = torch.randn(1024, 1024, generator=g), torch.randn(1024, 1024, generator=g)
        torch.mm(a, b)  # warm
        c0, t0 = time.process_time(), time.perf_counter()
        for _ in range(60):
            torch.mm(a, b)
        return {"wall_s": round(time.perf_counter() - t0, 3), "cpu_s": round(time.process_time() - c0, 3)}
    finally:
        torch.set_num_threads(threads)


def _scales(results: dict) -> None:
    results["gemm_s"].append(round(gemm_seconds(), 4))
    results["gemm25"].append(gemm25())


# The files issue 13 changed: "before" is the working tree with these as they are at --before (absent there:
# removed), so the comparison isolates this work from others' uncommitted changes in the same tree.
ISSUE13_FILES = ("model/efficientnet.py", "model/lite0.py", "model/flow.py", "model/animallift_model.py",
                 "stages/texture_flow.py", "animallift/canon/uv_raster.py", "animallift/coat/photo_coat.py",
                 "animallift/coat/candidates.py", "animallift/coat/candidate_curves.npz",
                 "animallift/photo/mask.py", "animallift/synth/render/render.py", "animallift/synth/render/strands.py",
                 "animallift/synth/render/shading.py", "animallift/synth/noise.py", "animallift/synth/texture.py",
                 "animallift/canon/morphology.py", "configs/pipeline_flow_texture.yaml")


_TREE = ("animallift", "stages", "model", "configs", "pipeline.yaml")


def snapshot(dest: Path, rev: str | None, revert: tuple[str, ...] = ISSUE13_FILES, whole_tree: bool = False) -> Path:
    """Importable copy of the working tree (animallift + stages/ + model/ in place, configs, pipeline.yaml); with
    ``rev``, the ``revert`` files are taken from git ``rev`` (`git show`, the index untouched) or removed; with
    ``whole_tree`` the copy is git ``rev``'s tree of those folders instead (`git archive`)."""
    src = dest / "src"
    if rev is not None and whole_tree:
        src.mkdir(parents=True)
        tar = subprocess.run(["git", "-C", str(ROOT), "archive", rev, *_TREE], capture_output=True, check=True)
        subprocess.run(["tar", "-x", "-C", str(src)], input=tar.stdout, check=True)
        rev = None
    else:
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


THREADS: dict = {"n": None}
"""--threads: OMP_NUM_THREADS of the pipeline processes (None: the machine's default)."""


def _env(src: Path, cache: Path | None = None) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src), PIPELINE_ARTIFACTS=str(src.parent / "art_default"))
    if THREADS["n"]:
        env["OMP_NUM_THREADS"] = str(THREADS["n"])
    if cache is not None:
        env["ANIMALLIFT_CACHE"] = str(cache)
    return env


def _fresh_cache(work: Path, tag: str) -> Path:
    """An ANIMALLIFT_CACHE that knows nothing of the code (no code facts) but holds the user's built template
    (rebuilding it is a one-off of installation, not of a run)."""
    cache = work / f"cache_{tag}"
    user = Path(os.environ.get("ANIMALLIFT_CACHE") or Path.home() / ".cache" / "animallift") / "template"
    if user.is_dir():
        shutil.copytree(user, cache / "template", dirs_exist_ok=True)
    else:
        cache.mkdir(parents=True, exist_ok=True)
    return cache


RUN_RECORDS = ("report.json", ".animallift-output")
"""Files of an output folder that record the run (paths, cache keys, seconds; the marker lists report.json's
digest), not the asset: left out of the byte comparison."""


def _digests(folder: Path) -> dict[str, str]:
    """relative path -> sha256 of every asset file under ``folder`` (animal.usdc, asset.json, preview.png,
    textures; not :data:`RUN_RECORDS`)."""
    import hashlib

    return {f.relative_to(folder).as_posix(): hashlib.sha256(f.read_bytes()).hexdigest()
            for f in sorted(folder.rglob("*")) if f.is_file() and f.name not in RUN_RECORDS}


def _load() -> float:
    return round(os.getloadavg()[0], 2)


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _cli(src: Path, args: list[str], cwd: Path, check: bool = True, importtime: bool = False,
         cache: Path | None = None):
    cmd = [sys.executable] + (["-X", "importtime"] if importtime else []) + ["-m", "animallift.cli", *args]
    t0, c0 = time.perf_counter(), _children_cpu()
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=_env(src, cache))
    wall = time.perf_counter() - t0
    out.cpu_s = round(_children_cpu() - c0, 2)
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


def bench_cold(src: Path, work: Path, tag: str, fresh_cache: bool = False) -> dict:
    """One fresh-store `pipeline run` of the cat; ``fresh_cache``: also a fresh ANIMALLIFT_CACHE (the first
    run of this code on the machine: no code facts kept)."""
    art, out_dir = work / f"art_cold_{tag}", work / f"out_{tag}"
    load = _load()
    wall, out = _cli(src, ["run", str(CAT), "-o", str(out_dir), "--artifacts", str(art), "--json",
                           "--pipeline", str(src / "pipeline.yaml")], work,
                     cache=_fresh_cache(work, tag) if fresh_cache else None)
    shutil.rmtree(art, ignore_errors=True)
    stages = json.loads(out.stdout)["stages"]
    return {"wall_s": round(wall, 2), "cpu_s": out.cpu_s, "load_before": load, "load_after": _load(),
            "fresh_cache": fresh_cache, "stages_s": {s["name"]: s["seconds"] for s in stages},
            "computed": sorted(s["name"] for s in stages if s["status"] == "computed"),
            "outputs": _digests(out_dir)}


def bench_batch(src: Path, work: Path, photos: list[Path], tag: str, workers: int | None = None) -> dict:
    """One `pipeline run` process over ``photos`` (fresh store), ``--workers`` as given (None: the default)."""
    art, out_dir = work / f"art_batch_{tag}", work / f"outb_{tag}"
    load = _load()
    wall, out = _cli(src, ["run", *map(str, photos), "-o", str(out_dir), "--artifacts", str(art),
                           "--json", "--pipeline", str(src / "pipeline.yaml"),
                           *(["--workers", str(workers)] if workers else [])], work, check=False)
    shutil.rmtree(art, ignore_errors=True)
    try:
        res = json.loads(out.stdout)
        res = res if isinstance(res, list) else [res]
        failed = sum(1 for r in res if any(s.get("status") == "failed" for s in r.get("stages", [])))
    except json.JSONDecodeError:
        failed = None
    return {"photos": len(photos), "workers": workers, "wall_s": round(wall, 2),
            "s_per_photo": round(wall / len(photos), 2), "cpu_s": out.cpu_s,
            "cpu_s_per_photo": round(out.cpu_s / len(photos), 2), "load_before": load, "load_after": _load(),
            "rc": out.returncode, "failed_photos": failed, "outputs": _digests(out_dir) if out_dir.is_dir() else {}}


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
    ap.add_argument("--whole-tree", action="store_true",
                    help="'before' is the revision's whole source tree (not the tree with ISSUE13_FILES reverted)")
    ap.add_argument("--threads", type=int, default=None, help="OMP_NUM_THREADS of the pipeline processes")
    ap.add_argument("--no-warm", action="store_true", help="skip the warm per-stage profile")
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--workers", default="",
                    help="comma-separated --workers values of the batch runs (e.g. 2,1); empty: the default")
    ap.add_argument("--no-batch", action="store_true", help="skip the batch runs")
    ap.add_argument("--fresh-cache", action="store_true",
                    help="also time each tree's cold run with a fresh ANIMALLIFT_CACHE (no code facts kept)")
    ap.add_argument("--json", type=Path, default=ROOT / "benchmarks" / "out" / "bench_pipeline.json")
    args = ap.parse_args()
    THREADS["n"] = args.threads
    workers = [int(w) for w in args.workers.split(",") if w.strip()] or [None]
    photos = sorted(p for p in args.photos.resolve().iterdir() if p.suffix.lower() in (".jpg", ".jpeg", ".png"))[:args.n]
    results: dict = {"cpus": os.cpu_count(), "threads": args.threads, "photos": [p.name for p in photos],
                     "gemm_s": [], "gemm25": [], "load_start": _load()}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        trees = {"after": snapshot(tmp / "after", None)}
        if args.before:
            trees["before"] = snapshot(tmp / "before", args.before, whole_tree=args.whole_tree)
        for src in trees.values():
            _check_imports_from(src)
        _scales(results)
        for tag, src in trees.items():
            results[tag] = {"cli": bench_cli(src, tmp), "cold": [], "cold_fresh_cache": [], "batch": []}
        for r in range(args.repeats):  # interleaved, so a disturbed stretch of the machine hits both
            for tag, src in trees.items():
                results[tag]["cold"].append(bench_cold(src, tmp, f"{tag}{r}"))
                if args.fresh_cache:
                    results[tag]["cold_fresh_cache"].append(bench_cold(src, tmp, f"{tag}{r}f", fresh_cache=True))
            _scales(results)
            for w in ([] if args.no_batch else workers):
                for tag, src in trees.items():
                    results[tag]["batch"].append(bench_batch(src, tmp, photos, f"{tag}{r}w{w}", w))
                _scales(results)
        if not args.no_warm:
            results["after"]["warm_stages"] = bench_warm(trees["after"], tmp)
            _scales(results)
    g = statistics.median(results["gemm_s"])
    g25 = statistics.median(x["wall_s"] for x in results["gemm25"])
    g25_cpu = statistics.median(x["cpu_s"] for x in results["gemm25"])
    results["gemm_median_s"], results["gemm25_median"] = g, {"wall_s": g25, "cpu_s": g25_cpu}
    results["load_end"] = _load()
    # the outputs a user gets must not depend on the tree (byte-identical before/after) nor on --workers
    runs = [(tag, c["outputs"]) for tag in trees for c in results[tag]["cold"] + results[tag]["cold_fresh_cache"]]
    results["cold_outputs_identical"] = all(o == runs[0][1] for _, o in runs)
    batches = [b["outputs"] for tag in trees for b in results[tag]["batch"]]
    results["batch_outputs_identical"] = all(o == batches[0] for o in batches) if batches else None
    for tag in trees:
        for run in results[tag]["cold"] + results[tag]["cold_fresh_cache"] + results[tag]["batch"]:
            run["outputs"] = len(run["outputs"])  # the digests were compared above; keep the JSON short
        cold = statistics.median(c["wall_s"] for c in results[tag]["cold"])
        cold_cpu = statistics.median(c["cpu_s"] for c in results[tag]["cold"])
        # issue 25's normalisation: seconds scaled to the reference machine, where the GEMM took 1.08 s
        k = GEMM25_REFERENCE_S / g25
        summary = {"cold_wall_s": cold, "cold_cpu_s": cold_cpu, "cold_over_gemm": round(cold / g, 1),
                   "cold_wall_at_reference_s": round(cold * k, 2)}
        if results[tag]["cold_fresh_cache"]:
            summary["cold_fresh_cache_cpu_s"] = statistics.median(c["cpu_s"] for c in results[tag]["cold_fresh_cache"])
        for w in workers:
            runs_w = [b for b in results[tag]["batch"] if b["workers"] == w]
            if runs_w:
                batch = statistics.median(b["s_per_photo"] for b in runs_w)
                summary[f"batch_workers_{w or 'default'}"] = {
                    "s_per_photo": batch, "cpu_s_per_photo": statistics.median(b["cpu_s_per_photo"] for b in runs_w),
                    "over_gemm": round(batch / g, 1), "s_per_photo_at_reference": round(batch * k, 2)}
        results[tag]["summary"] = summary
    text = json.dumps(results, indent=1)
    print(text)
    from animallift.atomic import atomic_write_text  # here, not at the top: the timed trees import their own

    atomic_write_text(args.json, text + "\n")


if __name__ == "__main__":
    main()

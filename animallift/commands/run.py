"""``pipeline run IMAGE…``: run the pipeline DAG (cached per stage) and write the asset, preview and report.

IMAGE may be a file, a folder (its images, sorted) or a glob pattern. Every photo is checked first
(:func:`animallift.imaging.load_image`); a bad one gets one line on stderr and the others still run; the exit
code is 0 when every image produced its asset, 2 when only bad inputs failed (each named with its fix), 1
when a stage failed unexpectedly (with its traceback and the command that resumes).
"""
from __future__ import annotations

import glob
import json
import os
import re
import shlex
import sys
import time
from pathlib import Path

from animallift.engine.cli_support import add_spec_args, open_spec, open_store

IMAGE_SUFFIXES = (".jpg", ".jpeg", ".png", ".tif", ".tiff", ".exr", ".webp")
_ADDRESS = re.compile(r"^([a-z]+://\S+|[\w.-]+:\d+)$")


def register(subparsers) -> None:
    p = subparsers.add_parser("run", help="photo(s) -> rigged USD asset (cached per stage)",
                              description="Run pipeline.yaml on one or more images (files, folders or globs). "
                                          "Every stage is cached under the artifacts directory by a key of "
                                          "everything it depends on.")
    p.add_argument("images", nargs="+", metavar="IMAGE")
    p.add_argument("-o", "--out", default="out", metavar="OUT", help="output directory (OUT/<image stem>/)")
    add_spec_args(p)
    p.add_argument("--only", action="append", default=[], metavar="S", help="run only stage S (repeatable)")
    p.add_argument("--from", dest="from_", metavar="S", help="stage S and everything downstream of it")
    p.add_argument("--until", metavar="S", help="stage S and everything it depends on")
    p.add_argument("--force", action="append", default=[], metavar="S", help="recompute S even if cached")
    p.add_argument("--dry", action="store_true", help="print what would be computed; run nothing")
    p.add_argument("--scheduler", metavar="ADDR", default=None,
                   help="sync | threads | local (a LocalCluster) | a dask scheduler address; default: sync "
                        "(images one after the other in this process, the model loaded once)")
    p.add_argument("--json", action="store_true", help="print one JSON object (a list for several images)")
    p.set_defaults(func=main)


def check_scheduler(value: str | None) -> str:
    from animallift.engine.errors import SpecError

    if value is None or value in ("sync", "threads", "local") or _ADDRESS.match(value):
        return value or "sync"
    raise SpecError(f"--scheduler {value!r}: expected sync, threads, local or a dask scheduler address "
                    f"(tcp://host:port)")


def expand_images(args_images: list[str]) -> tuple[list[str], list[str]]:
    """(image paths, one-line errors): folders give their images (sorted), globs their matches."""
    paths, errors = [], []
    for arg in args_images:
        p = Path(arg)
        if p.is_dir():
            found = sorted(str(f) for f in p.iterdir() if f.suffix.lower() in IMAGE_SUFFIXES and f.is_file())
            if not found:
                errors.append(f"folder '{arg}' holds no images ({', '.join(IMAGE_SUFFIXES)}); give photo files "
                              f"or a folder of photos")
            paths += found
        elif not p.exists() and glob.has_magic(arg):
            found = sorted(f for f in glob.glob(arg) if Path(f).is_file())
            if not found:
                errors.append(f"pattern '{arg}' matches no file; check it")
            paths += found
        else:
            paths.append(arg)
    return paths, errors


def check_images(paths: list[str]) -> tuple[list[str], list[str]]:
    """(readable photos, one-line errors): every photo decoded once with the pipeline's checks."""
    from animallift.errors import AnimalLiftError
    from animallift.imaging import load_image

    good, errors = [], []
    for path in paths:
        try:
            load_image(path)
            good.append(path)
        except AnimalLiftError as exc:
            errors.append(str(exc))
    return good, errors


def pin_threads() -> None:
    """Run every torch stage single-threaded, in this process and in dask workers (they inherit the
    environment): float reductions depend on the thread count, so without this a stage that runs before the
    model stages pin torch to 1 thread (recognize) writes other bytes under the same key depending on the
    machine and on which image came first."""
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(1)


def main(args) -> int:
    from animallift.engine.plan import Selection
    from animallift.engine.runner import run

    pin_threads()
    scheduler = check_scheduler(args.scheduler)
    spec = open_spec(args)
    store = open_store(args)
    sel = Selection(tuple(args.only), args.from_, args.until, tuple(args.force))
    sel.resolve(spec)  # flag errors before any image is read
    paths, errors = expand_images(args.images)
    images, bad = check_images(paths)
    errors += bad
    for e in errors:
        print(f"error: {e}", file=sys.stderr)
    if not images:
        return 2
    if args.dry:
        return _dry(spec, store, sel, args, images) or (2 if errors else 0)
    live = not args.json
    t0, n = time.perf_counter(), len(images)

    def on_image(i: int, res) -> None:
        if not live:
            return
        if (warning := asset_warning(res)) is not None:  # e.g. no dog/cat/... recognised: one line, not an error
            print(f"warning: {res.image}: {warning}", file=sys.stderr, flush=True)
        counts = {}
        for r in res.records.values():
            counts[r.status] = counts.get(r.status, 0) + 1
        summary = ", ".join(f"{v} {k}" for k, v in counts.items()) or "nothing to do"
        state = "failed" if not res.ok else "done"
        where = Path(res.outputs["report"]).parent if res.outputs.get("report") else ""
        if sequential:
            for label, path in res.outputs.items():
                print(f"  {label:<15} {path}")
        if n > 1:
            print(f"[{i + 1}/{n}] {res.image}: {state} ({summary}) in {time.perf_counter() - t0:.1f} s"
                  + (f" -> {where}" if where else ""), flush=True)

    def on_record(rec) -> None:
        print(_line(rec), flush=True)

    def before_image(i: int) -> None:
        print(images[i] if n == 1 else f"[{i + 1}/{n}] {images[i]}", flush=True)

    sequential = scheduler == "sync"
    results = run(spec, images, store, selection=sel, scheduler=scheduler, out_dir=args.out, sequential=sequential,
                  on_record=on_record if live and sequential else None, before_image=before_image if live else None,
                  progress=live and scheduler not in ("sync", "threads"), on_image=on_image if live else None)
    if live and not sequential:
        for res in results:
            print(res.image)
            for rec in res.records.values():
                print(_line(rec))
            for label, path in res.outputs.items():
                print(f"  {label:<15} {path}")
    if args.json:
        data = [r.to_json() | ({"error": r.error} if r.error else {})
                | ({"warning": w} if (w := asset_warning(r)) is not None else {}) for r in results]
        print(json.dumps(data[0] if len(data) == 1 else data, indent=1))
    return _report_failures(args, results, bool(errors))


def _report_failures(args, results, had_bad_inputs: bool) -> int:
    internal = []
    for res in results:
        for note in res.notes:
            print(f"note: {note}", file=sys.stderr)
        if res.error:
            print(f"error: {res.error}", file=sys.stderr)
        by_reason: dict[str, list[str]] = {}  # one line per distinct problem (a full disk fails several stages)
        for rec in res.failed:
            if rec.user_error:
                by_reason.setdefault(rec.reason, []).append(rec.name)
            else:
                internal.append((res, rec))
        for reason, names in by_reason.items():
            what = f"stage {names[0]}" if len(names) == 1 else f"stages {', '.join(names)}"
            print(f"error: {res.image}: {what} failed: {reason}", file=sys.stderr)
    for res, rec in internal:
        print(f"error: {res.image}: stage {rec.name} failed: {rec.reason}", file=sys.stderr)
        if rec.error:
            print(rec.error.rstrip(), file=sys.stderr)
    if internal:
        failed = [r for r in results if any(not x.user_error for x in r.failed)]
        print("resume with: " + resume_command(args, failed), file=sys.stderr)
        return 1
    return 2 if had_bad_inputs or any(not r.ok for r in results) else 0


def asset_warning(res) -> str | None:
    """The warning the asset carries in its asset.json (the recognizer's "no animal found"), if any."""
    path = res.outputs.get("metadata")
    if not path:
        return None
    try:
        return json.loads(Path(path).read_text()).get("warning")
    except (OSError, ValueError):
        return None


def _line(rec) -> str:
    why = f"  ({rec.reason})" if rec.reason and rec.status != "failed" else ""
    return f"  {rec.name:<15} {rec.status:<9} {rec.seconds:8.2f} s  {rec.key[:12]}{why}"


def resume_command(args, failed: list) -> str:
    """The command that finishes the failed images: the same flags, the failed images only, and --force only
    for forced stages that did not recompute (those that did are stored; the others may still hold the old
    entry, which the rerun must not serve)."""
    images = [r.image for r in failed]
    originals = {str(Path(a).absolute()): a for a in args.images}
    parts = ["pipeline", "run", *[originals.get(i, i) for i in images], "-o", args.out]
    for flag, values in (("--set", args.overrides), ("--only", args.only)):
        for v in values:
            parts += [flag, v]
    for s in args.force:
        if any(r.records.get(s) is None or r.records[s].status != "computed" for r in failed):
            parts += ["--force", s]
    for flag, v in (("--from", args.from_), ("--until", args.until), ("--pipeline", args.pipeline),
                    ("--artifacts", args.artifacts), ("--scheduler", args.scheduler)):
        if v:
            parts += [flag, v]
    if args.json:
        parts.append("--json")
    return shlex.join(parts)


def _dry(spec, store, sel, args, images) -> int:
    from animallift.engine.plan import image_input, plan_image

    out = []
    for img in images:
        plan = plan_image(spec, image_input(img, store.digests), store, sel)
        rows = [{"name": p.name, "status": "would compute" if p.status == "compute" else p.status,
                 "reason": p.reason, "key": p.key} for p in plan.stages.values()]
        out.append({"image": img, "stages": rows})
    if args.json:
        print(json.dumps(out[0] if len(out) == 1 else out, indent=1))
        return 0
    for item in out:
        print(item["image"])
        for r in item["stages"]:
            why = f"  ({r['reason']})" if r["reason"] else ""
            print(f"  {r['name']:<15} {r['status']:<13} {r['key'][:12]}{why}")
    return 0

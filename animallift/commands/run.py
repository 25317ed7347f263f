"""``pipeline run IMAGE…``: run the pipeline DAG (cached per stage) and write the asset, preview and report."""
from __future__ import annotations

import json
import shlex
import sys

from animallift.engine.cli_support import add_spec_args, open_spec, open_store


def register(subparsers) -> None:
    p = subparsers.add_parser("run", help="photo(s) -> rigged USD asset (cached per stage)",
                              description="Run pipeline.yaml on one or more images. Every stage is cached under "
                                          "the artifacts directory by a key of everything it depends on.")
    p.add_argument("images", nargs="+", metavar="IMAGE")
    p.add_argument("-o", "--out", default="out", metavar="OUT", help="output directory (OUT/<image stem>/)")
    add_spec_args(p)
    p.add_argument("--only", action="append", default=[], metavar="S", help="run only stage S (repeatable)")
    p.add_argument("--from", dest="from_", metavar="S", help="stage S and everything downstream of it")
    p.add_argument("--until", metavar="S", help="stage S and everything it depends on")
    p.add_argument("--force", action="append", default=[], metavar="S", help="recompute S even if cached")
    p.add_argument("--dry", action="store_true", help="print what would be computed; run nothing")
    p.add_argument("--scheduler", metavar="ADDR", default=None,
                   help="sync | threads | local (a LocalCluster) | a dask scheduler address; "
                        "default: sync for one image, local for several")
    p.add_argument("--json", action="store_true", help="print one JSON object (a list for several images)")
    p.set_defaults(func=main)


def main(args) -> int:
    from animallift.engine.plan import Selection, image_input, plan_image
    from animallift.engine.runner import run

    spec = open_spec(args)
    store = open_store(args)
    sel = Selection(tuple(args.only), args.from_, args.until, tuple(args.force))
    if args.dry:
        return _dry(spec, store, sel, args)
    scheduler = args.scheduler or ("sync" if len(args.images) == 1 else "local")
    live = not args.json and len(args.images) == 1
    if live:
        print(args.images[0])
    results = run(spec, list(args.images), store, selection=sel, scheduler=scheduler, out_dir=args.out,
                  on_record=(lambda r: print(_line(r), flush=True)) if live else None,
                  progress=not args.json and scheduler not in ("sync", "threads"))
    if args.json:
        data = [r.to_json() for r in results]
        print(json.dumps(data[0] if len(data) == 1 else data, indent=1))
    else:
        for res in results:
            if not live:
                print(res.image)
                for rec in res.records.values():
                    print(_line(rec))
            for label, path in res.outputs.items():
                print(f"  {label:<15} {path}")
    failed = [r for r in results if r.failed]
    for res in failed:
        for rec in res.failed:
            print(f"error: {res.image}: stage {rec.name} failed: {rec.reason}", file=sys.stderr)
            if rec.error:
                print(rec.error.rstrip(), file=sys.stderr)
    if failed:
        user_only = all(rec.user_error for res in failed for rec in res.failed)
        label = "fix the input named above, then rerun: " if user_only else "resume with: "
        print(label + resume_command(args, [r.image for r in failed]), file=sys.stderr)
        return 2 if user_only else 1
    return 0


def _line(rec) -> str:
    why = f"  ({rec.reason})" if rec.reason and rec.status != "failed" else ""
    return f"  {rec.name:<15} {rec.status:<9} {rec.seconds:8.2f} s  {rec.key[:12]}{why}"


def resume_command(args, images: list[str]) -> str:
    """The same command for the failed images, without --force (forced stages that finished are stored)."""
    parts = ["pipeline", "run", *images, "-o", args.out]
    for flag, values in (("--set", args.overrides), ("--only", args.only)):
        for v in values:
            parts += [flag, v]
    for flag, v in (("--from", args.from_), ("--until", args.until), ("--pipeline", args.pipeline),
                    ("--artifacts", args.artifacts), ("--scheduler", args.scheduler)):
        if v:
            parts += [flag, v]
    return shlex.join(parts)


def _dry(spec, store, sel, args) -> int:
    from animallift.engine.plan import image_input, plan_image

    out = []
    for img in args.images:
        plan = plan_image(spec, image_input(img), store, sel)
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

"""``pipeline clean``: remove leftovers, corrupt entries and (on request) unreferenced or all entries."""
from __future__ import annotations

import os
import shutil
import time
import uuid

from animallift.engine.cli_support import add_cache_args, human_bytes, open_store

_LEFTOVER_AGE_S = 3600  # a younger temp dir may belong to a run in progress


def register(subparsers) -> None:
    p = subparsers.add_parser("clean", help="remove leftovers, corrupt and (optionally) unused cache entries",
                              description="Default: temp dirs older than an hour and corrupt entries. "
                                          "--unreferenced: also entries no image's last run uses. "
                                          "--stage S: every entry of S. --all: the whole cache.")
    add_cache_args(p)
    p.add_argument("--stage", action="append", default=[], metavar="S", help="remove every entry of stage S")
    p.add_argument("--unreferenced", action="store_true", help="remove entries not used by any last run")
    p.add_argument("--all", action="store_true", help="remove the whole cache")
    p.add_argument("--dry", action="store_true", help="list what would be removed")
    p.set_defaults(func=main)


def _size(path) -> int:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file()) if path.is_dir() else 0


def _remove(p) -> None:
    """Rename aside first, so a concurrent reader sees an entry either whole or absent, never half-deleted."""
    if not p.is_dir():
        p.unlink(missing_ok=True)
        return
    trash = p.parent / f".trash-{uuid.uuid4().hex}"
    try:
        os.rename(p, trash)
    except OSError:
        trash = p
    shutil.rmtree(trash, ignore_errors=True)


def main(args) -> int:
    store = open_store(args)
    if not store.root.is_dir():
        print(f"cache {store.root} does not exist; nothing to clean")
        return 0
    victims = []
    if args.all:
        victims = [p for p in store.root.iterdir()]
    else:
        now = time.time()
        victims += [p for p in store.leftovers() if args.stage or now - p.stat().st_mtime > _LEFTOVER_AGE_S]
        used = {(s, k) for r in store.runs() for s, k in r.get("stages", {}).items()}
        for stage in store.stages():
            for key in store.keys(stage):
                entry, _ = store.check(stage, key)
                if entry is None or stage in args.stage or (args.unreferenced and (stage, key) not in used):
                    victims.append(store.entry_dir(stage, key))
    freed = 0
    for p in victims:
        size = _size(p) if p.is_dir() else p.stat().st_size
        freed += size
        print(f"{'would remove' if args.dry else 'removed'} {p} ({human_bytes(size)})")
        if not args.dry:
            _remove(p)
    print(f"{'would free' if args.dry else 'freed'} {human_bytes(freed)} in {len(victims)} path(s)")
    return 0

"""``pipeline doctor``: report (and with ``--repair`` remove) what killed runs left behind.

Looks at the artifacts store — is it ours (marker, or the layout of a store from before the marker), its
temporary ``.tmp-/.scratch-/.trash-`` folders and half-written files with their owner process alive or gone,
corrupt entries, paths that are not ours — and at each ``-o OUT`` folder: hidden ``.<stem>.al-partial-*`` /
``.al-old-*`` copies of interrupted publishes. ``--repair`` removes only leftovers whose owner is gone (or,
without an owner token, older than an hour) and only inside folders of ours; corrupt entries and unknown paths
are reported, never removed here (``pipeline clean`` removes corrupt entries). Exit code 0 when nothing is
left to repair, 1 when leftovers remain (so scripts can check), 2 when the folder is not ours.
"""
from __future__ import annotations

from pathlib import Path

from animallift.engine.cli_support import add_cache_args, human_bytes, open_store


def register(subparsers) -> None:
    p = subparsers.add_parser("doctor", help="report (--repair: remove) leftovers of killed runs",
                              description="Check the artifacts store and output folders for what interrupted "
                                          "runs left behind; --repair removes leftovers of dead runs only.")
    add_cache_args(p)
    p.add_argument("-o", "--out", action="append", default=[], metavar="OUT",
                   help="also check this output folder of `pipeline run -o` (repeatable; default: ./out if present)")
    p.add_argument("--repair", action="store_true", help="remove leftovers whose owner process is gone")
    p.set_defaults(func=main)


def _size(p: Path) -> int:
    try:
        return sum(f.lstat().st_size for f in p.rglob("*") if f.is_file()) if p.is_dir() else p.lstat().st_size
    except OSError:
        return 0


def main(args) -> int:
    import shutil

    from animallift.engine import owner
    from animallift.engine.runner import hidden_leftovers

    store = open_store(args)
    kind = store.require_ours()
    remaining = 0
    print(f"cache {store.root}: " + {"store": "artifacts store", "legacy": "artifacts store from before the "
                                     "marker (adopted on the next write)", "empty": "empty"}[kind])
    if kind != "empty":
        dead = set(store.dead_leftovers())
        for p in store.leftovers():
            state = "dead run" if p in dead else "live run (or too recent to tell)"
            print(f"  leftover {p} ({human_bytes(_size(p))}, {state})")
        corrupt = [(s, k, r) for s in store.stages() for k in store.keys(s)
                   for e, r in [store.check(s, k)] if e is None]
        for s, k, reason in corrupt:
            print(f"  corrupt entry {s}/{k[:12]}: {reason} (`pipeline clean` removes it)")
        for p in store.unknown():
            print(f"  not ours (left alone): {p}")
        if args.repair and dead:
            if kind == "legacy":
                store.prepare_write()
            gone = store.reap()
            print(f"  removed {len(gone)} leftover(s)")
            dead -= set(gone)
        remaining += len(dead)
    outs = [Path(o) for o in args.out] or ([Path("out")] if Path("out").is_dir() else [])
    for out in outs:
        hidden = hidden_leftovers(out.absolute())
        print(f"output {out.absolute()}: {len(hidden)} hidden partial copie(s)")
        for p in hidden:
            is_dead = owner.is_dead_leftover(p)
            print(f"  leftover {p} ({human_bytes(_size(p))}, {'dead run' if is_dead else 'live run'})")
            if args.repair and is_dead:
                shutil.rmtree(p, ignore_errors=True)
                print(f"  removed {p}")
            elif is_dead:
                remaining += 1
    if remaining and not args.repair:
        print(f"{remaining} leftover(s) of dead runs; remove them with `pipeline doctor --repair`")
    return 1 if remaining and not args.repair else 0

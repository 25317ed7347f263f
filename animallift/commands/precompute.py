"""``pipeline precompute``: regenerate the committed tables that spare every run deterministic work.

Two tables: the texture stage's recipe-candidate curves (animallift/coat/candidate_curves.npz, ~20 s) and every
breed's fitted shape-key coefficients (animallift/canon/breed_coeffs.npz, ~1 min). ``--check`` only reports whether
they are fresh (exit 1 when one is stale). A stale table is ignored at run time (the values are computed instead,
same result, slower), and tests/coat/test_candidates.py or tests/canon/test_breed_table.py fails until it is rebuilt.
"""
from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("precompute", help="regenerate committed precomputed tables (texture recipe candidates, "
                                          "breed shape coefficients)")
    p.add_argument("--check", action="store_true", help="only check the tables are fresh (exit 1 if stale)")
    p.description = ("Rebuild the tables the repository ships so that runs skip deterministic work; needed only "
                     "after changing the code they are computed by. A stale table is ignored at run time (the "
                     "values are computed instead: same result, slower). --check reports whether each is fresh.")
    p.set_defaults(func=run)


def run(args) -> int:
    from animallift.canon import breed_table
    from animallift.canon.morphology import build_breed_table
    from animallift.canon.template import load_template
    from animallift.coat import candidates

    t = load_template()
    tables = ((breed_table, build_breed_table, "breed coefficient rows"),
              (candidates, candidates.build, "candidate curves"))
    if args.check:
        fresh = {mod: bool(mod.stored(t)) for mod, _, _ in tables}
        for mod, ok in fresh.items():
            print(f"{mod.TABLE.name}: {'fresh' if ok else 'STALE (run `pipeline precompute`)'}")
        return 0 if all(fresh.values()) else 1
    for mod, build, what in tables:
        print(f"{mod.TABLE}: {build(t)} {what}")
    return 0

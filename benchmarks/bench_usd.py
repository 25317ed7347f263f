"""USD export at scale: 250k guide strands × 64 points (the paper's 512² UV grid, S = 64) into one .usdc.

Measures strand rebuild, per-strand root skin weights, and write_asset (skinned body + one BasisCurves prim),
with fur unskinned, rigidly skinned per strand with the root's 4 influences (k4), or with its top joint (k1),
plus reopen + access to the points (crate maps the file, so this is lazy). Run:
    .venv/bin/python benchmarks/bench_usd.py [--guides 250000] [--points 64] [--format usdc] [--repeat 2]
Results go to benchmarks/RESULTS.md (section "USD export") by hand.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import tempfile
import time
from pathlib import Path

import numpy as np


def _synthetic_fur(animal, guides: int, points: int, seed: int):
    """Fur maps on a side×side grid where every cell is valid (random face, random barycentric)."""
    from animallift.usd.toy import toy_fur_maps

    side = int(np.ceil(np.sqrt(guides)))
    rng = np.random.default_rng(seed)
    face = rng.integers(0, len(animal.faces), (side, side))
    bary = rng.dirichlet(np.ones(3), (side, side)).astype(np.float32)
    valid = np.zeros(side * side, bool)
    valid[:guides] = True
    offsets, density, _ = toy_fur_maps(side, points, seed=seed)
    return (face, bary, valid.reshape(side, side)), offsets, density


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--guides", type=int, default=250_000)
    ap.add_argument("--points", type=int, default=64)
    ap.add_argument("--format", default="usdc", choices=["usdc", "usda", "usdz"])
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()

    from pxr import Usd, UsdGeom

    from animallift.fur.strand_rebuild import rebuild_strands, root_skin_weights
    from animallift.usd.asset import write_asset
    from animallift.usd.toy import toy_animal

    animal = toy_animal(subdivisions=5)  # 10 242 vertices / 20 480 faces, template-sized
    lookup, offsets, density = _synthetic_fur(animal, args.guides, args.points, args.seed)
    rows = []
    with tempfile.TemporaryDirectory(dir=".") as tmp:
        for rep in range(args.repeat):
            t0 = time.perf_counter()
            strands = rebuild_strands(lookup, animal.vertices, animal.faces, offsets, density)
            t1 = time.perf_counter()
            skin = root_skin_weights(strands.face, strands.bary, animal.faces, animal.skin_indices,
                                     animal.skin_weights, num_joints=35)
            t2 = time.perf_counter()
            # k=1: each strand rigidly follows its root's dominant joint (weights all 1.0: crate compresses them)
            skin_k1 = root_skin_weights(strands.face, strands.bary, animal.faces, animal.skin_indices,
                                        animal.skin_weights, k=1, num_joints=35)
            for skinned, root_skin in (("no", None), ("k4", skin), ("k1", skin_k1)):
                path = Path(tmp) / f"bench_{skinned}.{args.format}"
                t3, c3 = time.perf_counter(), time.process_time()
                w = write_asset(path, vertices=animal.vertices, faces=animal.faces, uv=animal.uv,
                                uv_faces=animal.uv_faces, joints=animal.joints, skin_indices=animal.skin_indices,
                                skin_weights=animal.skin_weights, texture=animal.texture, strands=strands,
                                root_skin=root_skin)
                t4, c4 = time.perf_counter(), time.process_time()
                stage = Usd.Stage.Open(str(w.path))
                pts = np.asarray(UsdGeom.BasisCurves(stage.GetPrimAtPath("/Animal/Fur")).GetPointsAttr().Get())
                t5 = time.perf_counter()
                assert pts.shape == (args.guides * args.points, 3)
                rows.append(dict(rep=rep, guides=len(strands), points=args.points, format=args.format,
                                 fur_skinned=skinned, rebuild_s=round(t1 - t0, 3), root_skin_s=round(t2 - t1, 3),
                                 write_s=round(t4 - t3, 3), write_cpu_s=round(c4 - c3, 3), reopen_read_s=round(t5 - t4, 3),
                                 size_mb=round(w.path.stat().st_size / 1e6, 1)))
                print(json.dumps(rows[-1]), flush=True)
                del stage, pts
    peak_gb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
    print(json.dumps({"load_average_1min": round(os.getloadavg()[0], 1), "peak_rss_gb": round(peak_gb, 2), "python": platform.python_version(),
                      "numpy": np.__version__, "usd": ".".join(map(str, Usd.GetVersion()))}))


if __name__ == "__main__":
    main()

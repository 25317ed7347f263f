"""Inference timing of a config: encode + geometry + fur + 50-step CFG texture sampling + AE decode.

    python -m animallift.model.benchmark configs/cpu.yaml [--threads 2] [--vertices 10242] [--rounds 3]

Uses an icosphere stand-in template with about `--vertices` vertices (the geometry head's last layer scales
with N) and untrained weights (the time does not depend on the values). Prints one line per stage (median ms).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import torch

from .animallift_model import TemplateArrays, build_model
from .config import load_config


def _icosphere(vertices: int) -> TemplateArrays:
    import trimesh
    sub = 0
    while 10 * 4 ** sub + 2 < vertices:
        sub += 1
    ico = trimesh.creation.icosphere(subdivisions=sub)
    return TemplateArrays(np.asarray(ico.vertices, np.float32) * 0.3, np.asarray(ico.faces), "benchmark")


def time_inference(cfg_path: str, threads: int = 2, vertices: int = 10242, rounds: int = 3,
                   steps: int | None = None) -> dict[str, float]:
    """-> median seconds per stage over `rounds` (after one warm-up round), and their sum under "total"."""
    torch.set_num_threads(threads)
    cfg = load_config(cfg_path)
    model = build_model(cfg, _icosphere(vertices)).eval()
    img = torch.rand(1, 3, cfg.image_size, cfg.image_size, generator=torch.Generator().manual_seed(0))
    times: dict[str, list[float]] = {}
    with torch.inference_mode():
        for r in range(rounds + 1):
            t0 = time.perf_counter()
            enc = model.encode(img)
            t1 = time.perf_counter()
            model.predict_geometry(enc)
            t2 = time.perf_counter()
            if cfg.fur.enabled:
                model.predict_fur(enc)
            t3 = time.perf_counter()
            # a descriptor-conditioned flow samples with one (its cost is the descriptor MLP, negligible)
            desc = torch.full((1, 35), 50.0) if model.texture_needs_descriptor else None
            z = model.sample_texture_latent(enc, steps=steps, seed=0, descriptor=desc)
            t4 = time.perf_counter()
            model.decode_texture(z)
            t5 = time.perf_counter()
            if r == 0:
                continue  # warm-up
            for k, v in (("encode", t1 - t0), ("geometry", t2 - t1), ("fur", t3 - t2), ("texture_flow", t4 - t3),
                         ("ae_decode", t5 - t4), ("total", t5 - t0)):
                times.setdefault(k, []).append(v)
    return {k: statistics.median(v) for k, v in times.items()}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--vertices", type=int, default=10242)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=None)
    a = ap.parse_args(argv)
    res = time_inference(a.config, a.threads, a.vertices, a.rounds, a.steps)
    for k, v in res.items():
        print(f"{k:>13s} {v * 1000:9.1f} ms")


if __name__ == "__main__":
    main()

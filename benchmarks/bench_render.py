"""Benchmark + preview of the CPU renderer (animallift.synth.render).

    .venv/bin/python benchmarks/bench_render.py [--strands 20000] [--points 12] [--n 8] [--workers 1 2]
                                                [--preview benchmarks/out/render_preview.png]

Scene: the canonical template (animallift.canon.template) when it exists, else a capsule "critter" (body, head,
four legs, tail) with spherical UVs; a procedural tabby-like texture; strands grown from area-weighted random
roots along the normals, combed towards the tail and drooping with gravity. Measures samples/s at 256² (ssaa 2)
with one process per worker (torch.set_num_threads(1) each), random camera / lighting / background per sample.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def _critter():
    import trimesh

    parts = []
    body = trimesh.creation.capsule(height=0.7, radius=0.2, count=[48, 48])
    body.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    body.apply_translation([0, 0, 0.6])
    parts.append(body)
    head = trimesh.creation.icosphere(subdivisions=3, radius=0.15)
    head.apply_translation([0.6, 0, 0.8])
    parts.append(head)
    for x in (0.3, -0.3):
        for y in (0.12, -0.12):
            leg = trimesh.creation.capsule(height=0.45, radius=0.06, count=[16, 16])
            leg.apply_translation([x, y, 0.285])
            parts.append(leg)
    tail = trimesh.creation.capsule(height=0.4, radius=0.04, count=[12, 12])
    tail.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 3, [0, 1, 0]))
    tail.apply_translation([-0.62, 0, 0.8])
    parts.append(tail)
    m = trimesh.util.concatenate(parts)
    v = np.asarray(m.vertices, np.float32)
    f = np.asarray(m.faces, np.int64)
    c = v - np.array([0, 0, 0.55], np.float32)
    uv = np.stack([0.5 + np.arctan2(c[:, 1], c[:, 0]) / (2 * np.pi),
                   0.5 + np.arcsin(np.clip(c[:, 2] / np.linalg.norm(c, axis=1), -1, 1)) / np.pi], 1)
    return v, f, uv.astype(np.float32), f.copy()


def load_scene_mesh():
    """(vertices, faces, uv, uv_faces, source name)."""
    try:
        from animallift.canon.template import load_template

        t = load_template()
        return t.vertices, t.faces, t.uv, t.uv_faces, "template"
    except Exception:  # the template module may not exist yet
        return (*_critter(), "critter")


def tabby_texture(res: int = 512, seed: int = 0) -> np.ndarray:
    """A procedural stripy orange/brown coat in UV space, sRGB float32 [res,res,3]."""
    rng = np.random.default_rng(seed)
    u, v = np.meshgrid((np.arange(res) + 0.5) / res, (np.arange(res) + 0.5) / res)
    warp = sum(rng.uniform(0.02, 0.05) * np.sin(2 * np.pi * (k * v + rng.uniform()) * rng.uniform(1, 3))
               for k in (1, 2, 4))
    stripes = 0.5 + 0.5 * np.sin(2 * np.pi * (u * 14 + warp * 6))
    stripes = np.clip((stripes - 0.55) * 4, 0, 1)
    light = np.array([0.85, 0.55, 0.28])
    dark = np.array([0.3, 0.16, 0.07])
    belly = np.clip((0.35 - v) * 4, 0, 1)[..., None]
    tex = light * (1 - stripes[..., None]) + dark * stripes[..., None]
    tex = tex * (1 - belly) + np.array([0.92, 0.82, 0.68]) * belly
    tex *= 1 + 0.08 * rng.standard_normal((res, res, 1))
    return np.clip(tex, 0, 1).astype(np.float32)


def grow_strands(v, f, uv, uvf, tex, n: int, p: int, seed: int, length=(0.025, 0.05)):
    """Strands [n,p,3] along normals, combed towards −X (tail) and drooping; colour = texture at the root."""
    import torch

    from animallift.synth.render.raster import sample_texture, vertex_normals
    from animallift.synth.render.scene import Strands

    rng = np.random.default_rng(seed)
    tri = v[f]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    face = rng.choice(len(f), size=n, p=area / area.sum())
    r1, r2 = np.sqrt(rng.uniform(size=n)), rng.uniform(size=n)
    b = np.stack([1 - r1, r1 * (1 - r2), r1 * r2], 1).astype(np.float32)
    root = (tri[face] * b[..., None]).sum(1)
    vn = vertex_normals(torch.from_numpy(v), torch.from_numpy(f)).numpy()
    nrm = (vn[f[face]] * b[..., None]).sum(1)
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    comb = np.array([-1.0, 0, -0.6])
    comb = comb - (comb @ nrm.T)[:, None] * nrm  # tangential part
    comb /= np.linalg.norm(comb, axis=1, keepdims=True) + 1e-9
    L = rng.uniform(*length, size=n)[:, None]
    s = np.linspace(0, 1, p)[None, :, None]
    lift = 0.45
    dirn = nrm[:, None] * (lift * (1 - s) + 0.1) + comb[:, None] * (0.6 + 0.4 * s)
    dirn /= np.linalg.norm(dirn, axis=2, keepdims=True)
    seg = dirn * (L[:, None] / (p - 1))
    seg[..., 2] -= 0.3 * s[..., 0] * L / (p - 1)  # gravity droop
    seg += rng.normal(scale=0.08, size=seg.shape) * L[:, None] / (p - 1)
    pts = root[:, None] + np.concatenate([np.zeros((n, 1, 3)), np.cumsum(seg[:, 1:], 1)], 1)
    uv_root = (uv[uvf[face]] * b[..., None]).sum(1)
    col = sample_texture(torch.from_numpy(tex), torch.from_numpy(uv_root.astype(np.float32))).numpy()
    col = np.clip(col * rng.uniform(0.85, 1.15, size=(n, 1)), 0, 1)
    tip = np.clip(col * 1.15 + 0.03, 0, 1)  # slightly lighter tips
    colors = col[:, None] * (1 - s) + tip[:, None] * s
    widths = rng.uniform(0.0012, 0.002, size=n)
    return Strands(pts.astype(np.float32), colors.astype(np.float32), widths.astype(np.float32),
                   nrm.astype(np.float32))


_SCENE = None


def _init(n_strands, points):
    import torch

    torch.set_num_threads(1)
    global _SCENE
    v, f, uv, uvf, _ = load_scene_mesh()
    tex = tabby_texture()
    _SCENE = (v, f, uv, uvf, tex, grow_strands(v, f, uv, uvf, tex, n_strands, points, seed=1))


def _render_one(i: int):
    from animallift.synth.render.camera import sample_camera
    from animallift.synth.render.render import render, sample_lighting

    v, f, uv, uvf, tex, st = _SCENE
    t0, c0 = time.perf_counter(), time.process_time()
    cam = sample_camera(np.concatenate([v, st.points.reshape(-1, 3)]), seed=i)
    out = render(v, f, uv, uvf, tex, st, cam, sample_lighting(i), background=i, res=256, ssaa=2, seed=i)
    return time.perf_counter() - t0, time.process_time() - c0, out


def bench(workers: int, n: int, n_strands: int, points: int) -> tuple[float, float]:
    """(samples/s wall clock, mean CPU seconds per sample) with `workers` processes."""
    with ProcessPoolExecutor(workers, initializer=_init, initargs=(n_strands, points)) as ex:
        list(ex.map(_render_one, range(1000, 1000 + workers)))  # warm-up: imports, caches
        t0 = time.perf_counter()
        res = list(ex.map(_render_one, range(n)))
        return n / (time.perf_counter() - t0), float(np.mean([r[1] for r in res]))


def write_png(path: str, img: np.ndarray) -> None:
    """Atomic PNG write (uint8 RGB or grey)."""
    import OpenImageIO as oiio

    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=os.path.dirname(path) or ".")
    os.close(fd)
    img = np.ascontiguousarray(img)
    ch = 1 if img.ndim == 2 else img.shape[2]
    out = oiio.ImageOutput.create(tmp)
    out.open(tmp, oiio.ImageSpec(img.shape[1], img.shape[0], ch, oiio.UINT8))
    out.write_image(img)
    out.close()
    os.replace(tmp, path)


def preview(path: str, n_strands: int, points: int, count: int = 8) -> None:
    """A contact sheet: `count` random training renders (top rows) + the 6-view turntable (bottom row)."""
    from animallift.synth.render.render import render_turntable

    _init(n_strands, points)
    v, f, uv, uvf, tex, st = _SCENE
    tiles = [(_render_one(i)[2].rgb * 255).astype(np.uint8) for i in range(count)]
    tiles += [(im * 255).astype(np.uint8) for im in render_turntable(v, f, uv, uvf, tex, st)]
    cols = 6
    rows = (len(tiles) + cols - 1) // cols
    sheet = np.zeros((rows * 256, cols * 256, 3), np.uint8)
    for k, t in enumerate(tiles):
        r, c = divmod(k, cols)
        sheet[r * 256:(r + 1) * 256, c * 256:(c + 1) * 256] = t
    write_png(path, sheet)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--strands", type=int, default=20000)
    ap.add_argument("--points", type=int, default=12)
    ap.add_argument("--n", type=int, default=8, help="samples per worker count")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--preview", default="benchmarks/out/render_preview.png")
    ap.add_argument("--no-bench", action="store_true")
    a = ap.parse_args(argv)
    if a.preview:
        preview(a.preview, a.strands, a.points)
        print(f"preview: {a.preview}")
    if not a.no_bench:
        _init(a.strands, a.points)
        print(f"mesh: {load_scene_mesh()[4]}, {len(_SCENE[0])} vertices, {len(_SCENE[1])} faces; "
              f"{a.strands} strands × {a.points} points; 256² ssaa 2")
        times = [_render_one(i)[:2] for i in range(3)]
        print(f"single-process latency: {np.median([t[0] for t in times]) * 1000:.0f} ms wall, "
              f"{np.median([t[1] for t in times]) * 1000:.0f} ms CPU (median of 3)")
        print(f"load average before the run: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
        for w in a.workers:
            sps, cpu = bench(w, max(a.n, w), a.strands, a.points)
            print(f"workers={w}: {sps:.2f} samples/s wall; {cpu * 1000:.0f} ms CPU/sample "
                  f"(→ {w / cpu:.2f} samples/s if {w} cores were free)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

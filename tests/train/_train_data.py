"""Tiny datasets for the training tests, written in the on-disk formats the readers take.

``write_tiny_dataset`` writes the contracts §2 layout. Each sample is structured so the image carries the
targets: two latent factors a (body length, colour hue) and b (fur length) drive the mesh (template stretched
along x by 1 + 0.15 a plus a small smooth bulge), the texture (a smooth colour field whose hue follows a) and
the fur (straight strands along +z of length 1 + b cm, density 1 + 4 b); the image is an orthographic side
view of the mesh vertices splatted in the texture's colour over a grey background, with a fur-length-dependent
halo.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from animallift.train._io import write_image_u8


@dataclass
class TinyTemplate:
    """Stand-in for the canonical template where only digest/vertices matter (dataset reader tests)."""

    vertices: np.ndarray
    digest: str = "tiny-template-digest"

    def uv_mask(self, res: int) -> np.ndarray:
        yy, xx = np.mgrid[0:res, 0:res]
        return ((xx + 0.5) / res - 0.5) ** 2 + ((yy + 0.5) / res - 0.5) ** 2 < 0.2


def tiny_template(n: int = 200, seed: int = 0) -> TinyTemplate:
    rng = np.random.default_rng(seed)
    v = rng.standard_normal((n, 3)).astype(np.float32)
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    v *= np.array([0.5, 0.15, 0.2], np.float32)
    v[:, 2] += 0.4
    return TinyTemplate(v)


def _hsv(h: float) -> np.ndarray:
    k = (np.array([5.0, 3.0, 1.0]) + h * 6.0) % 6.0
    return 0.9 - 0.6 * np.clip(np.minimum(k, 4.0 - k), 0.0, 1.0)


def sample_arrays(template, a: float, b: float, image_res: int, texture_res: int, fur_res: int, points: int):
    """The targets and image of one sample (see module docstring)."""
    base = np.asarray(template.vertices, dtype=np.float32)
    verts = base.copy()
    verts[:, 0] *= 1.0 + 0.15 * a
    verts[:, 2] += 0.02 * b * np.cos(3.0 * base[:, 0])
    colour = _hsv(0.5 + 0.3 * a)
    vv, uu = np.mgrid[0:texture_res, 0:texture_res] / float(texture_res)
    texture = np.clip(colour[None, None] * (0.75 + 0.25 * np.stack([uu, vv, 1 - uu], -1)), 0, 1)
    texture = np.where(template.uv_mask(texture_res)[..., None], texture, 0.0)
    fur_mask = template.uv_mask(fur_res)
    length = 0.01 * (1.0 + b)
    steps = np.linspace(0.0, 1.0, points)[1:]
    strand = np.stack([0 * steps, 0 * steps, steps * length], -1).astype(np.float32)   # [S-1,3]
    offsets = np.where(fur_mask[..., None, None], strand[None, None], 0.0).astype(np.float32)
    density = np.where(fur_mask, 1.0 + 4.0 * b, 0.0).astype(np.float32)
    image = np.full((image_res, image_res, 3), 0.45, np.float32)
    mask = np.zeros((image_res, image_res), np.float32)
    px = np.clip(((verts[:, 0] / 1.3 + 0.5) * image_res).astype(int), 0, image_res - 1)
    pz = np.clip(((1.0 - verts[:, 2] / 0.9) * image_res).astype(int), 0, image_res - 1)
    halo = 1 + int(round(2 * b))
    for dx in range(-halo, halo + 1):
        for dz in range(-halo, halo + 1):
            x, z = np.clip(px + dx, 0, image_res - 1), np.clip(pz + dz, 0, image_res - 1)
            image[z, x] = colour * (0.8 if max(abs(dx), abs(dz)) > 1 else 1.0)
            mask[z, x] = 1.0
    return verts, texture, offsets, density, fur_mask, image, mask


def write_tiny_dataset(root: Path, template, n: int = 12, image_res: int = 32, texture_res: int = 32,
                       fur_res: int = 8, points: int = 4, seed: int = 0, splits=("train", "val", "test")) -> Path:
    """Write ``n`` samples (split round-robin over ``splits`` weighted 4:1:1 when all three are given)."""
    root = Path(root)
    rng = np.random.default_rng(seed)
    (root / "samples").mkdir(parents=True, exist_ok=True)
    info = {"format": "animallift-dataset", "version": 1, "template_digest": template.digest,
            "texture_res": texture_res, "image_res": image_res, "fur_res": fur_res, "strand_points": points,
            "seed": seed}
    (root / "dataset.json").write_text(json.dumps(info))
    pattern = ["train"] * 4 + ["val", "test"] if tuple(splits) == ("train", "val", "test") else list(splits)
    rows = []
    for i in range(n):
        a, b = rng.uniform(-1, 1), rng.uniform(0, 1)
        split = pattern[i % len(pattern)]
        verts, texture, offsets, density, fur_mask, image, mask = sample_arrays(
            template, a, b, image_res, texture_res, fur_res, points)
        sid = f"{i:06d}"
        folder = root / "samples" / sid
        folder.mkdir(exist_ok=True)
        write_image_u8(folder / "image.png", (image * 255 + 0.5).astype(np.uint8))
        write_image_u8(folder / "mask.png", (mask * 255).astype(np.uint8))
        write_image_u8(folder / "texture.png", (texture * 255 + 0.5).astype(np.uint8))
        np.savez(folder / "geometry.npz", vertices=verts, joints=np.zeros((35, 3), np.float32))
        scale = np.maximum(np.abs(offsets).reshape(-1, 3).max(0), 1e-6) / 127.0
        q = np.clip(np.round(offsets / scale), -127, 127).astype(np.int8)
        np.savez(folder / "fur.npz", offsets_q=q, offset_scale=scale.astype(np.float32), density=density,
                 mask=fur_mask)
        meta = {"id": sid, "split": split, "species": "cat", "breed": f"{split}-breed{i % 2}", "seed": i,
                "latent": [float(a), float(b)]}
        (folder / "meta.json").write_text(json.dumps(meta))
        rows.append(meta)
    (root / "manifest.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    (root / "splits.json").write_text(json.dumps({s: sorted({r["breed"] for r in rows if r["split"] == s})
                                                  for s in ("train", "val", "test")}))
    return root

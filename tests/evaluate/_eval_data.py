"""A stand-in template and a tiny dataset in the contracts §2 layout, for the evaluation tests.

The template is an ellipsoid "animal" (icosphere scaled to 1.0 × 0.3 × 0.4 m, standing on z = 0) with a UV
atlas that gives every face its own triangle in a grid (so every UV cell lookup is exact). Samples of two
species differ in body length, coat colour and fur length, so the per-species oracle must beat the global mean.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from animallift.fur.uv_lookup import uv_cell_lookup
from animallift.imaging import write_png

SPECIES = {"dog": (1.15, (0.6, 0.4, 0.2), 0.03), "cat": (0.9, (0.3, 0.3, 0.35), 0.01)}
"""species -> (length factor along x, coat RGB, fur length in metres)"""


@dataclass
class FakeTemplate:
    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray
    uv_faces: np.ndarray
    digest: str = "fake-eval-template"
    _lookups: dict = field(default_factory=dict)

    def uv_cell_lookup(self, res: int):
        if res not in self._lookups:
            self._lookups[res] = uv_cell_lookup(self.uv, self.uv_faces, res)
        return self._lookups[res]

    def uv_mask(self, res: int) -> np.ndarray:
        return self.uv_cell_lookup(res)[2].copy()


def fake_template(subdivisions: int = 2) -> FakeTemplate:
    import trimesh

    ico = trimesh.creation.icosphere(subdivisions=subdivisions)
    v = np.asarray(ico.vertices, np.float32) * np.array([0.5, 0.15, 0.2], np.float32)
    v[:, 2] += 0.2
    faces = np.asarray(ico.faces, np.int64)
    n = int(np.ceil(np.sqrt(len(faces))))
    uv, uv_faces = [], []
    for f in range(len(faces)):
        r, c = divmod(f, n)
        x0, y0, s = c / n, 1.0 - (r + 1) / n, 1.0 / n
        uv += [(x0 + 0.05 * s, y0 + 0.05 * s), (x0 + 0.95 * s, y0 + 0.05 * s), (x0 + 0.05 * s, y0 + 0.95 * s)]
        uv_faces.append((3 * f, 3 * f + 1, 3 * f + 2))
    return FakeTemplate(v, faces, np.asarray(uv, np.float32), np.asarray(uv_faces, np.int64))


def species_vertices(t: FakeTemplate, species: str, jitter: float = 0.0, rng=None) -> np.ndarray:
    v = t.vertices.copy()
    v[:, 0] *= SPECIES[species][0]
    if jitter and rng is not None:
        v[:, 0] *= 1.0 + jitter * rng.standard_normal()
        v[:, 1] *= 1.0 + jitter * rng.standard_normal()
    return v


def write_tiny_dataset(root: Path, t: FakeTemplate, n_train: int = 4, n_test: int = 2, image_res: int = 64,
                       texture_res: int = 32, fur_res: int = 8, strand_points: int = 4, seed: int = 0) -> Path:
    """Write DIR/{dataset.json, splits.json, manifest.jsonl, samples/<id>/...}; returns DIR."""
    rng = np.random.default_rng(seed)
    root.mkdir(parents=True, exist_ok=True)
    (root / "dataset.json").write_text(json.dumps({
        "format": "animallift-dataset", "version": 1, "template_digest": t.digest, "texture_res": texture_res,
        "image_res": image_res, "fur_res": fur_res, "strand_points": strand_points, "seed": seed}))
    (root / "splits.json").write_text(json.dumps({"train": ["dog_a", "cat_a"], "val": [],
                                                  "test": ["dog_b", "cat_b"]}))
    manifest = []
    uv_mask_tex = t.uv_mask(texture_res)
    fur_mask = t.uv_mask(fur_res)
    for i in range(n_train + n_test):
        split = "train" if i < n_train else "test"
        species = ("dog", "cat")[i % 2]
        breed = f"{species}_{'a' if split == 'train' else 'b'}"
        length_f, colour, fur_len = SPECIES[species]
        sid = f"{i:06d}"
        d = root / "samples" / sid
        d.mkdir(parents=True)
        verts = species_vertices(t, species, 0.03, rng)
        np.savez(d / "geometry.npz", vertices=verts, joints=np.zeros((35, 3), np.float32))
        tex = np.clip(np.asarray(colour)[None, None] + 0.05 * rng.standard_normal((texture_res, texture_res, 3)), 0, 1)
        tex = np.where(uv_mask_tex[..., None], tex, 0.0)
        write_png(d / "texture.png", tex)
        steps = np.linspace(0, 1, strand_points)[1:]
        length = fur_len * (1.0 + 0.1 * rng.standard_normal())
        off = np.zeros((fur_res, fur_res, strand_points - 1, 3), np.float32)
        off[..., 2] = steps * length
        off[~fur_mask] = 0.0
        scale = np.array([1e-4, 1e-4, 0.05 / 127], np.float32)
        q = np.clip(np.rint(off / scale), -127, 127).astype(np.int8)
        np.savez(d / "fur.npz", offsets_q=q, offset_scale=scale,
                 density=np.where(fur_mask, 2.0, 0.0).astype(np.float32), mask=fur_mask)
        img = np.clip(np.asarray(colour)[None, None] * 255 + 20 * rng.standard_normal((image_res, image_res, 3)),
                      0, 255).astype(np.uint8)
        write_png(d / "image.png", img)
        write_png(d / "mask.png", np.full((image_res, image_res), 255, np.uint8))
        azimuth = (0.0, 45.0, 90.0, 135.0, 180.0, 270.0)[i % 6]
        meta = {"id": sid, "split": split, "species": species, "breed": breed, "seed": seed + i,
                "shape_coeffs": [], "pose": [[0.0, 0.0, 0.0]] * 35, "trans": [0.0, 0.0, 0.0],
                "camera": {"azimuth_deg": azimuth, "elevation_deg": 10.0, "distance": 3.0, "fov_deg": 40.0,
                           "target": [0.0, 0.0, 0.3], "roll_deg": 0.0},
                "lighting": {}}
        (d / "meta.json").write_text(json.dumps(meta))
        manifest.append(meta)
    (root / "manifest.jsonl").write_text("".join(json.dumps(m) + "\n" for m in manifest))
    return root

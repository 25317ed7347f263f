"""A small synthetic skinned animal for tests, the USD benchmark and the Blender check.

Not the canonical template (animallift.canon.template): an ellipsoid body with the real 35-joint SMAL skeleton,
inverse-distance skin weights, a two-chart UV layout (left / right half, so UV faces differ from position
faces: seams), a procedural texture and synthetic fur maps. Everything is deterministic for a given seed.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.canon.skeleton import JOINT_NAMES, PARENTS, NUM_JOINTS
from animallift.fur.uv_lookup import uv_cell_lookup

# rest joint positions (canonical frame: +X forward, +Y left, +Z up, metres), a cat-sized layout
_SPINE = {"root": (-0.22, 0, 0.30), "pelvis0": (-0.18, 0, 0.31), "spine": (-0.10, 0, 0.32), "spine0": (-0.02, 0, 0.32),
          "spine1": (0.06, 0, 0.32), "spine2": (0.14, 0, 0.32), "spine3": (0.20, 0, 0.32),
          "Neck": (0.27, 0, 0.38), "Head": (0.33, 0, 0.42), "Mouth": (0.40, 0, 0.40),
          "LEar": (0.33, 0.04, 0.48), "REar": (0.33, -0.04, 0.48)}


def toy_joints() -> np.ndarray:
    """Rest joint positions float32 [35,3] (canonical, metres) in SMAL joint order."""
    pos = dict(_SPINE)
    for side, y in (("L", 0.06), ("R", -0.06)):
        for i, z in enumerate((0.26, 0.17, 0.08)):
            pos[f"{side}Leg{i + 1}"] = (0.18, y, z)
            pos[f"{side}LegBack{i + 1}"] = (-0.20, y, z)
        pos[f"{side}Foot"] = (0.19, y, 0.0)
        pos[f"{side}FootBack"] = (-0.19, y, 0.0)
    for i in range(7):
        pos[f"Tail{i + 1}"] = (-0.26 - 0.04 * i, 0, 0.31 + 0.01 * i)
    return np.array([pos[n] for n in JOINT_NAMES], dtype=np.float32)


@dataclass(frozen=True)
class ToyAnimal:
    """Shapes as in contracts.md §1: vertices [N,3], faces [F,3], uv [U,2], uv_faces [F,3], joints [35,3],
    parents [35], skin_indices/skin_weights [N,4], texture float32 [T,T,3] in [0,1]."""
    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray
    uv_faces: np.ndarray
    joints: np.ndarray
    parents: np.ndarray
    skin_indices: np.ndarray
    skin_weights: np.ndarray
    texture: np.ndarray

    def uv_cell_lookup(self, res: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(face [res,res], bary [res,res,3], valid [res,res]), as ``CanonicalTemplate.uv_cell_lookup``."""
        return uv_cell_lookup(self.uv, self.uv_faces, res)


def toy_animal(subdivisions: int = 3, texture_res: int = 64) -> ToyAnimal:
    """An ellipsoid body (~0.5 m long) around the toy skeleton; subdivisions 3 → 642 vertices, 1280 faces."""
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=subdivisions)
    v = np.asarray(sphere.vertices) * np.array([0.30, 0.09, 0.10]) + np.array([0.0, 0.0, 0.32])
    faces = np.asarray(sphere.faces, dtype=np.int64)              # trimesh: CCW outward
    joints = toy_joints()

    # skin: the 4 nearest joints, weights ∝ 1/d⁴ (smooth enough for a test body)
    d = np.linalg.norm(v[:, None, :] - joints[None, :, :], axis=-1)
    idx = np.argsort(d, axis=1, kind="stable")[:, :4]
    w = 1.0 / np.maximum(np.take_along_axis(d, idx, axis=1), 1e-3) ** 4
    w /= w.sum(axis=1, keepdims=True)

    # two UV charts (left half y ≥ 0 → u in [0, 0.5], right half → u in [0.5, 1]): a projection onto XZ per side
    lo, hi = v.min(0), v.max(0)
    u0 = 0.02 + 0.46 * (v[:, 0] - lo[0]) / (hi[0] - lo[0])
    vv = 0.02 + 0.96 * (v[:, 2] - lo[2]) / (hi[2] - lo[2])
    chart = (v[faces].mean(axis=1)[:, 1] < 0).astype(np.int64)   # 0 = left, 1 = right
    uv = np.concatenate([np.stack([u0, vv], 1), np.stack([u0 + 0.5, vv], 1)]).astype(np.float32)
    uv_faces = faces + chart[:, None] * len(v)

    ys, xs = np.mgrid[0:texture_res, 0:texture_res] / max(texture_res - 1, 1)
    texture = np.stack([0.55 + 0.35 * xs, 0.40 + 0.2 * np.sin(6 * np.pi * ys), 0.25 + 0.1 * ys], -1)
    return ToyAnimal(vertices=v.astype(np.float32), faces=faces, uv=uv, uv_faces=uv_faces, joints=joints,
                     parents=np.asarray(PARENTS, np.int64), skin_indices=idx.astype(np.int64),
                     skin_weights=w.astype(np.float32), texture=texture.astype(np.float32))


def toy_fur_maps(res: int, strand_points: int, seed: int = 0, length: float = 0.03
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Synthetic fur head output: (offsets float32 [res,res,S−1,3] (canonical, metres; gently curved strands
    pointing up-back), density float32 [res,res] in [0, 6], mask bool [res,res] (a band left out))."""
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, strand_points)[1:]                              # [S-1]
    direction = np.array([-0.5, 0.0, 0.8]) + 0.2 * rng.standard_normal((res, res, 3))
    direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
    droop = np.array([0.0, 0.0, -0.3])
    offsets = length * (s[None, None, :, None] * direction[:, :, None, :] + (s ** 2)[None, None, :, None] * droop)
    density = rng.uniform(0.0, 6.0, (res, res)).astype(np.float32)
    mask = np.ones((res, res), dtype=bool)
    mask[: max(res // 8, 1)] = False                                          # e.g. no fur on some part
    return offsets.astype(np.float32), density, mask


__all__ = ["ToyAnimal", "toy_animal", "toy_fur_maps", "toy_joints", "NUM_JOINTS"]

"""A reference SMAL-layout rig for previews and tests: rest joints following the SMAL rest-bone directions
(../shared/notes/procedural-animals.md §1.2) and a skinned stick mesh (one tube per bone).

It is not the canonical template (:mod:`animallift.canon.template`); it lets pose code be checked without it.
Frame: canonical (+X forward, +Y left, +Z up, metres); paws at z = 0; a ~0.55 m tall dog-sized animal.
"""
from __future__ import annotations

import numpy as np

from animallift.canon.skeleton import JOINT_INDEX, NUM_JOINTS, PARENTS

# (joint, parent-relative direction, length m) for bones hanging off already-placed joints; directions are the
# SMAL rest-bone directions of the notes (left side; the right side mirrors y).
_CHAINS = {
    "LLeg2": ((0.04, -0.10, -0.99), 0.17), "LLeg3": ((0.01, -0.18, -0.98), 0.20), "LFoot": ((0.0, 0.0, -1.0), 0.07),
    "LLegBack2": ((0.34, 0.09, -0.94), 0.18), "LLegBack3": ((-0.19, -0.08, -0.98), 0.18),
    "LFootBack": ((0.0, 0.0, -1.0), 0.08),
}
_FIXED = {  # absolute positions before grounding
    "root": (-0.28, 0.0, 0.50), "pelvis0": (-0.20, 0.0, 0.51), "spine": (-0.10, 0.0, 0.52),
    "spine0": (0.00, 0.0, 0.53), "spine1": (0.08, 0.0, 0.54), "spine2": (0.16, 0.0, 0.55),
    "spine3": (0.22, 0.0, 0.55), "LLeg1": (0.22, 0.08, 0.45), "LLegBack1": (-0.26, 0.07, 0.45),
    "Neck": (0.28, 0.0, 0.58), "Head": (0.43, 0.0, 0.56), "Mouth": (0.51, 0.0, 0.53),
    "LEar": (0.41, 0.05, 0.62), "Tail1": (-0.34, 0.0, 0.50),
}


def reference_joints() -> np.ndarray:
    """Rest joint positions float32 [35, 3] of the reference rig (paws on z = 0)."""
    j = np.full((NUM_JOINTS, 3), np.nan)
    for name, pos in _FIXED.items():
        j[JOINT_INDEX[name]] = pos
        if name.startswith("L"):
            j[JOINT_INDEX["R" + name[1:]]] = (pos[0], -pos[1], pos[2])
    for k in range(2, 8):
        j[JOINT_INDEX[f"Tail{k}"]] = j[JOINT_INDEX[f"Tail{k - 1}"]] + (-0.06, 0.0, -0.008)
    for i in range(NUM_JOINTS):  # parents come first, so chained bones can be placed in index order
        name = [n for n, k in JOINT_INDEX.items() if k == i][0]
        key = name if name.startswith("L") else ("L" + name[1:] if name.startswith("R") else None)
        if key in _CHAINS:
            d, length = _CHAINS[key]
            d = np.asarray(d, dtype=np.float64) * (1.0 if name.startswith("L") else (1.0, -1.0, 1.0))
            j[i] = j[PARENTS[i]] + length * d / np.linalg.norm(d)
    assert not np.isnan(j).any()
    feet = [JOINT_INDEX[n] for n in ("LFoot", "RFoot", "LFootBack", "RFootBack")]
    j[:, 2] -= j[feet, 2].min() - 0.015  # paw joints sit 1.5 cm above the ground, their tubes touch it
    return j.astype(np.float32)


def stick_mesh(joints: np.ndarray | None = None, radius: float = 0.02, sides: int = 8
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A tube per bone, rigidly skinned to the bone's rotating (parent) joint.

    Returns (vertices float32 [N,3], faces int64 [F,3] outward, dense weights float32 [N,35]). Paws and the
    tail tip get a short end segment so the bones that rotate them carry geometry too.
    """
    j = reference_joints() if joints is None else np.asarray(joints, dtype=np.float64)
    bones: list[tuple[np.ndarray, np.ndarray, int]] = []
    for c in range(1, NUM_JOINTS):
        bones.append((j[PARENTS[c]], j[c], PARENTS[c]))
    for name, d in (("LFoot", (0.05, 0, -0.01)), ("RFoot", (0.05, 0, -0.01)), ("LFootBack", (0.05, 0, -0.01)),
                    ("RFootBack", (0.05, 0, -0.01)), ("Tail7", (-0.06, 0, 0)), ("Mouth", (0.04, 0, 0)),
                    ("LEar", (0, 0, 0.05)), ("REar", (0, 0, 0.05))):
        k = JOINT_INDEX[name]
        bones.append((j[k], j[k] + np.asarray(d), k))
    verts, faces, owner = [], [], []
    ang = 2 * np.pi * np.arange(sides) / sides
    for a, b, joint in bones:
        axis = b - a
        length = np.linalg.norm(axis)
        if length < 1e-9:
            continue
        axis = axis / length
        helper = np.array([0.0, 0.0, 1.0]) if abs(axis[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        u = np.cross(axis, helper)
        u /= np.linalg.norm(u)
        w = np.cross(axis, u)
        ring = radius * (np.cos(ang)[:, None] * u + np.sin(ang)[:, None] * w)
        base = sum(len(v) for v in verts)
        verts.append(np.concatenate([a + ring, b + ring]))
        owner.append(np.full(2 * sides, joint))
        for s in range(sides):
            s1 = (s + 1) % sides
            faces.append([base + s, base + s1, base + sides + s1])
            faces.append([base + s, base + sides + s1, base + sides + s])
    v = np.concatenate(verts).astype(np.float32)
    weights = np.zeros((len(v), NUM_JOINTS), dtype=np.float32)
    weights[np.arange(len(v)), np.concatenate(owner)] = 1.0
    return v, np.asarray(faces, dtype=np.int64), weights

"""SMAL's 35-joint skeleton: names, order and hierarchy (a convention, safe to reuse; no SMAL data).

Joint 0 is the root (global orientation). Every parent index is smaller than its child, so a forward pass
over joints in index order is a valid topological traversal.
"""
from __future__ import annotations

import numpy as np

JOINT_NAMES: tuple[str, ...] = (
    "root", "pelvis0", "spine", "spine0", "spine1", "spine2", "spine3",
    "LLeg1", "LLeg2", "LLeg3", "LFoot",
    "RLeg1", "RLeg2", "RLeg3", "RFoot",
    "Neck", "Head",
    "LLegBack1", "LLegBack2", "LLegBack3", "LFootBack",
    "RLegBack1", "RLegBack2", "RLegBack3", "RFootBack",
    "Tail1", "Tail2", "Tail3", "Tail4", "Tail5", "Tail6", "Tail7",
    "Mouth", "LEar", "REar",
)

PARENTS: tuple[int, ...] = (
    -1, 0, 1, 2, 3, 4, 5,
    6, 7, 8, 9,
    6, 11, 12, 13,
    6, 15,
    0, 17, 18, 19,
    0, 21, 22, 23,
    0, 25, 26, 27, 28, 29, 30,
    16, 16, 16,
)

NUM_JOINTS = len(JOINT_NAMES)
JOINT_INDEX: dict[str, int] = {name: i for i, name in enumerate(JOINT_NAMES)}

assert NUM_JOINTS == 35 and len(PARENTS) == 35
assert all(p < i for i, p in enumerate(PARENTS))


def parents_array() -> np.ndarray:
    """Parent index per joint, int64 [35]; -1 for the root."""
    return np.asarray(PARENTS, dtype=np.int64)


def children(joint: int) -> list[int]:
    """Direct children of ``joint`` in index order."""
    return [i for i, p in enumerate(PARENTS) if p == joint]


def joint_paths() -> list[str]:
    """UsdSkel-style joint paths ("root/pelvis0/spine/..."), unique and parent-before-child."""
    paths: list[str] = []
    for i, name in enumerate(JOINT_NAMES):
        p = PARENTS[i]
        paths.append(name if p < 0 else f"{paths[p]}/{name}")
    return paths


def descendants(joint: int) -> list[int]:
    """All joints below ``joint`` (not including it)."""
    out: list[int] = []
    stack = children(joint)
    while stack:
        j = stack.pop()
        out.append(j)
        stack.extend(children(j))
    return sorted(out)

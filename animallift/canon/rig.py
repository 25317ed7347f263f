"""Joint regressor and bone segments of the canonical rig, defined on cage landmarks.

Each joint is a fixed convex combination of fine-mesh vertices (the Catmull–Clark images of cage ring vertices,
whose indices are the cage indices), so joints follow every shape change linearly: J = R · V.
Bones (joint → end point) drive the skinning's nearest-bone seeding.
"""
from __future__ import annotations

import numpy as np

from animallift.canon.cage import Cage
from animallift.canon.skeleton import JOINT_INDEX, NUM_JOINTS


def _mix(*terms) -> dict:
    """terms: (weight, vertex indices) -> {vertex: weight} (weights spread evenly over each index set)."""
    out: dict = {}
    for w, idx in terms:
        idx = np.atleast_1d(idx)
        for v in idx:
            out[int(v)] = out.get(int(v), 0.0) + w / len(idx)
    return out


def joint_definitions(cage: Cage) -> tuple[dict, dict]:
    """({joint name: {vertex: weight}}, {joint name: end-point {vertex: weight}}) on fine vertices."""
    L = cage.landmarks
    body = L["body_rings"]
    ring = lambda r: body[r]  # noqa: E731
    j: dict = {
        "root": _mix((0.5, ring(1)), (0.5, ring(2))),
        "pelvis0": _mix((0.5, ring(2)), (0.5, ring(3))),
        "spine": _mix((0.5, ring(3)), (0.5, ring(4))),
        "spine0": _mix((0.5, ring(4)), (0.5, ring(5))),
        "spine1": _mix((0.5, ring(5)), (0.5, ring(6))),
        "spine2": _mix((0.5, ring(6)), (0.5, ring(7))),
        "spine3": _mix((1.0, ring(7))),
        "Neck": _mix((0.5, ring(8)), (0.5, ring(9))),
        "Head": _mix((1.0, ring(11))),
        "Mouth": _mix((0.6, ring(12)), (0.4, ring(13)[[0, 1, 11]])),
    }
    ends: dict = {"Head": _mix((1.0, L["nose_tip"])), "Mouth": _mix((1.0, ring(16)[[0, 1, 11]]))}
    for s, S in (("l", "L"), ("r", "R")):
        ear = L[f"ear_{s}"]
        j[f"{S}Ear"] = _mix((1.0, ear[0]))
        ends[f"{S}Ear"] = _mix((1.0, ear[-1]))
        fl, hl = L[f"leg_f{s}"], L[f"leg_h{s}"]
        j[f"{S}Leg1"] = _mix((0.5, fl[0]), (0.25, ring(6)), (0.25, ring(7)))
        j[f"{S}Leg2"] = _mix((1.0, fl[1]))
        j[f"{S}Leg3"] = _mix((1.0, fl[4]))
        j[f"{S}Foot"] = _mix((1.0, fl[6]))
        ends[f"{S}Foot"] = _mix((1.0, fl[7]))
        j[f"{S}LegBack1"] = _mix((0.5, hl[0]), (0.25, ring(1)), (0.25, ring(2)))
        j[f"{S}LegBack2"] = _mix((1.0, hl[2]))
        j[f"{S}LegBack3"] = _mix((1.0, hl[4]))
        j[f"{S}FootBack"] = _mix((1.0, hl[6]))
        ends[f"{S}FootBack"] = _mix((1.0, hl[7]))
    tail = L["tail_rings"]
    for k, r in zip(range(1, 8), (0, 2, 3, 5, 6, 8, 9)):
        j[f"Tail{k}"] = _mix((1.0, tail[r]))
    ends["Tail7"] = _mix((1.0, tail[10]))
    assert len(j) == NUM_JOINTS, sorted(set(JOINT_INDEX) - set(j))
    return j, ends


def regressor_matrix(defs: dict, n_vertices: int) -> np.ndarray:
    """Dense float32 [35, N] regressor from joint definitions (rows sum to 1)."""
    R = np.zeros((NUM_JOINTS, n_vertices), dtype=np.float32)
    for name, mix in defs.items():
        for v, w in mix.items():
            R[JOINT_INDEX[name], v] += w
    return R

"""Smooth skinning weights by heat diffusion of nearest-bone seeds over the surface.

1. Seed: every vertex is bound to the nearest bone segment among the joints allowed for its body region
   (a left-front-leg vertex can only pick left-front-leg bones, so weights never jump between limbs).
2. Diffuse: solve (I + τ·L) W = W₀ with the graph Laplacian L of the fine mesh; diffusion runs along the surface,
   so influence falls off geodesically and crosses between limbs only through the body.
3. Zero limb (L*/R*) weights across the midline, keep the 4 largest influences per vertex and renormalise to sum 1.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from animallift.canon.parts import PART_ID
from animallift.canon.skeleton import JOINT_INDEX, NUM_JOINTS, PARENTS

MAX_INFLUENCES = 4

_CHAIN_CHILD = {
    "root": "pelvis0", "pelvis0": "spine", "spine": "spine0", "spine0": "spine1", "spine1": "spine2",
    "spine2": "spine3", "spine3": "Neck", "Neck": "Head",
    **{f"{S}Leg{k}": f"{S}Leg{k + 1}" for S in "LR" for k in (1, 2)},
    **{f"{S}Leg3": f"{S}Foot" for S in "LR"},
    **{f"{S}LegBack{k}": f"{S}LegBack{k + 1}" for S in "LR" for k in (1, 2)},
    **{f"{S}LegBack3": f"{S}FootBack" for S in "LR"},
    **{f"Tail{k}": f"Tail{k + 1}" for k in range(1, 7)},
}

_TORSO = ["root", "pelvis0", "spine", "spine0", "spine1", "spine2", "spine3"]


def _candidates(region: str, part: int) -> list[str]:
    if part == PART_ID["jaw"]:
        return ["Mouth"]
    if region == "torso":
        return _TORSO
    if region == "rump":
        return ["root", "Tail1"]
    if region == "neck":
        return ["spine3", "Neck"]
    if region in ("head", "muzzle", "nose"):
        return ["Head"]
    if region.startswith("ear"):
        return [("L" if region.endswith("_l") else "R") + "Ear"]
    if region.startswith("leg_") or region.startswith("sole_"):
        side = "L" if region.endswith("l") else "R"
        if region[-2] == "f":
            return [f"{side}Leg1", f"{side}Leg2", f"{side}Leg3", f"{side}Foot"]
        return [f"{side}LegBack1", f"{side}LegBack2", f"{side}LegBack3", f"{side}FootBack"]
    if region.startswith("tail"):
        return [f"Tail{k}" for k in range(1, 8)]
    raise ValueError(f"no skinning candidates for region {region!r}")


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(((p - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)


def graph_laplacian(faces: np.ndarray, n: int) -> sp.csr_matrix:
    """Uniform graph Laplacian D − A of a triangle mesh, [n, n]."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    e = np.unique(np.sort(e, axis=1), axis=0)
    A = sp.csr_matrix((np.ones(2 * len(e)), (np.r_[e[:, 0], e[:, 1]], np.r_[e[:, 1], e[:, 0]])), shape=(n, n))
    return (sp.diags(np.asarray(A.sum(axis=1)).ravel()) - A).tocsr()


def compute_weights(vertices: np.ndarray, faces: np.ndarray, vertex_region: list, vertex_part: np.ndarray,
                    joints: np.ndarray, bone_ends: dict, tau: float = 4.0):
    """Skin weights of the fine mesh: (indices int64 [N,4], weights float32 [N,4])."""
    n = len(vertices)
    ends = {}
    for name, j in JOINT_INDEX.items():
        if name in _CHAIN_CHILD:
            ends[name] = joints[JOINT_INDEX[_CHAIN_CHILD[name]]]
        elif name in bone_ends:
            ends[name] = bone_ends[name]
        else:
            ends[name] = joints[j]
    seed = np.zeros(n, dtype=np.int64)
    groups: dict = {}
    for v in range(n):
        groups.setdefault((vertex_region[v], int(vertex_part[v] == PART_ID["jaw"])), []).append(v)
    for (region, is_jaw), vs in groups.items():
        vs = np.asarray(vs)
        cands = _candidates(region, PART_ID["jaw"] if is_jaw else -1)
        d = np.stack([_segment_distance(vertices[vs], joints[JOINT_INDEX[c]], ends[c]) for c in cands], axis=1)
        seed[vs] = np.array([JOINT_INDEX[c] for c in cands])[np.argmin(d, axis=1)]
    W0 = np.zeros((n, NUM_JOINTS))
    W0[np.arange(n), seed] = 1.0
    L = graph_laplacian(faces, n)
    solve = spla.factorized((sp.identity(n) + tau * L).tocsc())
    W = np.stack([solve(W0[:, j]) if W0[:, j].any() else np.zeros(n) for j in range(NUM_JOINTS)], axis=1)
    W = np.clip(W, 0.0, None)
    # a limb's influence stops at the midline (diffusion would otherwise leak a few % across the chest)
    for name, j in JOINT_INDEX.items():
        if name[0] in "LR" and name not in ("root",):
            W[(vertices[:, 1] * (1 if name[0] == "L" else -1)) < -1e-6, j] = 0.0
    idx = np.argsort(-W, axis=1, kind="stable")[:, :MAX_INFLUENCES]
    w = np.take_along_axis(W, idx, axis=1)
    w /= w.sum(axis=1, keepdims=True)
    return idx.astype(np.int64), w.astype(np.float32)


__all__ = ["compute_weights", "graph_laplacian", "MAX_INFLUENCES", "PARENTS"]

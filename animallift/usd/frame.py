"""The one place where the canonical frame becomes the USD frame.

Canonical frame (docs/contracts.md): +X forward (tail→head), +Y animal's left, +Z up, metres.
USD frame, ``up_axis="Y"`` (the DCC default, ../shared/notes/usd-dcc.md §1): a rotation of −90° about X,
(x, y, z) → (x, z, −y). +X stays forward, +Y becomes up, the animal's left becomes −Z. Blender's importer undoes
exactly this rotation on its root empty (world rows [1,0,0],[0,0,−1],[0,1,0]), so the asset lands back in the
canonical frame there. ``up_axis="Z"`` is the identity. Units stay metres (``metersPerUnit = 1``).

Because the map is a proper rotation C, joint frames that are world-aligned in the canonical frame stay
world-aligned in USD: points map as C·p, transforms as C·M·Cᵀ, local rotations as C·R·Cᵀ.
"""
from __future__ import annotations

import numpy as np

UP_AXES = ("Y", "Z")
METERS_PER_UNIT = 1.0


def canonical_to_usd(up_axis: str = "Y") -> np.ndarray:
    """The rotation C (float64 [3,3], det +1) taking canonical coordinates to USD coordinates (column vectors)."""
    if up_axis == "Y":
        return np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    if up_axis == "Z":
        return np.eye(3)
    raise ValueError(f"up_axis must be 'Y' or 'Z', got {up_axis!r}")


def points_to_usd(points: np.ndarray, up_axis: str = "Y") -> np.ndarray:
    """Points or directions [..., 3] (canonical, metres) → float32 [..., 3] in the USD frame."""
    canonical_to_usd(up_axis)  # validates up_axis
    p = np.asarray(points)
    if up_axis == "Z":
        return np.ascontiguousarray(p, dtype=np.float32)
    # the Y-up map is a permutation with one sign flip: do it by indexing, no matmul over millions of points
    out = np.empty(p.shape, dtype=np.float32)
    out[..., 0] = p[..., 0]
    out[..., 1] = p[..., 2]
    out[..., 2] = -p[..., 1]
    return out


def rotations_to_usd(rots: np.ndarray, up_axis: str = "Y") -> np.ndarray:
    """Rotation matrices [..., 3, 3] (canonical) → float64 [..., 3, 3] in the USD frame (C·R·Cᵀ)."""
    c = canonical_to_usd(up_axis)
    return np.einsum("ij,...jk,lk->...il", c, np.asarray(rots, dtype=np.float64), c)


def transforms_to_usd_rows(mats: np.ndarray, up_axis: str = "Y") -> np.ndarray:
    """Column-vector 4×4 transforms [..., 4, 4] (canonical) → float64 [..., 4, 4] as USD stores them.

    USD (Gf.Matrix4d) uses row vectors, p' = p·M, translation in the last row: the transpose of C·M·Cᵀ.
    """
    m = np.asarray(mats, dtype=np.float64)
    c4 = np.eye(4)
    c4[:3, :3] = canonical_to_usd(up_axis)
    usd = np.einsum("ij,...jk,lk->...il", c4, m, c4)
    return np.ascontiguousarray(np.swapaxes(usd, -1, -2))


def points_from_usd(points: np.ndarray, up_axis: str = "Y") -> np.ndarray:
    """Inverse of :func:`points_to_usd`: USD-frame points/directions [..., 3] → float64 canonical."""
    c = canonical_to_usd(up_axis)
    return np.asarray(points, dtype=np.float64) @ c          # Cᵀ·p for row vectors is p·C


def rotations_from_usd(rots: np.ndarray, up_axis: str = "Y") -> np.ndarray:
    """Inverse of :func:`rotations_to_usd`: USD-frame rotation matrices [..., 3, 3] → canonical (Cᵀ·R·C)."""
    c = canonical_to_usd(up_axis)
    return np.einsum("ji,...jk,kl->...il", c, np.asarray(rots, dtype=np.float64), c)

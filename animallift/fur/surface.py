"""Where strands sit on the body: UV → (face, barycentric) lookup, surface frames, and re-rooting strands on
another body of the same topology (fur and shape transfer).

A root's (face, bary) is what makes fur portable across poses and shapes on our shared topology; USD stores
only the root UV (``primvars:st``), which identifies it uniquely because the template's UV charts do not
overlap. All positions are canonical frame, metres.
"""
from __future__ import annotations

import numpy as np


def _bary_2d(tri: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Barycentric coordinates [..., 3] of 2-D points p [..., 2] in triangles tri [..., 3, 2] (NaN if degenerate)."""
    a, b, c = tri[..., 0, :], tri[..., 1, :], tri[..., 2, :]
    v0, v1, v2 = b - a, c - a, p - a
    det = v0[..., 0] * v1[..., 1] - v1[..., 0] * v0[..., 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        l1 = (v2[..., 0] * v1[..., 1] - v1[..., 0] * v2[..., 1]) / det
        l2 = (v0[..., 0] * v2[..., 1] - v2[..., 0] * v0[..., 1]) / det
    return np.stack([1.0 - l1 - l2, l1, l2], axis=-1)


def locate_uv(uv: np.ndarray, uv_faces: np.ndarray, query: np.ndarray, *, k: int = 24, eps: float = 1e-5
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Find the UV triangle holding each query point.

    uv float [U,2], uv_faces int [F,3], query float [M,2] → (face int64 [M], bary float32 [M,3] (≥ 0, sum 1),
    found bool [M]). Candidates are the ``k`` triangles with the nearest UV centroids; a point outside every
    candidate (off the charts) gets the candidate it is closest to inside (bary clipped), with found=False.
    """
    from scipy.spatial import cKDTree

    uv = np.asarray(uv, dtype=np.float64)
    tri = uv[np.asarray(uv_faces, dtype=np.int64)]                       # [F,3,2]
    query = np.asarray(query, dtype=np.float64).reshape(-1, 2)
    k = int(min(k, len(tri)))
    _, cand = cKDTree(tri.mean(axis=1)).query(query, k=k)
    cand = cand.reshape(len(query), k)
    bary = _bary_2d(tri[cand], query[:, None, :])                        # [M,k,3]
    score = np.nan_to_num(bary.min(axis=-1), nan=-np.inf)                # ≥ -eps: inside
    best = np.argmax(score, axis=1)                                      # first max = nearest centroid on ties
    rows = np.arange(len(query))
    face = cand[rows, best].astype(np.int64)
    b = np.clip(np.nan_to_num(bary[rows, best]), 0.0, None)
    b = b / np.maximum(b.sum(axis=1, keepdims=True), 1e-12)
    return face, b.astype(np.float32), score[rows, best] >= -eps


def surface_points(vertices: np.ndarray, faces: np.ndarray, face: np.ndarray, bary: np.ndarray) -> np.ndarray:
    """Points float64 [M,3] at barycentric ``bary`` [M,3] inside ``face`` [M] of a mesh (vertices [N,3], faces [F,3])."""
    tri = np.asarray(vertices, dtype=np.float64)[np.asarray(faces, dtype=np.int64)[np.asarray(face)]]
    return np.einsum("mk,mkc->mc", np.asarray(bary, dtype=np.float64), tri)


def face_frames(vertices: np.ndarray, faces: np.ndarray, face: np.ndarray) -> np.ndarray:
    """Orthonormal frames float64 [M,3,3] (columns: first edge, bitangent, outward normal) of faces ``face`` [M]."""
    tri = np.asarray(vertices, dtype=np.float64)[np.asarray(faces, dtype=np.int64)[np.asarray(face)]]
    t = tri[:, 1] - tri[:, 0]
    n = np.cross(t, tri[:, 2] - tri[:, 0])
    t /= np.maximum(np.linalg.norm(t, axis=-1, keepdims=True), 1e-20)
    n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-20)
    return np.stack([t, np.cross(n, t), n], axis=-1)


def reroot(points: np.ndarray, face: np.ndarray, bary: np.ndarray, faces: np.ndarray, source_vertices: np.ndarray,
           target_vertices: np.ndarray) -> np.ndarray:
    """Move strands from one body to another of the same topology: float32 [M,P,3].

    ``points`` [M,P,3] strands on ``source_vertices`` [N,3] (point 0 the root at (face, bary)); each strand's
    root-relative offsets are expressed in its root face's frame on the source and re-expressed in the same
    face's frame on ``target_vertices``, so a strand keeps its length and its angle to the skin. With equal
    source and target bodies this returns ``points`` with the root snapped onto the surface.
    """
    pts = np.asarray(points, dtype=np.float64)
    src_root = surface_points(source_vertices, faces, face, bary)
    dst_root = surface_points(target_vertices, faces, face, bary)
    rot = face_frames(target_vertices, faces, face) @ np.swapaxes(face_frames(source_vertices, faces, face), -1, -2)
    offsets = pts - pts[:, :1]
    out = dst_root[:, None, :] + np.einsum("mab,mpb->mpa", rot, offsets)
    return out.astype(np.float32)

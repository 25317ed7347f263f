"""Per-UV-cell surface frames, to turn strand offsets stored in a root's local frame into the canonical frame.

Local frame of a UV cell (the convention assumed for the paper's ``*_uvlocal`` hair maps, see
paper_dataset.py): columns (t, b, n) with
  n  the unit surface normal at the root (barycentric blend of area-weighted vertex normals),
  t  the unit direction of increasing u on the surface (∂p/∂u of the root's face), made orthogonal to n,
  b  = n × t (close to the direction of increasing v for an unflipped chart).
local offset (x, y, z) -> canonical offset x·t + y·b + z·n.

UV convention (contracts): cell (r, c) of an H×W grid sits at uv = ((c + 0.5)/W, 1 − (r + 0.5)/H).
"""
from __future__ import annotations

import numpy as np

from animallift.normals import vertex_normals


def uv_cell_lookup(uv: np.ndarray, uv_faces: np.ndarray, res: int):
    """Rasterise UV triangles at cell centres.

    uv float [U,2] in [0,1]², uv_faces int [F,3] -> (face int64 [res,res] (−1 outside every chart),
    bary float32 [res,res,3], valid bool [res,res]). A cell on a shared edge goes to the lowest face index.
    """
    uv = np.asarray(uv, dtype=np.float64)
    uv_faces = np.asarray(uv_faces, dtype=np.int64)
    face = np.full((res, res), -1, dtype=np.int64)
    bary = np.zeros((res, res, 3), dtype=np.float32)
    tri = uv[uv_faces]                                                  # [F,3,2]
    # texel-space coordinates: column x = u·res − 0.5, row y = (1 − v)·res − 0.5 (cell centres are integers)
    px = tri[..., 0] * res - 0.5
    py = (1.0 - tri[..., 1]) * res - 0.5
    x0 = np.clip(np.ceil(px.min(1)), 0, res - 1).astype(int)
    x1 = np.clip(np.floor(px.max(1)), 0, res - 1).astype(int)
    y0 = np.clip(np.ceil(py.min(1)), 0, res - 1).astype(int)
    y1 = np.clip(np.floor(py.max(1)), 0, res - 1).astype(int)
    for f in np.flatnonzero((x1 >= x0) & (y1 >= y0))[::-1]:             # reversed: lowest index written last
        ys, xs = np.mgrid[y0[f]:y1[f] + 1, x0[f]:x1[f] + 1]
        (ax, bx, cx), (ay, by, cy) = px[f], py[f]
        det = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy)
        if abs(det) < 1e-12:
            continue
        l0 = ((by - cy) * (xs - cx) + (cx - bx) * (ys - cy)) / det
        l1 = ((cy - ay) * (xs - cx) + (ax - cx) * (ys - cy)) / det
        l2 = 1.0 - l0 - l1
        inside = (l0 >= -1e-9) & (l1 >= -1e-9) & (l2 >= -1e-9)
        face[ys[inside], xs[inside]] = f
        bary[ys[inside], xs[inside]] = np.stack([l0, l1, l2], -1)[inside]
    return face, bary, face >= 0


def face_u_tangents(vertices: np.ndarray, faces: np.ndarray, uv: np.ndarray, uv_faces: np.ndarray) -> np.ndarray:
    """∂p/∂u per face, float64 [F,3] (unnormalised; zero for degenerate UV triangles)."""
    p = np.asarray(vertices, dtype=np.float64)[faces]
    t = np.asarray(uv, dtype=np.float64)[uv_faces]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    d1, d2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    inv = np.where(np.abs(det) > 1e-14, 1.0 / np.where(det == 0, 1.0, det), 0.0)
    return (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * inv[:, None]


def cell_frames(vertices, faces, uv, uv_faces, res: int, lookup=None):
    """Local frames of every UV cell: (frames float32 [res,res,3,3] with columns (t, b, n), valid bool [res,res]).

    ``lookup`` = (face, bary, valid) from ``uv_cell_lookup`` (or a template's ``uv_cell_lookup(res)``) to skip
    the rasterisation. Cells outside every chart get the identity.
    """
    faces = np.asarray(faces, dtype=np.int64)
    face, bary, valid = lookup if lookup is not None else uv_cell_lookup(uv, uv_faces, res)
    vn = vertex_normals(vertices, faces)
    tu = face_u_tangents(vertices, faces, uv, uv_faces)
    frames = np.broadcast_to(np.eye(3), (res, res, 3, 3)).copy()
    f = face[valid]
    n = (vn[faces[f]] * bary[valid][..., None]).sum(1)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    t = tu[f] - (tu[f] * n).sum(1, keepdims=True) * n
    norm = np.linalg.norm(t, axis=1, keepdims=True)
    # degenerate UV faces: any unit vector orthogonal to n keeps the frame a rotation
    fallback = np.cross(n, np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]]))
    t = np.where(norm > 1e-12, t / np.maximum(norm, 1e-12), fallback / np.linalg.norm(fallback, axis=1, keepdims=True))
    b = np.cross(n, t)
    frames[valid] = np.stack([t, b, n], axis=-1)
    return frames.astype(np.float32), valid


def local_to_canonical(offsets: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """offsets float [H,W,P,3] in each cell's (t, b, n) frame -> float32 [H,W,P,3] canonical."""
    return np.einsum("hwij,hwpj->hwpi", frames.astype(np.float32), offsets.astype(np.float32)).astype(np.float32)

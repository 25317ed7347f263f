"""Reference UV-cell → (face, barycentric) rasteriser for any UV-mapped triangle mesh.

The canonical template provides its own ``uv_cell_lookup(res)``; this one serves meshes that are not the
template (the synthetic test body) and can cross-check the template's. Texel (r, c) of a res×res grid has
its centre at uv = ((c + 0.5)/res, 1 − (r + 0.5)/res) (contracts.md). A Python loop over *faces* (each
touching a handful of texels) keeps memory small; it runs once per template and resolution, never per strand.
"""
from __future__ import annotations

import numpy as np


def uv_cell_lookup(uv: np.ndarray, uv_faces: np.ndarray, res: int, *, eps: float = 1e-6
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rasterise UV triangles onto a res×res grid of texel centres.

    uv float [U,2], uv_faces int [F,3] → (face int64 [res,res] (−1 where empty), bary float32 [res,res,3]
    (weights of the face's 3 corners, summing to 1), valid bool [res,res]). Where charts overlap, the lowest
    face index wins.
    """
    uv = np.asarray(uv, dtype=np.float64)
    tri = uv[np.asarray(uv_faces, dtype=np.int64)]                   # [F,3,2]
    face = np.full((res, res), -1, dtype=np.int64)
    bary = np.zeros((res, res, 3), dtype=np.float32)
    # texel index ranges covered by each triangle's bounding box
    cols_lo = np.clip(np.ceil(tri[..., 0].min(1) * res - 0.5), 0, res).astype(int)
    cols_hi = np.clip(np.floor(tri[..., 0].max(1) * res - 0.5), -1, res - 1).astype(int)
    rows_lo = np.clip(np.ceil((1.0 - tri[..., 1].max(1)) * res - 0.5), 0, res).astype(int)
    rows_hi = np.clip(np.floor((1.0 - tri[..., 1].min(1)) * res - 0.5), -1, res - 1).astype(int)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    for f in np.nonzero((np.abs(det) > 1e-14) & (cols_hi >= cols_lo) & (rows_hi >= rows_lo))[0]:
        rr, cc = np.meshgrid(np.arange(rows_lo[f], rows_hi[f] + 1), np.arange(cols_lo[f], cols_hi[f] + 1), indexing="ij")
        pu, pv = (cc + 0.5) / res, 1.0 - (rr + 0.5) / res
        l1 = ((pu - a[f, 0]) * (c[f, 1] - a[f, 1]) - (c[f, 0] - a[f, 0]) * (pv - a[f, 1])) / det[f]
        l2 = ((b[f, 0] - a[f, 0]) * (pv - a[f, 1]) - (pu - a[f, 0]) * (b[f, 1] - a[f, 1])) / det[f]
        l0 = 1.0 - l1 - l2
        inside = (l0 >= -eps) & (l1 >= -eps) & (l2 >= -eps) & (face[rr, cc] < 0)
        r_in, c_in = rr[inside], cc[inside]
        face[r_in, c_in] = f
        w = np.clip(np.stack([l0[inside], l1[inside], l2[inside]], axis=-1), 0.0, None)
        bary[r_in, c_in] = w / w.sum(axis=-1, keepdims=True)
    return face, bary, face >= 0

"""Rasterise the UV layout: which face and barycentric covers each texel of an H×W UV image.

Texel (row r, col c) samples uv = ((c + 0.5)/W, 1 − (r + 0.5)/H); row 0 is v = 1 (USD / OpenGL convention).
"""
from __future__ import annotations

import numpy as np

_CHUNK = 1 << 21  # (face, texel) candidate pairs evaluated at once: ~100 MB of temporaries


def rasterize_uv(uv: np.ndarray, uv_faces: np.ndarray, res: int) -> tuple[np.ndarray, np.ndarray]:
    """(face int64 [res,res] with -1 outside every chart, bary float32 [res,res,3]).

    A texel inside several triangles (shared edges) belongs to the highest face index. Vectorised over every
    (face, texel-of-its-bounding-box) pair; the arithmetic is the per-face loop's, so the bytes are the same.
    """
    face = np.full((res, res), -1, dtype=np.int64)
    bary = np.zeros((res, res, 3), dtype=np.float32)
    # texel-space coordinates: x = u*res - 0.5 (column), y = (1 - v)*res - 0.5 (row)
    p = np.stack([uv[:, 0] * res - 0.5, (1.0 - uv[:, 1]) * res - 0.5], axis=1).astype(np.float64)
    tri = p[uv_faces]  # [F,3,2]
    lo = np.clip(np.floor(tri.min(axis=1)).astype(int), 0, res - 1)
    hi = np.clip(np.ceil(tri.max(axis=1)).astype(int), 0, res - 1)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    den = (b[:, 1] - c[:, 1]) * (a[:, 0] - c[:, 0]) + (c[:, 0] - b[:, 0]) * (a[:, 1] - c[:, 1])
    eps = 1e-9
    faces = np.flatnonzero(np.abs(den) > 1e-14)
    nx = hi[faces, 0] - lo[faces, 0] + 1
    count = nx * (hi[faces, 1] - lo[faces, 1] + 1)
    ends = np.cumsum(count)
    start = 0
    while start < len(faces):  # chunks of whole faces, in ascending face order
        stop = max(start + 1, int(np.searchsorted(ends, (ends[start - 1] if start else 0) + _CHUNK, "right")))
        fs, n = faces[start:stop], count[start:stop]
        f = np.repeat(fs, n)
        off = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
        w_ = np.repeat(nx[start:stop], n)
        X = lo[f, 0] + off % w_
        Y = lo[f, 1] + off // w_
        w0 = ((b[f, 1] - c[f, 1]) * (X - c[f, 0]) + (c[f, 0] - b[f, 0]) * (Y - c[f, 1])) / den[f]
        w1 = ((c[f, 1] - a[f, 1]) * (X - c[f, 0]) + (a[f, 0] - c[f, 0]) * (Y - c[f, 1])) / den[f]
        w2 = 1.0 - w0 - w1
        inside = (w0 >= -eps) & (w1 >= -eps) & (w2 >= -eps)
        f, t = f[inside], Y[inside] * res + X[inside]
        # the highest face of each texel wins, as if the faces were drawn in order (later chunks: higher faces)
        flat = face.reshape(-1)
        flat[t] = -1
        np.maximum.at(flat, t, f)
        win = flat[t] == f
        bary.reshape(-1, 3)[t[win]] = np.stack([w0[inside][win], w1[inside][win], w2[inside][win]], axis=1)
        start = stop
    return face, bary

"""Rasterise the UV layout: which face and barycentric covers each texel of an H×W UV image.

Texel (row r, col c) samples uv = ((c + 0.5)/W, 1 − (r + 0.5)/H); row 0 is v = 1 (USD / OpenGL convention).
"""
from __future__ import annotations

import numpy as np


def rasterize_uv(uv: np.ndarray, uv_faces: np.ndarray, res: int) -> tuple[np.ndarray, np.ndarray]:
    """(face int64 [res,res] with -1 outside every chart, bary float32 [res,res,3])."""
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
    for f in np.flatnonzero(np.abs(den) > 1e-14):
        ys = np.arange(lo[f, 1], hi[f, 1] + 1)
        xs = np.arange(lo[f, 0], hi[f, 0] + 1)
        X, Y = np.meshgrid(xs, ys)
        w0 = ((b[f, 1] - c[f, 1]) * (X - c[f, 0]) + (c[f, 0] - b[f, 0]) * (Y - c[f, 1])) / den[f]
        w1 = ((c[f, 1] - a[f, 1]) * (X - c[f, 0]) + (a[f, 0] - c[f, 0]) * (Y - c[f, 1])) / den[f]
        w2 = 1.0 - w0 - w1
        inside = (w0 >= -eps) & (w1 >= -eps) & (w2 >= -eps)
        if not inside.any():
            continue
        yy, xx = Y[inside], X[inside]
        face[yy, xx] = f
        bary[yy, xx] = np.stack([w0[inside], w1[inside], w2[inside]], axis=1)
    return face, bary

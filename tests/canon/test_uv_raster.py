"""The vectorised UV rasteriser gives the bytes of the per-face reference loop (highest face wins)."""
import numpy as np

from animallift.canon.template import load_template
from animallift.canon.uv_raster import rasterize_uv


def _reference(uv, uv_faces, res):
    face = np.full((res, res), -1, dtype=np.int64)
    bary = np.zeros((res, res, 3), dtype=np.float32)
    p = np.stack([uv[:, 0] * res - 0.5, (1.0 - uv[:, 1]) * res - 0.5], axis=1).astype(np.float64)
    tri = p[uv_faces]
    lo = np.clip(np.floor(tri.min(axis=1)).astype(int), 0, res - 1)
    hi = np.clip(np.ceil(tri.max(axis=1)).astype(int), 0, res - 1)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    den = (b[:, 1] - c[:, 1]) * (a[:, 0] - c[:, 0]) + (c[:, 0] - b[:, 0]) * (a[:, 1] - c[:, 1])
    for f in np.flatnonzero(np.abs(den) > 1e-14):
        X, Y = np.meshgrid(np.arange(lo[f, 0], hi[f, 0] + 1), np.arange(lo[f, 1], hi[f, 1] + 1))
        w0 = ((b[f, 1] - c[f, 1]) * (X - c[f, 0]) + (c[f, 0] - b[f, 0]) * (Y - c[f, 1])) / den[f]
        w1 = ((c[f, 1] - a[f, 1]) * (X - c[f, 0]) + (a[f, 0] - c[f, 0]) * (Y - c[f, 1])) / den[f]
        w2 = 1.0 - w0 - w1
        inside = (w0 >= -1e-9) & (w1 >= -1e-9) & (w2 >= -1e-9)
        face[Y[inside], X[inside]] = f
        bary[Y[inside], X[inside]] = np.stack([w0[inside], w1[inside], w2[inside]], axis=1)
    return face, bary


def test_vectorised_raster_matches_reference_bytes(monkeypatch):
    t = load_template()
    import animallift.canon.uv_raster as R

    monkeypatch.setattr(R, "_CHUNK", 5000)  # several chunks: later chunks must still win over earlier ones
    for res in (24, 64):
        f, b = rasterize_uv(t.uv, t.uv_faces, res)
        rf, rb = _reference(t.uv, t.uv_faces, res)
        assert np.array_equal(f, rf) and b.tobytes() == rb.tobytes()
        assert (f >= 0).mean() > 0.5

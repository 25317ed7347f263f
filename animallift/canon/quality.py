"""Measured quality of the template: triangle angles, UV coverage, overlaps and texel-density stretch."""
from __future__ import annotations

import numpy as np


def min_angles_deg(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Smallest interior angle of every triangle, degrees [F]."""
    t = np.asarray(vertices, dtype=np.float64)[faces]
    e = [np.linalg.norm(t[:, (k + 1) % 3] - t[:, (k + 2) % 3], axis=1) for k in range(3)]  # side opposite k
    ang = []
    for k in range(3):
        a, b, c = e[k], e[(k + 1) % 3], e[(k + 2) % 3]
        ang.append(np.arccos(np.clip((b * b + c * c - a * a) / (2 * b * c + 1e-30), -1, 1)))
    return np.degrees(np.min(np.stack(ang), axis=0))


def triangle_quality(vertices, faces) -> dict:
    a = min_angles_deg(vertices, faces)
    return {"min_angle_deg": float(a.min()), "frac_min_angle_ge_20": float((a >= 20).mean()),
            "median_min_angle_deg": float(np.median(a))}


def uv_signed_areas(uv: np.ndarray, uv_faces: np.ndarray) -> np.ndarray:
    t = np.asarray(uv, dtype=np.float64)[uv_faces]
    return 0.5 * ((t[:, 1, 0] - t[:, 0, 0]) * (t[:, 2, 1] - t[:, 0, 1]) - (t[:, 2, 0] - t[:, 0, 0]) * (t[:, 1, 1] - t[:, 0, 1]))


def texel_density(template) -> np.ndarray:
    """sqrt(UV area / 3-D area) per triangle, normalised by its median (1 = uniform)."""
    a_uv = uv_signed_areas(template.uv, template.uv_faces)
    t = template.vertices.astype(np.float64)[template.faces]
    a3 = 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    d = np.sqrt(np.clip(a_uv, 0, None) / a3)
    return d / np.median(d)


def uv_overlap_texels(uv: np.ndarray, uv_faces: np.ndarray, res: int = 512) -> int:
    """Texels whose centre lies strictly inside two or more UV triangles (0 for a valid layout)."""
    count = np.zeros((res, res), dtype=np.int32)
    p = np.stack([uv[:, 0] * res - 0.5, (1.0 - uv[:, 1]) * res - 0.5], axis=1).astype(np.float64)
    tri = p[uv_faces]
    lo = np.clip(np.floor(tri.min(axis=1)).astype(int), 0, res - 1)
    hi = np.clip(np.ceil(tri.max(axis=1)).astype(int), 0, res - 1)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    den = (b[:, 1] - c[:, 1]) * (a[:, 0] - c[:, 0]) + (c[:, 0] - b[:, 0]) * (a[:, 1] - c[:, 1])
    eps = 1e-6
    for f in np.flatnonzero(np.abs(den) > 1e-14):
        X, Y = np.meshgrid(np.arange(lo[f, 0], hi[f, 0] + 1), np.arange(lo[f, 1], hi[f, 1] + 1))
        w0 = ((b[f, 1] - c[f, 1]) * (X - c[f, 0]) + (c[f, 0] - b[f, 0]) * (Y - c[f, 1])) / den[f]
        w1 = ((c[f, 1] - a[f, 1]) * (X - c[f, 0]) + (a[f, 0] - c[f, 0]) * (Y - c[f, 1])) / den[f]
        inside = (w0 > eps) & (w1 > eps) & (1 - w0 - w1 > eps)
        count[Y[inside], X[inside]] += 1
    return int((count > 1).sum())


def uv_stats(template) -> dict:
    ar = uv_signed_areas(template.uv, template.uv_faces)
    d = texel_density(template)
    p = np.percentile(d, [1, 5, 50, 95, 99])
    return {"coverage": float(ar.sum()), "flipped_triangles": int((ar <= 0).sum()),
            "in_bounds": bool(template.uv.min() >= 0 and template.uv.max() <= 1),
            "texel_density_percentiles_1_5_50_95_99": [float(x) for x in p],
            "texel_density_ratio_p95_p5": float(p[3] / p[1]), "texel_density_ratio_p99_p1": float(p[4] / p[0])}

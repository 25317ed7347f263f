"""Geometry metric: Chamfer-L1 after unit-bounding-box normalisation and similarity ICP (the paper's protocol).

Protocol (every step seeded, so the same inputs give the same number):

1. sample ``n_points`` points on each triangle surface, area-weighted, uniform inside each triangle
   (prediction with ``seed``, ground truth with ``seed + 1``: independent samples);
2. normalise each point set on its own to a unit bounding box: centre the axis-aligned box at the origin and
   divide by its longest side (so the longest side is 1);
3. align prediction to ground truth with similarity ICP: each iteration pairs every point with its nearest
   neighbour in the other set (both directions, so a shrinking fit is not rewarded) and solves the
   rotation, uniform scale and translation in closed form (Umeyama 1991, with scale), starting from the
   identity (both shapes are in the canonical frame, so they start roughly aligned); the fit uses the first
   ``icp_points`` samples of each set (the samples are i.i.d., so that is a random subset) and the resulting
   transform is applied to all of them;
4. Chamfer-L1 = ½ (mean_p min_q ‖p − q‖₂ + mean_q min_p ‖q − p‖₂): the symmetric *mean of unsquared
   Euclidean* nearest-neighbour distances (the "L1" names the unsquared distance, as in Occupancy Networks),
   in units of the GT's unit bounding box.

Two independent samples of the same surface give a small floor (≈0.005 at 10k points for a
unit-box animal; ≈0.0075 at 4k), not 0.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from animallift.errors import InputError


@dataclass(frozen=True)
class ChamferConfig:
    """Parameters of the geometry protocol."""

    n_points: int = 10000
    """points sampled on each surface"""
    icp_points: int = 2000
    """samples per set used to fit the ICP transform (speed; the Chamfer distance uses all n_points)"""
    icp_iters: int = 30
    """maximum similarity-ICP iterations"""
    icp_tol: float = 1e-7
    """stop when the mean paired distance improves by less than this (unit-box units)"""
    seed: int = 0
    """sampling seed (prediction uses seed, ground truth seed + 1)"""


def sample_surface(vertices: np.ndarray, faces: np.ndarray, n: int, seed: int) -> np.ndarray:
    """Area-weighted uniform samples on a triangle mesh.

    vertices float [V,3], faces int [F,3] -> float64 [n,3]. Raises InputError on a mesh with no area.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
        raise InputError(f"mesh must be vertices [V,3] and faces [F,3], got {v.shape} and {f.shape}")
    if not np.all(np.isfinite(v)):
        raise InputError("mesh has non-finite vertex positions; check the prediction")
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    total = float(area.sum())
    if total <= 0:
        raise InputError("mesh has zero surface area; cannot sample points for Chamfer distance")
    rng = np.random.default_rng(seed)
    idx = rng.choice(len(f), size=n, p=area / total)
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)  # sqrt makes the barycentric samples uniform over the triangle's area
    w0, w1, w2 = 1.0 - s, s * (1.0 - r2), s * r2
    return w0[:, None] * a[idx] + w1[:, None] * b[idx] + w2[:, None] * c[idx]


def normalise_unit_bbox(points: np.ndarray) -> np.ndarray:
    """Centre the axis-aligned bounding box at 0 and scale its longest side to 1. [n,3] -> [n,3]."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    extent = float((hi - lo).max())
    if extent <= 0:
        raise InputError("point set is degenerate (zero bounding box)")
    return (points - 0.5 * (lo + hi)) / extent


def umeyama(src: np.ndarray, dst: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Closed-form similarity (scale s, rotation R [3,3], translation t [3]) minimising Σ‖s R src + t − dst‖².

    src, dst float [n,3] paired rows. Umeyama (1991), with the reflection fix.
    """
    mu_s, mu_d = src.mean(axis=0), dst.mean(axis=0)
    xs, xd = src - mu_s, dst - mu_d
    var_s = float((xs**2).sum() / len(src))
    cov = xd.T @ xs / len(src)
    u, d, vt = np.linalg.svd(cov)
    sign = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        sign[2, 2] = -1.0
    rot = u @ sign @ vt
    scale = float(np.trace(np.diag(d) @ sign) / var_s) if var_s > 0 else 1.0
    trans = mu_d - scale * rot @ mu_s
    return scale, rot, trans


def similarity_icp(src: np.ndarray, dst: np.ndarray, iters: int = 30,
                   tol: float = 1e-7) -> tuple[float, np.ndarray, np.ndarray]:
    """Similarity ICP with symmetric pairs aligning ``src`` [n,3] to ``dst`` [m,3].

    Returns (scale, rotation [3,3], translation [3]) with aligned = scale · src @ rotation.T + translation.
    """
    tree_d = cKDTree(dst)
    cur = src.copy()
    s, r, t = 1.0, np.eye(3), np.zeros(3)
    prev = np.inf
    for _ in range(iters):
        d_sd, j = tree_d.query(cur)
        d_ds, i = cKDTree(cur).query(dst)
        err = 0.5 * (d_sd.mean() + d_ds.mean())
        if prev - err < tol:
            break
        prev = err
        # pairs from both directions: src point -> its NN in dst, and dst point -> its NN in src
        pair_src = np.concatenate([src, src[i]])
        pair_dst = np.concatenate([dst[j], dst])
        s, r, t = umeyama(pair_src, pair_dst)
        cur = s * src @ r.T + t
    return s, r, t


def chamfer_l1(a: np.ndarray, b: np.ndarray) -> float:
    """½ (mean NN distance a→b + mean NN distance b→a), Euclidean, unsquared. a [n,3], b [m,3]."""
    d_ab, _ = cKDTree(b).query(a)
    d_ba, _ = cKDTree(a).query(b)
    return float(0.5 * (d_ab.mean() + d_ba.mean()))


def chamfer_l1_protocol(
    pred_vertices: np.ndarray,
    gt_vertices: np.ndarray,
    faces: np.ndarray,
    cfg: ChamferConfig = ChamferConfig(),
    gt_faces: np.ndarray | None = None,
) -> float:
    """The paper's CD-L1 between a predicted and a GT mesh (see module docstring).

    pred_vertices [N,3], gt_vertices [M,3] (any consistent length unit; the result is in unit-box units),
    faces [F,3] for the prediction, gt_faces for the GT (defaults to ``faces``: shared topology).
    """
    p = normalise_unit_bbox(sample_surface(pred_vertices, faces, cfg.n_points, cfg.seed))
    g = normalise_unit_bbox(sample_surface(gt_vertices, faces if gt_faces is None else gt_faces,
                                           cfg.n_points, cfg.seed + 1))
    k = min(cfg.icp_points, cfg.n_points)
    s, r, t = similarity_icp(p[:k], g[:k], cfg.icp_iters, cfg.icp_tol)
    return chamfer_l1(s * p @ r.T + t, g)

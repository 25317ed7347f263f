"""The fur: every guide strand in ONE linear UsdGeomBasisCurves prim (usd-dcc.md §1.3–1.5, §3).

Linear + nonperiodic + vertex widths is the only combination Blender, Maya and Hydra read alike. Root UV is
written twice, as ``primvars:st`` and ``primvars:surface_uv_coordinate`` (Blender's native hair attribute),
both uniform (one per curve); ``primvars:child_count`` is uniform int; ``primvars:displayColor`` (uniform,
linear RGB) is the coat colour at each root; ``primvars:rest`` (vertex) repeats the rest-pose points for
Houdini's Guide Deform (usd-dcc.md §3), which must survive skinning of ``points``. Arrays go through
``Vt.*Array.FromNumpy`` (perf-facts.md §4: 250k × 64 points in ~0.6 s against ~27 s for a Python loop).
"""
from __future__ import annotations

import numpy as np
from pxr import Sdf, Usd, UsdGeom, UsdSkel, Vt

from animallift.usd.skel import bind_skin, normalise_weights


def column_min(a: np.ndarray) -> np.ndarray:
    """Per-column minimum of [N,3] (column by column: ~3x faster than ``a.min(0)`` on 16M points)."""
    return np.array([a[:, i].min() for i in range(a.shape[1])], dtype=np.float32)


def column_max(a: np.ndarray) -> np.ndarray:
    """Per-column maximum of [N,3]; see :func:`column_min`."""
    return np.array([a[:, i].max() for i in range(a.shape[1])], dtype=np.float32)


def write_curves(stage: Usd.Stage, path: str, *, points: np.ndarray, widths: np.ndarray, root_uv: np.ndarray,
                 child_count: np.ndarray, colors: np.ndarray | None = None, skel: UsdSkel.Skeleton | None = None,
                 skin_indices: np.ndarray | None = None, skin_weights: np.ndarray | None = None) -> UsdGeom.BasisCurves:
    """Write M guide strands of P points each.

    ``points`` float [M,P,3] (USD frame, metres; point 0 the root, on the skin); ``widths`` float [M,P] or [P]
    (metres, one per point: vertex interpolation); ``root_uv`` float [M,2]; ``child_count`` int [M];
    ``colors`` float [M,3] linear RGB per strand (``primvars:displayColor``, uniform), or None;
    ``skin_indices``/``skin_weights`` [M,K] per *strand*: every point of strand m gets strand m's influences
    (rigid per strand), so UsdSkel-aware tools (Hydra, Solaris, BakeSkinning) carry the fur with the body.
    """
    points = np.asarray(points)
    if points.ndim != 3 or points.shape[2] != 3:
        raise ValueError(f"strand points must be [M, P, 3], got {points.shape}")
    m, p = points.shape[:2]
    widths = np.broadcast_to(np.asarray(widths, dtype=np.float32), (m, p))
    root_uv = np.asarray(root_uv, dtype=np.float32)
    child_count = np.asarray(child_count)
    if root_uv.shape != (m, 2) or child_count.shape != (m,):
        raise ValueError(f"root_uv {root_uv.shape} must be [{m}, 2] and child_count {child_count.shape} [{m}]")

    curves = UsdGeom.BasisCurves.Define(stage, path)
    curves.CreateTypeAttr(UsdGeom.Tokens.linear)        # the fallback is cubic Bezier: always author it
    curves.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
    curves.CreateCurveVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(m, p, np.int32)))
    flat = np.ascontiguousarray(points.reshape(-1, 3), dtype=np.float32)
    curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(flat))
    curves.CreateWidthsAttr(Vt.FloatArray.FromNumpy(np.ascontiguousarray(widths).reshape(-1)))
    curves.SetWidthsInterpolation(UsdGeom.Tokens.vertex)
    if m:
        pad = float(widths.max()) / 2
        curves.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(np.stack([column_min(flat) - pad, column_max(flat) + pad])))
    pv = UsdGeom.PrimvarsAPI(curves.GetPrim())
    uv = Vt.Vec2fArray.FromNumpy(np.ascontiguousarray(root_uv))
    for name in ("st", "surface_uv_coordinate"):
        pv.CreatePrimvar(name, Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.uniform).Set(uv)
    pv.CreatePrimvar("child_count", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.uniform).Set(
        Vt.IntArray.FromNumpy(np.ascontiguousarray(child_count, np.int32)))
    pv.CreatePrimvar("rest", Sdf.ValueTypeNames.Point3fArray, UsdGeom.Tokens.vertex).Set(
        Vt.Vec3fArray.FromNumpy(flat))
    if colors is not None:
        colors = np.ascontiguousarray(colors, dtype=np.float32)
        if colors.shape != (m, 3):
            raise ValueError(f"colors {colors.shape} must be [{m}, 3]")
        curves.CreateDisplayColorPrimvar(UsdGeom.Tokens.uniform).Set(Vt.Vec3fArray.FromNumpy(colors))
    if skel is not None:
        if skin_indices is None or skin_weights is None:
            raise ValueError("skinned fur needs per-strand skin_indices and skin_weights")
        # normalise per strand, then repeat: M rows of work instead of M·P
        k = np.shape(skin_indices)[1]
        per_point = lambda a: np.broadcast_to(a[:, None, :], (m, p, k)).reshape(m * p, k)  # copy once, C order
        bind_skin(curves.GetPrim(), skel, per_point(np.asarray(skin_indices, np.int32)),
                  per_point(normalise_weights(skin_weights)), normalised=True)
    return curves

"""Does the fur follow the body? usd-core's reference skinning (``UsdSkel.BakeSkinning``) at one time code,
measured as the distance of every strand root from its own surface point on the skinned body.

Each root's surface point is the barycentric point of its face (recovered from the root UV), so this is an upper
bound of the distance to the nearest surface point. Used by tests and by ``pipeline animate --check``-style
reports; metres in the layer's units.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class SkinCheck:
    """time: the time code; body_moved: max |posed − rest| over body points (m); root_distance: float64 [M] (m)."""

    time: float
    body_moved: float
    root_distance: np.ndarray

    def percentile(self, q: float) -> float:
        return float(np.percentile(self.root_distance, q)) if self.root_distance.size else 0.0


def bake_and_measure(path: str | Path, time: float | None = None) -> SkinCheck:
    """Bake skinning of the layer at ``path`` in memory at ``time`` (default: the middle frame) and measure."""
    from pxr import Gf, Usd, UsdGeom, UsdSkel

    from animallift.fur.surface import locate_uv, surface_points

    stage = Usd.Stage.Open(str(path))
    if time is None:
        time = float(np.floor(0.5 * (stage.GetStartTimeCode() + stage.GetEndTimeCode())))
    body = UsdGeom.Mesh(stage.GetPrimAtPath("/Animal/Body"))
    fur = UsdGeom.BasisCurves(stage.GetPrimAtPath("/Animal/Fur"))
    rest = np.asarray(body.GetPointsAttr().Get(), np.float64)
    faces = np.asarray(body.GetFaceVertexIndicesAttr().Get(), np.int64).reshape(-1, 3)
    st = UsdGeom.PrimvarsAPI(body.GetPrim()).GetPrimvar("st")
    uv, uv_faces = np.asarray(st.Get(), np.float64), np.asarray(st.GetIndices(), np.int64).reshape(-1, 3)
    counts = np.asarray(fur.GetCurveVertexCountsAttr().Get(), np.int64)
    root_uv = np.asarray(UsdGeom.PrimvarsAPI(fur.GetPrim()).GetPrimvar("st").Get(), np.float64)
    if not UsdSkel.BakeSkinning(stage.Traverse(), Gf.Interval(time, time)):
        raise RuntimeError(f"{path}: UsdSkel.BakeSkinning failed")
    posed = np.asarray(body.GetPointsAttr().Get(time), np.float64)
    fur_pts = np.asarray(fur.GetPointsAttr().Get(time), np.float64)
    roots = fur_pts[np.concatenate([[0], np.cumsum(counts)[:-1]])] if counts.size else np.zeros((0, 3))
    face, bary, _ = locate_uv(uv, uv_faces, root_uv)
    dist = np.linalg.norm(roots - surface_points(posed, faces, face, bary), axis=1)
    return SkinCheck(time=float(time), body_moved=float(np.abs(posed - rest).max()), root_distance=dist)

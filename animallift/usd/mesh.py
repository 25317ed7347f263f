"""The skinned body: a triangle Mesh with `st`, normals and UsdSkel joint influences (usd-dcc.md §2)."""
from __future__ import annotations

import numpy as np
from pxr import Sdf, Usd, UsdGeom, UsdSkel, Vt

from animallift.normals import vertex_normals as _unit_normals
from animallift.usd.skel import bind_skin


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals as USD stores them: float32 [N,3] (:mod:`animallift.normals`)."""
    return _unit_normals(vertices, faces).astype(np.float32)


def write_mesh(stage: Usd.Stage, path: str, *, points: np.ndarray, faces: np.ndarray, uv: np.ndarray,
               uv_faces: np.ndarray, normals: np.ndarray, skel: UsdSkel.Skeleton | None = None,
               skin_indices: np.ndarray | None = None, skin_weights: np.ndarray | None = None) -> UsdGeom.Mesh:
    """Write a triangle mesh.

    ``points`` float [N,3] and ``normals`` float [N,3] in the USD frame; ``faces`` int [F,3] CCW outward
    (USD's default rightHanded orientation); ``uv`` float [U,2] with ``uv_faces`` int [F,3] (separate UV
    index buffer: seams) → indexed faceVarying ``primvars:st``; ``skin_indices``/``skin_weights`` [N,K].
    """
    faces = np.asarray(faces)
    uv_faces = np.asarray(uv_faces)
    if faces.ndim != 2 or faces.shape[1] != 3 or uv_faces.shape != faces.shape:
        raise ValueError(f"faces {faces.shape} and uv_faces {uv_faces.shape} must both be [F, 3]")
    pts = np.ascontiguousarray(points, dtype=np.float32)
    mesh = UsdGeom.Mesh.Define(stage, path)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(pts))
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(faces), 3, np.int32)))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(np.ascontiguousarray(faces, np.int32).reshape(-1)))
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)  # a dense scan-like mesh, not a cage
    mesh.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(normals, np.float32)))
    mesh.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    mesh.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(np.stack([pts.min(0), pts.max(0)])))
    st = UsdGeom.PrimvarsAPI(mesh.GetPrim()).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                                               UsdGeom.Tokens.faceVarying)
    st.Set(Vt.Vec2fArray.FromNumpy(np.ascontiguousarray(uv, np.float32)))
    st.SetIndices(Vt.IntArray.FromNumpy(np.ascontiguousarray(uv_faces, np.int32).reshape(-1)))
    if skel is not None:
        if skin_indices is None or skin_weights is None:
            raise ValueError("a skinned mesh needs skin_indices and skin_weights")
        bind_skin(mesh.GetPrim(), skel, skin_indices, skin_weights)
    return mesh


"""Read an AnimalLift USD asset back into arrays: the inverse of :func:`animallift.usd.asset.write_asset`.

Everything a derived asset needs (``pipeline animate / pose / edit / blend``) comes from the layer itself, so
any asset dir works, also one copied away from the artifact cache. Arrays come back in the canonical frame
(+X forward, +Y left, +Z up, metres). Strand roots' (face, bary) are not stored in USD: they are recovered from
the root UV (``primvars:st``) on the body's UV layout (:func:`animallift.fur.surface.locate_uv`).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from animallift.errors import InputError


from animallift.usd.animal import ROOT_SKIN_INFLUENCES, AnimalAsset  # noqa: F401  (re-exported: the typed owner)


class AssetReadError(InputError):
    """The USD layer is not an AnimalLift asset (or is damaged)."""


def _array(attr, dtype) -> np.ndarray:
    value = attr.Get() if attr else None
    if value is None:
        return np.zeros((0,), dtype=dtype)
    return np.asarray(value, dtype=dtype)


def _animallift_data(prim) -> dict:
    """A prim's ``animallift:*`` customData (a nested dictionary in USD: key paths split at ':') as plain data."""
    def plain(v):
        return {str(k): plain(x) for k, x in v.items()} if hasattr(v, "items") else v

    return plain(prim.GetCustomData().get("animallift", {}))


def _joint_tree(tokens: list[str]) -> tuple[tuple[str, ...], tuple[int, ...]]:
    index = {tok: i for i, tok in enumerate(tokens)}
    names, parents = [], []
    for tok in tokens:
        head, _, leaf = tok.rpartition("/")
        names.append(leaf)
        parents.append(index[head] if head else -1)
    return tuple(names), tuple(parents)


def _texture_file(stage, layer_path: Path) -> Path:
    from pxr import UsdShade

    prim = stage.GetPrimAtPath("/Animal/Looks/BodyMat/albedoTex")
    if not prim:
        raise AssetReadError(f"{layer_path}: no /Animal/Looks/BodyMat/albedoTex texture; is it an AnimalLift asset?")
    asset = UsdShade.Shader(prim).GetInput("file").Get()
    resolved = asset.resolvedPath or str((layer_path.parent / asset.path).resolve())
    path = Path(resolved)
    if not path.is_file():
        raise AssetReadError(f"{layer_path}: its texture {asset.path} is missing; copy the asset dir with its textures/ folder")
    return path


def _read_clips(stage, skel_prim, joints_usd: np.ndarray, parents, up_axis: str) -> tuple:
    from pxr import UsdSkel
    from scipy.spatial.transform import Rotation

    from animallift.anim.clips import Clip
    from animallift.usd.frame import points_from_usd, rotations_from_usd

    anims = [p for p in skel_prim.GetChildren() if p.IsA(UsdSkel.Animation)]
    if not anims:
        return ()
    bound = UsdSkel.BindingAPI(skel_prim).GetAnimationSourceRel().GetTargets()
    first = bound[0].name if bound else None
    # the bound clip first, then the order they were written in (customData animallift:order)
    anims.sort(key=lambda p: (p.GetName() != first, int(_animallift_data(p).get("order", 0)), p.GetName()))
    stage_fps = float(stage.GetTimeCodesPerSecond() or 24.0)
    parents = np.asarray(parents)
    rest_local0 = joints_usd[0]
    clips = []
    for prim in anims:
        anim = UsdSkel.Animation(prim)
        r_attr, t_attr = anim.GetRotationsAttr(), anim.GetTranslationsAttr()
        times = r_attr.GetTimeSamples()
        if not times:
            continue
        quats = np.stack([np.asarray(r_attr.Get(t), np.float64) for t in times])          # [T,J,4] x,y,z,w
        tr = np.stack([np.asarray(t_attr.Get(t), np.float64) for t in times]) if t_attr.GetTimeSamples() \
            else np.repeat(np.asarray(t_attr.Get(), np.float64)[None], len(times), axis=0)
        n_t, n_j = quats.shape[:2]
        rots = rotations_from_usd(Rotation.from_quat(quats.reshape(-1, 4)).as_matrix().reshape(n_t, n_j, 3, 3), up_axis)
        pose = Rotation.from_matrix(rots.reshape(-1, 3, 3)).as_rotvec().reshape(n_t, n_j, 3)
        trans = points_from_usd(tr[:, 0] - rest_local0, up_axis)
        cd = _animallift_data(prim)
        cd.pop("order", None)
        clips.append(Clip(name=prim.GetName(), pose=pose.astype(np.float32), trans=trans.astype(np.float32),
                          fps=float(cd.get("fps", stage_fps)), loop=bool(cd.get("loop", False)),
                          source=str(cd.get("source", "usd")), seed=cd.get("seed")))
    return tuple(clips)


def read_asset(path: str | Path) -> AnimalAsset:
    """Open an AnimalLift .usdc/.usda layer and return it as an :class:`AnimalAsset`; AssetReadError otherwise."""
    from pxr import Usd, UsdGeom, UsdSkel

    from animallift.fur.strand_rebuild import Strands
    from animallift.fur.surface import locate_uv
    from animallift.imaging import load_image
    from animallift.usd.frame import points_from_usd

    path = Path(path)
    if path.suffix.lower() == ".usdz":
        raise AssetReadError(f"{path}: .usdz packages cannot be edited in place; export the asset as .usdc "
                             f"(usd_export.format=usdc) and use that asset dir")
    stage = Usd.Stage.Open(str(path)) if path.is_file() else None
    if stage is None:
        raise AssetReadError(f"{path}: USD cannot open it; give the animal.usdc of a `pipeline run` asset dir")
    up_axis = str(UsdGeom.GetStageUpAxis(stage)).upper()
    root = stage.GetDefaultPrim()
    skel_prim, body_prim = stage.GetPrimAtPath("/Animal/Skel"), stage.GetPrimAtPath("/Animal/Body")
    if not (root and root.IsA(UsdSkel.Root) and skel_prim and body_prim):
        raise AssetReadError(f"{path}: not an AnimalLift asset (needs /Animal SkelRoot with Skel and Body)")
    cdata = _animallift_data(root)

    skel = UsdSkel.Skeleton(skel_prim)
    names, parents = _joint_tree([str(t) for t in skel.GetJointsAttr().Get()])
    bind = np.asarray(skel.GetBindTransformsAttr().Get(), np.float64)                      # [J,4,4] rows
    joints_usd = bind[:, 3, :3]
    joints = points_from_usd(joints_usd, up_axis).astype(np.float32)

    mesh = UsdGeom.Mesh(body_prim)
    vertices = points_from_usd(_array(mesh.GetPointsAttr(), np.float32), up_axis).astype(np.float32)
    counts = _array(mesh.GetFaceVertexCountsAttr(), np.int64)
    if counts.size == 0 or np.any(counts != 3):
        raise AssetReadError(f"{path}: the body must be a triangle mesh")
    faces = _array(mesh.GetFaceVertexIndicesAttr(), np.int64).reshape(-1, 3)
    normals = points_from_usd(_array(mesh.GetNormalsAttr(), np.float32), up_axis).astype(np.float32)
    st = UsdGeom.PrimvarsAPI(body_prim).GetPrimvar("st")
    uv = np.asarray(st.Get(), np.float32)
    uv_faces = np.asarray(st.GetIndices(), np.int64).reshape(-1, 3)
    binding = UsdSkel.BindingAPI(body_prim)
    k = binding.GetJointIndicesPrimvar().GetElementSize()
    skin_indices = np.asarray(binding.GetJointIndicesPrimvar().Get(), np.int64).reshape(-1, k)
    skin_weights = np.asarray(binding.GetJointWeightsPrimvar().Get(), np.float32).reshape(-1, k)

    tex_path = _texture_file(stage, path)
    texture = load_image(tex_path).rgb

    strands = root_skin = None
    fur_prim = stage.GetPrimAtPath("/Animal/Fur")
    if fur_prim:
        curves = UsdGeom.BasisCurves(fur_prim)
        counts = _array(curves.GetCurveVertexCountsAttr(), np.int64)
        if counts.size and np.any(counts != counts[0]):
            raise AssetReadError(f"{path}: fur curves must all have the same point count")
        m = int(counts.size)
        p = int(counts[0]) if m else 0
        points = points_from_usd(_array(curves.GetPointsAttr(), np.float32), up_axis).astype(np.float32).reshape(m, p, 3)
        widths = _array(curves.GetWidthsAttr(), np.float32).reshape(m, p)
        pv = UsdGeom.PrimvarsAPI(fur_prim)
        root_uv = np.asarray(pv.GetPrimvar("st").Get(), np.float32).reshape(m, 2)
        child_count = np.asarray(pv.GetPrimvar("child_count").Get(), np.int32).reshape(m)
        face, bary, _ = locate_uv(uv, uv_faces, root_uv)
        strands = Strands(points=points, widths=widths, root_uv=root_uv, child_count=child_count, face=face,
                          bary=bary, cell=np.full((m, 2), -1, np.int64))
        fb = UsdSkel.BindingAPI(fur_prim)
        if fb.GetJointIndicesPrimvar() and fb.GetJointIndicesPrimvar().HasValue():
            kf = fb.GetJointIndicesPrimvar().GetElementSize()
            idx = np.asarray(fb.GetJointIndicesPrimvar().Get(), np.int32).reshape(m, p, kf)[:, 0]
            w = np.asarray(fb.GetJointWeightsPrimvar().Get(), np.float32).reshape(m, p, kf)[:, 0]
            root_skin = (idx, w)
    clips = _read_clips(stage, skel_prim, joints_usd, parents, up_axis)
    return AnimalAsset(vertices=vertices, normals=normals, faces=faces, uv=uv, uv_faces=uv_faces, joints=joints,
                       joint_names=names, parents=parents, skin_indices=skin_indices, skin_weights=skin_weights,
                       texture=texture, texture_path=tex_path, strands=strands, root_skin=root_skin, clips=clips,
                       custom_data=cdata, up_axis=up_axis if up_axis in ("Y", "Z") else "Y")

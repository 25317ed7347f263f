"""The written asset: structure per usd-dcc.md §2, UsdValidation clean, skinning equal to lbs_np, atomic writes."""
import shutil

import numpy as np
import pytest
from pxr import Usd, UsdGeom, UsdShade, UsdSkel

from animallift.canon.lbs import lbs_np, sparse_to_dense_weights
from animallift.canon.skeleton import JOINT_NAMES, joint_paths
from animallift.usd import asset as asset_mod
from animallift.usd.asset import write_asset
from animallift.usd.frame import points_to_usd
from animallift.usd.validate import validate_asset, validation_problems

from usd_helpers import STRAND_POINTS, asset_kwargs


@pytest.fixture(scope="module")
def written(tmp_path_factory, animal, strands, root_skin, tail_wag):
    pose, trans = tail_wag
    out = tmp_path_factory.mktemp("asset") / "cat.usdc"
    return write_asset(out, **asset_kwargs(animal, strands, root_skin), pose=pose, trans=trans)


@pytest.fixture(scope="module")
def stage(written):
    return Usd.Stage.Open(str(written.path))


def test_root_is_a_component_skelroot_with_stage_metadata(stage, written):
    assert written.path.read_bytes()[:8] == b"PXR-USDC"
    root = stage.GetDefaultPrim()
    assert root.GetPath() == "/Animal" and root.IsA(UsdSkel.Root)
    assert Usd.ModelAPI(root).GetKind() == "component"
    assert UsdGeom.GetStageUpAxis(stage) == "Y" and UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode(), stage.GetTimeCodesPerSecond()) == (1, 5, 24)
    assert all(str(p.GetPath()).startswith("/Animal") for p in stage.Traverse())


def test_skeleton_has_35_joints_with_unique_leaves_and_bind_rest(stage, animal):
    skel = UsdSkel.Skeleton(stage.GetPrimAtPath("/Animal/Skel"))
    joints = list(skel.GetJointsAttr().Get())
    assert joints == joint_paths() and len(joints) == 35
    assert len({j.split("/")[-1] for j in joints}) == 35
    bind = np.array(skel.GetBindTransformsAttr().Get())
    rest = np.array(skel.GetRestTransformsAttr().Get())
    assert np.allclose(bind[:, 3, :3], points_to_usd(animal.joints), atol=1e-6)   # world bind
    assert np.allclose(rest[1, 3, :3], points_to_usd(animal.joints[1] - animal.joints[0]), atol=1e-6)  # local rest


def test_body_skinning_st_normals_and_material(stage, animal, written):
    body = stage.GetPrimAtPath("/Animal/Body")
    mesh = UsdGeom.Mesh(body)
    assert len(mesh.GetPointsAttr().Get()) == len(animal.vertices)
    assert len(mesh.GetNormalsAttr().Get()) == len(animal.vertices) and mesh.GetNormalsInterpolation() == "vertex"
    binding = UsdSkel.BindingAPI(body)
    assert body.HasAPI(UsdSkel.BindingAPI)
    for pv in (binding.GetJointIndicesPrimvar(), binding.GetJointWeightsPrimvar()):
        assert pv.GetElementSize() == 4 and pv.GetInterpolation() == "vertex"
    assert binding.GetSkeletonRel().GetTargets() == ["/Animal/Skel"]
    st = UsdGeom.PrimvarsAPI(body).GetPrimvar("st")
    assert st.GetInterpolation() == "faceVarying" and st.GetTypeName() == "texCoord2f[]"
    assert np.array_equal(np.array(st.GetIndices()), animal.uv_faces.reshape(-1))
    material, _ = UsdShade.MaterialBindingAPI(body).ComputeBoundMaterial()
    assert material.GetPath() == "/Animal/Looks/BodyMat"
    tex = UsdShade.Shader(stage.GetPrimAtPath("/Animal/Looks/BodyMat/albedoTex"))
    file_path = tex.GetInput("file").Get()
    assert file_path.path.startswith("./textures/") and not file_path.path.startswith("/")
    assert (written.path.parent / file_path.path).is_file() and file_path.resolvedPath == str(written.texture)
    reader = UsdShade.Shader(stage.GetPrimAtPath("/Animal/Looks/BodyMat/stReader"))
    assert reader.GetInput("varname").GetTypeName() == "string"


def test_fur_is_one_linear_curves_prim_with_tapered_widths_and_root_uv(stage, strands, root_skin):
    curves_prims = [p for p in stage.Traverse() if p.IsA(UsdGeom.BasisCurves)]
    assert [str(p.GetPath()) for p in curves_prims] == ["/Animal/Fur"]
    fur = UsdGeom.BasisCurves(curves_prims[0])
    assert fur.GetTypeAttr().Get() == "linear" and fur.GetWrapAttr().Get() == "nonperiodic"
    counts = np.array(fur.GetCurveVertexCountsAttr().Get())
    assert len(counts) == len(strands) and (counts == STRAND_POINTS).all()
    widths = np.array(fur.GetWidthsAttr().Get()).reshape(len(strands), STRAND_POINTS)
    assert fur.GetWidthsInterpolation() == "vertex"
    assert (np.diff(widths, axis=1) < 0).all() and widths[:, -1].max() < widths[:, 0].min()
    assert np.allclose(np.array(fur.GetPointsAttr().Get()), points_to_usd(strands.points).reshape(-1, 3))
    pv = UsdGeom.PrimvarsAPI(fur)
    for name in ("st", "surface_uv_coordinate"):
        p = pv.GetPrimvar(name)
        assert p.GetInterpolation() == "uniform" and p.GetTypeName() == "texCoord2f[]"
        assert np.allclose(np.array(p.Get()), strands.root_uv)
    cc = pv.GetPrimvar("child_count")
    assert cc.GetInterpolation() == "uniform" and np.array_equal(np.array(cc.Get()), strands.child_count)
    # rigid per strand: every point of strand m carries strand m's root influences
    idx = np.array(UsdSkel.BindingAPI(fur.GetPrim()).GetJointIndicesPrimvar().Get()).reshape(len(strands), STRAND_POINTS, 4)
    assert (idx == root_skin[0][:, None, :]).all()


def test_usd_validation_and_skel_checks_are_clean(written):
    assert validate_asset(written.path, expect_targets=("Body", "Fur")) == []


def test_validator_catches_a_missing_texture(tmp_path, animal):
    w = write_asset(tmp_path / "a.usda", **asset_kwargs(animal))
    w.texture.unlink()
    problems = validate_asset(w.path)
    assert any("MissingReference" in p for p in problems), problems


def test_bake_skinning_matches_lbs(tmp_path, written, animal, strands, root_skin, tail_wag):
    """UsdSkel's reference deformation of the exported asset equals our LBS, body and fur, in the USD frame."""
    copy = tmp_path / "bake.usdc"
    shutil.copy(written.path, copy)
    stage = Usd.Stage.Open(str(copy))
    assert UsdSkel.BakeSkinning(stage.Traverse())
    pose, trans = tail_wag
    body = UsdGeom.Mesh(stage.GetPrimAtPath("/Animal/Body")).GetPointsAttr()
    fur = UsdGeom.BasisCurves(stage.GetPrimAtPath("/Animal/Fur")).GetPointsAttr()
    dense = sparse_to_dense_weights(animal.skin_indices, animal.skin_weights)
    fur_dense = np.repeat(sparse_to_dense_weights(root_skin[0].astype(np.int64), root_skin[1]), STRAND_POINTS, axis=0)
    for t in (0, 4):
        want = points_to_usd(lbs_np(animal.vertices, dense, animal.joints, pose[t], trans[t]))
        got = np.array(body.Get(Usd.TimeCode(1 + t)))
        assert np.abs(got - want).max() < 1e-5
        want_fur = points_to_usd(lbs_np(strands.points.reshape(-1, 3), fur_dense, animal.joints, pose[t], trans[t]))
        assert np.abs(np.array(fur.Get(Usd.TimeCode(1 + t))) - want_fur).max() < 1e-5
    moved = np.abs(np.array(body.Get(5)) - np.array(body.Get(1))).max()
    assert moved > 0.05  # the animation really moves the body


@pytest.mark.parametrize("suffix", [".usda", ".usdz"])
def test_usda_and_usdz_variants(tmp_path, animal, strands, root_skin, suffix):
    w = write_asset(tmp_path / f"cat{suffix}", **asset_kwargs(animal, strands, root_skin))
    assert validate_asset(w.path, expect_targets=("Body", "Fur")) == []
    if suffix == ".usdz":
        from pxr import Sdf
        assert w.texture is None and not (tmp_path / "textures").exists()
        names = Sdf.ZipFile.Open(str(w.path)).GetFileNames()
        assert names == ["cat.usdc", "textures/cat_albedo.png"]
    else:
        assert w.path.read_text().startswith("#usda") and w.texture.is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([w.path.name] + ([] if w.texture is None else ["textures"]))


def test_z_up_and_no_fur(tmp_path, animal):
    w = write_asset(tmp_path / "z", **asset_kwargs(animal), up_axis="Z")
    assert w.path.suffix == ".usdc" and w.num_strands == 0
    stage = Usd.Stage.Open(str(w.path))
    assert UsdGeom.GetStageUpAxis(stage) == "Z"
    assert np.allclose(np.array(UsdGeom.Mesh(stage.GetPrimAtPath("/Animal/Body")).GetPointsAttr().Get()), animal.vertices)
    assert not stage.GetPrimAtPath("/Animal/Fur") and validation_problems(stage) == []


def test_same_inputs_same_bytes(tmp_path, animal, strands, root_skin):
    a = write_asset(tmp_path / "a" / "cat.usdc", **asset_kwargs(animal, strands, root_skin))
    b = write_asset(tmp_path / "b" / "cat.usdc", **asset_kwargs(animal, strands, root_skin))
    assert a.path.read_bytes() == b.path.read_bytes() and a.texture.read_bytes() == b.texture.read_bytes()


def test_texture_from_a_file_is_copied(tmp_path, animal):
    from animallift.imaging import write_png
    src = write_png(tmp_path / "src" / "albedo.png", animal.texture)
    w = write_asset(tmp_path / "out" / "cat.usdc", **asset_kwargs(animal, texture=src))
    assert w.texture.read_bytes() == src.read_bytes()


def test_failure_mid_write_leaves_nothing(tmp_path, animal, strands, root_skin, monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("disk full (simulated)")
    monkeypatch.setattr(asset_mod, "write_curves", boom)
    with pytest.raises(RuntimeError, match="simulated"):
        write_asset(tmp_path / "cat.usdc", **asset_kwargs(animal, strands, root_skin))
    assert list(tmp_path.iterdir()) == []


def test_failure_keeps_the_previous_asset(tmp_path, animal, strands, root_skin, monkeypatch):
    first = write_asset(tmp_path / "cat.usdc", **asset_kwargs(animal))
    before = first.path.read_bytes()
    monkeypatch.setattr(asset_mod, "write_curves", lambda *a, **k: (_ for _ in ()).throw(OSError("simulated")))
    with pytest.raises(OSError):
        write_asset(tmp_path / "cat.usdc", **asset_kwargs(animal, strands, root_skin))
    assert first.path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cat.usdc", "textures"]


def test_bad_suffix_and_duplicate_leaves(tmp_path, animal):
    with pytest.raises(ValueError, match=r"\.usdc, \.usda or \.usdz"):
        write_asset(tmp_path / "cat.obj", **asset_kwargs(animal))
    names = list(JOINT_NAMES)
    names[34] = "LEar"
    with pytest.raises(ValueError, match="unique"):
        write_asset(tmp_path / "cat.usdc", **asset_kwargs(animal), joint_names=names)
    assert list(tmp_path.iterdir()) == []


def test_exr_texture_is_not_marked_srgb(tmp_path, animal):
    from animallift.imaging import write_exr
    src = write_exr(tmp_path / "src" / "albedo.exr", animal.texture)
    w = write_asset(tmp_path / "out" / "cat.usda", **asset_kwargs(animal, texture=src))
    stage = Usd.Stage.Open(str(w.path))
    tex = UsdShade.Shader(stage.GetPrimAtPath("/Animal/Looks/BodyMat/albedoTex"))
    assert tex.GetInput("sourceColorSpace").Get() == "auto" and w.texture.suffix == ".exr"
    assert validate_asset(w.path) == []

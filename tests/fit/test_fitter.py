"""The photo fitter on a synthetic render (the exact mask is known): it recovers the silhouette, its result is
deterministic, and the USD ``photo`` clip reprojected through usd-core with K / world_to_camera reproduces the
IoU it recorded."""
import numpy as np
import pytest

pytest.importorskip("torch")

from animallift.canon.template import load_template  # noqa: E402
from animallift.fit.camera import silhouette_iou, world_to_camera_usd  # noqa: E402
from animallift.fit.fitter import FitConfig, fit_photo  # noqa: E402

RES = 128


@pytest.fixture(scope="module")
def scene():
    """(mask uint8 [RES,RES], true posed vertices): the template standing, seen from 70° azimuth by
    the project's renderer."""
    from animallift.synth.pose_apply import pose_mesh
    from animallift.synth.poses import POSES
    from animallift.synth.render.camera import Camera
    from animallift.synth.render.render import render

    t = load_template()
    p = POSES["stand"](np.random.default_rng(5), "dog")
    posed = pose_mesh(t.vertices, t.dense_weights(), t.joints, p.pose, contacts=p.contacts)
    centre = 0.5 * (posed.vertices.min(0) + posed.vertices.max(0))
    cam = Camera(azimuth_deg=70.0, elevation_deg=12.0, distance=2.4, fov_deg=45.0, target=tuple(centre))
    tex = np.full((16, 16, 3), 0.6, np.float32)
    r = render(posed.vertices, t.faces, t.uv, t.uv_faces, tex, None, cam, res=RES, ssaa=1)
    return r.mask_uint8(), posed.vertices


@pytest.fixture(scope="module")
def fitted(scene):
    mask, _ = scene
    return fit_photo(mask, load_template(), load_template().vertices, load_template().joints, "dog", FitConfig())


def test_fit_recovers_the_rendered_silhouette(scene, fitted):
    mask, _ = scene
    t = load_template()
    assert fitted.image_size == (RES, RES)
    # 0.81-0.84 with session 10's settings (3 key poses, a mesh one level below the template, 20 + 100 steps);
    # 0.74 with today's faster defaults (two levels below, 10 + 50 steps: a third of the CPU time, the devset's
    # traced-mask IoU held, benchmarks/RESULTS.md "Photo fit"); fine_steps=25 brings it back to 0.79
    assert fitted.iou >= 0.7, fitted
    # the recorded IoU is the hard silhouette of the returned pose + trans through K and world_to_camera
    from animallift.fit.overlay import posed_vertices

    world = posed_vertices(t, t.vertices, t.joints, fitted.pose, fitted.trans)
    assert silhouette_iou(world, t.faces, fitted.K, fitted.world_to_camera, mask) == pytest.approx(fitted.iou, abs=1e-6)
    assert world[:, 2].min() == pytest.approx(0.0, abs=1e-4)  # on the ground, the camera moved with it
    from animallift.synth.pose_limits import within_limits

    assert within_limits(fitted.pose)
    R = fitted.world_to_camera[:3, :3]
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-6) and np.linalg.det(R) == pytest.approx(1.0, abs=1e-6)


def test_usd_photo_clip_reprojects_to_the_recorded_iou(scene, fitted, tmp_path):
    """The asset as usd_export writes it (photo clip in the clip variant set, asset.json's world_to_camera in
    the Y-up stage frame): usd-core's skinning at the clip's one frame, projected, gives the fit's IoU."""
    from pxr import Gf, Usd, UsdGeom, UsdSkel

    from animallift.fit.report import photo_fit_summary
    from animallift.parts import CameraFit, Geometry, Texture
    from animallift.usd.animal import AnimalAsset, photo_clip

    mask, _ = scene
    t = load_template()
    asset = AnimalAsset.from_prediction(t, geometry=Geometry(t.vertices, t.joints),
                                        texture=Texture(np.full((8, 8, 3), 128, np.uint8)), strands=None,
                                        custom_data={"species": "dog"}, up_axis="Y")
    written = asset.write(tmp_path / "animal.usda", clips=(photo_clip(fitted.pose, fitted.trans),))
    summary = photo_fit_summary(CameraFit(np.array(fitted.image_size), fitted.K, fitted.world_to_camera,
                                          float(fitted.iou), fitted.pose, fitted.trans), "Y")
    assert summary["iou"] == pytest.approx(fitted.iou, abs=1e-4) and summary["image_size"] == [RES, RES]

    stage = Usd.Stage.Open(str(written.path))
    vset = stage.GetDefaultPrim().GetVariantSets().GetVariantSet("clip")
    assert "photo" in vset.GetVariantNames() and vset.GetVariantSelection() == "photo"
    assert UsdSkel.BakeSkinning(stage.Traverse(), Gf.Interval(1, 1))
    body = UsdGeom.Mesh(stage.GetPrimAtPath("/Animal/Body"))
    pts = np.asarray(body.GetPointsAttr().Get(1), np.float64)
    faces = np.asarray(body.GetFaceVertexIndicesAttr().Get(), np.int64).reshape(-1, 3)
    got = silhouette_iou(pts, faces, np.array(summary["K"]), np.array(summary["world_to_camera"]), mask)
    assert got == pytest.approx(fitted.iou, abs=0.01)
    # the Z-up conversion describes the same camera
    m_z = world_to_camera_usd(fitted.world_to_camera, "Z")
    assert np.allclose(m_z, fitted.world_to_camera)


def test_fit_is_deterministic_and_handles_an_empty_mask(scene):
    mask, _ = scene
    t = load_template()
    quick = FitConfig(res=48, steps=3, camera_steps=2, keep=1, poses=("stand",), azimuths=(90.0, -90.0))
    a = fit_photo(mask, t, t.vertices, t.joints, "dog", quick)
    b = fit_photo(mask, t, t.vertices, t.joints, "dog", quick)
    assert a.pose.tobytes() == b.pose.tobytes() and a.world_to_camera.tobytes() == b.world_to_camera.tobytes()
    assert a.iou == b.iou
    empty = fit_photo(np.zeros((40, 60), np.uint8), t, t.vertices, t.joints, "cat", quick)
    assert empty.image_size == (60, 40) and empty.iou == 0.0


def test_coarse_meshes_nest_in_the_template_and_draw_its_silhouette():
    """The fit's working meshes (one and two levels below the template) are the template's first vertices and
    draw nearly the template's silhouette: what lets the loop run on 388 vertices."""
    from animallift.fit.fitter import coarse_mesh
    from animallift.fit.silhouette import hard_silhouette, iou

    t = load_template()
    v = t.vertices
    xy = (v[:, [0, 2]] - v[:, [0, 2]].min(0)) / np.ptp(v[:, [0, 2]], 0).max() * 80 + 8
    xy[:, 1] = 96 - xy[:, 1]
    z = 2.0 - v[:, 1]
    full = hard_silhouette(xy, z, t.faces, 96, 96)
    for drop, n in ((1, 1546), (2, 388)):
        ids, tris = coarse_mesh(int(t.config.levels), len(v), drop)
        assert len(ids) == n and np.array_equal(ids, np.arange(n)) and tris.max() < n
        assert iou(hard_silhouette(xy[ids], z[ids], tris, 96, 96), full) >= 0.9


def test_coarse_to_fine_steps_run_on_the_finer_mesh(scene):
    """fine_steps > 0 continues the fit on the mesh one level below the template; still deterministic."""
    mask, _ = scene
    t = load_template()
    quick = FitConfig(res=48, steps=4, fine_steps=2, camera_steps=2, keep=1, poses=("stand",), azimuths=(90.0,))
    a = fit_photo(mask, t, t.vertices, t.joints, "dog", quick)
    b = fit_photo(mask, t, t.vertices, t.joints, "dog", quick)
    c = fit_photo(mask, t, t.vertices, t.joints, "dog", FitConfig(**{**quick.__dict__, "fine_steps": 0}))
    assert a.pose.tobytes() == b.pose.tobytes() and a.iou == b.iou
    assert a.pose.tobytes() != c.pose.tobytes()  # the two fine steps did move the pose

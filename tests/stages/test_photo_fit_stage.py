"""The photo_fit stage through its declaration (the output contract is checked on every call), what usd_export
makes of it (asset.json block in the USD frame, the low-IoU warning), and its place in pipeline.yaml."""
import re
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("torch")

ROOT = Path(__file__).resolve().parents[2]


def _recognition(mask: np.ndarray):
    from animallift.recognize.recognition import Recognition

    rows, cols = np.nonzero(mask)
    box = np.array([cols.min(), rows.min(), cols.max() + 1, rows.max() + 1], np.float32)
    probs = np.zeros(6, np.float32)
    probs[0] = 1.0
    from animallift.canon.breeds import load_breeds

    rec = Recognition(probs, np.zeros(len(load_breeds()), np.float32), np.arange(5), np.full(5, 0.2, np.float32),
                      1.0, box.astype(np.int64), box, mask, False, 0.25)
    return rec


def test_stage_output_meets_its_declaration():
    from animallift.canon.template import load_template
    from animallift.engine.stage import StageContext
    from animallift.fit.camera import project
    from animallift.fit.silhouette import hard_silhouette
    from animallift.parts import Geometry
    from animallift.fit.fitter import FitConfig
    from animallift.stages.photo_fit import DECLARATION

    t = load_template()
    # an exact mask: the template seen from its left side by a known camera
    K = np.array([[90.0, 0, 48], [0, 90.0, 40], [0, 0, 1]])
    M = np.eye(4)
    M[:3, :3] = [[-1, 0, 0], [0, 0, -1], [0, -1, 0]]
    M[:3, 3] = [0.0, 0.45, 1.8]
    xy, z = project(t.vertices, K, M)
    mask = (hard_silhouette(xy, z, t.faces, 80, 96) * 255).astype(np.uint8)
    params = FitConfig(res=48, steps=10, camera_steps=5, keep=1)
    out = DECLARATION(params, {"recognize": _recognition(mask), "geometry": Geometry(t.vertices, t.joints)},
                      StageContext("photo_fit", "k", Path(".")))
    assert list(out.image_size) == [96, 80]
    assert 0.3 < out.iou <= 1.0  # a short fit of an easy view
    assert out.K[0, 0] == pytest.approx(0.5 * 96 / np.tan(np.radians(55.0) / 2))


def test_usd_export_block_and_warning():
    from animallift.fit.report import LOW_IOU, fit_warning, photo_fit_summary
    from animallift.parts import CameraFit
    from animallift.recognize.recognition import add_warnings

    M = np.eye(4)
    M[:3, 3] = [0.1, 0.2, 3.0]
    fit = CameraFit(image_size=np.array([640, 480]), K=np.diag([500.0, 500.0, 1.0]), canonical_to_camera=M,
                    iou=0.42, pose=np.zeros((35, 3), np.float32), trans=np.zeros(3, np.float32))
    s = photo_fit_summary(fit, "Y")
    assert set(s) == {"image_size", "K", "world_to_camera", "iou"} and s["image_size"] == [640, 480]
    # a USD Y-up point (x, y, z) is the canonical (x, -z, y): the matrix takes USD points to the same camera point
    p_can = np.array([0.3, -0.2, 0.5, 1.0])
    p_usd = np.array([0.3, 0.5, 0.2, 1.0])
    assert np.allclose(np.array(s["world_to_camera"]) @ p_usd, M @ p_can)
    assert fit_warning(0.42) and fit_warning(LOW_IOU + 0.01) is None
    # usd_export adds it to the recognizer's warnings: the list in asset.json, one line in the run output
    two = add_warnings({"warnings": ["no dog"], "warning": "no dog"}, [fit_warning(0.42), fit_warning(0.9)])
    assert two["warnings"][0] == "no dog" and "IoU 0.42" in two["warnings"][1] and len(two["warnings"]) == 2
    assert two["warning"] == "; ".join(two["warnings"])


def test_pipeline_places_photo_fit_after_geometry():
    from animallift.engine.spec import load_spec

    for pipe in (ROOT / "pipeline.yaml", ROOT / "configs" / "pipeline_flow_texture.yaml"):
        spec = load_spec(pipe)
        order = list(spec.stages)
        assert spec.stages["photo_fit"].inputs == {"recognize": "recognize", "geometry": "geometry"}
        assert order.index("geometry") < order.index("photo_fit") < order.index("usd_export")
        assert spec.stages["usd_export"].inputs["photo_fit"] == "photo_fit"


@pytest.mark.parametrize("override, words", [
    ("photo_fit.poses=[stand, sitt]", "--set photo_fit: poses: unknown pose 'sitt'"),
    ("photo_fit.azimuths=[]", "azimuths: give at least one camera azimuth"),
    ("photo_fit.lr_pose=0", "--set photo_fit.lr_pose: must be > 0.0 and <= 1.0, got 0.0"),
])
def test_the_fitters_config_is_the_stage_params(override, words):
    """FitConfig is photo_fit's params class: every field is a --set param, checked before anything runs."""
    from animallift.engine.errors import SpecError
    from animallift.engine.spec import load_spec
    from animallift.fit.fitter import FitConfig

    spec = load_spec(ROOT / "pipeline.yaml", overrides=("photo_fit.margin=0.2",))
    assert isinstance(spec.stages["photo_fit"].params, FitConfig) and spec.stages["photo_fit"].params.margin == 0.2
    with pytest.raises(SpecError, match=re.escape(words)):
        load_spec(ROOT / "pipeline.yaml", overrides=(override,))

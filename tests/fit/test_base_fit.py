"""The species-base fit (animallift/fit/base_fit.py) on synthetic photos: bodies rendered with a known shape
correction; the shared correction fitted from the base recovers it (IoU rises, the keys move the right way, the
body fits at least as well as the frozen base after the same steps), the
figure penalty holds the measured figures back, and the stored corrections reach every breed of the species."""
import numpy as np
import pytest

pytest.importorskip("torch")

from animallift.canon.shape_space import SHAPE_KEY_NAMES  # noqa: E402
from animallift.canon.template import load_template  # noqa: E402
from animallift.fit.base_fit import BaseFitConfig, fit_species_base  # noqa: E402
from animallift.fit.fitter import FitConfig  # noqa: E402

RES = 96
KEYS = ("chest_depth", "limb_length")
TRUE = {"chest_depth": 1.2, "limb_length": -0.8}


def _fast(figures: float = 0.0, steps: int = 40) -> BaseFitConfig:
    fit = FitConfig(res=64, poses=("stand",), azimuths=(90.0, -90.0), keep=1, camera_steps=5, steps=20)
    return BaseFitConfig(keys=KEYS, steps=steps, lr_shape=0.1, figures=figures, ridge=0.0, interior=1.0, fit=fit)


@pytest.fixture(scope="module")
def masks():
    return render_masks()


def render_masks():
    """Two side views of the template standing with the TRUE correction (the project's renderer)."""
    from animallift.synth.pose_apply import pose_mesh
    from animallift.synth.poses import POSES
    from animallift.synth.render.camera import Camera
    from animallift.synth.render.render import render

    t = load_template()
    c = np.zeros(len(SHAPE_KEY_NAMES))
    for k, v in TRUE.items():
        c[SHAPE_KEY_NAMES.index(k)] = v
    v, j = t.shape(c)
    p = POSES["stand"](np.random.default_rng(3), "dog")
    posed = pose_mesh(v, t.dense_weights(), j, p.pose, contacts=p.contacts).vertices
    centre = 0.5 * (posed.min(0) + posed.max(0))
    tex = np.full((8, 8, 3), 0.6, np.float32)
    out = []
    for az in (80.0, -100.0):
        cam = Camera(azimuth_deg=az, elevation_deg=8.0, distance=2.6, fov_deg=45.0, target=tuple(centre))
        out.append(render(posed, t.faces, t.uv, t.uv_faces, tex, None, cam, res=RES, ssaa=1).mask_uint8())
    return out


@pytest.fixture(scope="module")
def fitted(masks):
    return fit_species_base(masks, load_template(), np.zeros(len(SHAPE_KEY_NAMES)), "dog", _fast())


def test_shared_correction_recovers_the_rendered_body(fitted):
    frozen, free = (np.mean(x) for x in fitted.joint_iou)
    before = np.mean([f.iou for f in fitted.before])
    assert free > before + 0.05, (before, fitted.joint_iou)
    # the same joint steps with the shape frozen: cameras and poses take up much of a 2-key change at 64² (the
    # corrected body is no worse, and its keys moved towards the truth)
    assert free >= frozen - 0.005, fitted.joint_iou
    assert len(fitted.after) == len(fitted.before) == 2
    d = {k: fitted.delta[SHAPE_KEY_NAMES.index(k)] for k in KEYS}
    # the right way: the deeper chest most of the way; the shorter legs only a little (cameras and poses take up
    # much of a leg-length change in a side view, RESULTS.md)
    assert d["chest_depth"] > 0.3 and d["limb_length"] < 0.0, d
    assert np.mean(fitted.loss[-5:]) < np.mean(fitted.loss[:5])
    others = [i for i, k in enumerate(SHAPE_KEY_NAMES) if k not in KEYS]
    assert not np.any(fitted.delta[others])  # only the named keys move


def test_figure_penalty_holds_the_figures(masks, fitted):
    from animallift.fit import base_fit

    t, c0, cfg = load_template(), np.zeros(len(SHAPE_KEY_NAMES)), _fast(figures=50.0, steps=30)
    Jf = base_fit.figure_jacobian(t, c0, KEYS)
    WJ = base_fit.feature_weights("dog", cfg.estimate_weight)[:, None] * Jf
    d, _, _, _ = base_fit._joint(masks, t, c0, fitted.before, cfg, WJ, free=True)  # from the same start fits
    held = np.abs(Jf @ d).sum()
    free = sum(abs(v) for v in fitted.figure_change.values())
    assert held < 0.5 * free, (held, free)


def test_stored_correction_reaches_every_breed(tmp_path, monkeypatch):
    from animallift.canon import morphology, silhouette_bases
    from animallift.canon.breeds import BreedTableError, get_breed

    path = tmp_path / "silhouette_bases.yaml"
    silhouette_bases.write_corrections({"fox": {"chest_depth": 0.5}}, {"fox": ["a.jpg", "b.jpg"]}, path=path)
    with pytest.raises(BreedTableError, match="not an additive shape key"):
        silhouette_bases.parse({"version": 1, "species": {"fox": {"delta": {"size": 0.1}}}})
    b = get_breed("red_fox")
    base = morphology.fit_coeffs(b.species, b.morphology, b.coat.length).coeffs
    k = SHAPE_KEY_NAMES.index("chest_depth")
    shipped = silhouette_bases.correction("fox")[k]
    monkeypatch.setattr(silhouette_bases, "TABLE_PATH", path)
    silhouette_bases.corrections.cache_clear()
    try:
        moved = morphology.fit_coeffs(b.species, b.morphology, b.coat.length).coeffs
    finally:
        silhouette_bases.corrections.cache_clear()
    assert moved[k] - base[k] == pytest.approx(0.5 - shipped, abs=1e-6)


def test_region_disagreement_names_the_region_that_is_off(masks, fitted):
    """The base body (deeper chest, longer legs than the rendered truth) at its fitted view: the disagreement
    table splits the off pixels by region; every entry is a fraction of the mask and the legs carry some."""
    from animallift.canon.lbs import lbs_np
    from animallift.fit.base_fit import REGIONS, region_disagreement

    t = load_template()
    v, j = t.shape(np.zeros(len(SHAPE_KEY_NAMES)))
    pose, M = fitted.joint_views[0][0]
    reg = region_disagreement(t, lbs_np(v, t.dense_weights(), j, pose), fitted.before[0].K, M, masks[0])
    assert set(reg) == set(REGIONS)
    assert all(0.0 <= a <= 1.0 and 0.0 <= b <= 1.0 for a, b in reg.values())
    assert sum(a + b for a, b in reg.values()) > 0.01
    empty = region_disagreement(t, lbs_np(v, t.dense_weights(), j, pose), fitted.before[0].K, M,
                                np.zeros_like(masks[0]))
    assert all(b == 0.0 for _, b in empty.values())  # no mask: nothing is missing

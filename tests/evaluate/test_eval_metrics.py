"""Reference metrics on tiny known cases: Chamfer-L1 protocol, L1-Hair in cm, masked texture metrics."""
from __future__ import annotations

import numpy as np
import pytest
from _eval_data import fake_template
from scipy.spatial.transform import Rotation

from animallift.errors import InputError
from animallift.evaluate.fur import l1_hair_cm, l2_hair_cm
from animallift.evaluate.geometry import (ChamferConfig, chamfer_l1, chamfer_l1_protocol, normalise_unit_bbox,
                                          sample_surface, umeyama)
from animallift.evaluate.texture import PSNR_CAP, masked_l1, masked_psnr, masked_ssim, texture_metrics

CFG = ChamferConfig(n_points=4000, seed=0)


@pytest.fixture(scope="module")
def tmpl():
    return fake_template()


def test_umeyama_recovers_similarity():
    rng = np.random.default_rng(0)
    src = rng.standard_normal((50, 3))
    rot = Rotation.from_euler("xyz", [10, -20, 35], degrees=True).as_matrix()
    dst = 1.7 * src @ rot.T + np.array([0.3, -1.0, 2.0])
    s, r, t = umeyama(src, dst)
    assert s == pytest.approx(1.7, rel=1e-9)
    np.testing.assert_allclose(r, rot, atol=1e-9)
    np.testing.assert_allclose(t, [0.3, -1.0, 2.0], atol=1e-9)


def test_identical_shape_under_similarity_is_near_zero(tmpl):
    rot = Rotation.from_euler("xyz", [8, -12, 15], degrees=True).as_matrix()
    moved = 2.5 * tmpl.vertices @ rot.T + np.array([1.0, -3.0, 0.5])
    cd_same = chamfer_l1_protocol(tmpl.vertices, tmpl.vertices, tmpl.faces, CFG)
    cd_moved = chamfer_l1_protocol(moved, tmpl.vertices, tmpl.faces, CFG)
    # two independent 4k-point samples of one surface: a sampling floor well under 0.01 unit-box units
    assert cd_same < 0.01
    assert cd_moved < 0.01
    assert abs(cd_moved - cd_same) < 0.003


def test_different_shape_scores_higher(tmpl):
    other = tmpl.vertices.copy()
    other[:, 1] *= 2.5          # much wider body: not a similarity of the original
    other[other[:, 0] > 0.2, 2] += 0.15  # and a raised front
    cd = chamfer_l1_protocol(other, tmpl.vertices, tmpl.faces, CFG)
    assert cd > 0.03


def test_chamfer_known_offset():
    a = np.zeros((1, 3))
    b = np.array([[0.0, 0.3, 0.4]])
    assert chamfer_l1(a, b) == pytest.approx(0.5)   # unsquared Euclidean, averaged both ways


def test_sampling_is_seeded(tmpl):
    a = sample_surface(tmpl.vertices, tmpl.faces, 100, seed=3)
    b = sample_surface(tmpl.vertices, tmpl.faces, 100, seed=3)
    c = sample_surface(tmpl.vertices, tmpl.faces, 100, seed=4)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert chamfer_l1_protocol(tmpl.vertices * 1.1, tmpl.vertices, tmpl.faces, CFG) == \
        chamfer_l1_protocol(tmpl.vertices * 1.1, tmpl.vertices, tmpl.faces, CFG)


def test_unit_bbox():
    p = normalise_unit_bbox(np.array([[0.0, 0, 0], [4, 2, 1]]))
    np.testing.assert_allclose(p.max(0) - p.min(0), [1.0, 0.5, 0.25])
    np.testing.assert_allclose(p.max(0) + p.min(0), 0.0)


def test_degenerate_mesh_rejected():
    with pytest.raises(InputError, match="zero surface area"):
        sample_surface(np.zeros((3, 3)), np.array([[0, 1, 2]]), 10, 0)


def test_l1_hair_known_offset_in_cm():
    gt = np.zeros((4, 4, 3, 3), np.float32)
    pred = gt.copy()
    mask = np.zeros((4, 4), bool)
    mask[:2] = True
    pred[..., 2] = 0.002           # 2 mm along z on every point
    pred[~mask] = 1.0              # huge error outside the GT mask must be ignored
    # element-wise mean over xyz: (0 + 0 + 0.2 cm) / 3
    assert l1_hair_cm(pred, gt, mask) == pytest.approx(0.2 / 3, rel=1e-5)
    assert l2_hair_cm(pred, gt, mask) == pytest.approx(0.2, rel=1e-5)
    assert l1_hair_cm(gt, gt, mask) == 0.0
    assert np.isnan(l1_hair_cm(pred, gt, np.zeros((4, 4), bool)))


def test_l1_hair_shape_mismatch():
    with pytest.raises(InputError, match="fur_res"):
        l1_hair_cm(np.zeros((4, 4, 3, 3)), np.zeros((8, 8, 3, 3)), np.ones((8, 8), bool))


def test_texture_metrics_identical_and_known():
    rng = np.random.default_rng(0)
    gt = rng.random((32, 32, 3))
    mask = np.zeros((32, 32), bool)
    mask[4:28, 4:28] = True
    m = texture_metrics(gt, gt, mask)
    assert m["tex_l1"] == 0.0 and m["psnr"] == PSNR_CAP and m["ssim"] == pytest.approx(1.0)
    pred = gt.copy()
    pred[mask] = np.clip(gt[mask] + 0.1, 0, 1)
    pred[~mask] = 1 - gt[~mask]    # outside the mask: ignored
    err = np.clip(gt[mask] + 0.1, 0, 1) - gt[mask]
    assert masked_l1(pred, gt, mask) == pytest.approx(np.abs(err).mean())
    assert masked_psnr(pred, gt, mask) == pytest.approx(10 * np.log10(1 / (err**2).mean()))
    assert masked_ssim(pred, gt, mask) < 1.0
    u8 = (gt * 255).astype(np.uint8)
    assert masked_l1(u8, u8, mask) == 0.0


def test_texture_size_mismatch():
    with pytest.raises(InputError, match="texture_res"):
        masked_l1(np.zeros((8, 8, 3)), np.zeros((16, 16, 3)), np.ones((16, 16), bool))

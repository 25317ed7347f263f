"""Finding the animal: alpha mask, --bbox, or the EfficientNet-Lite0 class-activation map."""
import numpy as np
import pytest
import torch
from skimage import data

from animallift.errors import InputError
from animallift.imaging import BACKGROUND, load_image, write_png
from animallift.preprocess import (PIPELINE_CAM_THRESHOLD, PreprocessConfig, crop_box, mask_box, model_input,
                                   saliency_box)

CAT = data.chelsea()  # [300, 451, 3]


@pytest.fixture(scope="module")
def cat_on_canvas(tmp_path_factory):
    """The cat pasted at rows 300:600, cols 450:901 of a 700×1000 noisy grey canvas, saved as JPEG."""
    rng = np.random.default_rng(0)
    canvas = np.clip(115 + rng.normal(0, 8, (700, 1000, 3)), 0, 255).astype(np.uint8)
    canvas[300:600, 450:901] = CAT
    return write_png(tmp_path_factory.mktemp("pre") / "canvas.png", canvas)


def _overlap(box, region):
    x0, y0, x1, y1 = box
    rx0, ry0, rx1, ry1 = region
    inter = max(0, min(x1, rx1) - max(x0, rx0)) * max(0, min(y1, ry1) - max(y0, ry0))
    return inter / ((x1 - x0) * (y1 - y0)), inter / ((rx1 - rx0) * (ry1 - ry0))


def test_saliency_finds_the_cat(cat_on_canvas):
    torch.set_num_threads(1)
    img = load_image(cat_on_canvas)
    box = saliency_box(img.rgb)
    precision, recall = _overlap(box, (450, 300, 901, 600))
    assert precision > 0.6 and recall > 0.6, (box, precision, recall)
    x0, y0, x1, y1 = crop_box(img)                                       # the pipeline's lower CAM threshold
    wide = saliency_box(img.rgb, PreprocessConfig(cam_threshold=PIPELINE_CAM_THRESHOLD))
    assert x1 - x0 == y1 - y0                                            # square
    assert x0 <= wide[0] and y0 <= wide[1] and x1 >= wide[2] and y1 >= wide[3]  # margin around the box
    assert _overlap((x0, y0, x1, y1), (450, 300, 901, 600))[1] > 0.9     # the cat is inside the crop


def _ellipse_rgba(tmp_path):
    yy, xx = np.mgrid[0:300, 0:451]
    alpha = ((((yy - 120) / 60.0) ** 2 + ((xx - 300) / 90.0) ** 2) < 1).astype(np.uint8) * 255
    return load_image(write_png(tmp_path / "rgba.png", np.dstack([CAT, alpha])))


def test_mask_drives_the_crop(tmp_path):
    img = _ellipse_rgba(tmp_path)
    x0, y0, x1, y1 = crop_box(img, margin=0.0, find_animal=False)
    assert abs((x0 + x1) / 2 - 300.5) < 1.5 and abs((y0 + y1) / 2 - 120.5) < 1.5 and abs((x1 - x0) - 179) < 2
    x = model_input(img, 64, margin=0.0, find_animal=False)
    assert x.shape == (3, 64, 64) and x.dtype == np.float32


def test_user_bbox_wins_over_the_mask(tmp_path):
    img = _ellipse_rgba(tmp_path)
    assert crop_box(img, bbox=(0, 0, 100, 100), margin=0.0) == (0, 0, 100, 100)


def test_opaque_alpha_is_not_a_mask(tmp_path, cat_on_canvas):
    img = load_image(write_png(tmp_path / "opaque.png", np.dstack([CAT, np.full((300, 451), 255, np.uint8)])))
    assert img.mask is not None and mask_box(img.mask) is None
    # an all-opaque alpha must not stop the search for the animal: same crop as the photo without alpha
    rgb = load_image(cat_on_canvas).rgb
    opaque = load_image(write_png(tmp_path / "canvas_rgba.png",
                                  np.dstack([np.rint(rgb * 255).astype(np.uint8), np.full(rgb.shape[:2], 255, np.uint8)])))
    assert crop_box(opaque) == crop_box(load_image(cat_on_canvas)) != crop_box(opaque, find_animal=False)


def test_bbox_crop_and_padding(tmp_path):
    img = load_image(write_png(tmp_path / "cat.png", CAT))
    x = model_input(img, 128, bbox=(0, 0, 451, 300), margin=0.0).transpose(1, 2, 0)
    assert np.allclose(x[:10], BACKGROUND, atol=1e-3)                    # padding above the photo
    assert np.abs(x[64] - x[64].mean()).max() > 0.05                     # the photo in the middle


@pytest.mark.parametrize("box, match", [((1, 2, 3), "not four numbers"), (("a", "b", "c", "d"), "not four numbers"),
                                        ((10, 10, 5, 20), "outside"), ((0, 0, 500, 10), "outside")])
def test_bad_bbox(box, match, tmp_path):
    img = load_image(write_png(tmp_path / "cat.png", CAT))
    with pytest.raises(InputError, match=match):
        crop_box(img, bbox=box)

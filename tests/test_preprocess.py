"""Finding the animal: alpha mask, --bbox, or the EfficientNet-Lite0 class-activation map."""
import numpy as np
import pytest
import torch
from skimage import data

from animallift.errors import InputError
from animallift.imaging import BACKGROUND, load_image, write_png
from animallift.preprocess import PreprocessConfig, mask_box, parse_bbox, preprocess, square_crop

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
    from animallift.preprocess import saliency_box
    img = load_image(cat_on_canvas)
    box = saliency_box(img.rgb)
    precision, recall = _overlap(box, (450, 300, 901, 600))
    assert precision > 0.6 and recall > 0.6, (box, precision, recall)
    out = preprocess(img)
    assert out.method == "saliency" and out.image.shape == (256, 256, 3) and out.mask is None
    x0, y0, x1, y1 = out.box
    assert np.isclose(x1 - x0, y1 - y0)                                  # square
    assert x0 <= box[0] and y0 <= box[1] and x1 >= box[2] and y1 >= box[3]  # margin around the box


def test_mask_wins_and_crop_follows_it(tmp_path):
    yy, xx = np.mgrid[0:300, 0:451]
    alpha = ((((yy - 120) / 60.0) ** 2 + ((xx - 300) / 90.0) ** 2) < 1).astype(np.uint8) * 255
    img = load_image(write_png(tmp_path / "rgba.png", np.dstack([CAT, alpha])))
    out = preprocess(img, bbox="0,0,10,10", config=PreprocessConfig(size=64, margin=0.0))
    assert out.method == "mask" and out.mask.shape == (64, 64)
    x0, y0, x1, y1 = out.box
    assert abs((x0 + x1) / 2 - 300.5) < 1.5 and abs((y0 + y1) / 2 - 120.5) < 1.5 and abs((x1 - x0) - 179) < 2
    # the crop is tight on the ellipse's long axis: mask reaches the left/right edges, not top/bottom
    assert out.mask[32, 0] > 0.3 and out.mask[32, -1] > 0.3 and out.mask[0, 32] < 0.1


def test_opaque_alpha_is_not_a_mask(tmp_path):
    img = load_image(write_png(tmp_path / "opaque.png", np.dstack([CAT, np.full((300, 451), 255, np.uint8)])))
    assert img.mask is not None and mask_box(img.mask) is None
    out = preprocess(img, bbox="100,50,300,250")
    assert out.method == "bbox"


def test_bbox_crop_and_padding(tmp_path):
    img = load_image(write_png(tmp_path / "cat.png", CAT))
    out = preprocess(img, bbox="0,0,451,300", config=PreprocessConfig(size=128, margin=0.0))
    assert out.method == "bbox" and out.box == pytest.approx((0.0, -75.5, 451.0, 375.5))
    assert np.allclose(out.image[:10], BACKGROUND, atol=1e-3)            # padding above the photo
    assert np.abs(out.image[64] - out.image[64].mean()).max() > 0.05      # the photo in the middle


def test_square_crop_identity():
    a = np.random.default_rng(0).random((20, 20, 3)).astype(np.float32)
    out, sq = square_crop(a, (0, 0, 20, 20), 20, 0.0, 0.5)
    assert sq == (0, 0, 20, 20) and np.allclose(out, a, atol=1e-6)


@pytest.mark.parametrize("text, match", [("1,2,3", "not four numbers"), ("a,b,c,d", "not four numbers"),
                                         ("10,10,5,20", "outside"), ("0,0,500,10", "outside")])
def test_bad_bbox(text, match):
    with pytest.raises(InputError, match=match):
        parse_bbox(text, 451, 300)

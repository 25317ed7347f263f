"""The recognizer: where the animal is (user box, alpha, found mask), what it is (species, breeds), and what a
photo without one of our animals gives (the closest species, with a warning)."""
import numpy as np
import pytest
import torch
from skimage import data

from animallift.canon.breeds import load_breeds
from animallift.canon.morphology import SPECIES
from animallift.errors import InputError
from animallift.imaging import BACKGROUND, load_image, write_png
from animallift.preprocess import crop_square
from animallift.recognize.recognition import Recognition, RecognizeConfig, add_warnings, recognize, square_box
from animallift.recognize.species_map import NEAR_MISS_WEIGHT, species_scores, species_weights

CAT = data.chelsea()  # [300, 451, 3], a tabby cat (ImageNet 281)


@pytest.fixture(scope="module", autouse=True)
def one_thread():
    torch.set_num_threads(1)


@pytest.fixture(scope="module")
def cat_on_canvas(tmp_path_factory):
    """The cat pasted at rows 300:600, cols 450:901 of a 700×1000 noisy grey canvas."""
    rng = np.random.default_rng(0)
    canvas = np.clip(115 + rng.normal(0, 8, (700, 1000, 3)), 0, 255).astype(np.uint8)
    canvas[300:600, 450:901] = CAT
    return write_png(tmp_path_factory.mktemp("rec") / "canvas.png", canvas)


def _overlap(box, region):
    x0, y0, x1, y1 = box
    rx0, ry0, rx1, ry1 = region
    inter = max(0, min(x1, rx1) - max(x0, rx0)) * max(0, min(y1, ry1) - max(y0, ry0))
    return inter / ((x1 - x0) * (y1 - y0)), inter / ((rx1 - rx0) * (ry1 - ry0))


def test_species_weights_count_our_classes_and_half_the_near_misses():
    w = species_weights()
    assert w.shape == (1000, 6)
    assert w[281, SPECIES.index("cat")] == 1.0 and w[151:269, SPECIES.index("dog")].min() == 1.0
    assert w[286, SPECIES.index("lion")] == NEAR_MISS_WEIGHT  # cougar
    assert w[339].sum() == 0.0  # sorrel (a horse) counts for nothing
    p = np.zeros(1000, np.float32)
    p[339] = 1.0
    probs, mass = species_scores(p)
    assert mass == 0.0 and np.allclose(probs, 1 / 6)


def test_finds_and_names_the_cat_on_a_canvas(cat_on_canvas):
    rec = recognize(load_image(cat_on_canvas))
    assert rec.species == "cat" and rec.animal_mass > 0.5 and rec.warning is None
    precision, recall = _overlap(rec.animal_box, (450, 300, 901, 600))
    assert precision > 0.6 and recall > 0.6, (rec.animal_box, precision, recall)
    x0, y0, x1, y1 = rec.crop_box
    assert x1 - x0 == y1 - y0 and _overlap((x0, y0, x1, y1), (450, 300, 901, 600))[1] > 0.9
    assert rec.mask.shape == (700, 1000) and rec.mask.dtype == np.uint8
    table = load_breeds()
    cats = [i for i, b in enumerate(table) if b.species == "cat"]
    assert abs(rec.breed_probs[cats].sum() - 1.0) < 1e-5  # breeds are read within the recognised species
    assert rec.top_breeds(1)[0][0] in {"tabby", "tiger_cat", "egyptian_cat", "persian_cat", "siamese_cat"}
    summary = rec.summary()
    assert summary["species"] == "cat" and summary["species_source"] == "recognised" and len(summary["breeds"]) == 3


def test_alpha_drives_the_box_and_the_user_box_wins(tmp_path):
    yy, xx = np.mgrid[0:300, 0:451]
    alpha = ((((yy - 120) / 60.0) ** 2 + ((xx - 300) / 90.0) ** 2) < 1).astype(np.uint8) * 255
    img = load_image(write_png(tmp_path / "rgba.png", np.dstack([CAT, alpha])))
    rec = recognize(img, RecognizeConfig(margin=0.0))
    x0, y0, x1, y1 = rec.animal_box
    assert abs((x0 + x1) / 2 - 300.5) < 1.5 and abs((y0 + y1) / 2 - 120.5) < 1.5 and abs((x1 - x0) - 179) < 2
    assert (rec.mask > 127).sum() == (alpha > 127).sum()
    user = recognize(img, RecognizeConfig(bbox=(0, 0, 100, 100), margin=0.0))
    assert tuple(user.animal_box) == (0, 0, 100, 100) and tuple(user.crop_box) == (0, 0, 100, 100)
    assert user.mask[150:, 150:].max() == 0  # nothing outside the user's box is animal


def test_user_species_override_and_bad_values(tmp_path):
    img = load_image(write_png(tmp_path / "cat.png", CAT))
    rec = recognize(img, RecognizeConfig(species="bear"))
    assert rec.species == "bear" and rec.overridden and rec.confidence == 1.0 and rec.warning is None
    bears = [i for i, b in enumerate(load_breeds()) if b.species == "bear"]
    assert abs(rec.breed_probs[bears].sum() - 1.0) < 1e-5
    with pytest.raises(InputError, match="recognize.species 'horse'"):
        recognize(img, RecognizeConfig(species="horse"))
    for box, match in [((1, 2, 3), "not four numbers"), ((10, 10, 5, 20), "outside"), ((0, 0, 500, 10), "outside")]:
        with pytest.raises(InputError, match=match):
            recognize(img, RecognizeConfig(bbox=box))


def test_no_animal_gives_the_closest_species_with_a_warning(tmp_path):
    rng = np.random.default_rng(1)
    sky = np.zeros((240, 320, 3), np.uint8)
    sky[:120] = (110, 160, 230)  # blue sky over a flat grey road: no animal at all
    sky[120:] = np.clip(120 + rng.normal(0, 6, (120, 320, 3)), 0, 255).astype(np.uint8)
    rec = recognize(load_image(write_png(tmp_path / "road.png", sky)))
    assert rec.species in SPECIES and rec.animal_mass < rec.min_animal_mass
    assert rec.warning and "no dog, cat, fox, wolf, bear or lion" in rec.warning and "recognize.species" in rec.warning
    assert rec.summary()["warning"] == rec.warning


def test_arrays_round_trip(cat_on_canvas, tmp_path):
    from animallift.engine.codecs import CODECS, normalize
    from animallift.engine.contract import check_outputs

    rec = recognize(load_image(cat_on_canvas))
    check_outputs("recognize", Recognition, rec)  # every field keeps its declared dtype and shape
    codec = CODECS["arrays"]
    back = codec.load(tmp_path, codec.save(rec, tmp_path), Recognition)
    assert isinstance(back.animal_mass, float) and isinstance(back.overridden, bool)
    assert back.summary() == normalize(rec).summary()  # the stored form is what every later stage reads


def test_crop_square_pads_with_background():
    x = crop_square(CAT.astype(np.float32) / 255, square_box((0, 0, 451, 300), 0.0), 128).transpose(1, 2, 0)
    assert x.shape == (128, 128, 3)
    assert np.allclose(x[:10], BACKGROUND, atol=1e-3) and np.abs(x[64] - x[64].mean()).max() > 0.05


def _reading(species_probs, mask, mass=0.9, overridden=False):
    n = len(load_breeds())
    return Recognition(np.asarray(species_probs, np.float32), np.full(n, 1.0 / n, np.float32),
                       np.arange(5, dtype=np.int64), np.full(5, 0.2, np.float32), mass,
                       np.array([0, 0, 10, 10], np.int64), np.array([0, 0, 10, 10], np.float32), mask, overridden,
                       0.25)


def test_warnings_say_when_the_species_margin_is_small_or_the_mask_is_doubtful():
    blob = np.zeros((100, 100), np.uint8)
    blob[30:70, 30:70] = 255
    sure = _reading([0.9, 0.02, 0.02, 0.02, 0.02, 0.02], blob)
    assert sure.warnings == [] and sure.warning is None and "warnings" not in sure.summary()
    close = _reading([0.45, 0.40, 0.05, 0.04, 0.03, 0.03], blob)
    assert len(close.warnings) == 1 and "species is uncertain: dog 0.45 against cat 0.40" in close.warning
    assert _reading([0.45, 0.40, 0.05, 0.04, 0.03, 0.03], blob, overridden=True).warnings == []
    ground = blob.copy()
    ground[30:] = 255                                            # the mask runs along 60 % of the border
    both = _reading([0.45, 0.40, 0.05, 0.04, 0.03, 0.03], ground, mass=0.1)
    assert len(both.warnings) == 3 and "no dog, cat" in both.warnings[0] and "border" in both.warnings[2]
    summary = both.summary()
    assert summary["warnings"] == both.warnings and summary["warning"] == "; ".join(both.warnings)


def test_add_warnings_appends_for_later_stages():
    blob = np.zeros((100, 100), np.uint8)
    blob[30:70, 30:70] = 255
    summary = _reading([0.45, 0.40, 0.05, 0.04, 0.03, 0.03], blob).summary()
    more = add_warnings(summary, ["fit IoU low (0.41)", ""])
    assert more["warnings"] == summary["warnings"] + ["fit IoU low (0.41)"]
    assert more["warning"].endswith("; fit IoU low (0.41)") and summary["warnings"] != more["warnings"]
    clean = _reading([0.9, 0.02, 0.02, 0.02, 0.02, 0.02], blob).summary()
    assert add_warnings(clean, []) == clean and add_warnings(clean, ["x"])["warning"] == "x"

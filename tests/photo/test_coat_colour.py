"""The coat descriptor recovers known colours of constructed images, ignores highlights/shadows, and stores."""
import numpy as np
import pytest

from animallift.errors import InputError
from animallift.photo.coat_colour import (COAT_CLASSES, COAT_REFERENCES_RGB, DESCRIPTOR_LENGTH, CoatDescriptor,
                                          coat_class_passes, coat_descriptor, nearest_coat_class)
from animallift.photo.colour import ciede2000, srgb_to_lab

DARK = np.array([0.30, 0.20, 0.12])    # a brown back
LIGHT = np.array([0.85, 0.78, 0.62])   # a cream belly


def two_tone(h=200, w=300, dark_rows=0.6, noise=0.01, seed=0):
    """A rectangle animal (rows 40:160, cols 50:250) whose upper ``dark_rows`` share is DARK, the rest LIGHT, on
    a saturated green background; mild pixel noise."""
    rng = np.random.default_rng(seed)
    rgb = np.empty((h, w, 3)); rgb[:] = (0.1, 0.7, 0.2)
    mask = np.zeros((h, w), np.float32)
    mask[40:160, 50:250] = 1
    split = 40 + int(round(120 * dark_rows))
    rgb[40:split, 50:250] = DARK
    rgb[split:160, 50:250] = LIGHT
    return np.clip(rgb + rng.normal(0, noise, rgb.shape), 0, 1).astype(np.float32), mask


def de(a, rgb):
    return float(ciede2000(a, srgb_to_lab(rgb)))


def test_regions_and_palette_recover_the_two_colours():
    rgb, mask = two_tone()
    d = coat_descriptor(rgb, mask, head_xy=(60.0, 50.0))            # head point in the dark upper-left corner
    assert de(d.dorsal_lab, DARK) < 2 and de(d.ventral_lab, LIGHT) < 2 and de(d.head_lab, DARK) < 2
    d75 = coat_descriptor(*two_tone(dark_rows=0.75))                 # a marginal median needs a clear majority
    assert de(d75.median_lab, DARK) < 2 and d75.head_lab.tobytes() == d75.median_lab.tobytes()  # no head point
    np.testing.assert_allclose(d75.median_rgb, DARK, atol=0.02)
    assert abs(d.palette_weight.sum() - 1) < 1e-5 and np.all(np.diff(d.palette_weight) <= 0)
    # every palette colour with real weight is one of the two, and both are there with ~their shares
    big = d.palette_weight > 0.02
    near_dark = np.array([de(c, DARK) < 3 for c in d.palette_lab])
    near_light = np.array([de(c, LIGHT) < 3 for c in d.palette_lab])
    assert np.all(near_dark[big] | near_light[big])
    assert abs(d.palette_weight[near_dark].sum() - 0.6) < 0.08 and abs(d.palette_weight[near_light].sum() - 0.4) < 0.08


def test_background_and_shading_do_not_move_the_median():
    rgb, mask = two_tone(dark_rows=1.0)
    clean = coat_descriptor(rgb, mask).median_lab
    rng = np.random.default_rng(1)
    shaded = rgb.copy()
    inside = np.argwhere(mask > 0)
    spec = inside[rng.choice(len(inside), len(inside) // 25, replace=False)]
    shaded[spec[:, 0], spec[:, 1]] = 1.0                            # 4 % specular highlights
    shadow = inside[rng.choice(len(inside), len(inside) // 12, replace=False)]
    shaded[shadow[:, 0], shadow[:, 1]] *= 0.25                       # 8 % deep shadow
    got = coat_descriptor(shaded, mask).median_lab
    assert float(ciede2000(got, clean)) < 1.5 and de(got, DARK) < 2
    # a mask 3 px too large (background halo) is absorbed by the interior erosion
    halo = np.zeros_like(mask); halo[37:163, 47:253] = 1
    assert de(coat_descriptor(rgb, halo).median_lab, DARK) < 2


def test_deterministic_and_array_round_trip():
    rgb, mask = two_tone(noise=0.05)
    a = coat_descriptor(rgb, mask, head_xy=(100.0, 60.0)).to_array()
    b = coat_descriptor(rgb, mask, head_xy=(100.0, 60.0)).to_array()
    assert a.dtype == np.float32 and a.shape == (DESCRIPTOR_LENGTH,) and a.tobytes() == b.tobytes()
    assert CoatDescriptor.from_array(a).to_array().tobytes() == a.tobytes()
    with pytest.raises(InputError, match="35 finite"):
        CoatDescriptor.from_array(a[:-1])


def test_bad_inputs_raise_one_line_errors():
    rgb, mask = two_tone()
    with pytest.raises(InputError, match="too few"):
        coat_descriptor(rgb, np.zeros_like(mask))
    with pytest.raises(InputError, match="same size"):
        coat_descriptor(rgb, mask[:-1])


def test_coat_classes_and_the_neighbour_rule():
    for name, ref in COAT_REFERENCES_RGB.items():
        assert nearest_coat_class(srgb_to_lab(np.array(ref) / 255)) == name
    assert coat_class_passes("cream", "white") and coat_class_passes("brown", "grey")
    assert not coat_class_passes("black", "white") and not coat_class_passes("ginger", "cream")
    assert len(COAT_CLASSES) == 7


def test_texture_coat_scores_a_texture_by_the_devset_rule():
    from animallift.canon.template import load_template
    from animallift.photo.check import coat_summary, texture_coat
    from animallift.photo.coat_colour import COAT_REFERENCES_RGB

    occ = load_template().uv_mask(64)
    tex = np.zeros((64, 64, 3), np.float32)                   # off-chart texels (black) must not count
    tex[occ] = np.array(COAT_REFERENCES_RGB["golden"], np.float32) / 255.0
    golden = texture_coat(tex, "golden", False)
    assert golden["exact"] and golden["passes"] and golden["de00"] < 0.5 and golden["nearest"] == "golden"
    ginger = texture_coat(tex, "ginger", False)                 # a neighbour: passes, not exact
    assert not ginger["exact"] and ginger["passes"] and ginger["de00"] > 5
    black = texture_coat(tex, "black", True)
    assert not black["passes"]
    got = coat_summary([golden, ginger, black])                 # the ambiguous one does not count
    assert (got["exact"], got["passes"], got["unambiguous"], got["n"]) == (1, 2, 2, 3)
    assert got["median_de00"] == round((golden["de00"] + ginger["de00"]) / 2, 2)


def test_check_assets_without_photos_is_one_usage_line(capsys):
    """`python -m animallift.photo.check --assets OUT` without --photos names the missing flag (exit 2), no traceback."""
    from animallift.photo.check import main

    with pytest.raises(SystemExit) as e:
        main(["--assets", "/nonexistent"])
    assert e.value.code == 2
    assert "--assets needs --photos" in capsys.readouterr().err

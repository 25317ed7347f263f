"""The photo coat reads only coat-coloured pixels (grass, a jacket are not fur) and corrects the scene's light."""
import numpy as np

from animallift.coat.photo_coat import PhotoCoatConfig, animal_pixels
from animallift.photo.colour import lab_to_srgb, srgb_to_lab


def fox_with_grass():
    """A ginger disc whose lower third is covered by green grass, all inside the mask -> (rgb, mask)."""
    yy, xx = np.mgrid[0:120, 0:160]
    mask = (((yy - 60) / 50.0) ** 2 + ((xx - 80) / 60.0) ** 2 < 1).astype(np.float32)
    rgb = np.full((120, 160, 3), 0.4, np.float32)
    rgb[mask > 0] = lab_to_srgb(np.array([52.0, 28.0, 42.0]))           # ginger
    rgb[(mask > 0) & (yy > 80)] = lab_to_srgb(np.array([50.0, -35.0, 40.0]))   # grass in front
    return rgb, mask


def test_grass_and_blue_cloth_are_not_coat_but_greys_are():
    rgb, mask = fox_with_grass()
    kept = animal_pixels(rgb, mask)
    assert len(kept) > 100 and kept[:, 1].min() > 20                      # only the ginger pixels
    everything = animal_pixels(rgb, mask, PhotoCoatConfig(coat_hues=False))
    assert everything[:, 1].min() < -20 and len(everything) > len(kept)
    grey = np.full_like(rgb, 0.5)
    grey[..., 2] = 0.53                                                    # a cool grey (low chroma): still coat
    assert len(animal_pixels(grey, mask)) == len(animal_pixels(grey, mask, PhotoCoatConfig(coat_hues=False)))


def test_a_vivid_red_toy_is_not_coat_but_a_red_fox_and_a_brown_mane_are():
    """Issue 22: the red frisbee in a lion's mouth (C* ~60, hue ~30°) was read as the darkest coat and painted on
    the mane (salmon); fur reds lie at hue >= 44°, and a near-grey of that hue stays coat."""
    rgb, mask = fox_with_grass()
    yy = np.mgrid[0:120, 0:160][0]
    rgb[(mask > 0) & (yy > 80)] = lab_to_srgb(np.array([45.0, 55.0, 32.0]))   # a red toy: hue 30°, C 64
    rgb[(mask > 0) & (yy < 40)] = lab_to_srgb(np.array([35.0, 9.0, 20.0]))    # a brown mane: hue 66°, C 22
    rgb[(mask > 0) & (yy >= 40) & (yy < 45)] = lab_to_srgb(np.array([40.0, 6.0, 3.0]))   # grey-mauve: C 6.7
    kept = animal_pixels(rgb, mask)
    hue = np.degrees(np.arctan2(kept[:, 2], kept[:, 1]))
    chroma = np.hypot(kept[:, 1], kept[:, 2])
    assert not ((chroma > 40) & (hue < 40)).any()                          # no toy pixel left
    assert (np.abs(kept[:, 0] - 35) < 2).sum() > 100 and (np.abs(kept[:, 0] - 52) < 2).sum() > 100
    assert (chroma < 8).sum() > 20                                         # the near-grey stays coat
    allowed = animal_pixels(rgb, mask, PhotoCoatConfig(vivid_hue_min=0.0))
    assert ((np.hypot(allowed[:, 1], allowed[:, 2]) > 40) & (np.degrees(np.arctan2(allowed[:, 2], allowed[:, 1]))
                                                            < 40)).sum() > 100


def test_an_all_green_mask_keeps_its_pixels_rather_than_none():
    rgb, mask = fox_with_grass()
    rgb[:] = lab_to_srgb(np.array([50.0, -35.0, 40.0]))
    assert len(animal_pixels(rgb, mask)) > 100


def test_photo_coat_corrects_a_cast_before_reading_the_coat():
    from animallift.canon.template import load_template
    from animallift.coat.photo_coat import photo_coat
    from animallift.photo.illuminant import linear_to_srgb, srgb_to_linear

    rng = np.random.default_rng(0)
    yy, xx = np.mgrid[0:160, 0:200]
    mask = (((yy - 80) / 50.0) ** 2 + ((xx - 100) / 70.0) ** 2 < 1).astype(np.float32)
    lin = np.where(mask[..., None] > 0, srgb_to_linear(np.array([0.5, 0.5, 0.5])),
                   0.1 + 0.7 * rng.random((160, 200, 1)))
    blue = linear_to_srgb(lin * np.array([0.75, 1.0, 1.35])).astype(np.float32)   # a grey animal in blue shade
    cfg = PhotoCoatConfig(res=64, candidates_per_breed=1, illuminant="grey_edge")
    t = load_template()
    _, plain = photo_coat(t, "wolf", blue, mask, PhotoCoatConfig(res=64, candidates_per_breed=1,
                                                                 illuminant="none"))
    _, fixed = photo_coat(t, "wolf", blue, mask, cfg)
    assert fixed["illuminant"]["corrected"] and not plain["illuminant"]["corrected"]
    assert plain["photo_median_lab"][2] < -8 and abs(fixed["photo_median_lab"][2]) < 3, (plain, fixed)


def test_the_breed_prior_weighs_by_how_little_the_photo_says_of_the_hue():
    from animallift.coat.photo_coat import breed_prior_weight

    cfg = PhotoCoatConfig(breed_prior=0.5, prior_chroma=8.0)
    grey = np.array([[40.0, 1.0, 1.0]] * 50)
    half = np.array([[40.0, 8.0 * 0.6, 8.0 * 0.8]] * 50)                 # chroma 8 = σ
    fox = np.array([[50.0, 25.0, 35.0]] * 50)
    assert abs(breed_prior_weight(grey, cfg) - 0.5 * 64 / 66) < 1e-9
    assert abs(breed_prior_weight(half, cfg) - 0.25) < 1e-9
    assert breed_prior_weight(fox, cfg) < 0.05
    assert breed_prior_weight(grey, PhotoCoatConfig(breed_prior=0.0)) == 0.0


def test_a_near_grey_photo_takes_the_breed_hue_but_keeps_its_lightness():
    """A mauve-grey animal (a* 3, b* -1: a brown bear under a tinted light) recognised as a brown bear: with the
    prior its coat turns toward the recipe's brown (b* up), its lightness unchanged; a saturated ginger one barely
    moves."""
    from animallift.canon.template import load_template
    from animallift.coat.photo_coat import photo_coat

    t = load_template()
    yy, xx = np.mgrid[0:120, 0:160]
    mask = (((yy - 60) / 50.0) ** 2 + ((xx - 80) / 60.0) ** 2 < 1).astype(np.float32)
    shade = 0.85 + 0.3 * (xx / 160.0)                                     # some lightness spread to rank

    def coat(lab, prior):
        rgb = np.full((120, 160, 3), 0.5, np.float32)
        rgb[mask > 0] = lab_to_srgb(np.array(lab))
        rgb = np.clip(rgb * shade[..., None], 0, 1).astype(np.float32)
        cfg = PhotoCoatConfig(res=64, candidates_per_breed=1, illuminant="none", breed_prior=prior)
        tex, info = photo_coat(t, "bear", rgb, mask, cfg, ("brown_bear",))
        occ = t.uv_mask(64)
        return np.median(srgb_to_lab(tex[occ].astype(np.float64)), axis=0), info

    plain, p_info = coat([35.0, 3.0, -1.0], 0.0)
    prior, info = coat([35.0, 3.0, -1.0], 0.5)
    assert p_info["breed_prior_weight"] == 0.0 and info["breed_prior_weight"] > 0.4
    assert prior[2] > plain[2] + 4, (plain, prior)                       # toward the recipe's brown
    assert abs(prior[0] - plain[0]) < 1.5                                 # lightness is the photo's
    g_plain, _ = coat([50.0, 25.0, 35.0], 0.0)
    g_prior, g_info = coat([50.0, 25.0, 35.0], 0.5)
    assert g_info["breed_prior_weight"] < 0.06 and np.abs(g_prior - g_plain).max() < 2.5, (g_plain, g_prior)


def test_without_a_seen_breed_no_striped_or_spotted_recipe_is_a_candidate():
    from animallift.canon.breeds import load_breeds
    from animallift.canon.template import load_template
    from animallift.coat.photo_coat import SPATIAL_PATTERNS, _breeds, photo_coat

    pattern = {b.id: b.coat.pattern for b in load_breeds()}
    for species in ("cat", "dog"):
        plain = _breeds(species, ())
        assert plain and not {pattern[b] for b in plain} & SPATIAL_PATTERNS, plain
    assert _breeds("cat", ("tabby",)) == ("tabby",)                      # a seen tabby keeps its stripes
    yy, xx = np.mgrid[0:120, 0:160]
    mask = (((yy - 60) / 50.0) ** 2 + ((xx - 80) / 60.0) ** 2 < 1).astype(np.float32)
    rgb = np.full((120, 160, 3), 0.3, np.float32) * (0.7 + 0.6 * (xx / 160.0))[..., None]   # uniform, side-lit
    _, info = photo_coat(load_template(), "cat", rgb.astype(np.float32), mask,
                         PhotoCoatConfig(res=64, illuminant="none"))
    assert pattern[info["recipe"]] not in SPATIAL_PATTERNS, info

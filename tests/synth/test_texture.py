"""Coat textures: shape/range, every breed paints, seam continuity, padding, determinism, errors."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from animallift.canon.morphology import BREEDS
from animallift.canon.template import load_template
from animallift.synth.texture import CoatError, coat_texture, sample_uv


@pytest.fixture(scope="module")
def t():
    return load_template()


def test_every_breed_paints(t):
    for species, breeds in BREEDS.items():
        for breed in breeds:
            img, info = coat_texture(t, species, breed, np.random.default_rng(0), 64)
            assert img.shape == (64, 64, 3) and img.dtype == np.float32
            assert np.isfinite(img).all() and img.min() >= 0.0 and img.max() <= 1.0
            assert info["species"] == species and info["breed"] == breed and info["pattern"]
            assert "base" in info["palette"] and "eye" in info["palette"] and "nose" in info["palette"]


def test_coats_differ_by_breed(t):
    mask = t.uv_mask(128)
    for seed in range(20):  # the first seed whose fox is the common red morph
        red_fox, info = coat_texture(t, "fox", "red_fox", np.random.default_rng(seed), 128)
        if info["pattern"] == "red_fox_red":
            break
    assert info["pattern"] == "red_fox_red"
    polar, _ = coat_texture(t, "bear", "polar_bear", np.random.default_rng(1), 128)
    assert red_fox[mask].mean(axis=0)[0] > red_fox[mask].mean(axis=0)[2] + 0.15  # orange
    assert polar[mask].mean() > 0.75  # cream-white


def _seam_pairs(t, res, eps):
    """Texel pairs whose 3-D points are within eps metres but whose texels are far apart in UV (seams)."""
    pm = t.position_map(res)
    inside = np.isfinite(pm[..., 0])
    rc = np.argwhere(inside)
    pairs = cKDTree(pm[inside]).query_pairs(eps, output_type="ndarray")
    far = np.abs(rc[pairs[:, 0]] - rc[pairs[:, 1]]).max(axis=1) > 4
    return rc, pairs[far]


def test_continuous_across_uv_seams(t):
    """Texels of (nearly) the same 3-D point agree, whichever chart they are in."""
    res = 512
    rc, pairs = _seam_pairs(t, res, 0.0012)
    assert len(pairs) > 200, "expected many texel pairs across seams"
    for species, breed, seed in (("cat", "domestic_shorthair", 3), ("dog", "beagle", 2), ("lion", "lion_male", 1)):
        img, _ = coat_texture(t, species, breed, np.random.default_rng(seed), res, detail=False)
        a, b = img[tuple(rc[pairs[:, 0]].T)], img[tuple(rc[pairs[:, 1]].T)]
        diff = np.abs(a - b).max(axis=1)
        assert np.median(diff) < 0.01 and np.quantile(diff, 0.98) < 0.06, (breed, np.quantile(diff, [0.5, 0.98]))
    # with the fine streaks (≈ 2.6 mm period) pairs 1.2 mm apart still agree far better than random pairs
    img, _ = coat_texture(t, "cat", "domestic_shorthair", np.random.default_rng(3), res)
    a, b = img[tuple(rc[pairs[:, 0]].T)], img[tuple(rc[pairs[:, 1]].T)]
    ctrl = img[tuple(rc[np.random.default_rng(0).integers(len(rc), size=len(pairs))].T)]
    assert np.median(np.abs(a - b).max(axis=1)) < 0.6 * np.median(np.abs(ctrl - a).max(axis=1))


def test_seam_vertices_sample_alike(t):
    """Bilinear lookups at every UV copy of a seam vertex agree (continuity + padding)."""
    img, _ = coat_texture(t, "dog", "beagle", np.random.default_rng(4), 512, detail=False)
    corner_v, corner_uv = t.faces.reshape(-1), t.uv_faces.reshape(-1)
    pairs = np.unique(np.stack([corner_v, corner_uv], 1), axis=0)
    v, first = np.unique(pairs[:, 0], return_index=True)
    counts = np.diff(np.append(first, len(pairs)))
    seam = np.repeat(counts > 1, counts)
    pv, puv = pairs[seam, 0], pairs[seam, 1]
    col = sample_uv(img, t.uv[puv])
    ref = {}
    diffs = []
    for vi, c in zip(pv, col):
        if vi in ref:
            diffs.append(np.abs(c - ref[vi]).max())
        else:
            ref[vi] = c
    diffs = np.asarray(diffs)
    assert len(diffs) > 100
    assert np.median(diffs) < 0.04 and np.quantile(diffs, 0.9) < 0.12


def test_padding_copies_nearest_chart_texel(t):
    img, info = coat_texture(t, "lion", "lion_male", np.random.default_rng(5), 256)
    mask = t.uv_mask(256)
    from scipy import ndimage
    d, (ri, ci) = ndimage.distance_transform_edt(~mask, return_indices=True)
    ring = (~mask) & (d <= info["pad_texels"])
    assert ring.sum() > 0
    np.testing.assert_array_equal(img[ring], img[ri[ring], ci[ring]])


def test_same_seed_same_bytes(t):
    a, ia = coat_texture(t, "wolf", "grey_wolf", np.random.default_rng(7), 128)
    b, ib = coat_texture(t, "wolf", "grey_wolf", np.random.default_rng(7), 128)
    c, _ = coat_texture(t, "wolf", "grey_wolf", np.random.default_rng(8), 128)
    assert a.tobytes() == b.tobytes() and ia == ib
    assert a.tobytes() != c.tobytes()


def test_instance_vertices_and_errors(t):
    from animallift.canon.morphology import sample
    s = sample("dog", np.random.default_rng(0), breed="pug")
    img, _ = coat_texture(t, "dog", "pug", np.random.default_rng(0), 64, vertices=s.vertices)
    assert img.shape == (64, 64, 3)
    with pytest.raises(CoatError, match="power of two"):
        coat_texture(t, "dog", "pug", np.random.default_rng(0), 100)
    with pytest.raises(CoatError, match="unknown breed"):
        coat_texture(t, "dog", "poodle", np.random.default_rng(0), 64)


def test_realism_coats_sloth_bear_dark_and_cat_grounds_vary(t):
    """Issue 14 (measured on the ImageNet classifier, benchmarks/RESULTS.md): the sloth bear is a dark coat with
    a small pale chest mark, not the table's bicolour (white belly and legs read as a badger or skunk), and the
    table's spotted/tabby cats draw their ground from every listed variety, not always the first (silver)."""
    mask = t.uv_mask(128)
    sloth, info = coat_texture(t, "bear", "sloth_bear", np.random.default_rng(0), 128)
    assert info["pattern"] == "sloth_black"
    lum = sloth[mask].mean(axis=1)
    assert np.median(lum) < 0.2 and (lum > 0.6).mean() < 0.05
    grounds = {tuple(coat_texture(t, "cat", "egyptian_cat", np.random.default_rng(s), 32)[1]["palette"]["base"])
               for s in range(12)}
    assert len({round(g[2] / max(g[0], 1e-6), 1) for g in grounds}) >= 2  # silver and brown/bronze grounds

"""One factor at a time: copies of an asset with its coat colour, its fur or its tail tuft changed, for
``bench_asset_realism.py --ablate`` (which renders each and asks the classifier what it sees).

Each variant changes one thing of the asset as ``pipeline run`` wrote it (texture or guide strands; the body is
left as it is) so the p(species) it gets, against the unchanged asset's, says how much that one factor weighs:

* ``base``: the asset unchanged;
* ``no_fur``: the guide strands dropped (the textured body alone);
* ``uniform_texture``: every coat texel (all but the nose) the texture's median coat colour (no markings,
  no mane colour);
* ``lion_colour``: every coat texel :data:`LION_BODY_LAB` (the median of real lions' body pixels);
* ``mane_dark``: the mane region (``groom_fields.mane_weight``) painted the body's median colour darkened and
  desaturated as real manes are (:data:`MANE_DELTA`), blended by the mane weight;
* ``mane_long``: guide strands on the mane lengthened × (1 + 0.6 · mane weight);
* ``tail_tuft``: the tail tip's texels the recipe's tuft colour and its strands × 3 long;
* ``fur_long``: every guide strand × 1.5 long (a bear's or wolf's heavier coat);
* ``lion_fixes``: ``mane_dark`` + ``mane_long`` + ``tail_tuft`` together.

Measured colours (research-use photos: the numbers carry over, the photos stay out of the repo): CIELAB medians
of hand-placed boxes over the mane and over the flank/haunch of three male lions (/work/shared/photos lion_01,
lion_02 and benchmarks/photos/lion_wiki_lion.webp): body L* 76.9 / 74.7 / 65.3, a* 14.0 / 1.9 / 9.1,
b* 31.2 / 20.1 / 35.0; mane minus body ΔL* −20.5 / −10.8 / −26.3, chroma ratio 0.75 / 0.95 / 0.68, hue
−16° / 0° / +1°: a mane is the body's colour, darker and a little less saturated, not a redder one.
"""
from __future__ import annotations

import dataclasses

import numpy as np

LION_BODY_LAB = (72.3, 8.3, 28.8)
"""CIELAB: the mean of the three male lions' body medians (module docstring)."""
MANE_DELTA = (-19.2, 0.79)
"""(ΔL*, chroma ratio) of a lion's mane against its body: the means of the three lions (module docstring)."""
TUFT_RGB = (0.12, 0.08, 0.06)
"""sRGB of the tail tuft (the lion coat recipe's, synth/texture_coats_wild.py)."""

VARIANTS = ("base", "no_fur", "uniform_texture", "lion_colour", "mane_dark", "mane_long", "tail_tuft", "fur_long",
            "lion_fixes")


def _coat_texels(template, res: int) -> np.ndarray:
    """bool [res,res]: the texels the photo coat recolours (the charts but the nose leather)."""
    from animallift.coat.photo_coat import _coat_texels as coat_texels

    return coat_texels(template, res)


def _vertex_map(template, res: int, values: np.ndarray) -> np.ndarray:
    """Per-vertex ``values`` [N] baked into UV [res,res] (0 outside the charts)."""
    from animallift.synth.groom_fields import bake

    return np.nan_to_num(bake(template, res, values, fill=0.0), nan=0.0)


def _strand_weight(template, strands, values: np.ndarray) -> np.ndarray:
    """Per-vertex ``values`` [N] at each guide strand's root (its root_uv in the baked map) → [M]."""
    from animallift.fur.root_color import sample_texture

    return sample_texture(_vertex_map(template, 256, values)[..., None], strands.root_uv)[:, 0]


def _lengthen(strands, factor: np.ndarray):
    """``strands`` with each guide scaled about its root by ``factor`` [M] (same points per strand)."""
    pts = np.asarray(strands.points, np.float32)
    root = pts[:, :1]
    return dataclasses.replace(strands, points=(root + (pts - root) * factor[:, None, None]).astype(np.float32))


def _median_coat_lab(tex: np.ndarray, coat: np.ndarray) -> np.ndarray:
    from animallift.photo.colour import srgb_to_lab

    return np.median(srgb_to_lab(tex[coat].astype(np.float64)), axis=0)


def _fill(tex: np.ndarray, where: np.ndarray, lab, weight=None) -> np.ndarray:
    """``tex`` with the texels ``where`` moved to CIELAB ``lab`` by ``weight`` (1 where None)."""
    from animallift.photo.colour import lab_to_srgb

    out = tex.astype(np.float32).copy()
    rgb = lab_to_srgb(np.asarray(lab, np.float64)[None])[0].astype(np.float32)
    w = np.ones(where.sum(), np.float32) if weight is None else weight[where].astype(np.float32)
    out[where] = (1.0 - w[:, None]) * out[where] + w[:, None] * rgb[None]
    return out


def mane_colour(body_lab) -> np.ndarray:
    """CIELAB of a mane on a body of median ``body_lab``: :data:`MANE_DELTA` applied, hue kept."""
    L, a, b = (float(v) for v in body_lab)
    dl, ratio = MANE_DELTA
    return np.array([max(L + dl, 0.0), a * ratio, b * ratio])


def ablate(asset, variant: str, template=None):
    """A copy of ``asset`` (an :class:`~animallift.usd.animal.AnimalAsset`) with the one change ``variant``
    (:data:`VARIANTS`, module docstring) made."""
    from animallift.canon.template import load_template
    from animallift.synth import groom_fields as gf

    if variant not in VARIANTS:
        raise ValueError(f"unknown ablation variant {variant!r}; one of {', '.join(VARIANTS)}")
    if variant == "base":
        return asset
    if variant == "lion_fixes":
        for v in ("mane_dark", "mane_long", "tail_tuft"):
            asset = ablate(asset, v, template)
        return asset
    template = template or load_template()
    tex = np.asarray(asset.texture, np.float32)
    res = tex.shape[0]
    coat = _coat_texels(template, res)
    strands = asset.strands
    if variant == "no_fur":
        return dataclasses.replace(asset, strands=None)
    if variant == "uniform_texture":
        return dataclasses.replace(asset, texture=_fill(tex, coat, _median_coat_lab(tex, coat)))
    if variant == "lion_colour":
        return dataclasses.replace(asset, texture=_fill(tex, coat, LION_BODY_LAB))
    mane = gf.mane_weight(template)
    if variant == "mane_dark":
        w = _vertex_map(template, res, mane)
        body = coat & (w < 0.05)
        return dataclasses.replace(asset, texture=_fill(tex, coat & (w > 0), mane_colour(_median_coat_lab(tex, body)),
                                                          weight=w))
    if variant == "mane_long":
        return dataclasses.replace(asset, strands=_lengthen(strands, 1.0 + 0.6 * _strand_weight(template, strands,
                                                                                              mane)))
    if variant == "fur_long":
        return dataclasses.replace(asset, strands=_lengthen(strands, np.full(len(strands.points), 1.5, np.float32)))
    # tail_tuft
    from animallift.canon.parts import PART_ID
    from animallift.photo.colour import srgb_to_lab

    tip = (gf.vertex_parts(template) == PART_ID["tail_tip"]).astype(np.float32)
    tuft_lab = srgb_to_lab(np.asarray([TUFT_RGB], np.float64))[0]
    tex = _fill(tex, coat & (_vertex_map(template, res, tip) > 0.5), tuft_lab)
    strands = _lengthen(strands, 1.0 + 2.0 * (_strand_weight(template, strands, tip) > 0.5))
    return dataclasses.replace(asset, texture=tex, strands=strands)

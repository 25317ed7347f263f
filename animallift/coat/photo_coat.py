"""A UV texture that has the coat of the animal in the photo.

What a photo cannot show — the UV layout, eyes, nose, pads, where a belly or a mask lies on the body — comes from
our procedural coat recipes (:mod:`animallift.synth.texture`); what they cannot know — the colours of *this*
animal — comes from the photo's animal pixels (the recognizer's mask). Two steps:

1. **Pick the recipe.** Candidates are coats of the recognised breeds (the recognizer's likeliest breed-table
   entries; when none is given, every breed of the species whose coat is not striped or spotted:
   :data:`SPATIAL_PATTERNS`), a few seeded colourways each, painted at low
   resolution; the one whose CIELAB lightness/chroma quantile curves over the UV charts are closest to the
   photo's animal pixels wins (so a black-and-white photo gets a piebald or tuxedo layout, a solid golden one a
   solid coat).
2. **Transfer the colours by lightness rank.** The winner is painted at full resolution; every chart texel takes
   the photo colour at its own lightness quantile (texel at the 30th percentile of the texture's L* gets the
   photo's 30th-percentile L*, and the mean a*, b* of the photo pixels of that lightness), plus half of its own
   chroma deviation, so the recipe's structure (dark saddle, light belly, tabby stripes) stays and the colour
   distribution, median included, becomes the photo's. The nose leather keeps the recipe's colour: it is not coat.

Photo pixels are the coat descriptor's mask interior (eroded, to drop background at the edges; the same pixels
:mod:`animallift.photo.coat_colour` reads), without the brightest and darkest 2 % (specular highlights, deep
shadow). A photo shows coat × shading, and shading only darkens: the texture
(an albedo, which the DCC shades again) takes its median from the photo's ``lit_median`` lightness quantile
rather than its median (texture rank q gets the L* of photo rank q^γ with 0.5^γ = lit_median), so a cream coat
half in shade does not turn grey. The chroma is lifted as light lifts it: a*, b* of the photo's own rank q,
scaled by (L*' + 16) / (L* + 16) (CIELAB's cube-root law: more light scales X, Y, Z alike), so a brightened
ginger stays ginger instead of taking the paler colours of the photo's brighter pixels (chest, highlights).

3. **Lean on the breed where the photo cannot tell the hue.** The a*, b* curves are blended with the picked
   recipe's own (the recognised breed's coat colour) by ``w = breed_prior · σ² / (σ² + C²)``, C the chroma of the
   photo's median coat colour and σ = ``prior_chroma``; lightness stays the photo's. An error of δ in a*, b* —
   the illuminant estimate's, the camera's white balance and tone curve, a tinted retouch — turns the hue of a
   colour of chroma C by about δ / C radians: for a near-grey coat (a grizzly under a mauve cast: C 2–4, a pug in
   blue shade) the photo says almost nothing about whether it is brown, grey or cream, and the breed says much;
   for a saturated coat (C > 20: a red fox, a lion) the photo's hue is reliable and the weight falls under 0.1.
   This is the shrinkage of a noisy measurement toward a prior (inverse-variance weighting, with the photo's
   hue variance growing as 1 / C²).

Which breeds' recipes are candidates: :mod:`animallift.coat.recipe_breeds`.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from animallift.coat.curves import QUANTILES, quantile_curves
from animallift.fields import param
from animallift.photo.colour import lab_to_srgb, srgb_to_lab
from animallift.photo.illuminant import IlluminantConfig, correct_colours


@dataclass(frozen=True)
class PhotoCoatConfig:
    """How the photo's coat becomes the texture: the texture stage's params (``--set texture.NAME=value``).
    ``breeds`` and ``species_from`` choose the candidate recipes (:mod:`animallift.coat.recipe_breeds`, called
    by the stage); ``illuminant*`` are :attr:`light`; the rest is read by :func:`photo_coat`."""

    res: int = param(512, "texture resolution, texels (a power of two; at most 2048: 8192 took > 300 s)", ge=16,
                     le=2048)
    breeds: int = param(1, "the recognizer's likeliest breeds whose coat recipes are candidates", ge=1, le=200)
    species_from: Literal["recognize", "fused"] = param(
        "fused", "species of the recipe: the recognizer's, or c·recognizer + (1 − c)·geometry head (c: the "
                 "recognizer's confidence)")
    candidates_per_breed: int = param(3, "seeded colourways per recipe breed among which the closest is picked",
                                      ge=1, le=64)
    chroma_keep: float = param(0.5, "share of the recipe's own colour variation kept on top of the photo's",
                               ge=0.0, le=1.0)
    lit_median: float = param(0.7, "photo lightness quantile that becomes the texture's median: shading only "
                                   "darkens a coat (0.5 = no compensation)", gt=0.0, lt=1.0)
    seed: int = param(0, "seed of the recipe colourways", ge=0, le=2**63 - 1)
    illuminant: Literal["none", "grey_world", "shades_of_grey", "grey_edge", "white_patch"] = param(
        "white_patch", "colour constancy: how the scene's light is estimated before the coat colours are read "
                       "(corrected to daylight by von Kries; grayscale photos are left as they are)")
    illuminant_region: Literal["background", "frame"] = param(
        "frame", "pixels the light is estimated from: outside the animal mask, or the whole photo")
    illuminant_strength: float = param(1.0, "share of the correction applied (0: none, 1: full)", ge=0.0, le=1.0)
    # Fur gets its colour from melanins, black-brown to red-yellow (hue ~20-100°): a pixel of chroma >=
    # coat_chroma outside coat_hue_range is not coat (grass in front of a fox, a dog's blue jacket, sky through
    # the mask) and is dropped, unless that would leave fewer than min_pixels.
    coat_hues: bool = param(True, "read only coat-coloured photo pixels (black-brown to red-yellow and greys; "
                                  "grass, sky, a blue jacket inside the mask are not fur)")
    coat_hue_range: tuple[float, float] = param((0.0, 110.0), "CIELAB hue angles (degrees) a coloured coat pixel "
                                                              "may have (with coat_hues)", ge=0.0, le=360.0)
    coat_chroma: float = param(8.0, "chroma (C*ab) from which a pixel's hue counts (greys and near-greys of any "
                                    "hue are coat)", ge=0.0, le=200.0)
    # Issue 22: of the devset's pixels of C >= 20, hue < 40° is 9.0 % of the frisbee lion's (lion_02: the red toy
    # in its mouth, median C 63, hue 31°) and at most 0.9 % of every other photo's (gums, tongues); the reddest
    # real coats (red foxes, the ridgeback, lions) lie at hue 44-75°. The rank transfer gave those red pixels to
    # the darkest coat texels, the mane, which turned salmon.
    vivid_chroma: float = param(20.0, "chroma (C*ab) from which a coat pixel's hue must also be >= "
                                      "vivid_hue_min (a vivid red is a toy, a collar, a tongue)", ge=0.0, le=200.0)
    vivid_hue_min: float = param(40.0, "the lowest CIELAB hue (degrees) of a coat pixel of chroma >= "
                                       "vivid_chroma", ge=0.0, le=360.0)
    min_pixels: int = param(64, "fewer animal pixels than this: the photo says too little, the recipe's own "
                                "colours are kept", ge=1, le=10**8)
    # Module docstring, step 3. Devset (issue 23): breed_prior 0.4–0.6 give the same classes.
    breed_prior: float = param(0.5, "weight of the picked recipe's a*, b* curves for a photo coat of chroma 0 "
                                    "(0: the photo's colours alone)", ge=0.0, le=1.0)
    prior_chroma: float = param(8.0, "σ of the breed prior's fall-off with the photo's chroma (C*ab): the weight "
                                     "halves at C = σ", gt=0.0, le=200.0)

    @property
    def light(self) -> IlluminantConfig:
        """Colour constancy: the scene light estimated and the photo corrected to daylight before its colours
        are read (:mod:`animallift.photo.illuminant`; its other settings at their defaults)."""
        return IlluminantConfig(method=self.illuminant, region=self.illuminant_region,
                                strength=self.illuminant_strength)


def animal_pixels(rgb: np.ndarray, mask: np.ndarray, config: PhotoCoatConfig | None = None) -> np.ndarray:
    """float64 [M,3] CIELAB of the photo's coat pixels: the coat descriptor's mask interior
    (:func:`animallift.photo.coat_colour.interior_lab`), without pixels of a colour no coat has
    (``config.coat_hues``, ``coat_hue_range``; vivid reds: ``config.vivid_hue_min``) and the 2 % lightest and
    darkest."""
    from animallift.photo.coat_colour import interior_lab

    config = config or PhotoCoatConfig()
    lab = interior_lab(rgb, mask)
    if config.coat_hues and len(lab):
        lo, hi = config.coat_hue_range
        hue = np.degrees(np.arctan2(lab[:, 2], lab[:, 1])) % 360.0
        chroma = np.hypot(lab[:, 1], lab[:, 2])
        coat = (chroma < config.coat_chroma) | ((hue >= lo) & (hue <= hi))
        coat &= (chroma < config.vivid_chroma) | (hue >= config.vivid_hue_min)
        if coat.sum() >= config.min_pixels:
            lab = lab[coat]
    if len(lab) < 50:
        return lab
    lo, hi = np.quantile(lab[:, 0], [0.02, 0.98])
    return lab[(lab[:, 0] >= lo) & (lab[:, 0] <= hi)]


def lit_curves(photo_curves: np.ndarray, lit_median: float) -> np.ndarray:
    """The photo's quantile curves [Q,3], shading-compensated: L* re-read at ranks q^γ (0.5^γ = lit_median),
    a*, b* of the same rank scaled by (L*' + 16) / (L* + 16), as more light would scale them."""
    gamma = np.log(lit_median) / np.log(0.5)
    out = photo_curves.astype(np.float64).copy()
    out[:, 0] = np.interp(QUANTILES ** gamma, QUANTILES, photo_curves[:, 0])
    gain = (out[:, 0] + 16.0) / np.maximum(photo_curves[:, 0] + 16.0, 1e-6)
    out[:, 1:] = photo_curves[:, 1:] * gain[:, None]
    return out


def breed_prior_weight(photo_lab: np.ndarray, config: PhotoCoatConfig) -> float:
    """The share of the breed recipe's a*, b* in the coat (module docstring, step 3) for the photo's coat pixels
    ``photo_lab`` [M,3] CIELAB: ``breed_prior`` · σ² / (σ² + C²), C the chroma of their median colour."""
    if config.breed_prior <= 0 or not len(photo_lab):
        return 0.0
    c = float(np.hypot(*np.median(photo_lab[:, 1:], axis=0)))
    s2 = config.prior_chroma ** 2
    return float(config.breed_prior * s2 / (s2 + c * c)) if s2 > 0 else 0.0


def blend_breed_prior(curves: np.ndarray, recipe_curves: np.ndarray, weight: float) -> np.ndarray:
    """Quantile curves [Q,3] with their a*, b* moved ``weight`` of the way to ``recipe_curves`` [Q,3]; L* kept."""
    out = np.asarray(curves, np.float64).copy()
    out[:, 1:] = (1.0 - weight) * out[:, 1:] + weight * np.asarray(recipe_curves, np.float64)[:, 1:]
    return out


def _coat_texels(template, res: int) -> np.ndarray:
    """bool [res,res]: chart texels that are coat: all but the nose (its leather keeps the recipe's colour;
    eyes, being small and dark, take the photo's darkest colours, which keeps them dark)."""
    from animallift.canon.parts import PART_ID

    return template.uv_mask(res) & (template.part_label_map(res) != PART_ID["nose"])


@lru_cache(maxsize=64)
def _candidates(template, species: str, breeds: tuple[str, ...], n_per_breed: int, seed: int, res: int = 64):
    """((breed, seed) ids, their quantile curves [C,Q,3]) of low-resolution recipe coats of ``breeds``.

    The default ones come from the committed table (:mod:`animallift.coat.candidates`: the same values, painted
    once offline); the others are painted here."""
    from animallift.coat import candidates as table

    known = table.stored(template) if res == table.RES and seed == table.SEED else {}
    ids, curves = [], []
    for breed in breeds:
        for k in range(n_per_breed):
            s = table.candidate_seed(breed, k, seed)
            c = known.get((species, breed, s))
            ids.append((breed, s))
            curves.append(c if c is not None else table.paint_curves(template, species, breed, s, res))
    return tuple(ids), np.stack(curves)


SPATIAL_PATTERNS = frozenset({"tabby", "spotted", "brindle", "merle", "ticked"})
"""Breed-table coat patterns made of repeated small marks (stripes, spots, flecks). The recipe pick compares
lightness-rank curves, which cannot tell stripes from shading: a uniform coat in side light has the same curves
as a tabby's. So such a pattern is used only when the recognizer saw its breed."""


def _breeds(species: str, breeds) -> tuple[str, ...]:
    """The candidate recipe breeds: ``breeds`` when the recognizer named some; else every breed of ``species``
    without a :data:`SPATIAL_PATTERNS` coat (all of them if none is left). With no breed seen, the stripes of
    a tabby would be a guess on the animal of the photo: the greyscale wolf and the spectacled bear, whose
    coats the render-trained head calls a cat's, came out striped."""
    from animallift.canon.breeds import load_breeds
    from animallift.canon.morphology import BREEDS

    if breeds:
        return tuple(breeds)
    pattern = {b.id: b.coat.pattern for b in load_breeds()}
    plain = tuple(b for b in BREEDS[species] if pattern.get(b) not in SPATIAL_PATTERNS)
    return plain or tuple(BREEDS[species])


def pick_recipe(template, species: str, photo_curves: np.ndarray, config: PhotoCoatConfig,
                breeds: tuple[str, ...] | None = None) -> tuple[str, int]:
    """(recipe breed, seed) whose coat's quantile curves are nearest the photo's (L1 in CIELAB)."""
    return _pick(template, species, photo_curves, config, breeds)[0]


def _pick(template, species, photo_curves, config, breeds):
    """((breed, seed), that candidate's quantile curves [Q,3]) of :func:`pick_recipe`."""
    ids, curves = _candidates(template, species, _breeds(species, breeds), config.candidates_per_breed,
                              config.seed)
    best = int(np.argmin(np.abs(curves - photo_curves[None]).sum(axis=(1, 2))))
    return ids[best], curves[best]


def transfer(texture: np.ndarray, coat: np.ndarray, photo_curves: np.ndarray, chroma_keep: float) -> np.ndarray:
    """Recolour the ``coat`` texels of ``texture`` float [H,W,3] sRGB by lightness rank (module docstring)."""
    lab = srgb_to_lab(texture[coat].astype(np.float64))
    rank = np.empty(len(lab))
    rank[np.argsort(lab[:, 0], kind="stable")] = (np.arange(len(lab)) + 0.5) / len(lab)
    own = quantile_curves(lab)
    new = np.empty_like(lab)
    for c in range(3):
        target = np.interp(rank, QUANTILES, photo_curves[:, c])
        if c == 0:
            new[:, 0] = target
        else:
            new[:, c] = target + chroma_keep * (lab[:, c] - np.interp(rank, QUANTILES, own[:, c]))
    out = texture.astype(np.float32).copy()
    out[coat] = lab_to_srgb(new).astype(np.float32)
    return out


def photo_coat(template, species: str, rgb: np.ndarray, mask: np.ndarray,
               config: PhotoCoatConfig = PhotoCoatConfig(), breeds: tuple[str, ...] | None = None
               ) -> tuple[np.ndarray, dict]:
    """(texture float32 [res,res,3] sRGB in [0,1] (contracts.md UV convention), info dict) for the animal in
    photo rgb float [H,W,3] under ``mask`` ([H,W], float in [0,1] or uint8), of the recognised ``species`` and
    (optionally) its likeliest breed-table ids ``breeds`` (their recipes are the candidates)."""
    from animallift.synth.texture import coat_texture

    rgb, light = correct_colours(rgb, mask, config.light)
    pixels = animal_pixels(rgb, mask, config)
    info = {"species": species, "animal_pixels": int(len(pixels)), "illuminant": light}
    if len(pixels) < config.min_pixels:
        breed, seed = _candidates(template, species, _breeds(species, breeds)[:1], 1, config.seed)[0][0]
        tex, recipe = coat_texture(template, species, breed, np.random.default_rng(seed), res=config.res)
        return tex, {**info, "recipe": breed, "recipe_seed": seed, "pattern": recipe["pattern"],
                     "transfer": False}
    curves = lit_curves(quantile_curves(pixels), config.lit_median)
    (breed, seed), own = _pick(template, species, curves, config, breeds)
    prior = breed_prior_weight(pixels, config)
    curves = blend_breed_prior(curves, own, prior)
    tex, recipe = coat_texture(template, species, breed, np.random.default_rng(seed), res=config.res)
    out = transfer(tex, _coat_texels(template, config.res), curves, config.chroma_keep)
    median = np.median(pixels, axis=0)
    return out, {**info, "recipe": breed, "recipe_seed": seed, "pattern": recipe["pattern"], "transfer": True,
                 "breed_prior_weight": round(prior, 4), "photo_median_lab": [round(float(v), 2) for v in median]}

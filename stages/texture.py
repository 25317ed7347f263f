"""texture: photo + recognised animal -> UV texture with the coat of the photo's animal (sRGB uint8 [Ht,Wt,3]).

Domain code: :func:`animallift.coat.photo_coat.photo_coat` — a procedural coat recipe of one of the recognised
breeds (the UV layout's eyes, nose, markings) recoloured, by lightness rank, to the photo's animal pixels under
the recognizer's mask, after the scene's light is taken off them (colour constancy,
:mod:`animallift.photo.illuminant`) and non-coat colours (grass, a jacket) are dropped; the species and breeds
whose recipes are candidates come from :func:`animallift.coat.recipe_breeds.recipe_breeds` (the recognizer,
fused by its confidence with the geometry head's species classifier: geometry's ``head_species_probs``). The
learned alternative (the texture flow + AE decoder, ``texture_flow`` → ``ae_decode``) plugs into usd_export's
``texture`` input instead (README, "Swapping the texture").
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from animallift.engine.stage import ImageInput, declare
from animallift.fields import param
from animallift.parts import Geometry, Texture
from animallift.recognize.recognition import Recognition


@dataclass(frozen=True)
class PhotoCoatParams:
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
    coat_hues: bool = param(True, "read only coat-coloured photo pixels (black-brown to red-yellow and greys; "
                                  "grass, sky, a blue jacket inside the mask are not fur)")


def texture(p: PhotoCoatParams, *, image: ImageInput, recognize: Recognition, geometry: Geometry) -> Texture:
    from animallift.canon.template import load_template
    from animallift.coat.photo_coat import PhotoCoatConfig, photo_coat
    from animallift.coat.recipe_breeds import recipe_breeds
    from animallift.imaging import load_image
    from animallift.photo.illuminant import IlluminantConfig

    species, breeds = recipe_breeds(recognize, geometry.head_species_probs,
                                    p.breeds, fused=p.species_from == "fused")
    light = IlluminantConfig(method=p.illuminant, region=p.illuminant_region, strength=p.illuminant_strength)
    cfg = PhotoCoatConfig(res=p.res, candidates_per_breed=p.candidates_per_breed,
                          chroma_keep=p.chroma_keep, lit_median=p.lit_median, seed=p.seed, illuminant=light,
                          coat_hues=PhotoCoatConfig.coat_hues if p.coat_hues else None)
    tex, _ = photo_coat(load_template(), species, load_image(image.path).rgb, recognize.mask, cfg,
                        breeds or None)
    return Texture(np.clip(np.rint(tex * 255.0), 0, 255).astype(np.uint8))


DECLARATION = declare(stage="texture", implementation="photo_coat", version="4", fn=texture)

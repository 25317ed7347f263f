"""texture: photo + recognised animal -> UV texture with the coat of the photo's animal (sRGB uint8 [Ht,Wt,3]).

Domain code: :func:`animallift.coat.photo_coat.photo_coat` — a procedural coat recipe of one of the recognised
breeds (the UV layout's eyes, nose, markings) recoloured, by lightness rank, to the photo's animal pixels under
the recognizer's mask. The learned alternative (the texture flow + AE decoder, ``texture_flow`` → ``ae_decode``)
plugs into usd_export's ``texture`` input instead (README, "Swapping the texture").
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.contract import out
from animallift.engine.params import param
from animallift.engine.stage import ImageInput, declare


@dataclass(frozen=True)
class PhotoCoatParams:
    res: int = param(512, "texture resolution, texels (a power of two)", ge=16, le=8192)
    breeds: int = param(5, "the recognizer's likeliest breeds whose coat recipes are candidates", ge=1, le=200)
    candidates_per_breed: int = param(3, "seeded colourways per recipe breed among which the closest is picked",
                                      ge=1, le=64)
    chroma_keep: float = param(0.5, "share of the recipe's own colour variation kept on top of the photo's",
                               ge=0.0, le=1.0)
    lit_median: float = param(0.6, "photo lightness quantile that becomes the texture's median: shading only "
                                   "darkens a coat (0.5 = no compensation)", gt=0.0, lt=1.0)
    seed: int = param(0, "seed of the recipe colourways", ge=0, le=2**63 - 1)


def texture(p: PhotoCoatParams, *, image: ImageInput, recognize) -> np.ndarray:
    from animallift.canon.breeds import load_breeds
    from animallift.canon.morphology import SPECIES
    from animallift.canon.template import load_template
    from animallift.coat.photo_coat import PhotoCoatConfig, photo_coat
    from animallift.imaging import load_image

    species = SPECIES[int(np.argmax(recognize["species_probs"]))]
    probs = np.asarray(recognize["breed_probs"])
    table = load_breeds()
    top = [table[i].id for i in np.argsort(-probs, kind="stable")[:p.breeds] if probs[i] > 0]
    cfg = PhotoCoatConfig(res=p.res, candidates_per_breed=p.candidates_per_breed,
                          chroma_keep=p.chroma_keep, lit_median=p.lit_median, seed=p.seed)
    tex, _ = photo_coat(load_template(), species, load_image(image.path).rgb, recognize["mask"], cfg,
                        tuple(top) or None)
    return np.clip(np.rint(tex * 255.0), 0, 255).astype(np.uint8)


DECLARATION = declare(stage="texture", implementation="photo_coat", version="1", inputs=("image", "recognize"),
                      params=PhotoCoatParams, codec="image", outputs=out("uint8", "H", "W", 3),
                      fn=texture)

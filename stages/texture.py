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

import numpy as np

from animallift.coat.photo_coat import PhotoCoatConfig
from animallift.engine.stage import ImageInput, declare
from animallift.parts import Geometry, Texture
from animallift.recognize.recognition import Recognition


def texture(p: PhotoCoatConfig, *, image: ImageInput, recognize: Recognition, geometry: Geometry) -> Texture:
    from animallift.canon.template import load_template
    from animallift.coat.photo_coat import photo_coat
    from animallift.coat.recipe_breeds import recipe_breeds
    from animallift.imaging import load_image

    species, breeds = recipe_breeds(recognize, geometry.head_species_probs,
                                    p.breeds, fused=p.species_from == "fused")
    tex, _ = photo_coat(load_template(), species, load_image(image.path).rgb, recognize.mask, p, breeds or None)
    return Texture(np.clip(np.rint(tex * 255.0), 0, 255).astype(np.uint8))


DECLARATION = declare(stage="texture", implementation="photo_coat", version="4", fn=texture)

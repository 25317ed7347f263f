"""fur: encoder features + what the recognizer read -> UV fur maps (root-relative strand offsets, density).

The learned fur head gives the strands; they are then pulled, by the recognizer's confidence c times
``groom_prior``, towards the groom prior of the recognised breeds (domain code: animallift/fur/groom_prior.py):
the breed table's coat length class through the generator's groom presets, grown on this asset's own mesh —
whole strands (``groom_shape``: lift, droop, clumping, a lion's standing mane) or their lengths only. A sure
reading of a lion grows its mane and of a pug a smooth coat; on our renders (c low) the head decides.
``groom_prior: 0`` is the head alone (v1).

The density (child strands per guide) is the recognised breeds' coat on this body whatever the confidence
(``density_prior``, default 1): each cell's skin area on the asset's own mesh × the presets' strands per m²
(animallift/fur/density.py), so a lion is as densely furred per cm² as a cat. The head's density was learned
per guide on mean-sized renders and does not follow the body's size (issue 22: 3 strands/cm² on a lion, 91
on a cat).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.stage import declare
from animallift.fields import param
from animallift.fur.groom_prior import (apply_length_prior, apply_strand_prior, breed_density_map, breed_length_map,
                                        breed_strand_map, prior_breeds)
from animallift.parts import Geometry, Groom
from animallift.recognize.recognition import Recognition
from animallift.stages._model import (Encoding, ModelParams, check_same_model, encoder_output, load_model,
                                      package_weight_files)


@dataclass(frozen=True)
class FurParams(ModelParams):
    seed: int = param(0, "sampler seed (used when the fur head is a flow model; seeds coat-variety choices)",
                      ge=0, le=2**63 - 1)
    groom_prior: float = param(1.0, "weight of the recognised breeds' grooms (strands, or lengths without "
                                    "groom_shape), times the recognizer's confidence (0 = the learned head alone)",
                               ge=0.0, le=1.0)
    prior_breeds: int = param(3, "the recognizer's likeliest breeds mixed into the groom prior", ge=1, le=20)
    groom_shape: bool = param(True, "pull whole strands (lift, droop, clumping, a lion's standing mane) towards "
                                    "the breeds' grooms grown on this body, not only their lengths")
    density_prior: float = param(1.0, "weight of the recognised breeds' child strands per guide (their strands "
                                      "per cm² × each cell's skin area on this body) against the head's; not "
                                      "scaled by the confidence", ge=0.0, le=1.0)


def fur(p: FurParams, *, encode: Encoding, recognize: Recognition, geometry: Geometry) -> Groom:
    """-> offsets float32 [Hf,Wf,S-1,3] (metres, canonical, root-relative), density float32 [Hf,Wf]."""
    import torch

    check_same_model(p, encode, "fur")
    model, template = load_model(p)
    with torch.inference_mode():
        offsets, density = model.predict_fur(encoder_output(encode), seed=p.seed)
    offsets = offsets[0].numpy().astype(np.float32)
    density = density[0].numpy().astype(np.float32)
    rec = recognize
    breeds = prior_breeds(rec, p.prior_breeds)
    weight = p.groom_prior * rec.confidence
    if weight > 0 and p.groom_shape:
        prior, grows = breed_strand_map(template, geometry.vertices, breeds, offsets.shape[0],
                                        offsets.shape[2] + 1, p.seed)
        offsets = apply_strand_prior(offsets, prior, grows, weight)
    elif weight > 0:
        prior = breed_length_map(template, geometry.vertices, breeds, offsets.shape[0], p.seed)
        offsets = apply_length_prior(offsets, prior, weight)
    if p.density_prior > 0:
        prior = breed_density_map(template, geometry.vertices, breeds, density.shape[0], p.seed)
        density = (p.density_prior * prior + (1.0 - p.density_prior) * np.maximum(density, 0.0)).astype(np.float32)
    return Groom(offsets=offsets, density=density)


DECLARATION = declare(stage="fur", implementation="model_fur", version="4", fn=fur, files=package_weight_files)

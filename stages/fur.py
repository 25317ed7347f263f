"""fur: encoder features + what the recognizer read -> UV fur maps (root-relative strand offsets, density).

The learned fur head gives the strands; their lengths are then pulled, by the recognizer's confidence c times
``groom_prior``, towards the groom prior of the recognised breeds (domain code: animallift/fur/groom_prior.py):
the breed table's coat length class through the generator's groom presets, on this asset's own mesh. A sure
reading of a lion grows its mane and of a pug a smooth coat; on our renders (c low) the head decides.
``groom_prior: 0`` is the head alone (v1).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.contract import out
from animallift.engine.params import param
from animallift.engine.stage import declare
from animallift.fur.groom_prior import apply_length_prior, breed_length_map, prior_breeds
from animallift.recognize.recognition import Recognition
from animallift.stages._model import (ModelParams, check_same_model, encoder_output, load_model,
                                      package_weight_files)


@dataclass(frozen=True)
class FurParams(ModelParams):
    seed: int = param(0, "sampler seed (used when the fur head is a flow model; seeds coat-variety choices)",
                      ge=0, le=2**63 - 1)
    groom_prior: float = param(1.0, "weight of the recognised breeds' strand lengths, times the recognizer's "
                                    "confidence (0 = the learned head alone)", ge=0.0, le=1.0)
    prior_breeds: int = param(3, "the recognizer's likeliest breeds mixed into the groom prior", ge=1, le=20)


def fur(p: FurParams, *, encode, recognize, geometry) -> dict[str, np.ndarray]:
    """-> offsets float32 [Hf,Wf,S-1,3] (metres, canonical, root-relative), density float32 [Hf,Wf]."""
    import torch

    check_same_model(p, encode, "fur")
    model, template = load_model(p)
    with torch.inference_mode():
        offsets, density = model.predict_fur(encoder_output(encode), seed=p.seed)
    offsets = offsets[0].numpy().astype(np.float32)
    rec = Recognition.from_arrays(recognize)
    weight = p.groom_prior * rec.confidence
    if weight > 0:
        prior = breed_length_map(template, geometry["vertices"], prior_breeds(rec, p.prior_breeds),
                                 offsets.shape[0], p.seed)
        offsets = apply_length_prior(offsets, prior, weight)
    return {"offsets": offsets, "density": density[0].numpy().astype(np.float32)}


DECLARATION = declare(stage="fur", implementation="model_fur", version="2",
                      inputs=("encode", "recognize", "geometry"), params=FurParams, codec="npz",
                      outputs={"offsets": out("float32", "H", "W", "S", 3), "density": out("float32", "H", "W")},
                      fn=fur, files=package_weight_files)

"""geometry: encoder features -> canonical mesh vertices (template topology) and regressed joints."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.stage import declare
from animallift.stages._model import (CODE, ModelParams, check_same_model, encoder_output, load_model,
                                      package_weight_files)


@dataclass(frozen=True)
class GeometryParams(ModelParams):
    pass


def geometry(p: GeometryParams, *, encode) -> dict[str, np.ndarray]:
    """-> vertices float32 [N,3], joints float32 [35,3]: canonical frame (zero pose), metres; with a species
    prior (config geometry.species) also species_probs float32 [6] in canon.morphology.SPECIES order."""
    import torch

    from animallift.canon.morphology import SPECIES

    check_same_model(p, encode, "geometry")
    model, template = load_model(p)
    enc = encoder_output(encode)
    with torch.inference_mode():
        v = model.predict_geometry(enc)[0].numpy().astype(np.float32)
        species = model.predict_species(enc)
    out = {"vertices": v, "joints": template.regress_joints(v)}
    if species is not None:
        out["species_probs"] = np.array([float(species[s][0]) if s in species else 0.0 for s in SPECIES],
                                        np.float32)
    return out


DECLARATION = declare(stage="geometry", implementation="model_geometry", version="1", inputs=("encode",),
                      params=GeometryParams, codec="npz",
                      code=("animallift.stages.geometry", "animallift.canon.morphology", *CODE),
                      fn=geometry, files=package_weight_files)

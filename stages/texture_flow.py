"""texture_flow: encoder features (+ the photo's coat descriptor) -> texture latent z, sampled by the conditional
flow (Euler, CFG).

A flow trained with ``flow.descriptor`` (``pipeline train-texture``) is conditioned on the coat descriptor of the
animal: :func:`animallift.photo.coat_colour.animal_descriptor` of the photo under the recognizer's mask, the code
that read the training renders under their exact masks.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from animallift.engine.stage import ImageInput, declare
from animallift.fields import param
from animallift.recognize.recognition import Recognition
from animallift.stages._model import (Encoding, ModelParams, TextureLatent, check_same_model, encoder_output,
                                      load_model, package_weight_files)


@dataclass(frozen=True)
class TextureFlowParams(ModelParams):
    steps: int = param(50, "steps of the flow sampler (heun / midpoint: 2 network passes per step)", ge=1, le=10000)
    sampler: Literal["euler", "heun", "midpoint"] = param("euler", "ODE integrator of the flow sampler")
    cfg_scale: float = param(3.0, "classifier-free guidance scale (1.0 = no guidance)", ge=0.0, le=100.0)
    seed: int = param(0, "seed of the initial noise", ge=0, le=2**63 - 1)

    def __post_init__(self):
        if self.steps < 1:
            raise ValueError(f"steps must be >= 1, got {self.steps}")


def texture_flow(p: TextureFlowParams, *, encode: Encoding, image: ImageInput, recognize: Recognition
                 ) -> TextureLatent:
    import torch

    check_same_model(p, encode, "texture_flow")
    model, _ = load_model(p)
    desc = np.zeros(35, np.float32)
    if model.texture_needs_descriptor:
        from animallift.imaging import load_image
        from animallift.photo.coat_colour import animal_descriptor

        desc = animal_descriptor(load_image(image.path).rgb, recognize.mask).to_array()
    z = model.sample_texture_latent(encoder_output(encode), steps=p.steps, cfg_scale=p.cfg_scale, seed=p.seed,
                                    sampler=p.sampler,
                                    descriptor=torch.from_numpy(desc)[None] if model.texture_needs_descriptor else None)
    return TextureLatent(z=z[0].numpy().astype(np.float32), descriptor=desc, model_id=np.asarray(encode.model_id))


DECLARATION = declare(stage="texture_flow", implementation="model_texture_flow", version="3", fn=texture_flow,
                      files=package_weight_files)

"""texture_flow: encoder features -> texture latent z, sampled by the conditional flow (Euler, CFG)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from animallift.engine.contract import out
from animallift.engine.params import param
from animallift.engine.stage import declare
from animallift.stages._model import (ModelParams, check_same_model, encoder_output, load_model,
                                      package_weight_files)


@dataclass(frozen=True)
class TextureFlowParams(ModelParams):
    steps: int = param(50, "steps of the flow sampler (heun / midpoint: 2 network passes per step)", ge=1, le=10000)
    sampler: Literal["euler", "heun", "midpoint"] = param("euler", "ODE integrator of the flow sampler")
    cfg_scale: float = param(3.0, "classifier-free guidance scale (1.0 = no guidance)", ge=0.0, le=100.0)
    seed: int = param(0, "seed of the initial noise", ge=0, le=2**63 - 1)

    def __post_init__(self):
        if self.steps < 1:
            raise ValueError(f"steps must be >= 1, got {self.steps}")


def texture_flow(p: TextureFlowParams, *, encode) -> dict[str, np.ndarray]:
    """-> z float32 [C,h,w] (the texture autoencoder's latent)."""
    check_same_model(p, encode, "texture_flow")
    model, _ = load_model(p)
    z = model.sample_texture_latent(encoder_output(encode), steps=p.steps, cfg_scale=p.cfg_scale, seed=p.seed,
                                       sampler=p.sampler)
    return {"z": z[0].numpy().astype(np.float32), "model_id": np.asarray(encode["model_id"])}


DECLARATION = declare(stage="texture_flow", implementation="model_texture_flow", version="1", inputs=("encode",),
                      params=TextureFlowParams, codec="safetensors",
                      outputs={"z": out("float32", "C", "h", "w"), "model_id": out("uint8", 32)}, fn=texture_flow, files=package_weight_files)

"""ae_decode: texture latent -> UV texture (sRGB uint8 [Ht,Wt,3], contracts.md UV convention)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.stage import declare
from animallift.parts import Texture
from animallift.stages._model import ModelParams, TextureLatent, check_same_model, load_model, package_weight_files


@dataclass(frozen=True)
class AeDecodeParams(ModelParams):
    pass


def ae_decode(p: AeDecodeParams, *, texture_flow: TextureLatent) -> Texture:
    import torch

    check_same_model(p, texture_flow, "ae_decode")
    model, _ = load_model(p)
    with torch.inference_mode():
        tex = model.decode_texture(torch.from_numpy(texture_flow.z)[None])[0]
    return Texture(np.clip(np.rint(tex.permute(1, 2, 0).numpy() * 255.0), 0, 255).astype(np.uint8))


DECLARATION = declare(stage="ae_decode", implementation="model_ae_decode", version="2", fn=ae_decode,
                      files=package_weight_files)

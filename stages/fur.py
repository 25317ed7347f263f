"""fur: encoder features -> UV fur maps (root-relative strand offsets, density)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.contract import out
from animallift.engine.params import param
from animallift.engine.stage import declare
from animallift.stages._model import (ModelParams, check_same_model, encoder_output, load_model,
                                      package_weight_files)


@dataclass(frozen=True)
class FurParams(ModelParams):
    seed: int = param(0, "sampler seed (used when the fur head is a flow model)", ge=0, le=2**63 - 1)


def fur(p: FurParams, *, encode) -> dict[str, np.ndarray]:
    """-> offsets float32 [Hf,Wf,S-1,3] (metres, canonical, root-relative), density float32 [Hf,Wf]."""
    import torch

    check_same_model(p, encode, "fur")
    model, _ = load_model(p)
    with torch.inference_mode():
        offsets, density = model.predict_fur(encoder_output(encode), seed=p.seed)
    return {"offsets": offsets[0].numpy().astype(np.float32), "density": density[0].numpy().astype(np.float32)}


DECLARATION = declare(stage="fur", implementation="model_fur", version="1", inputs=("encode",), params=FurParams,
                      codec="npz", outputs={"offsets": out("float32", "H", "W", "S", 3), "density": out("float32", "H", "W")}, fn=fur, files=package_weight_files)

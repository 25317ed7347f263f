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
    """-> vertices float32 [N,3], joints float32 [35,3]: canonical frame (zero pose), metres."""
    import torch

    check_same_model(p, encode, "geometry")
    model, template = load_model(p)
    with torch.inference_mode():
        v = model.predict_geometry(encoder_output(encode))[0].numpy().astype(np.float32)
    return {"vertices": v, "joints": template.regress_joints(v)}


DECLARATION = declare(stage="geometry", implementation="model_geometry", version="1", inputs=("encode",),
                      params=GeometryParams, codec="npz", code=("animallift.stages.geometry", *CODE),
                      fn=geometry, files=package_weight_files)

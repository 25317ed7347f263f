"""encode: photo -> encoder features (tokens, intermediate tokens, color token) + the preprocessed input.

Reads the image through :func:`animallift.imaging.load_image` (any supported format, alpha composited, EXIF
orientation undone); crops to ``bbox`` when given, else to the alpha mask's bounding box, else to the animal
found by the EfficientNet-Lite0 classifier's class-activation map (``find_animal``), else the whole frame; pads to a square with the background grey and resizes to the model's input size.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.params import param
from animallift.engine.stage import ImageInput, declare
from animallift.stages._model import CODE, ModelParams, load_model, model_id, package_weight_files


@dataclass(frozen=True)
class EncodeParams(ModelParams):
    bbox: tuple[float, float, float, float] | None = param(None, "crop box x0, y0, x1, y1 in pixels of the "
                                                                 "upright photo; null: the alpha mask, else find_animal")
    margin: float = param(0.08, "extra border around the crop box, as a fraction of its longer side")
    find_animal: bool = param(True, "without bbox or alpha: crop to the ImageNet classifier's class-activation "
                                    "map of the animal (false: use the full frame)")


def preprocess(loaded, p: EncodeParams, size: int) -> np.ndarray:
    """float32 [3,size,size] in [0,1]: the photo cropped to the animal (animallift.preprocess.model_input)."""
    from animallift.preprocess import model_input

    return model_input(loaded, size, bbox=p.bbox, margin=p.margin, find_animal=p.find_animal)


def encode(p: EncodeParams, *, image: ImageInput) -> dict[str, np.ndarray]:
    import torch

    from animallift.imaging import load_image

    model, _ = load_model(p)
    x = preprocess(load_image(image.path), p, model.cfg.image_size)
    with torch.inference_mode():
        enc = model.encode(torch.from_numpy(x)[None])
    out = {"tokens": enc.tokens.numpy(), "intermediate": enc.intermediate.numpy(), "image": x,
           "model_id": model_id(p)}
    if enc.color is not None:
        out["color"] = enc.color.numpy()
    return out


DECLARATION = declare(stage="encode", implementation="model_encode", version="1", inputs=("image",),
                      params=EncodeParams, codec="npz", code=("animallift.stages.encode", "animallift.imaging", "animallift.preprocess", *CODE),
                      fn=encode, files=package_weight_files)

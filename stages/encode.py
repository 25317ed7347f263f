"""encode: photo -> encoder features (tokens, intermediate tokens, color token) + the preprocessed input.

Reads the image through :func:`animallift.imaging.load_image` (any supported format, alpha composited, EXIF
orientation undone) and crops it to a square around the ``recognize`` stage's animal box (the user's bbox, the
alpha mask or the found animal) in which the animal fills ``fill`` of the side, as in the training renders
(outside the photo = background grey), resized to the model's input. Framing matters: with the classifier's
tight crop (the animal filling 86 % of the side) the shipped model's CD-L1 on the first 120 synthetic test
samples rose from 0.0099 to 0.0108 (MODEL.md).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.stage import ImageInput, declare
from animallift.fields import param
from animallift.recognize.recognition import Recognition
from animallift.stages._model import Encoding, ModelParams, load_model, model_id, package_weight_files


@dataclass(frozen=True)
class EncodeParams(ModelParams):
    fill: float = param(0.65, "share of the model input's side that the animal's longer side fills (the "
                              "median of the training renders is 0.65)", gt=0.05, le=1.0)


def encode(p: EncodeParams, *, image: ImageInput, recognize: Recognition) -> Encoding:
    import torch

    from animallift.imaging import load_image
    from animallift.preprocess import model_input

    model, _ = load_model(p)
    x, box = model_input(load_image(image.path).rgb, recognize.animal_box, p.fill, model.cfg.image_size)
    with torch.inference_mode():
        enc = model.encode(torch.from_numpy(x)[None])
    return Encoding(tokens=enc.tokens.numpy(), intermediate=enc.intermediate.numpy(), image=x,
                    crop_box=box.astype(np.int64), model_id=model_id(p),
                    color=None if enc.color is None else enc.color.numpy())


DECLARATION = declare(stage="encode", implementation="model_encode", version="4", fn=encode,
                      files=package_weight_files)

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
                                                                 "upright photo; null: alpha bbox or full frame")
    margin: float = param(0.08, "extra border around the crop box, as a fraction of its longer side")
    find_animal: bool = param(True, "without bbox or alpha: crop to the ImageNet classifier's class-activation "
                                    "map of the animal (false: use the full frame)")


def _crop_box(loaded, p: EncodeParams) -> tuple[int, int, int, int]:
    h, w = loaded.rgb.shape[:2]
    if p.bbox is not None:
        x0, y0, x1, y1 = p.bbox
    elif loaded.mask is not None and (loaded.mask > 0.5).any():
        ys, xs = np.nonzero(loaded.mask > 0.5)
        x0, y0, x1, y1 = xs.min(), ys.min(), xs.max() + 1, ys.max() + 1
    elif p.find_animal:
        from animallift.preprocess import PreprocessConfig, saliency_box
        # CAMs peak on the head: a low threshold keeps the body in the crop (training renders show whole animals)
        x0, y0, x1, y1 = saliency_box(loaded.rgb, PreprocessConfig(cam_threshold=0.1))
    else:
        x0, y0, x1, y1 = 0, 0, w, h
    side = max(x1 - x0, y1 - y0) * (1 + 2 * p.margin)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return (int(round(cx - side / 2)), int(round(cy - side / 2)), int(round(cx + side / 2)),
            int(round(cy + side / 2)))


def preprocess(loaded, p: EncodeParams, size: int) -> np.ndarray:
    """float32 [3,size,size] in [0,1]: square crop (padded with the background grey), antialiased resize."""
    import torch
    import torch.nn.functional as F

    from animallift.imaging import BACKGROUND

    x0, y0, x1, y1 = _crop_box(loaded, p)
    h, w = loaded.rgb.shape[:2]
    canvas = np.full((y1 - y0, x1 - x0, 3), BACKGROUND, np.float32)
    sx0, sy0, sx1, sy1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
    canvas[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0] = loaded.rgb[sy0:sy1, sx0:sx1]
    t = torch.from_numpy(canvas).permute(2, 0, 1)[None]
    t = F.interpolate(t, size=(size, size), mode="bilinear", antialias=True, align_corners=False)
    return t[0].clamp(0, 1).numpy().astype(np.float32)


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

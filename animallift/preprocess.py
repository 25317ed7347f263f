"""Find the animal in a photo and crop to it: the square the model sees (`pipeline run`'s encode stage and
`pipeline eval --photos` both call :func:`model_input`).

Where the animal is comes from, in order: the user's box (``encode.bbox``), the image's alpha mask (when it is
informative: not empty, not all opaque), or a saliency map — the class-activation map (CAM, Zhou et al. 2016) of
the ImageNet EfficientNet-Lite0 classifier the default encoder already carries (``animallift.model.efficientnet``),
restricted to ImageNet's animal classes (0–397) — or, with ``find_animal`` off, the whole frame.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.errors import InputError
from animallift.imaging import BACKGROUND, LoadedImage

ANIMAL_CLASSES = slice(0, 398)  # ImageNet-1k indices 0..397 are animals (fish … mammals)


@dataclass(frozen=True)
class PreprocessConfig:
    """How the class-activation map finds the animal."""
    cam_long_side: int = 512
    """the photo is resized to this long side before the CAM classifier (the net is fully convolutional)."""
    cam_threshold: float = 0.3
    """CAM cells above this fraction of the peak belong to the animal (the component holding the peak)."""
    cam_top_k: int = 5
    """the CAM sums the maps of the k most likely animal classes, weighted by their probability."""


def check_bbox(box, width: int, height: int) -> tuple[float, float, float, float]:
    """A user crop box (x0, y0, x1, y1), pixels of the upright photo -> floats; InputError when malformed or
    outside the photo."""
    fix = (f"set encode.bbox=[x0,y0,x1,y1] in pixels with 0 <= x0 < x1 <= {width} and 0 <= y0 < y1 <= {height} "
           f"(or null to find the animal)")
    try:
        x0, y0, x1, y1 = (float(v) for v in box)
    except (TypeError, ValueError):
        raise InputError(f"encode.bbox {box!r} is not four numbers; {fix}") from None
    if not (0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height):
        raise InputError(f"encode.bbox {list(box)!r} is outside the {width}x{height} photo or empty; {fix}")
    return x0, y0, x1, y1


def mask_box(mask: np.ndarray | None, threshold: float = 0.5) -> tuple[float, float, float, float] | None:
    """Bounding box of ``mask > threshold``; None when the mask says nothing (absent, empty or all opaque)."""
    if mask is None:
        return None
    fg = mask > threshold
    coverage = fg.mean()
    if coverage == 0.0 or coverage > 0.999:
        return None
    rows, cols = np.nonzero(fg.any(axis=1))[0], np.nonzero(fg.any(axis=0))[0]
    return float(cols[0]), float(rows[0]), float(cols[-1] + 1), float(rows[-1] + 1)


def class_activation_map(rgb: np.ndarray, config: PreprocessConfig = PreprocessConfig()) -> np.ndarray:
    """CAM of the ImageNet EfficientNet-Lite0 classifier: float32 [h,w] in [0,1] (h,w = input/32), peak 1."""
    import torch
    import torch.nn.functional as F

    from animallift.model.efficientnet import load_efficientnet_lite0_imagenet
    from animallift.model.encoders import normalize_imagenet

    model = _classifier(load_efficientnet_lite0_imagenet)
    h, w = rgb.shape[:2]
    s = config.cam_long_side / max(h, w)
    x = torch.from_numpy(np.ascontiguousarray(rgb)).permute(2, 0, 1)[None].float()
    x = F.interpolate(x, size=(max(32, round(h * s)), max(32, round(w * s))), mode="bilinear",
                      antialias=True, align_corners=False)
    with torch.inference_mode():
        feats = model.forward_features(normalize_imagenet(x))[0]          # [1280, h', w']
        weight, bias = model.classifier.weight, model.classifier.bias      # [1000, 1280], [1000]
        logits = weight @ feats.mean(dim=(1, 2)) + bias
        probs = torch.softmax(logits[ANIMAL_CLASSES], dim=0)
        top = torch.topk(probs, config.cam_top_k)
        cam = torch.einsum("k,kc,chw->hw", top.values, weight[ANIMAL_CLASSES][top.indices], feats)
    cam = cam.clamp(min=0).numpy()
    return (cam / cam.max() if cam.max() > 0 else np.ones_like(cam)).astype(np.float32)


_MODEL_CACHE: dict = {}


def _classifier(loader):
    if "lite0" not in _MODEL_CACHE:  # ~0.5 s to build; one per process
        _MODEL_CACHE["lite0"] = loader()
    return _MODEL_CACHE["lite0"]


def saliency_box(rgb: np.ndarray, config: PreprocessConfig = PreprocessConfig()) -> tuple[float, float, float, float]:
    """Box (source pixels) around the CAM component that holds the peak, thresholded at ``cam_threshold``."""
    from scipy import ndimage

    cam = class_activation_map(rgb, config)
    labels, _ = ndimage.label(cam >= config.cam_threshold)
    peak = np.unravel_index(np.argmax(cam), cam.shape)
    rows, cols = np.nonzero(labels == labels[peak])
    h, w = rgb.shape[:2]
    sy, sx = h / cam.shape[0], w / cam.shape[1]                          # each CAM cell covers sy × sx pixels
    return float(cols.min() * sx), float(rows.min() * sy), float((cols.max() + 1) * sx), float((rows.max() + 1) * sy)


PIPELINE_CAM_THRESHOLD = 0.1
"""CAMs peak on the head: a low threshold keeps the body in the crop (training renders show whole animals)."""


def crop_box(image: LoadedImage, bbox: tuple[float, float, float, float] | None = None, margin: float = 0.08,
             find_animal: bool = True) -> tuple[int, int, int, int]:
    """Square crop box (x0, y0, x1, y1) in pixels of the upright photo, may extend past it: around ``bbox``
    when given (validated), else the alpha mask's bounding box (an all-opaque alpha says nothing), else the CAM
    component of the animal (``find_animal``), else the whole frame; ``margin`` of the longer side is added on
    each side."""
    h, w = image.rgb.shape[:2]
    if bbox is not None:
        x0, y0, x1, y1 = check_bbox(bbox, w, h)
    elif (from_mask := mask_box(image.mask)) is not None:
        x0, y0, x1, y1 = from_mask
    elif find_animal:
        x0, y0, x1, y1 = saliency_box(image.rgb, PreprocessConfig(cam_threshold=PIPELINE_CAM_THRESHOLD))
    else:
        x0, y0, x1, y1 = 0, 0, w, h
    side = max(x1 - x0, y1 - y0) * (1 + 2 * margin)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return (int(round(cx - side / 2)), int(round(cy - side / 2)), int(round(cx + side / 2)),
            int(round(cy + side / 2)))


def model_input(image: LoadedImage, size: int, bbox: tuple[float, float, float, float] | None = None,
                margin: float = 0.08, find_animal: bool = True) -> np.ndarray:
    """float32 [3,size,size] in [0,1]: the :func:`crop_box` square (outside the photo = BACKGROUND grey),
    antialiased bilinear resize."""
    import torch
    import torch.nn.functional as F

    x0, y0, x1, y1 = crop_box(image, bbox, margin, find_animal)
    h, w = image.rgb.shape[:2]
    canvas = np.full((y1 - y0, x1 - x0, 3), BACKGROUND, np.float32)
    sx0, sy0, sx1, sy1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
    canvas[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0] = image.rgb[sy0:sy1, sx0:sx1]
    t = torch.from_numpy(canvas).permute(2, 0, 1)[None]
    t = F.interpolate(t, size=(size, size), mode="bilinear", antialias=True, align_corners=False)
    return t[0].clamp(0, 1).numpy().astype(np.float32)

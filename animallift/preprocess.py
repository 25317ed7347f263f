"""Find the animal in a photo and crop to it: a square crop with margin, resized to the model's input.

Where the animal is comes from, in order: the image's alpha mask (when it is informative), the user's
``--bbox x0,y0,x1,y1``, or a saliency map — the class-activation map (CAM, Zhou et al. 2016) of the ImageNet
EfficientNet-Lite0 classifier the default encoder already carries (``animallift.model.efficientnet``),
restricted to ImageNet's animal classes (0–397).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.errors import InputError
from animallift.imaging import BACKGROUND, LoadedImage

ANIMAL_CLASSES = slice(0, 398)  # ImageNet-1k indices 0..397 are animals (fish … mammals)


@dataclass(frozen=True)
class PreprocessConfig:
    """How the crop is made (hashed by the stage that calls :func:`preprocess`)."""
    size: int = 256
    """output side, pixels (the model's input resolution)."""
    margin: float = 0.1
    """extra border on each side, as a fraction of the box's longer side."""
    cam_long_side: int = 512
    """the photo is resized to this long side before the CAM classifier (the net is fully convolutional)."""
    cam_threshold: float = 0.3
    """CAM cells above this fraction of the peak belong to the animal (the component holding the peak)."""
    cam_top_k: int = 5
    """the CAM sums the maps of the k most likely animal classes, weighted by their probability."""


@dataclass(frozen=True)
class Preprocessed:
    """The model's input. image: float32 [size,size,3] in [0,1] (sRGB, outside the photo = BACKGROUND);
    mask: float32 [size,size] or None; box: (x0, y0, x1, y1) the square crop in source pixels (may extend past
    the photo); method: "mask" | "bbox" | "saliency"."""
    image: np.ndarray
    mask: np.ndarray | None
    box: tuple[float, float, float, float]
    method: str


def parse_bbox(text: str, width: int, height: int) -> tuple[float, float, float, float]:
    """``"x0,y0,x1,y1"`` (pixels of the upright photo) → a validated box; InputError otherwise."""
    fix = f"give --bbox x0,y0,x1,y1 in pixels with 0 <= x0 < x1 <= {width} and 0 <= y0 < y1 <= {height}"
    try:
        x0, y0, x1, y1 = (float(v) for v in text.split(","))
    except ValueError:
        raise InputError(f"--bbox {text!r} is not four numbers; {fix}") from None
    if not (0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height):
        raise InputError(f"--bbox {text!r} is outside the {width}x{height} image or empty; {fix}")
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


def square_crop(array: np.ndarray, box: tuple[float, float, float, float], size: int, margin: float,
                fill: float) -> tuple[np.ndarray, tuple[float, float, float, float]]:
    """Crop the square around ``box`` (+ margin) out of ``array`` [H,W,...], padding with ``fill``, resize to size²."""
    from skimage.transform import resize

    x0, y0, x1, y1 = box
    side = max(x1 - x0, y1 - y0) * (1.0 + 2.0 * margin)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    sq = (cx - side / 2, cy - side / 2, cx + side / 2, cy + side / 2)
    ix0, iy0 = int(np.floor(sq[0])), int(np.floor(sq[1]))
    n = max(int(np.ceil(side)), 1)
    h, w = array.shape[:2]
    pad = [(max(0, -iy0), max(0, iy0 + n - h)), (max(0, -ix0), max(0, ix0 + n - w))] + [(0, 0)] * (array.ndim - 2)
    padded = np.pad(array, pad, mode="constant", constant_values=fill)
    window = padded[iy0 + pad[0][0]: iy0 + pad[0][0] + n, ix0 + pad[1][0]: ix0 + pad[1][0] + n]
    out = resize(window, (size, size) + array.shape[2:], order=1, anti_aliasing=n > size, preserve_range=True)
    return out.astype(np.float32), sq


def preprocess(image: LoadedImage, *, bbox: str | tuple | None = None,
               config: PreprocessConfig = PreprocessConfig()) -> Preprocessed:
    """Crop ``image`` to the animal (mask → ``bbox`` → saliency) and resize to ``config.size``²."""
    h, w = image.rgb.shape[:2]
    box, method = mask_box(image.mask), "mask"
    if box is None and bbox is not None:
        box = parse_bbox(bbox, w, h) if isinstance(bbox, str) else parse_bbox(",".join(map(str, bbox)), w, h)
        method = "bbox"
    if box is None:
        box, method = saliency_box(image.rgb, config), "saliency"
    rgb, square = square_crop(image.rgb, box, config.size, config.margin, BACKGROUND)
    mask = None
    if image.mask is not None:
        mask, _ = square_crop(image.mask, box, config.size, config.margin, 0.0)
    return Preprocessed(image=np.clip(rgb, 0.0, 1.0), mask=mask, box=square, method=method)


# The crop `pipeline run` feeds the model (the encode stage), also used by `pipeline eval --photos` so the
# reference-free metrics see exactly the product's input.
PIPELINE_CAM_THRESHOLD = 0.1
"""CAMs peak on the head: a low threshold keeps the body in the crop (training renders show whole animals)."""


def crop_box(image: LoadedImage, bbox: tuple[float, float, float, float] | None = None, margin: float = 0.08,
             find_animal: bool = True) -> tuple[int, int, int, int]:
    """Square crop box (x0, y0, x1, y1) in pixels of the upright photo, may extend past it: around ``bbox``
    when given, else the alpha mask's bounding box, else the CAM component of the animal (``find_animal``),
    else the whole frame; ``margin`` of the longer side is added on each side."""
    h, w = image.rgb.shape[:2]
    if bbox is not None:
        x0, y0, x1, y1 = bbox
    elif image.mask is not None and (image.mask > 0.5).any():
        ys, xs = np.nonzero(image.mask > 0.5)
        x0, y0, x1, y1 = xs.min(), ys.min(), xs.max() + 1, ys.max() + 1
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

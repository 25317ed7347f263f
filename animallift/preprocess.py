"""The square crop every model input goes through, and the checks of where an animal is.

Where the animal is, is decided by the recognizer (:mod:`animallift.recognize.recognition`: the user's box, an
informative alpha mask, else the animal mask of :mod:`animallift.photo.mask`); this module crops to it.
"""
from __future__ import annotations

import numpy as np

from animallift.errors import InputError
from animallift.imaging import BACKGROUND


def check_bbox(box, width: int, height: int) -> tuple[float, float, float, float]:
    """A user crop box (x0, y0, x1, y1), pixels of the upright photo -> floats; InputError when malformed or
    outside the photo."""
    fix = (f"set recognize.bbox=[x0,y0,x1,y1] in pixels with 0 <= x0 < x1 <= {width} and 0 <= y0 < y1 <= {height} "
           f"(or null to find the animal)")
    try:
        x0, y0, x1, y1 = (float(v) for v in box)
    except (TypeError, ValueError):
        raise InputError(f"recognize.bbox {box!r} is not four numbers; {fix}") from None
    if not (0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height):
        raise InputError(f"recognize.bbox {list(box)!r} is outside the {width}x{height} photo or empty; {fix}")
    return x0, y0, x1, y1


def crop_square(rgb: np.ndarray, box, size: int, fill: float = BACKGROUND) -> np.ndarray:
    """float32 [3,size,size] in [0,1]: the integer square box (x0, y0, x1, y1; may extend past the photo, which
    is padded with ``fill``, BACKGROUND grey by default) of rgb float [H,W,3], antialiased bilinear resize. The
    one crop every model input goes through (the recognizer's classifier and the encoder alike)."""
    import torch
    import torch.nn.functional as F

    x0, y0, x1, y1 = (int(v) for v in box)
    h, w = rgb.shape[:2]
    canvas = np.full((y1 - y0, x1 - x0, 3), fill, np.float32)
    sx0, sy0, sx1, sy1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
    if sx1 > sx0 and sy1 > sy0:
        canvas[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0] = rgb[sy0:sy1, sx0:sx1]
    t = torch.from_numpy(canvas).permute(2, 0, 1)[None]
    t = F.interpolate(t, size=(size, size), mode="bilinear", antialias=True, align_corners=False)
    return t[0].clamp(0, 1).numpy().astype(np.float32)


def model_input(rgb: np.ndarray, animal_box, fill: float, size: int) -> tuple[np.ndarray, np.ndarray]:
    """The encoder's input for a photo or a render: (float32 [3,size,size], int64 square box) — the square
    around ``animal_box`` (x0, y0, x1, y1) in which the animal's longer side fills ``fill`` of the side, as in
    the training renders (the encode stage and texture training share it)."""
    from animallift.recognize.recognition import square_box

    box = square_box(animal_box, margin=(1.0 / fill - 1.0) / 2.0)
    return crop_square(rgb, box, size), box


"""The square crop every model input goes through, and the checks of where an animal is.

Where the animal is, is decided by the recognizer (:mod:`animallift.recognize.recognition`: the user's box, an
informative alpha mask, else the animal mask of :mod:`animallift.photo.mask`); this module crops to it.
"""
from __future__ import annotations

import numpy as np

from animallift.errors import InputError
from animallift.imaging import BACKGROUND


MIN_BOX_PX = 32
"""The shortest side a user's box may have, in pixels (the shortest side a photo may have)."""
FRACTION_PREFIX = "frac:"
"""``recognize.bbox=frac:x0,y0,x1,y1``: the box in fractions of the frame (0 = left/top edge, 1 = right/bottom)."""


def parse_fraction_bbox(text: str) -> tuple[float, float, float, float]:
    """``"frac:x0,y0,x1,y1"`` -> four fractions with 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1; InputError
    otherwise (checked when the pipeline file is read, before any photo)."""
    fix = "write recognize.bbox=frac:x0,y0,x1,y1 with fractions of the frame, e.g. frac:0.4,0.45,0.55,0.7"
    body = text[len(FRACTION_PREFIX):] if text.startswith(FRACTION_PREFIX) else None
    try:
        values = tuple(float(v) for v in body.split(",")) if body is not None else ()
    except ValueError:
        values = ()
    if len(values) != 4:
        raise InputError(f"recognize.bbox {text!r} is not {FRACTION_PREFIX} and four numbers; {fix} (or "
                         f"[x0,y0,x1,y1] in pixels)")
    x0, y0, x1, y1 = values
    if not (0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1):
        raise InputError(f"recognize.bbox {text!r} is outside the frame or empty; {fix}")
    return x0, y0, x1, y1


def check_bbox(box, width: int, height: int) -> tuple[float, float, float, float]:
    """A user crop box -> (x0, y0, x1, y1) floats in pixels of the upright photo; InputError when malformed,
    outside the photo or under :data:`MIN_BOX_PX` on a side. ``box``: four pixel values, or the string
    ``"frac:x0,y0,x1,y1"`` in fractions of the frame (scaled by the photo's width and height)."""
    fix = (f"set recognize.bbox=[x0,y0,x1,y1] in pixels with 0 <= x0 < x1 <= {width} and 0 <= y0 < y1 <= "
           f"{height}, or frac:x0,y0,x1,y1 in fractions of the frame (or null to find the animal)")
    if isinstance(box, str):
        fx0, fy0, fx1, fy1 = parse_fraction_bbox(box)
        x0, y0, x1, y1 = fx0 * width, fy0 * height, fx1 * width, fy1 * height
        shown = f"{box!r} ({x0:.0f},{y0:.0f},{x1:.0f},{y1:.0f} px)"
    else:
        try:
            x0, y0, x1, y1 = (float(v) for v in box)
        except (TypeError, ValueError):
            raise InputError(f"recognize.bbox {box!r} is not four numbers; {fix}") from None
        shown = f"{list(box)!r}"
        if not (0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height):
            raise InputError(f"recognize.bbox {shown} is outside the {width}x{height} photo or empty; {fix}")
    if min(x1 - x0, y1 - y0) < MIN_BOX_PX:
        hint = (f"; its values are all <= 1: for fractions of the frame write "
                f"recognize.bbox={FRACTION_PREFIX}{','.join(f'{float(v):g}' for v in box)}"
                if not isinstance(box, str) and max(x0, y0, x1, y1) <= 1 else "")
        raise InputError(f"recognize.bbox {shown} is {x1 - x0:.0f}x{y1 - y0:.0f} px, under the {MIN_BOX_PX} px "
                         f"minimum side{hint}; {fix}")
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


def square_box(box, margin: float) -> np.ndarray:
    """int64 [4]: the square around box (x0, y0, x1, y1) with ``margin`` of its longer side on each side."""
    x0, y0, x1, y1 = (float(v) for v in box)
    side = max(x1 - x0, y1 - y0) * (1 + 2 * margin)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    left, top, n = round(cx - side / 2), round(cy - side / 2), round(side)  # one rounded side: always square
    return np.array([left, top, left + n, top + n], np.int64)


def model_input(rgb: np.ndarray, animal_box, fill: float, size: int) -> tuple[np.ndarray, np.ndarray]:
    """The encoder's input for a photo or a render: (float32 [3,size,size], int64 square box) — the square
    around ``animal_box`` (x0, y0, x1, y1) in which the animal's longer side fills ``fill`` of the side, as in
    the training renders (the encode stage and texture training share it)."""
    box = square_box(animal_box, margin=(1.0 / fill - 1.0) / 2.0)
    return crop_square(rgb, box, size), box


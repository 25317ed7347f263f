"""What the fit tells the user: the ``photo_fit`` block of asset.json and its low-IoU warning."""
from __future__ import annotations

import numpy as np

from animallift.parts import CameraFit

LOW_IOU = 0.5
"""below this silhouette IoU the asset carries a warning: the mask or the fitted pose is doubtful"""

LOW_IOU_WARNING = ("the fitted body covers the photo's animal mask poorly (silhouette IoU {iou:.2f} < {low:.2f}): "
                   "the mask or the pose may be wrong; look at preview.png")


def photo_fit_summary(fit: CameraFit, up_axis: str = "Y") -> dict:
    """asset.json's ``photo_fit``: image_size [W, H], K (rows, photo pixels), world_to_camera (rows; USD stage
    world coordinates and units → OpenCV camera), iou — from the photo_fit stage's output."""
    from animallift.fit.camera import world_to_camera_usd

    m = world_to_camera_usd(fit.canonical_to_camera, up_axis)
    return {"image_size": [int(v) for v in np.asarray(fit.image_size)],
            "K": [[float(v) for v in row] for row in np.asarray(fit.K, np.float64)],
            "world_to_camera": [[float(v) for v in row] for row in m],
            "iou": round(float(fit.iou), 4)}


def fit_warning(iou: float, low: float = LOW_IOU) -> str | None:
    """The sentence for :func:`animallift.recognize.recognition.add_warnings` when ``iou`` is low, else None."""
    return LOW_IOU_WARNING.format(iou=iou, low=low) if iou < low else None

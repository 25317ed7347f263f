"""photo_fit: the asset's body fitted to the photo's animal mask -> camera (K, world→camera), pose, IoU.

Domain code: :func:`animallift.fit.fitter.fit_photo` (pose-pool initialisation, then Adam on camera and the 35
joints within their limits against a soft silhouette). The camera is in the canonical frame here (+X forward,
+Y left, +Z up, metres → OpenCV camera: +z forward, x right, y down); usd_export converts it to the USD stage's
frame for asset.json and writes the pose as the ``photo`` clip.
"""
from __future__ import annotations

import numpy as np

from animallift.engine.stage import declare
from animallift.fit.fitter import FitConfig
from animallift.parts import CameraFit, Geometry
from animallift.recognize.recognition import Recognition


def photo_fit(p: FitConfig, *, recognize: Recognition, geometry: Geometry) -> CameraFit:
    from animallift.canon.template import load_template
    from animallift.fit.fitter import fit_photo

    f = fit_photo(recognize.mask, load_template(), geometry.vertices, geometry.joints, recognize.species, p)
    return CameraFit(image_size=np.asarray(f.image_size, np.int64), K=np.asarray(f.K, np.float64),
                     canonical_to_camera=np.asarray(f.world_to_camera, np.float64), iou=float(f.iou),
                     pose=np.asarray(f.pose, np.float32), trans=np.asarray(f.trans, np.float32))


DECLARATION = declare(stage="photo_fit", implementation="silhouette_photo_fit", version="2", fn=photo_fit)

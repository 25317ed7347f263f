"""photo_fit: the asset's body fitted to the photo's animal mask -> camera (K, world→camera), pose, IoU.

Domain code: :func:`animallift.fit.fitter.fit_photo` (pose-pool initialisation, then Adam on camera and the 35
joints within their limits against a soft silhouette). The camera is in the canonical frame here (+X forward,
+Y left, +Z up, metres → OpenCV camera: +z forward, x right, y down); usd_export converts it to the USD stage's
frame for asset.json and writes the pose as the ``photo`` clip.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.stage import declare
from animallift.fields import param
from animallift.parts import CameraFit, Geometry
from animallift.recognize.recognition import Recognition


@dataclass(frozen=True)
class PhotoFitParams:
    res: int = param(96, "side of the working crop around the mask, pixels", ge=16, le=512)
    fov_deg: float = param(55.0, "assumed field of view across the photo's longer side, degrees", gt=1.0, lt=170.0)
    steps: int = param(100, "Adam steps on camera + pose", ge=0, le=2000)
    camera_steps: int = param(20, "camera-only steps for each kept initialisation", ge=0, le=2000)
    keep: int = param(2, "initialisations (key pose x azimuth) refined by a camera-only fit", ge=1, le=21)
    prior: float = param(0.01, "weight of the pose prior (squared distance from the key pose in pose-pool noise "
                               "units)", ge=0.0, le=100.0)
    seed: int = param(0, "seed of the pose-pool key poses")


def photo_fit(p: PhotoFitParams, *, recognize: Recognition, geometry: Geometry) -> CameraFit:
    from animallift.canon.template import load_template
    from animallift.fit.fitter import FitConfig, fit_photo

    cfg = FitConfig(res=p.res, fov_deg=p.fov_deg, steps=p.steps, camera_steps=p.camera_steps, keep=p.keep,
                    prior=p.prior, seed=p.seed)
    f = fit_photo(recognize.mask, load_template(), geometry.vertices, geometry.joints, recognize.species,
                  cfg)
    return CameraFit(image_size=np.asarray(f.image_size, np.int64), K=np.asarray(f.K, np.float64),
                     canonical_to_camera=np.asarray(f.world_to_camera, np.float64), iou=float(f.iou),
                     pose=np.asarray(f.pose, np.float32), trans=np.asarray(f.trans, np.float32))


DECLARATION = declare(stage="photo_fit", implementation="silhouette_photo_fit", version="2", fn=photo_fit)

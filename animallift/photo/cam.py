"""The frozen ImageNet EfficientNet-Lite0 classifier, run once on a whole photo: its probabilities and the
class-activation map (CAM, Zhou et al. 2016) of the six species' ImageNet classes.

The CAM says *where* the classifier saw a cat/dog/bear/...: the 1280-channel final feature map (input/32 grid)
weighted by the classifier rows of the most likely species classes. It peaks on the most discriminative part,
which for these animals is almost always the head (used by :mod:`.coat_colour` for the head region).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _cam_classes() -> np.ndarray:
    """The classes whose maps the CAM sums: every class that counts for a species, near misses included
    (:mod:`animallift.recognize.species_map` owns the list), so a lion taken for a cougar still gets its mask."""
    from animallift.recognize.species_map import species_weights

    return np.nonzero(species_weights().sum(axis=1) > 0)[0]


CAM_CLASSES: np.ndarray = _cam_classes()


@dataclass(frozen=True)
class CamResult:
    """One classifier pass over a whole photo.

    cam: float32 [h,w] in [0,1], peak exactly 1 (h, w = the classifier input / 32; cell (i, j) covers photo
      pixels [i·H/h, (i+1)·H/h) × [j·W/w, (j+1)·W/w)); all ones when nothing activates.
    probs: float32 [1000] softmax over ImageNet-1k of the whole frame.
    animal_mass: float, the species-weighted probability (:func:`animallift.recognize.species_map.species_scores`;
      low: a landscape, a horse, a toy).
    peak_xy: (x, y) float photo pixels of the CAM peak cell's centre (refined to the mass centre of the cells
      above 0.8 connected to it, so a flat plateau does not jump between cells).
    """
    cam: np.ndarray
    probs: np.ndarray
    animal_mass: float
    peak_xy: tuple[float, float]


def species_cam(rgb: np.ndarray, long_side: int = 448, top_k: int = 5) -> CamResult:
    """Run the classifier on ``rgb`` (float [H,W,3] in [0,1], sRGB) resized to ``long_side`` (aspect kept; the
    net is fully convolutional) and return its :class:`CamResult`. The CAM sums the maps of the ``top_k`` most
    likely :data:`CAM_CLASSES`, weighted by their probability. Deterministic (CPU inference, no randomness)."""
    import torch
    import torch.nn.functional as F
    from scipy import ndimage

    from animallift.model.encoders import normalize_imagenet
    from animallift.recognize.classifier import classifier
    from animallift.recognize.species_map import species_scores

    model = classifier()
    h, w = rgb.shape[:2]
    s = long_side / max(h, w)
    x = torch.from_numpy(np.ascontiguousarray(rgb, dtype=np.float32)).permute(2, 0, 1)[None]
    x = F.interpolate(x, size=(max(32, round(h * s)), max(32, round(w * s))), mode="bilinear", antialias=True,
                      align_corners=False)
    cls = torch.from_numpy(CAM_CLASSES)
    with torch.inference_mode():
        feats = model.forward_features(normalize_imagenet(x))[0]            # [1280, h', w']
        weight, bias = model.classifier.weight, model.classifier.bias        # [1000, 1280], [1000]
        probs = torch.softmax(weight @ feats.mean(dim=(1, 2)) + bias, dim=0)
        top = torch.topk(probs[cls], min(top_k, len(cls)))
        cam = torch.einsum("k,kc,chw->hw", top.values, weight[cls[top.indices]], feats).clamp(min=0).numpy()
    cam = (cam / cam.max() if cam.max() > 0 else np.ones_like(cam)).astype(np.float32)
    labels, _ = ndimage.label(cam >= 0.8)
    ys, xs = np.nonzero(labels == labels[np.unravel_index(np.argmax(cam), cam.shape)])
    wgt = cam[ys, xs]
    sy, sx = h / cam.shape[0], w / cam.shape[1]
    peak = (float((np.average(xs, weights=wgt) + 0.5) * sx), float((np.average(ys, weights=wgt) + 0.5) * sy))
    probs_np = probs.numpy().astype(np.float32)
    return CamResult(cam=cam, probs=probs_np, animal_mass=species_scores(probs_np)[1], peak_xy=peak)

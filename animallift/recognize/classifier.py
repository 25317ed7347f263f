"""The frozen ImageNet classifier (EfficientNet-Lite0 with the package's real ImageNet weights), one per process.

Trained on real photos, it knows what the animal in a photo *is* far better than anything trained on our renders
(MODEL.md: 18 of the 20 devset photos from its summed species classes, against 5 for our render-trained head).
:func:`imagenet_probabilities` averages four views: the animal crop and the whole frame (short side resized to
256, centre crop 224, ImageNet's own protocol), each also mirrored. Measured on the 20 devset photos: every
single view and every mix of them names 18 species right; the crop lifts small and partly hidden animals (the
red fox on pavement 0.64 → 0.93, the lion close-up 0.77 → 0.93), the whole frame keeps context where the crop
is tight (the polar bear in water 0.96 → 0.45 on the crop alone), so the mix is the most robust.
"""
from __future__ import annotations

import numpy as np

_CACHE: dict = {}


def classifier():
    """The ImageNet EfficientNet-Lite0 (eval mode, no grad), built once per process (~0.5 s)."""
    if "lite0" not in _CACHE:
        from animallift.model.efficientnet import load_efficientnet_lite0_imagenet

        _CACHE["lite0"] = load_efficientnet_lite0_imagenet()
    return _CACHE["lite0"]


def imagenet_probabilities(rgb: np.ndarray, crop_box: tuple[int, int, int, int] | None,
                           flip: bool = True, whole_frame: bool = True) -> np.ndarray:
    """float32 [1000]: ImageNet class probabilities of the photo rgb float [H,W,3] in [0,1], averaged over the
    animal crop (``crop_box``, square, pixels; None: not used) and the whole frame, each also mirrored when
    ``flip``. At least one of crop_box / whole_frame must be given."""
    import torch

    from animallift.model.efficientnet import imagenet_classify_preprocess
    from animallift.model.encoders import normalize_imagenet
    from animallift.preprocess import crop_square

    views = []
    if crop_box is not None:
        views.append(normalize_imagenet(torch.from_numpy(crop_square(rgb, crop_box, 224))[None]))
    if whole_frame or not views:
        views.append(imagenet_classify_preprocess(torch.from_numpy(np.ascontiguousarray(rgb)).permute(2, 0, 1)))
    x = torch.cat(views)
    if flip:
        x = torch.cat([x, x.flip(-1)])
    with torch.inference_mode():
        p = torch.softmax(classifier()(x).float(), dim=1).mean(0)
    return p.numpy().astype(np.float32)

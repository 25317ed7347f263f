"""Texture metrics in UV space, under the template's UV occupancy mask.

Both textures are float RGB [Ht,Wt,3] in [0,1] (uint8 inputs are divided by 255). The mask is
``load_template().uv_mask(Ht)`` (bool [Ht,Wt]); texels outside every chart carry no surface and are ignored.

* ``tex_l1``: mean |pred − gt| over masked texels and the 3 channels, on the [0,1] scale;
* ``psnr``: 10 log10(1 / MSE) over masked texels (data range 1), dB; identical textures give MSE = 0,
  reported as ``PSNR_CAP`` (100 dB) so tables and JSON stay finite;
* ``ssim``: skimage's SSIM map (Gaussian window σ = 1.5, as in Wang et al. 2004) on the whole image,
  averaged over masked texels only.
"""
from __future__ import annotations

import numpy as np
from skimage.metrics import structural_similarity

from animallift.errors import InputError

PSNR_CAP = 100.0
"""PSNR reported for identical textures (MSE = 0), in dB."""


def as_float_rgb(img: np.ndarray) -> np.ndarray:
    """uint8 or float RGB [H,W,3] -> float64 [H,W,3] in [0,1]."""
    a = np.asarray(img)
    if a.ndim != 3 or a.shape[2] != 3:
        raise InputError(f"texture must be RGB [H,W,3], got {a.shape}")
    if a.dtype == np.uint8:
        return a.astype(np.float64) / 255.0
    return np.clip(a.astype(np.float64), 0.0, 1.0)


def _prepare(pred: np.ndarray, gt: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    p, g = as_float_rgb(pred), as_float_rgb(gt)
    if p.shape != g.shape:
        raise InputError(f"predicted texture {p.shape} and GT texture {g.shape} differ in size; "
                         "resample the prediction to the dataset's texture_res")
    m = np.asarray(mask, dtype=bool)
    if m.shape != g.shape[:2]:
        raise InputError(f"UV mask {m.shape} does not match the texture {g.shape[:2]}")
    if not m.any():
        raise InputError("UV mask is empty; check the template's uv_mask")
    return p, g, m


def masked_l1(pred: np.ndarray, gt: np.ndarray, mask: np.ndarray) -> float:
    """Mean absolute error over masked texels and channels, [0,1] scale."""
    p, g, m = _prepare(pred, gt, mask)
    return float(np.abs(p[m] - g[m]).mean())


def masked_psnr(pred: np.ndarray, gt: np.ndarray, mask: np.ndarray) -> float:
    """PSNR in dB over masked texels (data range 1), capped at PSNR_CAP."""
    p, g, m = _prepare(pred, gt, mask)
    mse = float(((p[m] - g[m]) ** 2).mean())
    if mse <= 10.0 ** (-PSNR_CAP / 10.0):
        return PSNR_CAP
    return float(10.0 * np.log10(1.0 / mse))


def masked_ssim(pred: np.ndarray, gt: np.ndarray, mask: np.ndarray) -> float:
    """Mean of the SSIM map over masked texels (channel-averaged SSIM map, data range 1)."""
    p, g, m = _prepare(pred, gt, mask)
    _, smap = structural_similarity(p, g, data_range=1.0, channel_axis=2, gaussian_weights=True,
                                    sigma=1.5, use_sample_covariance=False, full=True)
    return float(smap.mean(axis=2)[m].mean())


def texture_metrics(pred: np.ndarray, gt: np.ndarray, mask: np.ndarray) -> dict[str, float]:
    """{"tex_l1", "psnr", "ssim"} for one texture pair."""
    return {"tex_l1": masked_l1(pred, gt, mask), "psnr": masked_psnr(pred, gt, mask),
            "ssim": masked_ssim(pred, gt, mask)}

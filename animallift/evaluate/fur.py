"""Fur metric: L1-Hair in centimetres at real-world scale.

Guide strands live on the fur UV grid [Hf,Wf]; each cell holds S−1 root-relative points in the canonical
frame, in metres (contracts §2). The canonical frame is at real-world scale, so no rescaling is applied;
metres become centimetres by ×100.

* ``l1_hair_cm`` = mean over GT-valid cells, strand points and the 3 coordinates of |pred − gt| × 100:
  the element-wise mean absolute error (torch's L1Loss convention).
* ``l2_hair_cm`` = mean over GT-valid cells and strand points of ‖pred − gt‖₂ × 100 (per-point distance),
  reported beside it because "per point" readers expect a distance.
"""
from __future__ import annotations

import numpy as np

from animallift.errors import InputError


def _check(pred: np.ndarray, gt: np.ndarray, mask: np.ndarray) -> np.ndarray:
    if pred.shape != gt.shape:
        raise InputError(f"predicted fur offsets {pred.shape} do not match the GT grid {gt.shape}; "
                         "the model's fur_res/strand_points must equal the dataset's")
    if gt.ndim != 4 or gt.shape[-1] != 3:
        raise InputError(f"fur offsets must be [Hf,Wf,S-1,3], got {gt.shape}")
    m = np.asarray(mask, dtype=bool)
    if m.shape != gt.shape[:2]:
        raise InputError(f"fur mask {m.shape} does not match the offset grid {gt.shape[:2]}")
    return m


def l1_hair_cm(pred: np.ndarray, gt: np.ndarray, mask: np.ndarray) -> float:
    """Element-wise mean |pred − gt| over GT-valid cells, in cm. pred, gt metres [Hf,Wf,S-1,3]; mask bool [Hf,Wf].

    Returns NaN when the GT has no valid cell (no fur to compare).
    """
    m = _check(pred, gt, mask)
    if not m.any():
        return float("nan")
    diff = np.abs(pred[m].astype(np.float64) - gt[m].astype(np.float64))
    return float(diff.mean() * 100.0)


def l2_hair_cm(pred: np.ndarray, gt: np.ndarray, mask: np.ndarray) -> float:
    """Mean per-point Euclidean error over GT-valid cells, in cm (same inputs as :func:`l1_hair_cm`)."""
    m = _check(pred, gt, mask)
    if not m.any():
        return float("nan")
    diff = pred[m].astype(np.float64) - gt[m].astype(np.float64)
    return float(np.linalg.norm(diff, axis=-1).mean() * 100.0)

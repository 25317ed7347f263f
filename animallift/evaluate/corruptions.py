"""The paper's robustness protocol: four input corruptions and viewpoint buckets.

Corruptions act on RGB uint8 [H,W,3] images and return uint8 [H,W,3]; the same image and seed give the same
bytes:

* ``brightness``: pixel values ×2.0, clipped to 255;
* ``jpeg``: JPEG encode/decode at quality 10 through OpenImageIO (its libjpeg defaults: 4:2:0 chroma);
* ``noise``: additive Gaussian noise σ = 40 on the 0–255 scale (numpy PCG64 seeded), rounded and clipped;
* ``motion_blur``: horizontal box kernel of 17 px (mean of 17 horizontal neighbours, edges replicated).

Viewpoint buckets (0° / 45° / 90°) come from the camera azimuth in the sample's ``meta.json`` (see
:func:`camera_azimuth_deg`), folded to [0°, 90°] and snapped to the nearest bucket.
"""
from __future__ import annotations

import math
import tempfile
from pathlib import Path
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import scipy.ndimage

from animallift.errors import InputError

BRIGHTNESS_FACTOR = 2.0
JPEG_QUALITY = 10
NOISE_SIGMA = 40.0
BLUR_KERNEL = 17
VIEW_BUCKETS = (0, 45, 90)


def _check(img: np.ndarray) -> np.ndarray:
    a = np.asarray(img)
    if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] != 3:
        raise InputError(f"corruptions take RGB uint8 [H,W,3] images, got {a.dtype} {a.shape}")
    return a


def brightness(img: np.ndarray, seed: int = 0, factor: float = BRIGHTNESS_FACTOR) -> np.ndarray:
    """Multiply by ``factor`` and clip (deterministic; seed unused)."""
    a = _check(img).astype(np.float32) * factor
    return np.clip(np.rint(a), 0, 255).astype(np.uint8)


def jpeg(img: np.ndarray, seed: int = 0, quality: int = JPEG_QUALITY) -> np.ndarray:
    """JPEG round trip at ``quality`` (deterministic; seed unused)."""
    from animallift.imaging import read_pixels, write_pixels

    a = np.ascontiguousarray(_check(img))
    with tempfile.TemporaryDirectory(prefix="animallift-jpeg-") as d:
        path = Path(d) / "c.jpg"
        try:
            write_pixels(path, a, {"compression": f"jpeg:{int(quality)}"})
            pixels = read_pixels(path, "uint8")
        except OSError as exc:
            raise InputError(f"JPEG corruption failed: {exc}") from None
    return pixels.reshape(a.shape)


def gaussian_noise(img: np.ndarray, seed: int = 0, sigma: float = NOISE_SIGMA) -> np.ndarray:
    """Add N(0, sigma²) noise per pixel and channel on the 0–255 scale."""
    a = _check(img).astype(np.float64)
    rng = np.random.default_rng(seed)
    return np.clip(np.rint(a + rng.normal(0.0, sigma, size=a.shape)), 0, 255).astype(np.uint8)


def motion_blur(img: np.ndarray, seed: int = 0, kernel: int = BLUR_KERNEL) -> np.ndarray:
    """Horizontal box blur of ``kernel`` px (deterministic; seed unused)."""
    a = _check(img).astype(np.float64)
    out = scipy.ndimage.uniform_filter1d(a, size=kernel, axis=1, mode="nearest")
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


CORRUPTIONS: dict[str, Callable[..., np.ndarray]] = {
    "brightness": brightness,
    "jpeg": jpeg,
    "noise": gaussian_noise,
    "motion_blur": motion_blur,
}
"""name -> corruption(img uint8 [H,W,3], seed) -> uint8 [H,W,3]"""


def corrupt(img: np.ndarray, name: str, seed: int = 0) -> np.ndarray:
    """Apply the named corruption. Raises InputError for an unknown name."""
    if name not in CORRUPTIONS:
        raise InputError(f"unknown corruption {name!r}; choose from {', '.join(CORRUPTIONS)}")
    return CORRUPTIONS[name](img, seed=seed)


def _root_heading_deg(meta: Mapping[str, Any]) -> float:
    """Yaw of the animal's forward axis (+X canonical) in the world, from the root joint's axis-angle pose."""
    pose = meta.get("pose")
    if not pose:
        return 0.0
    aa = np.asarray(pose[0], dtype=np.float64)
    angle = float(np.linalg.norm(aa))
    if angle < 1e-12:
        return 0.0
    k = aa / angle
    x = np.array([1.0, 0.0, 0.0])
    # Rodrigues: R x
    rx = x * math.cos(angle) + np.cross(k, x) * math.sin(angle) + k * (k @ x) * (1 - math.cos(angle))
    return math.degrees(math.atan2(rx[1], rx[0]))


def camera_azimuth_deg(meta: Mapping[str, Any]) -> float:
    """Camera azimuth around the animal in degrees, from a sample's meta.json.

    Reads, in order: ``camera["azimuth_deg"]``; ``camera["azimuth"]`` (degrees); else computes it from the
    camera position (``camera["position"]`` / ``"eye"`` / ``"origin"``, world frame, metres) relative to the
    animal (``meta["trans"]``) and the animal's heading (root joint of ``meta["pose"]``), as the angle of the
    camera around the animal measured from the animal's +X (head) direction, counter-clockwise seen from +Z.
    Raises InputError when the camera block has none of these.
    """
    cam = meta.get("camera") or {}
    for key in ("azimuth_deg", "azimuth"):
        if key in cam:
            return float(cam[key])
    for key in ("position", "eye", "origin", "location"):
        if key in cam:
            pos = np.asarray(cam[key], dtype=np.float64)
            centre = np.asarray(meta.get("trans", [0.0, 0.0, 0.0]), dtype=np.float64)
            d = pos - centre
            return math.degrees(math.atan2(d[1], d[0])) - _root_heading_deg(meta)
    raise InputError(f"sample {meta.get('id', '?')}: meta.json camera has no azimuth or position; "
                     "regenerate the dataset with a camera block (contracts §2)")


def view_bucket(azimuth_deg: float) -> int:
    """Fold an azimuth to [0°, 90°] (left/right and front/back symmetric) and snap to 0, 45 or 90.

    0° = camera on the animal's head axis (frontal or from behind) if azimuth is measured from +X as in
    :func:`camera_azimuth_deg`; 90° = side view.
    """
    a = azimuth_deg % 180.0
    a = min(a, 180.0 - a)
    return min(VIEW_BUCKETS, key=lambda b: abs(b - a))

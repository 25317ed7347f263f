"""Photo augmentations that narrow the gap between procedural renders and real photos.

Only the input image (and its alpha mask, for crops) changes: every training target is canonical, so no
augmentation here touches a target. Each call takes an explicit integer seed and draws every random choice
from ``numpy.random.default_rng(seed)``; the global torch/numpy RNGs are never read, so the same seed gives
the same bytes in any process, worker or resume.

Images are float32 [3,R,R] in [0,1]; masks float32 [1,R,R] in [0,1].
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F

from animallift.blur import gaussian_kernel, separable_blur


@dataclass(frozen=True)
class AugmentConfig:
    """Probabilities and ranges of each augmentation (applied in this order: crop, colour, occluders, blur,
    noise, JPEG — camera-like order: the scene, then the lens, then the sensor, then the file)."""

    enabled: bool = True
    """Master switch; validation and test never augment."""
    p_crop: float = 0.5
    """Probability of a random square crop resized back to R (a closer or off-centre framing)."""
    crop_min_scale: float = 0.75
    """Smallest crop side as a fraction of the image side."""
    p_color: float = 0.8
    """Probability of colour jitter (brightness, contrast, saturation, hue, gamma, each within its range)."""
    brightness: float = 0.35
    """Brightness factor drawn from [1 − b, 1 + b]."""
    contrast: float = 0.3
    saturation: float = 0.35
    hue: float = 0.04
    """Hue rotation in turns (fraction of 360°)."""
    gamma: float = 0.25
    """Gamma exponent drawn from [1 − g, 1 + g]."""
    p_occluder: float = 0.3
    """Probability of 1..max_occluders solid or noisy rectangles/ellipses over the animal (grass, fences, hands)."""
    max_occluders: int = 2
    occluder_size: tuple[float, float] = (0.08, 0.3)
    """Occluder side range as a fraction of the image side."""
    p_blur: float = 0.3
    """Probability of a Gaussian (defocus) or box motion blur."""
    blur_sigma: tuple[float, float] = (0.3, 1.8)
    """Gaussian sigma range in pixels at R = 256 (scaled with R)."""
    motion_kernel: tuple[int, int] = (3, 11)
    """Motion-blur box length range in pixels at R = 256 (scaled with R)."""
    p_noise: float = 0.3
    """Probability of Gaussian sensor noise."""
    noise_sigma: tuple[float, float] = (0.005, 0.08)
    """Noise std range on the [0,1] scale (the paper's robustness test uses 40/255 ≈ 0.16)."""
    p_jpeg: float = 0.3
    """Probability of JPEG re-encoding."""
    jpeg_quality: tuple[int, int] = (15, 90)


class Augmenter:
    """``Augmenter(cfg)(image, mask, seed) -> (image, mask)``; pure function of its arguments."""

    def __init__(self, cfg: AugmentConfig | None = None):
        self.cfg = cfg or AugmentConfig()

    def __call__(self, image: torch.Tensor, mask: torch.Tensor | None, seed: int):
        cfg = self.cfg
        if not cfg.enabled:
            return image, mask
        rng = np.random.default_rng(np.random.SeedSequence([int(seed) & 0xFFFFFFFFFFFF, 0xA06]))
        # one uniform per step, always drawn, so switching a step off does not reshuffle the others
        coins = rng.random(6)
        res = image.shape[-1]
        image = image.float()
        if coins[0] < cfg.p_crop:
            image, mask = random_crop(image, mask, rng, cfg.crop_min_scale)
        if coins[1] < cfg.p_color:
            image = color_jitter(image, rng, cfg)
        if coins[2] < cfg.p_occluder:
            image = occlude(image, mask, rng, cfg.max_occluders, cfg.occluder_size)
        if coins[3] < cfg.p_blur:
            image = blur(image, rng, cfg, res)
        if coins[4] < cfg.p_noise:
            sigma = rng.uniform(*cfg.noise_sigma)
            noise = rng.standard_normal(image.shape).astype(np.float32) * sigma
            image = image + torch.from_numpy(noise)
        image = image.clamp(0.0, 1.0)
        if coins[5] < cfg.p_jpeg:
            image = jpeg(image, int(rng.integers(cfg.jpeg_quality[0], cfg.jpeg_quality[1] + 1)))
        return image.contiguous(), mask


def random_crop(image: torch.Tensor, mask: torch.Tensor | None, rng: np.random.Generator, min_scale: float):
    """Square crop of side s·R at a random position, resized back to R (bilinear, antialiased)."""
    res = image.shape[-1]
    side = max(8, int(round(res * rng.uniform(min_scale, 1.0))))
    top = int(rng.integers(0, res - side + 1))
    left = int(rng.integers(0, res - side + 1))

    def crop(x: torch.Tensor) -> torch.Tensor:
        x = x[:, top:top + side, left:left + side][None]
        return F.interpolate(x, size=(res, res), mode="bilinear", align_corners=False, antialias=True)[0]

    return crop(image), (crop(mask) if mask is not None else None)


_RGB_TO_YIQ = torch.tensor([[0.299, 0.587, 0.114], [0.596, -0.274, -0.322], [0.211, -0.523, 0.312]])


def color_jitter(image: torch.Tensor, rng: np.random.Generator, cfg: AugmentConfig) -> torch.Tensor:
    """Brightness, contrast, saturation, hue (rotation of the YIQ chroma plane) and gamma."""
    b = rng.uniform(1 - cfg.brightness, 1 + cfg.brightness)
    c = rng.uniform(1 - cfg.contrast, 1 + cfg.contrast)
    s = rng.uniform(1 - cfg.saturation, 1 + cfg.saturation)
    h = rng.uniform(-cfg.hue, cfg.hue) * 2 * np.pi
    g = rng.uniform(1 - cfg.gamma, 1 + cfg.gamma)
    x = image * b
    grey = (x * _RGB_TO_YIQ[0].view(3, 1, 1)).sum(0, keepdim=True)
    x = (x - grey.mean()) * c + grey.mean()
    grey = (x * _RGB_TO_YIQ[0].view(3, 1, 1)).sum(0, keepdim=True)
    x = grey + (x - grey) * s
    rot = torch.tensor([[1, 0, 0], [0, np.cos(h), -np.sin(h)], [0, np.sin(h), np.cos(h)]], dtype=torch.float32)
    m = torch.linalg.inv(_RGB_TO_YIQ) @ rot @ _RGB_TO_YIQ
    x = torch.einsum("ij,jhw->ihw", m, x)
    return x.clamp(0.0, 1.0) ** g


def occlude(image: torch.Tensor, mask: torch.Tensor | None, rng: np.random.Generator, max_count: int,
            size: tuple[float, float]) -> torch.Tensor:
    """Paint 1..max_count rectangles or ellipses, centred on animal pixels when a mask is given, filled with
    a flat colour or coloured noise."""
    res = image.shape[-1]
    out = image.clone()
    yy, xx = torch.meshgrid(torch.arange(res, dtype=torch.float32), torch.arange(res, dtype=torch.float32),
                            indexing="ij")
    fg = None
    if mask is not None:
        fg = torch.nonzero(mask[0] > 0.5)
    for _ in range(int(rng.integers(1, max_count + 1))):
        if fg is not None and len(fg):
            cy, cx = (float(v) for v in fg[int(rng.integers(0, len(fg)))])
        else:
            cy, cx = rng.uniform(0, res, size=2)
        hh, hw = rng.uniform(*size, size=2) * res / 2
        if rng.random() < 0.5:
            region = ((yy - cy).abs() <= hh) & ((xx - cx).abs() <= hw)
        else:
            region = ((yy - cy) / hh) ** 2 + ((xx - cx) / hw) ** 2 <= 1.0
        colour = torch.from_numpy(rng.random(3).astype(np.float32)).view(3, 1, 1)
        if rng.random() < 0.5:
            noise = torch.from_numpy(rng.standard_normal((3, res, res)).astype(np.float32)) * 0.15
            fill = (colour + noise).clamp(0, 1)
        else:
            fill = colour.expand(3, res, res)
        out = torch.where(region[None], fill, out)
    return out


def blur(image: torch.Tensor, rng: np.random.Generator, cfg: AugmentConfig, res: int) -> torch.Tensor:
    """Separable Gaussian (defocus) or a horizontal/vertical box (motion), reflect-padded."""
    scale = res / 256.0
    if rng.random() < 0.6:
        sigma = max(0.5, rng.uniform(*cfg.blur_sigma) * scale)
        k = gaussian_kernel(sigma, radius=max(1, int(np.ceil(3 * sigma))))
        kx, ky = k, k
    else:
        length = max(2, int(round(rng.integers(cfg.motion_kernel[0], cfg.motion_kernel[1] + 1) * scale)))
        box = torch.full((length,), 1.0 / length)
        one = torch.ones(1)
        kx, ky = (box, one) if rng.random() < 0.5 else (one, box)
    return separable_blur(image, kx, ky, "reflect")


def jpeg(image: torch.Tensor, quality: int) -> torch.Tensor:
    """Encode/decode through libjpeg (torchvision.io), in memory (no temp files per sample)."""
    import warnings

    with warnings.catch_warnings():  # torchvision 0.29 flags its image codecs as moving to torchcodec
        warnings.simplefilter("ignore", DeprecationWarning)
        from torchvision.io import decode_jpeg, encode_jpeg

        u8 = (image.clamp(0, 1) * 255.0 + 0.5).to(torch.uint8)
        return decode_jpeg(encode_jpeg(u8, quality=quality)).float() / 255.0


def config_from_model(aug) -> AugmentConfig:
    """Map ``animallift.model`` ``cfg.train.augment`` (color_jitter strength, blur_p, noise_p, noise_sigma, jpeg_p,
    jpeg_quality_min, crop_p, crop_scale_min, occluder_p) onto this module's AugmentConfig. ``color_jitter`` is
    the brightness/contrast/saturation/gamma range (hue gets a fifth of it, in turns); noise std is drawn
    from [noise_sigma/4, noise_sigma]."""
    cj = float(aug.color_jitter)
    return AugmentConfig(
        enabled=True, p_crop=float(aug.crop_p), crop_min_scale=float(aug.crop_scale_min),
        p_color=0.8 if cj > 0 else 0.0, brightness=cj, contrast=cj, saturation=cj, hue=cj / 5.0, gamma=cj,
        p_occluder=float(aug.occluder_p), p_blur=float(aug.blur_p), p_noise=float(aug.noise_p),
        noise_sigma=(float(aug.noise_sigma) / 4.0, float(aug.noise_sigma)), p_jpeg=float(aug.jpeg_p),
        jpeg_quality=(int(aug.jpeg_quality_min), max(int(aug.jpeg_quality_min), 90)))

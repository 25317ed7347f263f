"""A colour descriptor of the animal only (its coat), computed by the same code on renders (exact mask) and
photos (:func:`animallift.photo.mask.animal_mask`), plus the seven coat classes of the devset labels.

Regions of the mask (all on the photo resized to ``DescriptorConfig.long_side``):
- interior: the mask (``> 0.5``) eroded by ``erode_fraction`` x sqrt(mask area) pixels, so edge pixels (mixed
  with the background, haloed by the mask's error) do not count; the erosion is halved until at least
  ``min_interior_share`` of the mask survives;
- head: interior pixels within ``head_radius`` x sqrt(mask area) of the head point (the classifier CAM's peak:
  :attr:`AnimalMask.head_xy`, or :func:`head_point` for renders), which is first moved to the nearest mask
  pixel;
- dorsal / ventral: for every image column, the top / bottom ``band`` share of that column's mask extent
  (first to last mask row), head excluded — the back and the belly/legs in a side view, the crown and the chin
  in a frontal one.
Shading: colours are robust statistics — the marginal median of L*, a*, b* over the pixels whose L* lies between
the ``shadow_percentile`` and ``highlight_percentile`` of the region (specular highlights and deep shadow out).
The palette is a deterministic k-means (k-means++ seeded by ``seed``) in CIELAB over the interior.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.errors import InputError
from animallift.photo.colour import ciede2000, lab_to_srgb, srgb_to_lab

PALETTE_SIZE = 5
DESCRIPTOR_LENGTH = PALETTE_SIZE * 3 + PALETTE_SIZE + 3 + 3 + 3 * 3   # 35 float32


@dataclass(frozen=True)
class DescriptorConfig:
    """How :func:`coat_descriptor` reads colours."""
    long_side: int = 320
    """rgb and mask are area-resized so their long side is at most this (speed; statistics barely change)."""
    erode_fraction: float = 0.03
    """interior = mask eroded by this x sqrt(mask area) pixels (at least 1)."""
    min_interior_share: float = 0.25
    """the erosion is halved until this share of the mask survives."""
    shadow_percentile: float = 10.0
    """per region, pixels darker (L*) than this percentile are shadow and do not count toward its median."""
    highlight_percentile: float = 95.0
    """per region, pixels brighter than this percentile are highlights and do not count."""
    palette_trim: tuple[float, float] = (2.0, 99.0)
    """L* percentiles outside which pixels do not enter the palette's k-means (only the extremes go)."""
    band: float = 0.3
    """dorsal/ventral = top/bottom share of each column's mask extent."""
    head_radius: float = 0.2
    """head region radius, as a multiple of sqrt(mask area)."""
    kmeans_iterations: int = 25
    kmeans_samples: int = 6000
    """k-means runs on at most this many interior pixels (a seeded random subset)."""
    seed: int = 0
    """seed of the k-means subset and initialisation."""


@dataclass(frozen=True)
class CoatDescriptor:
    """Colours of one animal. CIELAB is D65 (L* 0–100); sRGB is display-referred in [0, 1]. All float32.

    palette_lab: [5,3] k-means centres, by weight (descending); palette_weight: [5] pixel shares, sum 1 (an
      unused centre — fewer distinct colours than 5 — has weight 0 and the median's colour).
    median_lab: [3] marginal median of the interior (shadows/highlights trimmed); median_rgb: [3] its sRGB.
    dorsal_lab, ventral_lab, head_lab: [3] the same statistic over those regions (the median when a region has
      fewer than 9 pixels, or for the head when no head point is known).
    """
    palette_lab: np.ndarray
    palette_weight: np.ndarray
    median_lab: np.ndarray
    median_rgb: np.ndarray
    dorsal_lab: np.ndarray
    ventral_lab: np.ndarray
    head_lab: np.ndarray

    def to_array(self) -> np.ndarray:
        """float32 [35]: palette_lab (15, row-major), palette_weight (5), median_lab, median_rgb, dorsal_lab,
        ventral_lab, head_lab (3 each) — for npz artifacts (``allow_pickle=False``) and model conditioning."""
        return np.concatenate([self.palette_lab.reshape(-1), self.palette_weight, self.median_lab, self.median_rgb,
                               self.dorsal_lab, self.ventral_lab, self.head_lab]).astype(np.float32)

    @classmethod
    def from_array(cls, a: np.ndarray) -> CoatDescriptor:
        """Inverse of :meth:`to_array`; InputError unless ``a`` has 35 finite values."""
        a = np.asarray(a, dtype=np.float32).reshape(-1)
        if a.size != DESCRIPTOR_LENGTH or not np.isfinite(a).all():
            raise InputError(f"a coat descriptor array has {DESCRIPTOR_LENGTH} finite float32 values, got "
                             f"{a.size}; rebuild it with CoatDescriptor.to_array()")
        k = PALETTE_SIZE
        o = k * 4
        return cls(palette_lab=a[:3 * k].reshape(k, 3).copy(), palette_weight=a[3 * k:o].copy(),
                   median_lab=a[o:o + 3].copy(), median_rgb=a[o + 3:o + 6].copy(), dorsal_lab=a[o + 6:o + 9].copy(),
                   ventral_lab=a[o + 9:o + 12].copy(), head_lab=a[o + 12:o + 15].copy())


def _resize_inputs(rgb: np.ndarray, mask: np.ndarray, long_side: int, head_xy):
    import cv2

    h, w = mask.shape
    s = long_side / max(h, w)
    if s >= 1:
        return rgb, mask > 0.5, head_xy
    size = (max(1, round(w * s)), max(1, round(h * s)))
    rgb = cv2.resize(rgb, size, interpolation=cv2.INTER_AREA)
    fg = cv2.resize(mask.astype(np.float32), size, interpolation=cv2.INTER_AREA) > 0.5
    if head_xy is not None:
        head_xy = (head_xy[0] * size[0] / w, head_xy[1] * size[1] / h)
    return rgb, fg, head_xy


def _interior(fg: np.ndarray, cfg: DescriptorConfig) -> np.ndarray:
    from scipy import ndimage

    r = max(1, int(round(cfg.erode_fraction * np.sqrt(fg.sum()))))
    while r >= 1:
        inner = ndimage.binary_erosion(fg, structure=ndimage.generate_binary_structure(2, 1), iterations=r)
        if inner.sum() >= cfg.min_interior_share * fg.sum():
            return inner
        r //= 2
    return fg


def interior_lab(rgb: np.ndarray, mask: np.ndarray, config: DescriptorConfig = DescriptorConfig()) -> np.ndarray:
    """float64 [P,3] CIELAB of the coat pixels every coat statistic reads: the mask's interior (eroded, away from
    the background at the edges) at the descriptor's working size; [0,3] for an empty mask. ``mask``: float
    [H,W] in [0,1] or uint8 [H,W] (255 = animal)."""
    mask = np.asarray(mask)
    mask = mask.astype(np.float32) / 255.0 if mask.dtype == np.uint8 else mask.astype(np.float32)
    rgb, fg, _ = _resize_inputs(np.clip(np.asarray(rgb, dtype=np.float32), 0, 1), mask, config.long_side, None)
    if not fg.any():
        return np.zeros((0, 3))
    return srgb_to_lab(rgb[_interior(fg, config)].astype(np.float64))


def robust_median(lab: np.ndarray, low: float, high: float) -> np.ndarray:
    """lab [P,3] -> [3]: marginal median over the pixels whose L* is within the [low, high] percentiles."""
    lo, hi = np.percentile(lab[:, 0], [low, high])
    keep = (lab[:, 0] >= lo) & (lab[:, 0] <= hi)
    return np.median(lab[keep] if keep.any() else lab, axis=0)


def kmeans_lab(lab: np.ndarray, k: int, iterations: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Deterministic k-means (k-means++ init from ``seed``) on lab [P,3] -> (centres [k,3], weights [k]),
    sorted by weight, descending; ties by L*. Fewer than k distinct colours -> extra centres of weight 0."""
    rng = np.random.default_rng(seed)
    x = lab.astype(np.float64)
    centres = [x[rng.integers(len(x))]]
    for _ in range(1, k):
        d2 = np.min(((x[:, None, :] - np.asarray(centres)[None]) ** 2).sum(-1), axis=1)
        if d2.sum() <= 0:
            centres.append(centres[0])
            continue
        centres.append(x[rng.choice(len(x), p=d2 / d2.sum())])
    c = np.asarray(centres)
    assign = np.zeros(len(x), np.int64)
    for _ in range(iterations):
        assign = np.argmin(((x[:, None, :] - c[None]) ** 2).sum(-1), axis=1)
        new = np.array([x[assign == j].mean(0) if (assign == j).any() else c[j] for j in range(k)])
        if np.allclose(new, c, atol=1e-6):
            break
        c = new
    weights = np.bincount(assign, minlength=k).astype(np.float64) / len(x)
    median = np.median(x, axis=0)
    c[weights == 0] = median
    order = np.lexsort((c[:, 0], -weights))
    return c[order], weights[order]


def head_point(rgb: np.ndarray, mask: np.ndarray) -> tuple[float, float]:
    """Where the head is, for images that have a mask but no :class:`AnimalMask` (renders): the species CAM's
    peak (x, y pixels) with the CAM restricted to the mask (so a background distraction cannot win)."""
    import cv2

    from animallift.photo.cam import species_cam

    cam = species_cam(rgb)
    h, w = mask.shape
    c = cv2.resize(cam.cam, (w, h), interpolation=cv2.INTER_LINEAR) * (mask > 0.5)
    if c.max() <= 0:
        return cam.peak_xy
    y, x = np.unravel_index(np.argmax(c), c.shape)
    return float(x) + 0.5, float(y) + 0.5


def coat_descriptor(rgb: np.ndarray, mask: np.ndarray, *, head_xy: tuple[float, float] | None = None,
                    config: DescriptorConfig = DescriptorConfig()) -> CoatDescriptor:
    """The :class:`CoatDescriptor` of the animal ``mask`` (float [H,W] in [0,1], animal > 0.5) covers in ``rgb``
    (float [H,W,3] in [0,1], sRGB). ``head_xy``: the head's (x, y) in pixels of ``rgb`` (AnimalMask.head_xy or
    :func:`head_point`); None -> head_lab = median_lab. Deterministic. InputError when shapes disagree or the
    mask is empty."""
    from scipy import ndimage

    rgb = np.asarray(rgb, dtype=np.float32)
    mask = np.asarray(mask, dtype=np.float32)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or mask.shape != rgb.shape[:2]:
        raise InputError(f"coat_descriptor needs rgb [H,W,3] and mask [H,W] of the same size, got {rgb.shape} "
                         f"and {mask.shape}")
    rgb, fg, head = _resize_inputs(np.clip(rgb, 0, 1), mask, config.long_side, head_xy)
    if fg.sum() < 4:
        raise InputError(f"the animal mask covers {int(fg.sum())} pixels, too few for coat colours; pass the "
                         "animal's mask (animallift.photo.mask.animal_mask) or a bbox around the animal")
    inner = _interior(fg, config)
    lab_img = srgb_to_lab(rgb)
    lab = lab_img[inner]
    lo, hi = config.shadow_percentile, config.highlight_percentile
    median = robust_median(lab, lo, hi)

    pl, ph = np.percentile(lab[:, 0], config.palette_trim)
    pal_px = lab[(lab[:, 0] >= pl) & (lab[:, 0] <= ph)]
    if len(pal_px) > config.kmeans_samples:
        idx = np.sort(np.random.default_rng(config.seed).choice(len(pal_px), config.kmeans_samples, replace=False))
        pal_px = pal_px[idx]
    centres, weights = kmeans_lab(pal_px, PALETTE_SIZE, config.kmeans_iterations, config.seed)

    h, w = fg.shape
    yy, xx = np.mgrid[0:h, 0:w]
    head_region = np.zeros_like(fg)
    if head is not None:
        if not fg[min(h - 1, max(0, int(head[1]))), min(w - 1, max(0, int(head[0])))]:
            # the point missed the mask (CAM cells are coarse): move it to the nearest mask pixel
            _, (iy, ix) = ndimage.distance_transform_edt(~fg, return_indices=True)
            cy, cx = min(h - 1, max(0, int(head[1]))), min(w - 1, max(0, int(head[0])))
            head = (float(ix[cy, cx]), float(iy[cy, cx]))
        radius = config.head_radius * np.sqrt(fg.sum())
        head_region = inner & ((xx - head[0]) ** 2 + (yy - head[1]) ** 2 <= radius ** 2)
    cols = fg.any(axis=0)
    top = np.where(cols, np.argmax(fg, axis=0), 0)
    bottom = np.where(cols, h - 1 - np.argmax(fg[::-1], axis=0), -1)
    extent = (bottom - top + 1).astype(np.float64)
    dorsal = inner & ~head_region & (yy <= top + config.band * extent)
    ventral = inner & ~head_region & (yy >= bottom - config.band * extent)

    def region(sel):
        return robust_median(lab_img[sel], lo, hi) if sel.sum() >= 9 else median

    f32 = np.float32
    return CoatDescriptor(
        palette_lab=centres.astype(f32), palette_weight=weights.astype(f32), median_lab=median.astype(f32),
        median_rgb=lab_to_srgb(median).astype(f32), dorsal_lab=region(dorsal).astype(f32),
        ventral_lab=region(ventral).astype(f32),
        head_lab=(region(head_region) if head is not None else median).astype(f32))


def animal_descriptor(rgb: np.ndarray, mask: np.ndarray, config: DescriptorConfig = DescriptorConfig()
                      ) -> CoatDescriptor:
    """The descriptor the texture flow is conditioned on, by the same code for photos (the recognizer's mask)
    and renders (their exact mask): :func:`coat_descriptor` with the head at :func:`head_point`. ``rgb`` float
    [H,W,3] in [0,1]; ``mask`` uint8 [H,W] (255 = animal) or float in [0,1]."""
    mask = np.asarray(mask)
    m = mask.astype(np.float32) / 255.0 if mask.dtype == np.uint8 else mask.astype(np.float32)
    rgb = np.asarray(rgb, dtype=np.float32)
    return coat_descriptor(rgb, m, head_xy=head_point(rgb, m), config=config)


# ------------------------------------------------------------------------------------------ the coat classes
COAT_REFERENCES_RGB: dict[str, tuple[int, int, int]] = {
    "white": (230, 226, 216), "cream": (218, 196, 158), "golden": (190, 146, 88), "ginger": (185, 100, 48),
    "brown": (105, 72, 48), "black": (35, 32, 30), "grey": (128, 124, 118)}
"""The devset's coat classes and their reference sRGB colours (../shared/photos/README.md, "Coat labels")."""
COAT_NEIGHBOURS: frozenset[frozenset[str]] = frozenset(frozenset(p) for p in (
    ("white", "cream"), ("cream", "golden"), ("golden", "ginger"), ("ginger", "brown"), ("brown", "black"),
    ("grey", "white"), ("grey", "brown")))
"""Pairs that count as a pass for each other in the coat check (same README)."""
COAT_CLASSES: tuple[str, ...] = tuple(COAT_REFERENCES_RGB)
_REF_LAB = srgb_to_lab(np.array(list(COAT_REFERENCES_RGB.values()), np.float64) / 255.0)


def coat_class_distances(lab: np.ndarray) -> np.ndarray:
    """CIEDE2000 from CIELAB colours [..., 3] to each of :data:`COAT_CLASSES` -> float64 [..., 7]."""
    return ciede2000(np.asarray(lab, np.float64)[..., None, :], _REF_LAB)


def nearest_coat_class(lab: np.ndarray) -> str:
    """The coat class whose reference is nearest (CIEDE2000) to one CIELAB colour [3]."""
    return COAT_CLASSES[int(np.argmin(coat_class_distances(lab)))]


def coat_class_passes(predicted: str, label: str) -> bool:
    """The devset rule: the nearest class is the labelled one or one of its listed neighbours."""
    return predicted == label or frozenset((predicted, label)) in COAT_NEIGHBOURS

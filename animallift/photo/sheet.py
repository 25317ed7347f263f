"""Inspection sheets: photos with their animal-mask outline, and the coat descriptor's swatches beside them.

Images are uint8 RGB arrays; callers write them with :func:`animallift.imaging.write_png`. Sheets of the devset
photos are research-use images: write them under /tmp or an ignored folder (out/), never into the repo.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from animallift.photo.coat_colour import CoatDescriptor
from animallift.photo.colour import lab_to_srgb


@dataclass(frozen=True)
class SheetItem:
    """One tile: ``rgb`` float [H,W,3] in [0,1], ``mask`` float [H,W] in [0,1], a title, optional lines of
    notes under it, an optional head point (x, y pixels) and an optional coat descriptor (swatches)."""
    title: str
    rgb: np.ndarray
    mask: np.ndarray
    notes: tuple[str, ...] = ()
    head_xy: tuple[float, float] | None = None
    descriptor: CoatDescriptor | None = None


def outline(rgb: np.ndarray, mask: np.ndarray, colour=(255, 40, 40), width: int = 2,
            dim_outside: float = 0.55) -> np.ndarray:
    """uint8 [H,W,3]: ``rgb`` with everything outside ``mask > 0.5`` dimmed by ``dim_outside`` and the mask's
    contour drawn ``width`` pixels wide."""
    import cv2

    img = np.round(np.clip(rgb, 0, 1) * 255).astype(np.uint8)
    fg = (mask > 0.5).astype(np.uint8)
    out = np.where(fg[..., None] > 0, img, np.round(img * dim_outside).astype(np.uint8))
    contours, _ = cv2.findContours(fg, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    out = np.ascontiguousarray(out)
    cv2.drawContours(out, contours, -1, tuple(int(c) for c in colour), width)
    return out


def _fit(img: np.ndarray, size: int) -> np.ndarray:
    """Resize uint8 [H,W,3] so its long side is ``size`` and pad to size x size with white."""
    import cv2

    h, w = img.shape[:2]
    s = size / max(h, w)
    small = cv2.resize(img, (max(1, round(w * s)), max(1, round(h * s))), interpolation=cv2.INTER_AREA)
    tile = np.full((size, size, 3), 255, np.uint8)
    tile[:small.shape[0], :small.shape[1]] = small
    return tile


def _swatches(desc: CoatDescriptor, width: int, height: int) -> np.ndarray:
    """A strip: palette bars (width ∝ weight) on the top half; median | dorsal | ventral | head below."""
    strip = np.full((height, width, 3), 255, np.uint8)
    half = height // 2
    x = 0
    rgb = np.round(lab_to_srgb(desc.palette_lab) * 255).astype(np.uint8)
    for k, wgt in enumerate(desc.palette_weight):
        x1 = width if k == len(desc.palette_weight) - 1 else x + int(round(wgt * width))
        strip[:half - 2, x:x1] = rgb[k]
        x = x1
    regions = np.stack([desc.median_lab, desc.dorsal_lab, desc.ventral_lab, desc.head_lab])
    regions = np.round(lab_to_srgb(regions) * 255).astype(np.uint8)
    q = width // 4
    for k in range(4):
        strip[half + 2:, k * q:(k + 1) * q - 3] = regions[k]
    return strip


def make_sheet(items: Sequence[SheetItem], columns: int = 5, tile: int = 300) -> np.ndarray:
    """uint8 [rows·(tile+extra), columns·tile, 3]: per item its outlined photo, title and notes, and the
    descriptor's swatches (palette by weight; then median, dorsal, ventral, head) when it has one."""
    from PIL import Image, ImageDraw

    n_notes = max((len(it.notes) for it in items), default=0)
    has_desc = any(it.descriptor is not None for it in items)
    text_h = 12 * (1 + n_notes) + 4
    sw_h = 44 if has_desc else 0
    cell_h = tile + text_h + sw_h
    rows = (len(items) + columns - 1) // columns
    sheet = Image.new("RGB", (columns * tile, rows * cell_h), "white")
    draw = ImageDraw.Draw(sheet)
    for i, it in enumerate(items):
        x, y = (i % columns) * tile, (i // columns) * cell_h
        img = outline(it.rgb, it.mask)
        if it.head_xy is not None:
            import cv2
            cv2.circle(img, (int(it.head_xy[0]), int(it.head_xy[1])), max(3, img.shape[1] // 80), (40, 220, 255), -1)
        draw.text((x + 3, y + 1), it.title[:46], fill="black")
        for j, line in enumerate(it.notes):
            draw.text((x + 3, y + 13 + 12 * j), line[:50], fill=(60, 60, 60))
        sheet.paste(Image.fromarray(_fit(img, tile - 4)), (x + 2, y + text_h))
        if it.descriptor is not None:
            sheet.paste(Image.fromarray(_swatches(it.descriptor, tile - 8, sw_h - 6)), (x + 4, y + text_h + tile))
    return np.asarray(sheet)

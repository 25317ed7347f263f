"""Image files in and out, through OpenImageIO.

Reading (:func:`load_image`): JPEG, PNG, TIFF, OpenEXR, WebP; 8/16-bit integer and half/float pixels; grey,
grey+alpha, RGB, RGBA; EXIF orientation honoured. The result is display-referred sRGB float32 in [0, 1]:
scene-linear files (EXR) are clipped to [0, 1] and sRGB-encoded. Alpha is the animal mask: the image is
composited over a neutral grey so what the model sees does not depend on the file's background.

Writing (:func:`write_png`, :func:`write_exr`): any of uint8/uint16/float arrays with 1, 2, 3 or 4 channels,
atomically (temp file in the same folder, then ``os.replace``), so a reader never sees half a file.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import OpenImageIO as oiio

from animallift.atomic import atomic_output  # noqa: F401  (re-exported: the writers below use it)
from animallift.errors import InputError

SUPPORTED_FORMATS = {"jpeg": "JPEG", "png": "PNG", "tiff": "TIFF", "openexr": "EXR", "webp": "WebP"}
BACKGROUND = 0.5  # neutral grey (display-referred) behind transparent pixels
_FIX = "use a JPEG, PNG, TIFF, EXR or WebP image"


@dataclass(frozen=True)
class LoadedImage:
    """An input photo, upright.

    rgb: float32 [H,W,3] in [0,1], display-referred sRGB, alpha already composited over ``BACKGROUND``.
    mask: float32 [H,W] in [0,1] (the file's alpha = the animal) or None when the file has no alpha.
    path: the source file. digest: sha256 hex of the file's bytes (cache keys hash this, not pixels).
    file_format: OIIO's format name ("jpeg", "png", ...). orientation: the EXIF orientation that was undone (1-8).
    """
    rgb: np.ndarray
    mask: np.ndarray | None
    path: Path
    digest: str
    file_format: str
    orientation: int


def file_digest(path: str | Path) -> str:
    """sha256 hex digest of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    """Scene-linear → sRGB-encoded (IEC 61966-2-1), clipping to [0, 1]; float32."""
    x = np.clip(np.asarray(linear, dtype=np.float32), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055).astype(np.float32)


def srgb_decode(encoded: np.ndarray) -> np.ndarray:
    """sRGB-encoded → linear; float32."""
    x = np.asarray(encoded, dtype=np.float32)
    return np.where(x <= 0.04045, x / 12.92, np.power((x + 0.055) / 1.055, 2.4)).astype(np.float32)


def _is_linear(buf: oiio.ImageBuf, file_format: str) -> bool:
    """Whether pixels are scene-linear: OIIO's colour-space tag when set ("lin_srgb", "ACEScg" → yes;
    "srgb_rec709_scene" → no), otherwise by convention (EXR is linear, the other formats display-referred)."""
    colorspace = buf.spec().get_string_attribute("oiio:ColorSpace", "").lower()
    if colorspace.startswith("lin") or "linear" in colorspace or "acescg" in colorspace:
        return True
    if colorspace:
        return False
    return file_format == "openexr"


def load_image(path: str | Path) -> LoadedImage:
    """Read an image file into a :class:`LoadedImage`; raises :class:`InputError` with a one-line fix."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"image '{path}' does not exist; check the path")
    buf = oiio.ImageBuf(str(path))
    if buf.has_error or not buf.read(0, 0, True, oiio.FLOAT):
        msg = buf.geterror().strip().splitlines()
        raise InputError(f"cannot read image '{path}' ({msg[0] if msg else 'unknown format'}); {_FIX}")
    file_format = buf.file_format_name
    if file_format not in SUPPORTED_FORMATS:
        raise InputError(f"image '{path}' is {file_format}, which is not supported; {_FIX}")
    spec = buf.spec()
    orientation = spec.get_int_attribute("Orientation", 1)
    if orientation != 1:
        buf = oiio.ImageBufAlgo.reorient(buf)  # undo EXIF orientation: the model wants the photo upright
        if buf.has_error:
            raise InputError(f"cannot reorient image '{path}' ({buf.geterror()}); {_FIX}")
    pixels = np.asarray(buf.get_pixels(oiio.FLOAT), dtype=np.float32)
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    if pixels.ndim == 4:  # volume images: take the first slice
        pixels = pixels[0]
    names = [n.upper() for n in spec.channelnames]
    alpha_idx = spec.alpha_channel if spec.alpha_channel >= 0 else (names.index("A") if "A" in names else -1)
    colour = [i for i in range(pixels.shape[2]) if i != alpha_idx][:3]
    if not colour:
        raise InputError(f"image '{path}' has no colour channels; {_FIX}")
    rgb = pixels[..., colour]
    if rgb.shape[2] < 3:  # grey (or grey + something): replicate
        rgb = np.repeat(rgb[..., :1], 3, axis=2)
    rgb = np.nan_to_num(rgb, nan=0.0, posinf=1.0, neginf=0.0)
    linear = _is_linear(buf, file_format)
    mask = None
    if alpha_idx >= 0:
        mask = np.clip(np.nan_to_num(pixels[..., alpha_idx]), 0.0, 1.0).astype(np.float32)
        # OIIO hands out associated (premultiplied) alpha for every format: over = c + (1 - a)·bg
        bg = srgb_decode(np.float32(BACKGROUND)) if linear else np.float32(BACKGROUND)
        rgb = rgb + (1.0 - mask[..., None]) * bg
    rgb = srgb_encode(rgb) if linear else np.clip(rgb, 0.0, 1.0)
    return LoadedImage(rgb=np.ascontiguousarray(rgb, dtype=np.float32), mask=mask, path=path,
                       digest=file_digest(path), file_format=file_format, orientation=orientation)


# ------------------------------------------------------------------------------------------------ writing
def _as_hwc(array: np.ndarray) -> np.ndarray:
    a = np.asarray(array)
    if a.ndim == 2:
        a = a[..., None]
    if a.ndim != 3 or a.shape[2] not in (1, 2, 3, 4):
        raise ValueError(f"image array must be [H,W] or [H,W,C] with C in 1..4, got {a.shape}")
    return np.ascontiguousarray(a)


def _channel_names(c: int) -> tuple[str, ...]:
    return {1: ("Y",), 2: ("Y", "A"), 3: ("R", "G", "B"), 4: ("R", "G", "B", "A")}[c]


def _write(path: Path, pixels: np.ndarray, file_type: oiio.TypeDesc, attrs: dict) -> None:
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], file_type)
    spec.channelnames = _channel_names(pixels.shape[2])
    if pixels.shape[2] in (2, 4):
        spec.alpha_channel = pixels.shape[2] - 1
    for key, value in attrs.items():
        spec.attribute(key, value)
    with atomic_output(path) as tmp:
        out = oiio.ImageOutput.create(str(tmp))
        if out is None or not out.open(str(tmp), spec):
            raise OSError(f"cannot write {path}: {oiio.geterror()}")
        ok = out.write_image(pixels)
        out.close()
        if not ok:
            raise OSError(f"cannot write {path}: {out.geterror()}")


def write_png(path: str | Path, array: np.ndarray, *, bits: int | None = None) -> Path:
    """Write a PNG atomically. ``array`` [H,W] or [H,W,C] (C = 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA).

    uint8 → 8-bit, uint16 → 16-bit; float (display-referred, [0,1], clipped) or bool → ``bits`` (8 default,
    or 16; a uint8/uint16 array with the other ``bits`` is rescaled). Other integer dtypes are refused.
    Alpha is written unassociated, as PNG requires.
    """
    path = Path(path)
    a = _as_hwc(array)
    if a.dtype == np.uint8 and bits in (None, 8):
        pixels, kind = a, oiio.UINT8
    elif a.dtype == np.uint16 and bits in (None, 16):
        pixels, kind = a, oiio.UINT16
    elif np.issubdtype(a.dtype, np.floating) or a.dtype in (np.uint8, np.uint16, np.bool_):
        bits = 8 if bits is None else bits
        if bits not in (8, 16):
            raise ValueError(f"PNG bits must be 8 or 16, got {bits}")
        scale = 255.0 if bits == 8 else 65535.0
        src = a.astype(np.float64) / (np.iinfo(a.dtype).max if a.dtype in (np.uint8, np.uint16) else 1.0)
        pixels = np.round(np.clip(np.nan_to_num(src), 0.0, 1.0) * scale).astype(np.uint8 if bits == 8 else np.uint16)
        kind = oiio.UINT8 if bits == 8 else oiio.UINT16
    else:
        raise ValueError(f"cannot write dtype {a.dtype} as PNG; pass uint8, uint16, bool or float in [0, 1]")
    # our arrays hold unassociated colour: tell OIIO not to un-premultiply on write
    _write(path, pixels, kind, {"oiio:UnassociatedAlpha": 1, "oiio:ColorSpace": "sRGB"})
    return path


def write_exr(path: str | Path, array: np.ndarray, *, half: bool = False) -> Path:
    """Write an OpenEXR atomically: float32 (or half with ``half=True``), [H,W] or [H,W,C], zip compression.

    Values are stored as given (EXR is scene-linear by convention; depth maps, inf included, pass through).
    """
    path = Path(path)
    pixels = _as_hwc(array).astype(np.float16 if half else np.float32)
    _write(path, pixels, oiio.HALF if half else oiio.FLOAT, {"compression": "zip"})
    return path

"""Image files in and out, through OpenImageIO.

Reading (:func:`load_image`): JPEG, PNG, TIFF, OpenEXR, WebP; 8/16-bit integer and half/float pixels; grey,
grey+alpha, RGB, RGBA; EXIF orientation honoured. Refused, each with one line naming the fix: missing, empty,
undecodable, truncated or damaged files (decoder warnings count), more than $ANIMALLIFT_MAX_MEGAPIXELS
(default 100) megapixels (checked from the header, before decoding) and, for photos, a shorter side under
32 px, an aspect ratio over 8:1 and an alpha channel that is zero everywhere.
The result is display-referred sRGB float32 in [0, 1]:
scene-linear files (EXR) are clipped to [0, 1] and sRGB-encoded. Alpha is the animal mask: the image is
composited over a neutral grey so what the model sees does not depend on the file's background.

Writing (:func:`write_png`, :func:`write_exr`, :func:`write_pixels` for other formats): any of uint8/uint16/float
arrays with 1, 2, 3 or 4 channels, atomically (temp file in the same folder, then ``os.replace``), so a reader never
sees half a file; :func:`read_pixels` reads back what the project wrote, as stored. This is the one module that
talks to OpenImageIO.
"""
from __future__ import annotations

import contextlib
import hashlib
import math
import os
import sys
import tempfile
import threading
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


MIN_SIDE = 32
"""Shortest side, pixels, of a photo that can hold an animal the model can read (its input is 64-518 px)."""
MAX_ASPECT = 8.0
"""Longest / shortest side above which a 'photo' is a strip (a banner, a scan line), not a picture of an animal."""
DEFAULT_MAX_MEGAPIXELS = 100.0
MAX_PIXELS_ENV = "ANIMALLIFT_MAX_MEGAPIXELS"
"""Environment variable raising (or lowering) the pixel limit, in megapixels, checked from the file header
before any pixel is decoded (a 30000² PNG is a 2.6 MB file but 10 GB of float pixels)."""
DEFAULT_MAX_DECODED_GIB = 4.0
MAX_BYTES_ENV = "ANIMALLIFT_MAX_DECODED_GIB"
"""Environment variable raising (or lowering) the memory limit of one decoded image, GiB: the megapixel limit
alone let through images whose float pixels and working copies took 5 GB (many channels, or 100 MP RGB)."""
DECODE_BYTES_PER_SAMPLE = 18
"""Bytes per decoded sample (of at least 3 channels) at the peak of :func:`load_image`: the float32 read plus the
reorient, colour-select and compositing copies alive at once. Measured: 14.2 for a 12 MP RGB PNG, 11.6 RGBA;
the issue's 100 MP PNG took 5.25 GB, 17.5 per sample."""
_stderr_lock = threading.Lock()


def _megapixels(n: int) -> str:
    """``n`` pixels in megapixels for a message: never "0" for a small image."""
    mp = n / 1e6
    return f"{mp:.0f}" if mp >= 10 else f"{mp:.2g}"


def max_decoded_bytes() -> int:
    """The memory limit of one decoded image: $ANIMALLIFT_MAX_DECODED_GIB (default 4) GiB, in bytes."""
    raw = os.environ.get(MAX_BYTES_ENV, "").strip()
    if not raw:
        return int(DEFAULT_MAX_DECODED_GIB * 2**30)
    try:
        gib = float(raw)
    except ValueError:
        gib = float("nan")
    if not (math.isfinite(gib) and gib > 0):
        raise InputError(f"{MAX_BYTES_ENV}={raw!r} is not a positive number of GiB; set e.g. {MAX_BYTES_ENV}=8 "
                         f"or unset it (default {DEFAULT_MAX_DECODED_GIB:g})")
    return int(gib * 2**30)


def max_pixels() -> int:
    """The decode limit in pixels: $ANIMALLIFT_MAX_MEGAPIXELS (default 100) x 10^6."""
    raw = os.environ.get(MAX_PIXELS_ENV, "").strip()
    if not raw:
        return int(DEFAULT_MAX_MEGAPIXELS * 1e6)
    try:
        mp = float(raw)
    except ValueError:
        mp = float("nan")
    if not (math.isfinite(mp) and mp > 0):
        raise InputError(f"{MAX_PIXELS_ENV}={raw!r} is not a positive number of megapixels; set e.g. "
                         f"{MAX_PIXELS_ENV}=200 or unset it (default {DEFAULT_MAX_MEGAPIXELS:g})")
    return int(mp * 1e6)


_DECODER_LINES = ("libpng", "Corrupt JPEG data", "Premature end of JPEG", "Invalid JPEG", "Bogus ",
                  "Warning: unknown JFIF", "Inconsistent progression")
"""Starts of the lines C decoders print on fd 2 about a damaged file (libpng; libjpeg's warnings, which it only
prints: the pixels it returns are garbled but it says nothing else)."""


@contextlib.contextmanager
def _quiet_stderr(captured: list[str]):
    """Collect what C libraries print on fd 2 meanwhile (libpng writes its errors there, libjpeg its warnings)
    into ``captured``; other lines go back to stderr afterwards."""
    with _stderr_lock:
        try:
            sys.stderr.flush()
            saved = os.dup(2)
        except (OSError, ValueError):
            yield
            return
        with tempfile.TemporaryFile() as sink:
            os.dup2(sink.fileno(), 2)
            try:
                yield
            finally:
                os.dup2(saved, 2)
                os.close(saved)
                sink.seek(0)
                lines = sink.read().decode(errors="replace").splitlines()
        captured += [ln for ln in lines if ln.startswith(_DECODER_LINES)]
        rest = [ln for ln in lines if not ln.startswith(_DECODER_LINES)]
        if rest:
            os.write(2, ("\n".join(rest) + "\n").encode())


def _first(msg: str) -> str:
    lines = [ln.strip() for ln in (msg or "").strip().splitlines() if ln.strip()]
    return lines[0] if lines else ""


def _is_linear(spec: oiio.ImageSpec, file_format: str) -> bool:
    """Whether pixels are scene-linear: OIIO's colour-space tag when set ("lin_srgb", "ACEScg" → yes;
    "srgb_rec709_scene" → no), otherwise by convention (EXR is linear, the other formats display-referred)."""
    colorspace = spec.get_string_attribute("oiio:ColorSpace", "").lower()
    if colorspace.startswith("lin") or "linear" in colorspace or "acescg" in colorspace:
        return True
    if colorspace:
        return False
    return file_format == "openexr"


def _reorient(pixels: np.ndarray, orientation: int) -> np.ndarray:
    """Undo EXIF orientation (1-8) on [H,W,C] pixels: the result is the photo as it should be displayed."""
    ops = {1: lambda a: a, 2: lambda a: a[:, ::-1], 3: lambda a: a[::-1, ::-1], 4: lambda a: a[::-1],
           5: lambda a: a.transpose(1, 0, 2), 6: lambda a: np.rot90(a, -1), 7: lambda a: np.rot90(a[:, ::-1], -1),
           8: lambda a: np.rot90(a, 1)}
    return np.ascontiguousarray(ops.get(orientation, ops[1])(pixels))


@dataclass(frozen=True)
class ImageHeader:
    """What the file header says (nothing decoded): upright width/height (EXIF orientation applied), channel
    count, OIIO format name and EXIF orientation."""
    width: int
    height: int
    channels: int
    file_format: str
    orientation: int


def probe_image(path: str | Path, *, photo: bool = True) -> ImageHeader:
    """Check an image file from its header only — exists, is a regular non-empty file, decodable format,
    supported, under :func:`max_pixels`; with ``photo`` also at least :data:`MIN_SIDE` px and at most
    :data:`MAX_ASPECT`:1 — and return its :class:`ImageHeader`; InputError with a one-line fix otherwise."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"image '{path}' does not exist; check the path")
    if path.is_dir():
        raise InputError(f"image '{path}' is a directory, not an image file; give the path of a photo")
    if not path.is_file():
        raise InputError(f"image '{path}' is not a regular file; give the path of a photo")
    try:
        size = path.stat().st_size
        with open(path, "rb"):
            pass
    except OSError as exc:
        raise InputError(f"image '{path}' cannot be opened ({exc.strerror}); check its permissions") from None
    if size == 0:
        raise InputError(f"image '{path}' is empty (0 bytes); {_FIX}")
    captured: list[str] = []
    with _quiet_stderr(captured):
        inp = oiio.ImageInput.open(str(path))
        err = oiio.geterror() if inp is None else ""
        if inp is not None:
            spec, file_format = inp.spec(), inp.format_name()
            inp.close()
    if inp is None:
        why = _first(err) or _first(chr(10).join(captured)) or "unknown format"
        raise InputError(f"cannot read image '{path}' ({why}); {_FIX}")
    if file_format not in SUPPORTED_FORMATS:
        raise InputError(f"image '{path}' is {file_format}, which is not supported; {_FIX}")
    orientation = spec.get_int_attribute("Orientation", 1)
    w, h = (spec.height, spec.width) if orientation in (5, 6, 7, 8) else (spec.width, spec.height)
    limit = max_pixels()
    if w * h > limit:
        raise InputError(f"image '{path}' is {w}x{h} = {_megapixels(w * h)} megapixels, above the limit of "
                         f"{limit / 1e6:g}; downscale it, or raise the limit with "
                         f"{MAX_PIXELS_ENV}={math.ceil(w * h / 1e6)}")
    decoded = w * h * max(spec.nchannels, 3) * DECODE_BYTES_PER_SAMPLE
    if decoded > max_decoded_bytes():
        raise InputError(f"image '{path}' is {w}x{h} with {spec.nchannels} channels: decoding it takes "
                         f"{decoded / 2**30:.1f} GiB, above the limit of {max_decoded_bytes() / 2**30:g} GiB; "
                         f"downscale it, or raise the limit with {MAX_BYTES_ENV}={math.ceil(decoded / 2**30)}")
    if photo and min(w, h) < MIN_SIDE:
        raise InputError(f"image '{path}' is {w}x{h} pixels, too small to show an animal (the shorter side "
                         f"must be at least {MIN_SIDE} px); use a larger photo")
    if photo and max(w, h) > MAX_ASPECT * min(w, h):
        raise InputError(f"image '{path}' is {w}x{h} pixels, a {max(w, h) / min(w, h):.0f}:1 strip, not a photo "
                         f"of an animal (at most {MAX_ASPECT:g}:1); crop it around the animal")
    return ImageHeader(w, h, spec.nchannels, file_format, orientation)


def load_image(path: str | Path, *, photo: bool = True) -> LoadedImage:
    """Read an image file into a :class:`LoadedImage`; raises :class:`InputError` with a one-line fix.

    Checked before decoding: :func:`probe_image`. Checked while decoding: any decoder error or warning (a
    truncated JPEG decodes with a grey bottom and only a warning) is an error. With ``photo`` (the default: a
    photo of an animal for the pipeline) an alpha channel that is zero everywhere is an error too — the mask
    says there is no animal. ``photo=False`` reads any image (textures, tests)."""
    path = Path(path)
    header = probe_image(path, photo=photo)
    captured: list[str] = []
    with _quiet_stderr(captured):
        oiio.geterror()
        inp = oiio.ImageInput.open(str(path))
        pixels, err = None, oiio.geterror()
        if inp is not None:
            spec = inp.spec()
            pixels = inp.read_image(oiio.FLOAT)
            err = inp.geterror() or oiio.geterror()
            inp.close()
    err = err or chr(10).join(captured)
    if pixels is not None and not err and header.file_format == "jpeg":
        err = _jpeg_damage(path)
    if pixels is None or err:
        raise InputError(f"image '{path}' is damaged or truncated ({_first(err) or 'decoder error'}); "
                         f"re-export or re-download it")
    file_format, orientation = header.file_format, header.orientation
    pixels = np.asarray(pixels, dtype=np.float32)
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    if pixels.ndim == 4:  # volume images: take the first slice
        pixels = pixels[0]
    pixels = _reorient(pixels, orientation)  # undo EXIF orientation: the model wants the photo upright
    names = [n.upper() for n in spec.channelnames]
    alpha_idx = spec.alpha_channel if spec.alpha_channel >= 0 else (names.index("A") if "A" in names else -1)
    colour = [i for i in range(pixels.shape[2]) if i != alpha_idx][:3]
    if not colour:
        raise InputError(f"image '{path}' has no colour channels; {_FIX}")
    rgb = pixels[..., colour]
    if rgb.shape[2] < 3:  # grey (or grey + something): replicate
        rgb = np.repeat(rgb[..., :1], 3, axis=2)
    rgb = np.nan_to_num(rgb, nan=0.0, posinf=1.0, neginf=0.0)
    linear = _is_linear(spec, file_format)
    mask = None
    if alpha_idx >= 0:
        mask = np.clip(np.nan_to_num(pixels[..., alpha_idx]), 0.0, 1.0).astype(np.float32)
        if photo and float(mask.max()) < 0.5 / 255:
            raise InputError(f"image '{path}' has an alpha channel that is transparent everywhere: the mask says "
                             f"there is no animal; fix the alpha (animal opaque) or save the photo without it")
        # OIIO hands out associated (premultiplied) alpha for every format: over = c + (1 - a)·bg
        bg = srgb_decode(np.float32(BACKGROUND)) if linear else np.float32(BACKGROUND)
        rgb = rgb + (1.0 - mask[..., None]) * bg
    rgb = srgb_encode(rgb) if linear else np.clip(rgb, 0.0, 1.0)
    return LoadedImage(rgb=np.ascontiguousarray(rgb, dtype=np.float32), mask=mask, path=path,
                       digest=file_digest(path), file_format=file_format, orientation=orientation)


def _jpeg_damage(path: Path) -> str:
    """libjpeg's warning about a damaged JPEG ("Corrupt JPEG data: 3 extraneous bytes before marker 0xd9"), or "".

    OpenImageIO reports libjpeg's errors but drops some of its warnings, and a JPEG with a corrupt entropy
    segment then decodes to garbled pixels with no word (8 of 10 in a byte-flip sweep). A second decode by
    OpenCV's libjpeg, which prints its warnings on fd 2, names the damage."""
    import cv2

    captured: list[str] = []
    with _quiet_stderr(captured):
        data = np.fromfile(path, np.uint8)
        decoded = cv2.imdecode(data, cv2.IMREAD_UNCHANGED)
    if decoded is None:
        return "OpenCV cannot decode it"
    return _first(chr(10).join(ln for ln in captured if not ln.startswith("libpng")))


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


_FILE_TYPES = {np.dtype(np.uint8): oiio.UINT8, np.dtype(np.uint16): oiio.UINT16, np.dtype(np.float16): oiio.HALF,
               np.dtype(np.float32): oiio.FLOAT}


def write_pixels(path: str | Path, array: np.ndarray, attrs: dict | None = None) -> Path:
    """Write pixels as stored, atomically, in the format of ``path``'s suffix (JPEG, TIFF, ...): uint8, uint16,
    float16 or float32 [H,W] or [H,W,C]; ``attrs``: OIIO spec attributes (``{"compression": "jpeg:10"}``).
    PNG and EXR have their own writers below (colour space, alpha, fixed header time)."""
    path = Path(path)
    pixels = _as_hwc(array)
    if pixels.dtype not in _FILE_TYPES:
        raise ValueError(f"cannot write dtype {pixels.dtype}; pass uint8, uint16, float16 or float32 pixels")
    _write(path, pixels, _FILE_TYPES[pixels.dtype], dict(attrs or {}))
    return path


def read_pixels(path: str | Path, kind: str | None = None) -> np.ndarray:
    """Pixels of an image file as stored, [H,W,C]: ``kind`` "uint8" or "float" converts, None keeps uint8 files
    uint8 and reads everything else as float32. No orientation, alpha or colour handling (:func:`load_image`
    does those for photos): for files this project wrote (datasets, caches, sheets). OSError naming the file
    when it cannot be read."""
    oiio.geterror()
    inp = oiio.ImageInput.open(str(path))
    if inp is None:
        raise OSError(f"cannot read {path}: {_first(oiio.geterror()) or 'unreadable'}")
    try:
        if kind is None:
            kind = "uint8" if inp.spec().format == oiio.TypeDesc("uint8") else "float"
        if kind not in ("uint8", "float"):
            raise ValueError(f"kind must be 'uint8', 'float' or None, got {kind!r}")
        pixels = inp.read_image(oiio.UINT8 if kind == "uint8" else oiio.FLOAT)
        err = inp.geterror()
    finally:
        inp.close()
    if pixels is None:
        raise OSError(f"cannot decode {path}: {_first(err) or 'undecodable'}")
    pixels = np.asarray(pixels, dtype=np.uint8 if kind == "uint8" else np.float32)
    return np.ascontiguousarray(pixels[..., None] if pixels.ndim == 2 else pixels)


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
    # the OpenEXR writer stamps the current time into a DateTime header unless one is given: pin it, so the same
    # pixels give the same bytes
    _write(path, pixels, oiio.HALF if half else oiio.FLOAT, {"compression": "zip", "DateTime": "1970:01:01 00:00:00"})
    return path

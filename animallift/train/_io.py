"""Small file helpers for training: 8-bit image reads/writes (through animallift.imaging) and atomic JSON/text
writes.

Every file training produces goes through a temp file in the same folder and ``os.replace``, so a killed run
never leaves a half-written checkpoint, log or PNG behind.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from animallift.atomic import atomic_output, atomic_write_bytes, atomic_write_json, atomic_write_text  # noqa: F401  (re-exported)
from animallift.errors import InputError


def read_image_u8(path: str | os.PathLike, channels: int | None = None) -> np.ndarray:
    """Read an 8-bit image (:func:`animallift.imaging.read_pixels`) -> uint8 [H,W,C] (C = ``channels`` if given).

    A grey image asked for 3 channels is replicated; an RGBA image asked for 3 drops alpha; an image asked for
    1 channel keeps its first channel. Raises InputError when the file is missing or unreadable.
    """
    from animallift.imaging import read_pixels

    try:
        pixels = read_pixels(path, "uint8")
    except OSError as exc:
        raise InputError(f"{exc}; regenerate or replace the file") from None
    if channels is not None and pixels.shape[2] != channels:
        if pixels.shape[2] == 1:
            pixels = np.repeat(pixels, channels, axis=2)
        elif pixels.shape[2] > channels:
            pixels = pixels[:, :, :channels]
        else:
            raise InputError(f"image {path} has {pixels.shape[2]} channels, expected {channels}")
    return np.ascontiguousarray(pixels)


def write_image_u8(path: str | os.PathLike, pixels: np.ndarray) -> None:
    """Write uint8 [H,W] or [H,W,C] as an image (format from the suffix) atomically (:mod:`animallift.imaging`)."""
    from animallift.imaging import write_pixels, write_png

    pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
    try:
        (write_png if Path(path).suffix.lower() == ".png" else write_pixels)(path, pixels)
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot write image {path}: {exc}") from None


def read_json(path: str | os.PathLike, what: str = "file"):
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except FileNotFoundError:
        raise InputError(f"{what} {path} not found") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{what} {path} is not valid JSON ({exc.msg} at line {exc.lineno})") from None


def load_npz(path: str | os.PathLike, keys: tuple[str, ...], what: str = "file") -> dict[str, np.ndarray]:
    """Load the named arrays of an npz with ``allow_pickle=False``; a missing key is an InputError."""
    try:
        with np.load(path, allow_pickle=False) as data:
            missing = [k for k in keys if k not in data.files]
            if missing:
                raise InputError(f"{what} {path} lacks array(s) {', '.join(missing)}; regenerate it")
            return {k: data[k] for k in keys}
    except FileNotFoundError:
        raise InputError(f"{what} {path} not found") from None
    except ValueError as exc:  # object arrays refuse to load without pickle
        raise InputError(f"{what} {path} cannot be read without pickle ({exc}); regenerate it") from None

"""Groom storage: int8 offsets with a per-axis scale (the paper's release format) or float16, and npz files.

This is the one implementation of the format (docs/contracts.md §2); datagen and the dataset readers use it:
scale = max |offset| per axis / 127 (metres per unit; 1.0 for an all-zero axis), q = round(offset / scale),
so |offset − q·scale| ≤ scale / 2 per axis.
"""
from __future__ import annotations

import io

import numpy as np

from animallift.atomic import atomic_write_bytes

def quantize_int8(offsets: np.ndarray, mask: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(q int8 [...,3], scale float32 [3]) for offsets float [Hf,Wf,S-1,3] metres (cells outside mask → 0)."""
    off = np.asarray(offsets, dtype=np.float64)
    if mask is not None:
        off = np.where(np.asarray(mask, dtype=bool)[..., None, None], off, 0.0)
    peak = np.abs(off).reshape(-1, 3).max(axis=0) if off.size else np.zeros(3)
    scale = np.where(peak > 0, peak / 127.0, 1.0).astype(np.float32)
    q = np.clip(np.rint(off / scale.astype(np.float64)), -127, 127).astype(np.int8)
    return q, scale


def dequantize_int8(q: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """float32 offsets = q · scale (scale float [3], metres per unit per axis)."""
    return np.asarray(q).astype(np.float32) * np.asarray(scale, dtype=np.float32).reshape(3)


def to_float16(offsets: np.ndarray) -> np.ndarray:
    """float16 copy (relative error ≤ 2⁻¹¹; fur offsets of 1 mm–30 cm are well inside its range)."""
    return np.asarray(offsets, dtype=np.float32).astype(np.float16)


def from_float16(offsets16: np.ndarray) -> np.ndarray:
    return np.asarray(offsets16).astype(np.float32)


def save_groom(path, groom, fmt: str = "int8") -> None:
    """Write offsets (int8 + scale, or float16), density, mask and roots to ``path`` (npz, atomic)."""
    if fmt == "int8":
        q, scale = quantize_int8(groom.offsets, groom.mask)
        arrays = {"offsets_q": q, "offset_scale": scale}
    elif fmt == "float16":
        arrays = {"offsets_f16": to_float16(groom.offsets)}
    else:
        raise ValueError(f"unknown groom storage format {fmt!r}; use 'int8' or 'float16'")
    arrays.update(density=groom.density.astype(np.float32), mask=groom.mask.astype(bool),
                  root_face=groom.root_face.astype(np.int64), root_bary=groom.root_bary.astype(np.float32),
                  colors=groom.colors.astype(np.float32), preset=np.array(groom.preset))
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    atomic_write_bytes(path, buf.getvalue())


def load_offsets(path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(offsets float32 [Hf,Wf,S-1,3], density float32 [Hf,Wf], mask bool [Hf,Wf]) from a saved groom."""
    with np.load(path, allow_pickle=False) as z:
        off = dequantize_int8(z["offsets_q"], z["offset_scale"]) if "offsets_q" in z else from_float16(z["offsets_f16"])
        return off, z["density"].astype(np.float32), z["mask"].astype(bool)

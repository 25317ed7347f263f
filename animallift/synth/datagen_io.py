"""File side of the dataset builder: atomic writes, deterministic npz, images, fur quantisation, the
tmp-dir-then-rename sample commit, resumability scans, the manifest and the breed-level split.

Layout (docs/contracts.md §2): ``DIR/samples/<id>/`` appears atomically (written in ``samples/.tmp-<id>-<uuid>/``
then renamed), so a sample directory without a ``meta.json`` never exists unless something outside the builder
made it. Every file here is written deterministically: same arrays → same bytes.
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import uuid
from pathlib import Path
from typing import Callable, Iterable, Mapping

import numpy as np

from animallift.atomic import atomic_write_bytes  # noqa: F401  (re-exported)
from animallift.npz import npz_bytes  # noqa: F401  (re-exported: the dataset's npz files)
from animallift.synth.groom_io import dequantize_int8 as dequantize_offsets  # noqa: F401
from animallift.synth.groom_io import quantize_int8 as quantize_offsets  # noqa: F401

SAMPLE_ID = re.compile(r"^\d{6}$")
TMP_PREFIX = ".tmp-"
SPLITS = ("train", "val", "test")
"""The dataset's splits (contracts.md 2), in splits.json order; training and evaluation read this one."""


def sample_id(index: int) -> str:
    """Zero-padded 6-digit sample id."""
    return f"{int(index):06d}"


# ---------------------------------------------------------------- atomic single files
def json_bytes(obj) -> bytes:
    """Canonical JSON (sorted keys, 2-space indent, trailing newline); numpy values become lists/scalars."""
    return (json.dumps(jsonable(obj), sort_keys=True, indent=2, allow_nan=False) + "\n").encode()


def jsonable(obj):
    """Plain-JSON view of numpy arrays/scalars, tuples and dataclass-like ``to_dict`` objects."""
    if hasattr(obj, "to_dict") and callable(obj.to_dict):
        obj = obj.to_dict()
    if isinstance(obj, Mapping):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def atomic_write_json(path: Path, obj) -> None:
    atomic_write_bytes(path, json_bytes(obj))


def read_npz(path: Path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


# ---------------------------------------------------------------- images
def write_image(path: Path, pixels: np.ndarray) -> None:
    """Write uint8 (PNG) or float32 (EXR) pixels [H,W] or [H,W,C] atomically (:mod:`animallift.imaging`)."""
    from animallift.imaging import write_exr, write_png

    path = Path(path)
    px = np.ascontiguousarray(pixels)
    want = {".png": np.uint8, ".exr": np.float32}.get(path.suffix.lower())
    if want is None:
        raise TypeError(f"{path.name}: dataset images are .png (uint8) or .exr (float32)")
    if px.dtype != want:
        raise TypeError(f"{path.name}: {path.suffix} pixels must be {np.dtype(want)}, got {px.dtype}")
    (write_png if want is np.uint8 else write_exr)(path, px)


def read_image(path: Path) -> np.ndarray:
    """Pixels of an image file as stored ([H,W,C], uint8 for PNG, float32 for EXR)."""
    from animallift.imaging import read_pixels

    return read_pixels(path)


def to_uint8(img: np.ndarray) -> np.ndarray:
    """Float image in [0,1] -> uint8 (round half to even after clipping)."""
    return np.clip(np.rint(np.asarray(img, dtype=np.float64) * 255.0), 0, 255).astype(np.uint8)


# ---------------------------------------------------------------- fur quantisation
# the int8 release format has one implementation, in groom_io (imported at the top as quantize/dequantize_offsets)


# ---------------------------------------------------------------- sample directories
def commit_sample(samples_dir: Path, sid: str, write: Callable[[Path], None]) -> bool:
    """Run ``write(tmp_dir)`` into ``samples/.tmp-<id>-<uuid>/`` and rename it to ``samples/<id>/``.

    Returns False (and discards the temp dir) when another writer committed the same id first — every writer of
    an id makes the same bytes, so either copy is right. The rename is the commit point: readers never see a
    partially written sample.
    """
    samples_dir = Path(samples_dir)
    samples_dir.mkdir(parents=True, exist_ok=True)
    tmp = samples_dir / f"{TMP_PREFIX}{sid}-{uuid.uuid4().hex}"
    tmp.mkdir()
    try:
        write(tmp)
        try:
            os.rename(tmp, samples_dir / sid)
        except OSError:
            if (samples_dir / sid / "meta.json").exists():
                return False
            raise
        return True
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def finished_ids(samples_dir: Path) -> set[str]:
    """Ids of committed samples (a ``<id>/meta.json`` exists)."""
    samples_dir = Path(samples_dir)
    if not samples_dir.is_dir():
        return set()
    return {p.name for p in samples_dir.iterdir() if SAMPLE_ID.match(p.name) and (p / "meta.json").is_file()}


def clean_partial(samples_dir: Path) -> int:
    """Remove leftovers of killed runs: ``.tmp-*`` dirs and id dirs without ``meta.json``. Returns the count.

    Only safe while no other builder writes into the same folder (the driver holds :func:`acquire_lock`).
    """
    samples_dir = Path(samples_dir)
    if not samples_dir.is_dir():
        return 0
    n = 0
    for p in samples_dir.iterdir():
        broken = SAMPLE_ID.match(p.name) and p.is_dir() and not (p / "meta.json").is_file()
        if p.name.startswith(TMP_PREFIX) or broken:
            shutil.rmtree(p, ignore_errors=True) if p.is_dir() else p.unlink()
            n += 1
    return n


def rebuild_manifest(out_dir: Path) -> int:
    """Write ``manifest.jsonl`` from ``samples/*/meta.json`` (one compact JSON line per sample, id order)."""
    out_dir = Path(out_dir)
    lines = []
    for sid in sorted(finished_ids(out_dir / "samples")):
        meta = json.loads((out_dir / "samples" / sid / "meta.json").read_text())
        lines.append(json.dumps(meta, sort_keys=True, separators=(",", ":")))
    atomic_write_bytes(out_dir / "manifest.jsonl", ("\n".join(lines) + ("\n" if lines else "")).encode())
    return len(lines)


# ---------------------------------------------------------------- lock
def acquire_lock(out_dir: Path) -> Path:
    """Create ``DIR/.datagen.lock`` (pid) exclusively; a lock whose process is gone is taken over."""
    from animallift.errors import InputError

    lock = Path(out_dir) / ".datagen.lock"
    for _ in range(2):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            try:
                pid = int(lock.read_text().strip() or "0")
            except (OSError, ValueError):
                pid = 0
            if pid and _alive(pid):
                raise InputError(f"another datagen (pid {pid}) is writing {out_dir}; wait for it, or delete "
                                 f"{lock} if that process is not a datagen") from None
            lock.unlink(missing_ok=True)
            continue
        with os.fdopen(fd, "w") as f:
            f.write(str(os.getpid()))
        return lock
    raise InputError(f"cannot lock {out_dir}; delete {lock} and retry")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


# ---------------------------------------------------------------- breed-level split
def breed_splits(breeds_by_species: Mapping[str, Iterable[str]],
                 fractions: tuple[float, float, float] = (0.8, 0.1, 0.1)) -> dict[str, list[str]]:
    """Deterministic breed-level train/val/test split; no breed in two splits.

    Within each species, breeds are ordered by sha256(species/breed) (stable, independent of list order and of the
    dataset seed) and dealt out by ``fractions``; a species with ≥ 3 breeds gets at least one val and one test
    breed, with 2 breeds one train + one test, with 1 breed train only. A breed name listed under two species
    goes where it first lands (in sorted species order) so the split stays disjoint.
    """
    out: dict[str, list[str]] = {s: [] for s in SPLITS}
    seen: set[str] = set()
    for species in sorted(breeds_by_species):
        names = sorted({b for b in breeds_by_species[species] if b not in seen},
                       key=lambda b: hashlib.sha256(f"{species}/{b}".encode()).hexdigest())
        n = len(names)
        n_test = 0 if n < 2 else max(1, int(round(fractions[2] * n)))
        n_val = 0 if n < 3 else max(1, int(round(fractions[1] * n)))
        out["test"] += names[:n_test]
        out["val"] += names[n_test:n_test + n_val]
        out["train"] += names[n_test + n_val:]
        seen.update(names)
    return {k: sorted(v) for k, v in out.items()}


def split_of(splits: Mapping[str, Iterable[str]]) -> dict[str, str]:
    """breed -> split name."""
    return {b: s for s, breeds in splits.items() for b in breeds}

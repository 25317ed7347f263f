"""Codecs: how a stage's output value becomes payload files in a cache entry, and back. No pickle anywhere.

=============  ===========================================  ================================
codec          value (what the stage returns / receives)    payload files
=============  ===========================================  ================================
npz            dict[str, np.ndarray] (numeric/bool dtypes)  data.npz (deterministic bytes)
safetensors    dict[str, np.ndarray]                        data.safetensors
json           JSON data (dict/list/str/number/bool/None)   data.json
image          np.ndarray [H,W] or [H,W,C]; uint8/uint16 →  image.png / image.exr (OpenImageIO)
               PNG, float32 → EXR (linear, unclamped)
directory      :class:`DirectoryArtifact`                   asset/... (moved in, not copied)
=============  ===========================================  ================================
"""
from __future__ import annotations

import io
import json
import os
import shutil
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from animallift.engine.errors import DeclarationError


@dataclass(frozen=True)
class DirectoryArtifact:
    """A directory of files (e.g. a USD asset with its textures) plus labelled entry points.

    root: the directory; outputs: label -> path relative to root (``{"usd": "asset.usdc", "preview": ...}``),
    the files ``pipeline run`` reports under ``outputs``.
    """

    root: Path
    outputs: dict[str, str] = field(default_factory=dict)


class Codec:
    name = ""

    def save(self, value: Any, dest: Path) -> dict:
        """Write ``value`` as files into the existing empty directory ``dest``; return extra manifest data."""
        raise NotImplementedError

    def load(self, src: Path, meta: dict) -> Any:
        """Read the value back from ``src`` (``meta``: what :meth:`save` returned)."""
        raise NotImplementedError


def _check_arrays(value: Any, codec: str) -> dict[str, np.ndarray]:
    if not isinstance(value, dict) or not value:
        raise DeclarationError(f"{codec} codec expects a non-empty dict of arrays, got {type(value).__name__}")
    out = {}
    for k, v in value.items():
        a = np.asarray(v)
        if a.dtype.kind not in "biuf":
            raise DeclarationError(f"{codec} codec: array {k!r} has dtype {a.dtype}; only bool/int/float")
        out[str(k)] = np.ascontiguousarray(a)
    return out


class NpzCodec(Codec):
    name = "npz"

    def save(self, value, dest):
        arrays = _check_arrays(value, self.name)
        # Own zip writer with a fixed timestamp: np.savez stamps the current time, so bytes would differ per run.
        with zipfile.ZipFile(dest / "data.npz", "w", zipfile.ZIP_STORED, allowZip64=True) as zf:
            for k in sorted(arrays):
                buf = io.BytesIO()
                np.lib.format.write_array(buf, arrays[k], allow_pickle=False)
                zf.writestr(zipfile.ZipInfo(f"{k}.npy", date_time=(1980, 1, 1, 0, 0, 0)), buf.getvalue())
        return {"arrays": {k: [str(a.dtype), list(a.shape)] for k, a in sorted(arrays.items())}}

    def load(self, src, meta):
        with np.load(src / "data.npz", allow_pickle=False) as z:
            return {k: z[k] for k in z.files}


class SafetensorsCodec(Codec):
    name = "safetensors"

    def save(self, value, dest):
        from safetensors.numpy import save_file

        arrays = _check_arrays(value, self.name)
        save_file(arrays, str(dest / "data.safetensors"))
        return {"arrays": {k: [str(a.dtype), list(a.shape)] for k, a in sorted(arrays.items())}}

    def load(self, src, meta):
        from safetensors.numpy import load_file

        return load_file(str(src / "data.safetensors"))


class JsonCodec(Codec):
    name = "json"

    def save(self, value, dest):
        (dest / "data.json").write_text(json.dumps(value, sort_keys=True, indent=1, allow_nan=False) + "\n")
        return {}

    def load(self, src, meta):
        return json.loads((src / "data.json").read_text())


class ImageCodec(Codec):
    name = "image"
    _formats = {np.dtype(np.uint8): ("png", "uint8"), np.dtype(np.uint16): ("png", "uint16"),
                np.dtype(np.float32): ("exr", "float")}

    def save(self, value, dest):
        import OpenImageIO as oiio

        a = np.asarray(value)
        if a.ndim == 2:
            a = a[:, :, None]
        if a.ndim != 3 or a.shape[2] not in (1, 2, 3, 4) or a.dtype not in self._formats:
            raise DeclarationError(f"image codec expects [H,W(,C<=4)] uint8/uint16/float32, got {a.dtype} {a.shape}")
        ext, fmt = self._formats[a.dtype]
        path = dest / f"image.{ext}"
        out = oiio.ImageOutput.create(str(path))
        spec = oiio.ImageSpec(a.shape[1], a.shape[0], a.shape[2], fmt)
        if not (out and out.open(str(path), spec) and out.write_image(np.ascontiguousarray(a)) and out.close()):
            raise OSError(f"OpenImageIO could not write {path}: {oiio.geterror()}")
        return {"file": path.name, "dtype": str(a.dtype), "shape": list(np.asarray(value).shape)}

    def load(self, src, meta):
        import OpenImageIO as oiio

        path = src / meta["file"]
        inp = oiio.ImageInput.open(str(path))
        if inp is None:
            raise OSError(f"OpenImageIO could not read {path}: {oiio.geterror()}")
        a = inp.read_image(self._formats[np.dtype(meta["dtype"])][1])
        inp.close()
        return np.asarray(a, dtype=meta["dtype"]).reshape(meta["shape"])


class DirectoryCodec(Codec):
    name = "directory"

    def save(self, value, dest):
        if not isinstance(value, DirectoryArtifact):
            raise DeclarationError(f"directory codec expects a DirectoryArtifact, got {type(value).__name__}")
        root = Path(value.root)
        for label, rel in value.outputs.items():
            if not (root / rel).is_file():
                raise DeclarationError(f"directory artifact output {label!r}: {rel} is not a file in {root}")
        try:
            os.replace(root, dest / "asset")  # scratch dirs live on the cache's filesystem: a rename, no copy
        except OSError:
            shutil.copytree(root, dest / "asset")
        return {"outputs": dict(sorted(value.outputs.items()))}

    def load(self, src, meta):
        return DirectoryArtifact(src / "asset", dict(meta.get("outputs", {})))


CODECS: dict[str, Codec] = {c.name: c for c in (NpzCodec(), SafetensorsCodec(), JsonCodec(), ImageCodec(),
                                                 DirectoryCodec())}

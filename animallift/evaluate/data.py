"""Read evaluation samples from a dataset folder (docs/contracts.md §2), as plain numpy arrays at GT resolution."""
from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from animallift.errors import InputError
from animallift.synth.datagen_io import SPLITS
from animallift.train._io import read_image_u8
from animallift.train.resample import dequantise_offsets


@dataclass(frozen=True)
class EvalSample:
    """One GT sample. Arrays at the dataset's own resolutions; canonical frame, metres.

    image uint8 [R,R,3]; texture uint8 [Ht,Wt,3]; vertices float32 [N,3] (zero pose);
    fur_offsets float32 [Hf,Wf,S-1,3] root-relative metres; fur_density float32 [Hf,Wf]; fur_mask bool [Hf,Wf].
    """

    id: str
    species: str
    breed: str
    meta: dict[str, Any]
    image: np.ndarray
    texture: np.ndarray
    vertices: np.ndarray
    fur_offsets: np.ndarray
    fur_density: np.ndarray
    fur_mask: np.ndarray


def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(f"{path} is missing; is this a dataset folder written by `pipeline datagen`?") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{path} is not valid JSON ({exc.msg}); regenerate the dataset") from None


class EvalDataset:
    """A dataset folder: header, split membership and sample loading."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        if not self.root.is_dir():
            raise InputError(f"dataset folder {self.root} does not exist; pass --data DIR from `pipeline datagen`")
        self.header = _read_json(self.root / "dataset.json")
        if self.header.get("format") != "animallift-dataset":
            raise InputError(f"{self.root / 'dataset.json'} is not an animallift dataset header")
        self.splits = _read_json(self.root / "splits.json")

    @property
    def template_digest(self) -> str | None:
        return self.header.get("template_digest")

    def sample_ids(self, split: str) -> list[str]:
        """Sorted ids of finished samples in ``split`` (from samples/*/meta.json; the manifest may lag)."""
        if split not in SPLITS:
            raise InputError(f"unknown split {split!r}; choose from {', '.join(SPLITS)}")
        ids = []
        for meta_path in sorted((self.root / "samples").glob("*/meta.json")):
            meta = _read_json(meta_path)
            if meta.get("split") == split:
                ids.append(meta_path.parent.name)
        return ids

    def meta(self, sid: str) -> dict[str, Any]:
        return _read_json(self.root / "samples" / sid / "meta.json")

    def load(self, sid: str) -> EvalSample:
        d = self.root / "samples" / sid
        meta = self.meta(sid)
        with np.load(d / "geometry.npz", allow_pickle=False) as g:
            vertices = g["vertices"].astype(np.float32)
        with np.load(d / "fur.npz", allow_pickle=False) as f:
            offsets = dequantise_offsets(f["offsets_q"], f["offset_scale"])
            density, mask = f["density"].astype(np.float32), f["mask"].astype(bool)
        return EvalSample(id=sid, species=str(meta.get("species", "")), breed=str(meta.get("breed", "")),
                          meta=meta, image=read_image_u8(d / "image.png", 3),
                          texture=read_image_u8(d / "texture.png", 3), vertices=vertices,
                          fur_offsets=offsets, fur_density=density, fur_mask=mask)

    def iter_split(self, split: str, limit: int | None = None) -> Iterator[EvalSample]:
        ids = self.sample_ids(split)
        for sid in ids[:limit] if limit else ids:
            yield self.load(sid)

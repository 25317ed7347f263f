"""Torch dataset over a dataset folder written by ``pipeline datagen`` (docs/contracts.md §2).

One item is the batch dict ``animallift.model`` ``losses(batch, phase)`` reads (shapes per sample; the
DataLoader adds the batch dimension B):

    image         float32 [3,R,R]        photo-like render, RGB in [0,1] (augmented when an Augmenter is set)
    image_mask    float32 [1,R,R]        animal alpha in [0,1] (cropped with the image)
    vertices      float32 [N,3]          canonical mesh (zero pose), metres, canonical frame
    joints        float32 [35,3]         canonical rest joints, metres (absent for the paper's layout)
    texture       float32 [3,Ht,Wt]      canonical UV texture in [0,1] at the model's texture_res
    fur_offsets   float32 [Hf,Wf,S−1,3]  root-relative guide-strand offsets, metres, canonical frame
    fur_density   float32 [Hf,Wf]        child strands per guide (0 outside the mask)
    fur_mask      bool    [Hf,Wf]        occupied UV cells
    index         int64   []             position of the sample in this dataset's list

Targets are brought to the resolutions of a :class:`TargetSpec` (textures by antialiased resize; fur grids by
nearest cell centre with area-preserving density; strands by arc-length resampling, see ``resample``).
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from torch.utils.data import Dataset

from animallift.errors import InputError, TopologyMismatchError
from animallift.synth.datagen_io import SPLITS
from animallift.train._io import load_npz, read_image_u8, read_json
from animallift.train.resample import dequantise_offsets, resample_fur_grid, resample_strand_points, resize_texture
from animallift.train.spec import TargetSpec

DATASET_FORMAT = "animallift-dataset"
DATASET_VERSION = 1
_SAMPLE_ID = re.compile(r"^\d{6}$")


def check_template_digest(digest: str | None, template=None, where: str = "dataset") -> None:
    """Raise TopologyMismatchError unless ``digest`` is the digest of ``template`` (default: load_template())."""
    if template is None:
        from animallift.canon.template import load_template

        template = load_template()
    if digest != template.digest:
        raise TopologyMismatchError(
            f"{where} was made for template {str(digest)[:12]}…, this install's template is {template.digest[:12]}…; "
            "regenerate the data with `pipeline datagen` from this version (or install the matching version)")


def make_sample(image: np.ndarray, mask: np.ndarray | None, texture: np.ndarray, vertices: np.ndarray,
                joints: np.ndarray | None, offsets: np.ndarray, density: np.ndarray, fur_mask: np.ndarray,
                spec: TargetSpec, index: int, augmenter=None, aug_seed: int | None = None) -> dict:
    """Stored arrays -> the batch dict above. image uint8 [R,R,3], mask uint8 [R,R] or None, texture uint8
    [Ht,Wt,3], offsets float32 [Hf,Wf,P,3] metres canonical, density float32 [Hf,Wf], fur_mask bool [Hf,Wf]."""
    img = torch.from_numpy(np.ascontiguousarray(image)).permute(2, 0, 1).float() / 255.0
    if mask is None:
        alpha = torch.ones(1, *img.shape[-2:])
    else:
        alpha = torch.from_numpy(np.ascontiguousarray(mask.reshape(mask.shape[0], mask.shape[1]))).float()[None] / 255.0
    if spec.image_res is not None and img.shape[-1] != spec.image_res:
        size = (spec.image_res, spec.image_res)
        aa = img.shape[-1] > spec.image_res
        img = F.interpolate(img[None], size=size, mode="bilinear", align_corners=False, antialias=aa)[0].clamp(0, 1)
        alpha = F.interpolate(alpha[None], size=size, mode="bilinear", align_corners=False, antialias=aa)[0]
    if augmenter is not None:
        img, alpha = augmenter(img, alpha, 0 if aug_seed is None else aug_seed)
    tex = torch.from_numpy(np.ascontiguousarray(texture)).permute(2, 0, 1).float() / 255.0
    if spec.texture_res is not None:
        tex = resize_texture(tex, spec.texture_res)
    fur_mask = np.asarray(fur_mask, dtype=bool)
    density = np.asarray(density, dtype=np.float32)
    if spec.fur_res is not None:
        offsets, density, fur_mask = resample_fur_grid(offsets, density, fur_mask, (spec.fur_res, spec.fur_res))
    if spec.strand_points is not None:
        offsets = resample_strand_points(offsets, spec.strand_points)
    sample = {
        "image": img.contiguous(),
        "image_mask": alpha.contiguous(),
        "vertices": torch.from_numpy(np.ascontiguousarray(vertices, dtype=np.float32)),
        "texture": tex.contiguous(),
        "fur_offsets": torch.from_numpy(np.ascontiguousarray(offsets, dtype=np.float32)),
        "fur_density": torch.from_numpy(np.ascontiguousarray(density, dtype=np.float32)),
        "fur_mask": torch.from_numpy(np.ascontiguousarray(fur_mask)),
        "index": torch.tensor(index, dtype=torch.int64),
    }
    if joints is not None:  # the paper's layout stores no joints
        sample["joints"] = torch.from_numpy(np.ascontiguousarray(joints, dtype=np.float32))
    return sample


class AnimalDataset(Dataset):
    """Samples of one split of a ``pipeline datagen`` folder.

    ``AnimalDataset(root, split="train", spec=TargetSpec(...), template=None, augmenter=None)``;
    ``split=None`` takes every sample. ``ds[i]`` is un-augmented (augmentation seed 0 is never used implicitly);
    ``ds.load(i, aug_seed)`` applies the augmenter with that seed. Raises InputError for a folder that is not a
    dataset (with the fix) and TopologyMismatchError when the dataset was made for another template.
    """

    def __init__(self, root: str | Path, split: str | None = "train", spec: TargetSpec | None = None,
                 template=None, augmenter=None, check_template: bool = True):
        self.root = Path(root)
        self.spec = spec or TargetSpec()
        self.augmenter = augmenter
        if split is not None and split not in SPLITS:
            raise InputError(f"unknown split '{split}'; use one of {', '.join(SPLITS)}")
        self.split = split
        info_path = self.root / "dataset.json"
        if not info_path.is_file():
            raise InputError(f"{self.root} is not an AnimalLift dataset (no dataset.json); make one with "
                             "`pipeline datagen --n N --out DIR`")
        self.info = read_json(info_path, "dataset description")
        if self.info.get("format") != DATASET_FORMAT:
            raise InputError(f"{info_path}: format is {self.info.get('format')!r}, expected '{DATASET_FORMAT}'")
        if int(self.info.get("version", -1)) != DATASET_VERSION:
            raise InputError(f"{info_path}: dataset version {self.info.get('version')} is not supported "
                             f"(expected {DATASET_VERSION}); regenerate it with `pipeline datagen`")
        if check_template:
            check_template_digest(self.info.get("template_digest"), template, where=f"dataset {self.root}")
        self.records = self._records()
        if not self.records:
            raise InputError(f"dataset {self.root} has no finished samples in split '{split}'; "
                             "generate more with `pipeline datagen` or pick another split")

    def _records(self) -> list[dict]:
        """Manifest rows (or meta.json files when there is no manifest) of finished samples in the split."""
        manifest = self.root / "manifest.jsonl"
        rows: list[dict] = []
        if manifest.is_file():
            for lineno, line in enumerate(manifest.read_text(encoding="utf-8").splitlines(), 1):
                if line.strip():
                    try:
                        rows.append(json.loads(line))
                    except json.JSONDecodeError:
                        raise InputError(f"{manifest}:{lineno} is not valid JSON; rebuild the manifest with "
                                         "`pipeline datagen` (it is rebuilt from samples/*/meta.json)") from None
        else:
            for meta in sorted((self.root / "samples").glob("*/meta.json")):
                rows.append(read_json(meta, "sample meta"))
        by_id: dict[str, dict] = {}
        for row in rows:
            sid = str(row.get("id", "")).zfill(6)
            # partial samples live in temp folders that never match the 6-digit id; skip vanished ones too
            if _SAMPLE_ID.match(sid) and (self.root / "samples" / sid / "meta.json").is_file():
                if self.split is None or row.get("split") == self.split:
                    by_id[sid] = {**row, "id": sid}
        return [by_id[k] for k in sorted(by_id)]

    @property
    def ids(self) -> list[str]:
        return [r["id"] for r in self.records]

    def __len__(self) -> int:
        return len(self.records)

    def __getitem__(self, index: int) -> dict:
        return self.load(index, None)

    def load_images(self, index: int, names: tuple[str, ...] = ("image", "mask", "texture")
                    ) -> dict[str, np.ndarray]:
        """The stored pictures ``names`` of the sample at ``index``, as written (no resampling, no augmentation):
        image uint8 [R,R,3], mask uint8 [R,R] (255 = animal; all 255 when the sample has none), texture uint8
        [Ht,Wt,3] — what texture training reads (the coat descriptor needs the exact mask)."""
        folder = self.root / "samples" / self.records[index]["id"]
        out = {}
        if "image" in names:
            out["image"] = read_image_u8(folder / "image.png", 3)
        if "mask" in names:
            mask_path = folder / "mask.png"
            out["mask"] = (read_image_u8(mask_path, 1)[:, :, 0] if mask_path.is_file() else
                           np.full(read_image_u8(folder / "image.png", 3).shape[:2], 255, np.uint8))
        if "texture" in names:
            out["texture"] = read_image_u8(folder / "texture.png", 3)
        return out

    def load(self, index: int, aug_seed: int | None) -> dict:
        """The sample at ``index``; augmented with ``aug_seed`` when both it and an augmenter are set."""
        folder = self.root / "samples" / self.records[index]["id"]
        image = read_image_u8(folder / "image.png", 3)
        mask_path = folder / "mask.png"
        mask = read_image_u8(mask_path, 1)[:, :, 0] if mask_path.is_file() else None
        texture = read_image_u8(folder / "texture.png", 3)
        geo = load_npz(folder / "geometry.npz", ("vertices", "joints"), "geometry")
        fur = load_npz(folder / "fur.npz", ("offsets_q", "offset_scale", "density", "mask"), "fur map")
        offsets = dequantise_offsets(fur["offsets_q"], fur["offset_scale"])
        aug = self.augmenter if aug_seed is not None else None
        return make_sample(image, mask, texture, geo["vertices"], geo["joints"], offsets, fur["density"],
                           fur["mask"], self.spec, index, aug, aug_seed)

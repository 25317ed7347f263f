"""Frozen-encoder token cache: the encoder runs once per (sample, augmented view), the heads train on the result.

On a CPU the encoder forward/backward is most of a joint step, and the geometry and fur heads read nothing but
the final tokens. With the encoder frozen, the tokens of each augmented view are a fixed function of
(checkpoint, image, augmentation seed), so they can be computed once and reused for thousands of head steps.

A cache file (safetensors, no pickle) holds, for one split:
    tokens     float16 [M, L, D]   final encoder tokens of M = n_samples x views images
    sample     int64   [M]         row of each view in the split's target arrays
and metadata {"key": ...}: a hash of the encoder weights, the sample ids and image bytes, the view count,
the seed and the augmentation config. A file whose key differs is rebuilt, never reused.

The targets of a split (:class:`HeadTargets`) stay in memory in their stored compact form (int8 fur offsets with
a per-sample scale), ~0.75 MB per sample at 128^2 x 15 points.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from animallift.atomic import atomic_output
from animallift.imaging import file_digest
from animallift.synth.groom_io import quantize_int8
from animallift.train._io import load_npz, read_image_u8
from animallift.train.resample import dequantise_offsets, resample_fur_grid, resample_strand_points

CACHE_FORMAT = "animallift-token-cache-1"


@dataclass(frozen=True)
class HeadTargets:
    """Regression targets of one split, row i = dataset sample i.

    vertices float32 [n,N,3] metres; fur_q int8 [n,Hf,Wf,S-1,3] with fur_scale float32 [n,3] (metres per unit);
    density float32 [n,Hf,Wf]; mask bool [n,Hf,Wf]; species int64 [n], index into the species list given to
    load_head_targets (-1: not in it)."""

    vertices: np.ndarray
    fur_q: np.ndarray
    fur_scale: np.ndarray
    density: np.ndarray
    mask: np.ndarray
    species: np.ndarray

    def __len__(self) -> int:
        return int(self.vertices.shape[0])

    def batch(self, rows: np.ndarray) -> dict[str, torch.Tensor]:
        """Rows -> the head-loss batch: vertices [B,N,3], fur_offsets [B,Hf,Wf,S-1,3] metres, fur_density,
        fur_mask [B,Hf,Wf]."""
        q = torch.from_numpy(self.fur_q[rows]).float()
        scale = torch.from_numpy(self.fur_scale[rows]).view(-1, 1, 1, 1, 3)
        out = {"vertices": torch.from_numpy(self.vertices[rows]),
               "fur_offsets": q * scale,
               "fur_density": torch.from_numpy(self.density[rows]),
               "fur_mask": torch.from_numpy(self.mask[rows])}
        species = self.species[rows]
        if (species >= 0).all():
            out["species"] = torch.from_numpy(species)
        return out


def load_head_targets(ds, progress: bool = False, species: list[str] | tuple[str, ...] = ()) -> HeadTargets:
    """Targets of every sample of an AnimalDataset, at its TargetSpec's fur resolution and strand points;
    ``species`` orders the species labels."""
    from tqdm import tqdm

    spec = ds.spec
    names = list(species)
    labels = np.array([names.index(r.get("species")) if r.get("species") in names else -1 for r in ds.records],
                      dtype=np.int64)
    verts, qs, scales, dens, masks = [], [], [], [], []
    for rec in tqdm(ds.records, desc=f"targets {ds.split}", disable=not progress, dynamic_ncols=True):
        folder = ds.root / "samples" / rec["id"]
        geo = load_npz(folder / "geometry.npz", ("vertices",), "geometry")
        fur = load_npz(folder / "fur.npz", ("offsets_q", "offset_scale", "density", "mask"), "fur map")
        q, scale = fur["offsets_q"], np.asarray(fur["offset_scale"], np.float32).reshape(3)
        density, mask = np.asarray(fur["density"], np.float32), np.asarray(fur["mask"], bool)
        res_ok = spec.fur_res is None or mask.shape == (spec.fur_res, spec.fur_res)
        pts_ok = spec.strand_points is None or q.shape[-2] == spec.strand_points - 1
        if not (res_ok and pts_ok):
            off = dequantise_offsets(q, scale)
            if not res_ok:
                off, density, mask = resample_fur_grid(off, density, mask, (spec.fur_res, spec.fur_res))
            if not pts_ok:
                off = resample_strand_points(off, spec.strand_points)
            q, scale = quantize_int8(off, mask)
        verts.append(np.asarray(geo["vertices"], np.float32))
        qs.append(np.asarray(q, np.int8))
        scales.append(scale)
        dens.append(density)
        masks.append(mask)
    return HeadTargets(np.stack(verts), np.stack(qs), np.stack(scales).astype(np.float32),
                       np.stack(dens).astype(np.float32), np.stack(masks), labels)


def images_digest(ds) -> str:
    """sha256 over the id, image and mask bytes of every sample (a regenerated sample changes it)."""
    h = hashlib.sha256()
    for rec in ds.records:
        folder = ds.root / "samples" / rec["id"]
        h.update(rec["id"].encode())
        for name in ("image.png", "mask.png"):
            if (folder / name).is_file():
                h.update(file_digest(folder / name).encode())
    return h.hexdigest()


def module_digest(module) -> str:
    """sha256 over a module's tensors (names and float32 values)."""
    h = hashlib.sha256()
    for name, tensor in sorted(module.state_dict().items()):
        h.update(name.encode())
        h.update(tensor.detach().to("cpu", torch.float32).contiguous().numpy().tobytes())
    return h.hexdigest()


def encoder_digest(model) -> str:
    """sha256 over the encoder's tensors (float32 values): the tokens depend on nothing else of a checkpoint,
    so a head run started from another head run's result reuses its cache."""
    return module_digest(model.encoder)


def cache_key(model, ds, views: int, seed: int, augment) -> str:
    """Hash of everything the cached tokens of ``ds`` depend on: the encoder weights, the images (with their
    ids), the view count, the seed, the augmentation settings and the input resolution."""
    payload = {"format": CACHE_FORMAT, "weights": encoder_digest(model),
               "images": images_digest(ds), "image_res": ds.spec.image_res, "views": int(views), "seed": int(seed),
               "augment": dataclasses.asdict(augment) if augment is not None else None}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:24]


def view_seed(seed: int, index: int, view: int) -> int:
    """Augmentation seed of one view (view 0 of an un-augmented split is the plain render)."""
    return int(np.random.SeedSequence([int(seed), int(index), int(view), 0xFEA7]).generate_state(1)[0])


def _load_image(ds, index: int, aug_seed: int | None) -> torch.Tensor:
    """float32 [3,R,R] in [0,1] at the spec's image resolution, augmented when aug_seed is given."""
    folder = ds.root / "samples" / ds.records[index]["id"]
    img = torch.from_numpy(read_image_u8(folder / "image.png", 3)).permute(2, 0, 1).float() / 255.0
    mask_path = folder / "mask.png"
    alpha = (torch.from_numpy(read_image_u8(mask_path, 1)).permute(2, 0, 1).float() / 255.0
             if mask_path.is_file() else torch.ones(1, *img.shape[-2:]))
    res = ds.spec.image_res
    if res is not None and img.shape[-1] != res:
        aa = img.shape[-1] > res
        img = F.interpolate(img[None], size=(res, res), mode="bilinear", align_corners=False, antialias=aa)[0]
        alpha = F.interpolate(alpha[None], size=(res, res), mode="bilinear", align_corners=False, antialias=aa)[0]
    if aug_seed is not None and ds.augmenter is not None:
        img, _ = ds.augmenter(img.clamp(0, 1), alpha, aug_seed)
    return img.clamp(0, 1)


@torch.no_grad()
def encode_split(model, ds, views: int, seed: int, batch_size: int = 32, progress: bool = False,
                 device: torch.device | str = "cpu") -> tuple[torch.Tensor, torch.Tensor]:
    """(tokens float16 [n*views,L,D], sample int64 [n*views]). With ds.augmenter set every view is augmented
    (seed from view_seed); without it, views must be 1 and the plain renders are encoded."""
    from tqdm import tqdm

    if ds.augmenter is None and views != 1:
        raise ValueError("an un-augmented split has exactly one view per sample")
    was_training = model.training
    model.eval()
    jobs = [(i, v) for i in range(len(ds)) for v in range(views)]
    tokens, rows = [], []
    bar = tqdm(total=len(jobs), desc=f"encode {ds.split} x{views}", disable=not progress, dynamic_ncols=True)
    for start in range(0, len(jobs), batch_size):
        chunk = jobs[start:start + batch_size]
        imgs = torch.stack([_load_image(ds, i, view_seed(seed, i, v) if ds.augmenter is not None else None)
                            for i, v in chunk]).to(device)
        tokens.append(model.encoder(imgs)[0].to("cpu", torch.float16))
        rows.extend(i for i, _ in chunk)
        bar.update(len(chunk))
    bar.close()
    model.train(was_training)
    return torch.cat(tokens), torch.tensor(rows, dtype=torch.int64)


def cached_tokens(path: Path, key: str, build) -> tuple[torch.Tensor, torch.Tensor]:
    """The (tokens, sample) cached at ``path`` under ``key``; else ``build()``, written atomically."""
    from safetensors import safe_open
    from safetensors.torch import save_file

    path = Path(path)
    if path.is_file():
        try:
            with safe_open(str(path), "pt") as f:
                if (f.metadata() or {}).get("key") == key:
                    return f.get_tensor("tokens"), f.get_tensor("sample")
        except Exception:  # a damaged cache is rebuilt: it is derived data
            pass
    tokens, sample = build()
    with atomic_output(path) as tmp:
        save_file({"tokens": tokens.contiguous(), "sample": sample.contiguous()}, str(tmp),
                  metadata={"key": key, "format": CACHE_FORMAT})
    return tokens, sample

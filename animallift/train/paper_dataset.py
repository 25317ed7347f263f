"""Reader for the layout of the paper's released dataset, so its owners can train on it.

Layout read (what we assume, since only the folder and array names are published):

    ROOT/<animal>/dataset/<group>/          ROOT may also be an <animal> folder, a dataset/ folder or a group
        augmented_images/   *.png|*.jpg|*.jpeg   input photos/renders, RGB or RGBA (alpha -> image_mask)
        textures/           *.png|*.jpg|*.jpeg   canonical UV textures (any square size; resized to the config's)
        shapes/             *.obj (``v x y z`` lines) | *.npy [N,3] | *.npz (``vertices``)   canonical meshes
        hair_maps_single_512_uvlocal/  *.npz with
            hair_offsets_local_q  int8 [H,W,S−1,3]   root-relative offsets in the root's local frame, quantised
            offset_scale          float32 [3]        metres per unit, per local axis
            density | hair_density (optional) float [H,W]   child strands per guide (default: 0)
            mask | hair_mask | valid (optional)  bool [H,W]  occupied cells (default: cells with any offset ≠ 0)

Pairing: inside one group, the files of each folder are put in natural sort order ("2" before "10") and the
i-th texture, shape and hair map form target i. ``augmented_images`` holds either one image per target (paired
the same way) or k images per target — then images i·k … i·k+k−1 (consecutive in natural order) all show target i.

Frame: offsets are stored in the root's local frame (columns t = ∂p/∂u, b = n × t, n = normal; see
``frames``). With ``frames="mesh"`` (default) they are rotated into the canonical frame with frames computed on
each sample's own canonical mesh, using the faces and UV layout of this project's template — this needs the
shapes in this project's topology (vertex count and UV layout), which a TopologyMismatchError enforces. With
``frames="none"`` the offsets stay local (for inspection, or for a model trained on local offsets).
The paper's own template (SMAL-derived, 3,889 vertices) differs from ours, so its data must be re-targeted to
this template's topology and UV layout before training; this reader does not do that re-targeting.

Splits: the layout has none, so groups (the paper splits at breed level; a group is taken to be a breed) are
shuffled with ``seed`` and cut by ``fractions`` into train/val/test — no group in two splits.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from torch.utils.data import Dataset

from animallift.errors import InputError, TopologyMismatchError
from animallift.train._io import load_npz, read_image_u8
from animallift.train.dataset import SPLITS, make_sample
from animallift.train.frames import cell_frames, local_to_canonical, uv_cell_lookup
from animallift.train.resample import dequantise_offsets
from animallift.train.spec import TargetSpec

FOLDERS = ("augmented_images", "textures", "shapes", "hair_maps_single_512_uvlocal")
IMAGE_EXT = (".png", ".jpg", ".jpeg")
SHAPE_EXT = (".obj", ".npy", ".npz")
_DENSITY_KEYS = ("density", "hair_density")
_MASK_KEYS = ("mask", "hair_mask", "valid")


def natural_key(name: str):
    """Sort key that orders embedded integers by value: a2 < a10."""
    return [(0, int(tok), "") if tok.isdigit() else (1, 0, tok.lower()) for tok in re.split(r"(\d+)", name) if tok]


def _files(folder: Path, exts: tuple[str, ...]) -> list[Path]:
    return sorted((p for p in folder.iterdir() if p.is_file() and not p.name.startswith(".")
                   and p.suffix.lower() in exts), key=lambda p: natural_key(p.name))


def find_groups(root: Path) -> list[Path]:
    """Group folders (holding all four sub-folders) at ROOT, ROOT/*, ROOT/dataset/* or ROOT/*/dataset/*."""
    candidates = [root, *root.glob("*"), *root.glob("dataset/*"), *root.glob("*/dataset/*")]
    groups = {p.resolve() for p in candidates if p.is_dir() and all((p / f).is_dir() for f in FOLDERS)}
    return sorted(groups, key=lambda p: natural_key(str(p)))


def read_shape(path: Path) -> np.ndarray:
    """Canonical mesh vertices float32 [N,3] from .obj (v lines), .npy or .npz (``vertices``)."""
    suffix = path.suffix.lower()
    if suffix == ".obj":
        verts = [line.split()[1:4] for line in path.read_text(encoding="utf-8", errors="replace").splitlines()
                 if line.startswith("v ")]
        arr = np.asarray(verts, dtype=np.float32)
    elif suffix == ".npy":
        arr = np.load(path, allow_pickle=False)
    else:
        arr = load_npz(path, ("vertices",), "shape")["vertices"]
    arr = np.asarray(arr, dtype=np.float32)
    if arr.ndim != 2 or arr.shape[1] != 3 or not len(arr):
        raise InputError(f"shape {path} holds {arr.shape}, expected vertices [N,3]")
    return arr


def _optional(data, keys):
    for k in keys:
        if k in data.files:
            return data[k]
    return None


class PaperDataset(Dataset):
    """Samples of the paper's released layout, as the same batch dicts as :class:`AnimalDataset`.

    ``PaperDataset(root, split=None, spec=TargetSpec(...), template=None, frames="mesh", fractions=(0.8, 0.1,
    0.1), seed=0, augmenter=None)``; ``ds.load(i, aug_seed)`` augments like AnimalDataset.
    """

    def __init__(self, root: str | Path, split: str | None = None, spec: TargetSpec | None = None, template=None,
                 frames: str = "mesh", fractions: tuple[float, float, float] = (0.8, 0.1, 0.1), seed: int = 0,
                 augmenter=None):
        self.root = Path(root)
        self.spec = spec or TargetSpec()
        self.augmenter = augmenter
        if frames not in ("mesh", "none"):
            raise InputError(f"frames must be 'mesh' or 'none', got {frames!r}")
        if split is not None and split not in SPLITS:
            raise InputError(f"unknown split '{split}'; use one of {', '.join(SPLITS)}")
        self.frames = frames
        groups = find_groups(self.root)
        if not groups:
            raise InputError(f"no group folder with {', '.join(FOLDERS)} under {self.root}; point --data at "
                             "<animal>/dataset/<group>, <animal>/dataset, <animal> or their parent")
        self.group_split = self._assign_splits(groups, fractions, seed)
        chosen = [g for g in groups if split is None or self.group_split[str(g)] == split]
        self.items: list[tuple[Path, Path, Path, Path]] = []
        for g in chosen:
            self.items.extend(self._pair(g))
        if not self.items:
            raise InputError(f"no samples for split '{split}' under {self.root} ({len(groups)} groups); "
                             "use split=None or more groups")
        self.template = template
        if frames == "mesh":
            if self.template is None:
                from animallift.canon.template import load_template

                self.template = load_template()
        self._lookup: dict[int, tuple] = {}

    @staticmethod
    def _assign_splits(groups: list[Path], fractions, seed: int) -> dict[str, str]:
        order = np.random.default_rng(seed).permutation(len(groups))
        cuts = np.cumsum(np.asarray(fractions, dtype=np.float64) / float(sum(fractions))) * len(groups)
        out = {}
        for rank, gi in enumerate(order):
            out[str(groups[gi])] = SPLITS[min(int(np.searchsorted(cuts, rank, side="right")), len(SPLITS) - 1)]
        return out

    def _pair(self, group: Path):
        images = _files(group / FOLDERS[0], IMAGE_EXT)
        textures = _files(group / FOLDERS[1], IMAGE_EXT)
        shapes = _files(group / FOLDERS[2], SHAPE_EXT)
        hair = _files(group / FOLDERS[3], (".npz",))
        n = len(textures)
        if not (len(shapes) == len(hair) == n):
            raise InputError(f"{group}: {n} textures, {len(shapes)} shapes, {len(hair)} hair maps; every target "
                             "needs one of each (paired by natural sort order)")
        if n == 0:
            return []
        if len(images) % n:
            raise InputError(f"{group}: {len(images)} augmented images for {n} targets; expected a multiple of {n}")
        k = len(images) // n
        return [(images[j], textures[j // k], shapes[j // k], hair[j // k]) for j in range(len(images))]

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, index: int) -> dict:
        return self.load(index, None)

    def _frames(self, vertices: np.ndarray, res: int) -> np.ndarray:
        t = self.template
        if len(vertices) != len(t.vertices):
            raise TopologyMismatchError(
                f"paper shapes have {len(vertices)} vertices, this template has {len(t.vertices)}; re-target the "
                "data to this project's topology, or read it with frames='none' for inspection")
        if res not in self._lookup:  # rasterising the UV layout depends on topology only: once per grid size
            self._lookup[res] = uv_cell_lookup(np.asarray(t.uv), np.asarray(t.uv_faces), res)
        frames, _ = cell_frames(vertices, np.asarray(t.faces), np.asarray(t.uv), np.asarray(t.uv_faces), res,
                                lookup=self._lookup[res])
        return frames

    def load(self, index: int, aug_seed: int | None) -> dict:
        image_path, texture_path, shape_path, hair_path = self.items[index]
        rgba = read_image_u8(image_path)
        image = read_image_u8(image_path, 3)
        mask = rgba[:, :, 3] if rgba.shape[2] == 4 else None
        texture = read_image_u8(texture_path, 3)
        vertices = read_shape(shape_path)
        try:
            with np.load(hair_path, allow_pickle=False) as data:
                if "hair_offsets_local_q" not in data.files or "offset_scale" not in data.files:
                    raise InputError(f"hair map {hair_path} lacks hair_offsets_local_q / offset_scale")
                q = data["hair_offsets_local_q"]
                scale = data["offset_scale"]
                density = _optional(data, _DENSITY_KEYS)
                fur_mask = _optional(data, _MASK_KEYS)
        except ValueError as exc:
            raise InputError(f"hair map {hair_path} cannot be read without pickle ({exc})") from None
        if q.ndim != 4 or q.shape[-1] != 3 or q.shape[0] != q.shape[1]:
            raise InputError(f"hair map {hair_path}: hair_offsets_local_q has shape {q.shape}, expected [H,H,S-1,3]")
        offsets = dequantise_offsets(q, scale)
        res = q.shape[0]
        fur_mask = (np.abs(q).sum((-1, -2)) > 0) if fur_mask is None else np.asarray(fur_mask, dtype=bool)
        density = np.zeros((res, res), np.float32) if density is None else np.asarray(density, np.float32)
        if self.frames == "mesh":
            offsets = local_to_canonical(offsets, self._frames(vertices, res))
        offsets = np.where(fur_mask[:, :, None, None], offsets, 0.0).astype(np.float32)
        density = np.where(fur_mask, density, 0.0).astype(np.float32)
        aug = self.augmenter if aug_seed is not None else None
        return make_sample(image, mask, texture, vertices, None, offsets, density, fur_mask, self.spec, index,
                           aug, aug_seed)

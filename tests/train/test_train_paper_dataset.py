"""Reader of the paper's released layout, on a fixture this test writes: natural-sort pairing, k images per
target, int8 local offsets rotated into the canonical frame with per-cell surface frames."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import torch

from animallift.errors import InputError, TopologyMismatchError
from animallift.train._io import write_image_u8
from animallift.train.frames import cell_frames
from animallift.train.paper_dataset import FOLDERS, PaperDataset, natural_key
from animallift.train.spec import TargetSpec

RES = 16        # hair-map grid
S = 5           # points per strand


@dataclass
class CylinderTemplate:
    """Half cylinder, radius 0.2 m along +Y: p(u, v) = (r cos πu, L(v − 0.5), r sin πu), uv = (u, v).
    Faces wound so normals point outward. Analytic frame: t = (−sin πu, 0, cos πu), n = (cos πu, 0, sin πu)."""

    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray
    uv_faces: np.ndarray
    digest: str = "cylinder"


def cylinder(n: int = 48) -> CylinderTemplate:
    u, v = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1), indexing="xy")
    theta = np.pi * u
    verts = np.stack([0.2 * np.cos(theta), 0.4 * (v - 0.5), 0.2 * np.sin(theta)], -1).reshape(-1, 3)
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, :-1], idx[1:, 1:]   # a=(u,v) b=(u+,v) c=(u,v+)
    faces = np.concatenate([np.stack([a, c, b], -1).reshape(-1, 3), np.stack([b, c, d], -1).reshape(-1, 3)])
    uv = np.stack([u, v], -1).reshape(-1, 2)
    return CylinderTemplate(verts.astype(np.float32), faces, uv.astype(np.float32), faces.copy())


def analytic_frames(res: int):
    u = (np.arange(res) + 0.5) / res
    theta = np.pi * np.broadcast_to(u[None, :], (res, res))
    t = np.stack([-np.sin(theta), 0 * theta, np.cos(theta)], -1)
    n = np.stack([np.cos(theta), 0 * theta, np.sin(theta)], -1)
    return np.stack([t, np.cross(n, t), n], -1)          # columns (t, b, n)


def test_cell_frames_match_the_analytic_cylinder():
    tpl = cylinder()
    frames, valid = cell_frames(tpl.vertices, tpl.faces, tpl.uv, tpl.uv_faces, RES)
    assert valid.all()
    assert np.abs(frames - analytic_frames(RES)).max() < 0.02
    assert np.allclose(np.linalg.det(frames), 1.0, atol=1e-4)   # proper rotations


def write_paper_layout(root, tpl, groups=("g2", "g10"), targets=3, images_per_target=2, seed=0):
    """<root>/cat/dataset/<group>/{augmented_images,textures,shapes,hair_maps_single_512_uvlocal}.
    Files are named so that only natural order pairs them right: t2 before t10. Target j of a group has
    strands straight out along the normal, (j + 1) cm long; its texture is flat grey level 20·(j+1); its shape
    is the cylinder scaled by 1 + 0.01 j; its images hold the target index in pixel (0,0) and the copy in (0,1)."""
    rng = np.random.default_rng(seed)
    names = [f"t{k}" for k in (2, 10, 33)][:targets]
    for g in groups:
        base = root / "cat" / "dataset" / g
        for f in FOLDERS:
            (base / f).mkdir(parents=True)
        for j, name in enumerate(names):
            write_image_u8(base / "textures" / f"{name}.png", np.full((8, 8, 3), 20 * (j + 1), np.uint8))
            np.save(base / "shapes" / f"{name}.npy", tpl.vertices * (1 + 0.01 * j))
            length = 0.01 * (j + 1)
            local = np.zeros((RES, RES, S - 1, 3), np.float32)
            local[..., 2] = np.linspace(0, length, S)[1:]
            local[..., 0] = rng.uniform(-1e-4, 1e-4)          # a little tangential noise
            scale = np.abs(local).reshape(-1, 3).max(0) / 127.0
            np.savez(base / FOLDERS[3] / f"{name}.npz",
                     hair_offsets_local_q=np.round(local / np.maximum(scale, 1e-12)).astype(np.int8),
                     offset_scale=scale.astype(np.float32), density=np.full((RES, RES), 3.0, np.float32))
            for k in range(images_per_target):
                img = np.full((12, 12, 4), 255, np.uint8)
                img[0, 0, :3], img[0, 1, :3] = j, k
                img[6:, :, 3] = 0                                 # bottom half transparent
                write_image_u8(base / "augmented_images" / f"{name}_{k}.png", img)
    return root


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    tpl = cylinder()
    return write_paper_layout(tmp_path_factory.mktemp("paper"), tpl), tpl


def test_natural_sort():
    assert sorted(["t10", "t2", "t1"], key=natural_key) == ["t1", "t2", "t10"]


def test_pairing_by_natural_order(paper):
    root, tpl = paper
    ds = PaperDataset(root, None, template=tpl)
    assert len(ds) == 2 * 3 * 2
    for i in range(len(ds)):
        s = ds[i]
        j, k = int(round(float(s["image"][0, 0, 0]) * 255)), int(round(float(s["image"][0, 0, 1]) * 255))
        assert k == i % 2 and j == (i // 2) % 3
        assert abs(float(s["texture"].mean()) * 255 - 20 * (j + 1)) < 0.5
        assert torch.allclose(s["vertices"], torch.from_numpy(tpl.vertices) * (1 + 0.01 * j), atol=1e-6)
        assert float(s["image_mask"][0, :6].min()) == 1.0 and float(s["image_mask"][0, 6:].max()) == 0.0


def test_local_offsets_become_canonical(paper):
    root, tpl = paper
    ds = PaperDataset(root, None, template=tpl)
    s = ds[2]                                                # target j = 1: 2 cm along the outward normal
    normal = torch.from_numpy(analytic_frames(RES)[..., 2]).float()
    tips = s["fur_offsets"][:, :, -1]
    assert torch.allclose(tips, 0.02 * normal, atol=0.02 * 0.03)
    assert bool(s["fur_mask"].all()) and torch.allclose(s["fur_density"], torch.tensor(3.0))
    local = PaperDataset(root, None, template=tpl, frames="none")[2]["fur_offsets"][:, :, -1]
    assert torch.allclose(local[..., 2], torch.tensor(0.02), atol=1e-4)


def test_resampled_to_model_grid(paper):
    root, tpl = paper
    s = PaperDataset(root, None, template=tpl, spec=TargetSpec(texture_res=4, fur_res=8, strand_points=3))[0]
    assert s["texture"].shape == (3, 4, 4) and s["fur_offsets"].shape == (8, 8, 2, 3)


def test_group_level_splits(paper):
    root, tpl = paper
    ds = PaperDataset(root, None, template=tpl, fractions=(0.5, 0.5, 0.0), seed=3)
    train = PaperDataset(root, "train", template=tpl, fractions=(0.5, 0.5, 0.0), seed=3)
    val = PaperDataset(root, "val", template=tpl, fractions=(0.5, 0.5, 0.0), seed=3)
    assert len(train) == len(val) == len(ds) // 2
    assert {p[0].parent.parent for p in train.items}.isdisjoint({p[0].parent.parent for p in val.items})


def test_errors(tmp_path, paper):
    root, tpl = paper
    with pytest.raises(InputError, match="no group folder"):
        PaperDataset(tmp_path, None, template=tpl)
    small = CylinderTemplate(tpl.vertices[:10], tpl.faces[:2], tpl.uv[:10], tpl.uv_faces[:2])
    with pytest.raises(TopologyMismatchError, match="re-target"):
        PaperDataset(root, None, template=small)[0]
    (root / "cat" / "dataset" / "g2" / "textures" / "t99.png").write_bytes(b"")
    try:
        with pytest.raises(InputError, match="4 textures, 3 shapes"):
            PaperDataset(root, None, template=tpl)
    finally:
        (root / "cat" / "dataset" / "g2" / "textures" / "t99.png").unlink()

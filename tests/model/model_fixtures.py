"""Plain helpers of the model tests (a module of its own: `from conftest import` clashes across test folders)."""

from pathlib import Path

import numpy as np
import torch

from animallift.model import TemplateArrays

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def icosphere_template(subdivisions: int = 1, digest: str = "icosphere-test") -> TemplateArrays:
    import trimesh
    ico = trimesh.creation.icosphere(subdivisions=subdivisions)
    return TemplateArrays(np.asarray(ico.vertices, np.float32) * 0.3, np.asarray(ico.faces, np.int64), digest)


def make_batch(cfg, template, b: int = 2, seed: int = 0) -> dict:
    g = torch.Generator().manual_seed(seed)
    n = len(template.vertices)
    ht, hf, s = cfg.autoencoder.resolution, cfg.fur.grid, cfg.fur.strand_points
    r = cfg.image_size
    verts = torch.as_tensor(template.vertices)[None] + 0.01 * torch.randn(b, n, 3, generator=g)
    mask = torch.rand(b, hf, hf, generator=g) > 0.5
    return {
        "image": torch.rand(b, 3, r, r, generator=g),
        "vertices": verts,
        "texture": torch.rand(b, 3, ht, ht, generator=g),
        "uv_mask": torch.rand(1, 1, ht, ht, generator=g) > 0.3,
        "fur_offsets": 0.01 * torch.randn(b, hf, hf, s - 1, 3, generator=g) * mask[..., None, None],
        "fur_density": torch.rand(b, hf, hf, generator=g) * mask,
        "fur_mask": mask,
    }

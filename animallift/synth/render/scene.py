"""Plain data types of the renderer: strands, render settings and the render result."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from .shading import HairShading
from .strands import StrandRaster


@dataclass
class Strands:
    """Explicit hair strands in the canonical frame (+X forward, +Y left, +Z up, metres).

    points: float [M,P,3], point 0 is the root (on the surface). colors: sRGB in [0,1], [M,3] per strand or
    [M,P,3] per point (e.g. root→tip gradient). widths: metres, [M] or [M,P]. root_normals: unit surface normal
    at each root [M,3]; None → the renderer uses the normal of the mesh vertex nearest to each root.
    """

    points: np.ndarray | torch.Tensor
    colors: np.ndarray | torch.Tensor
    widths: np.ndarray | torch.Tensor | float
    root_normals: np.ndarray | torch.Tensor | None = None

    def tensors(self):
        """(points [M,P,3], colors, widths [M] or [M,P], root normals [M,3] or None) as float32 torch tensors."""
        pts = torch.as_tensor(np.asarray(self.points) if not torch.is_tensor(self.points) else self.points,
                              dtype=torch.float32)
        m = pts.shape[0]
        col = torch.as_tensor(np.asarray(self.colors) if not torch.is_tensor(self.colors) else self.colors,
                              dtype=torch.float32)
        if col.dim() == 1:
            col = col[None].expand(m, 3)
        wid = self.widths
        if isinstance(wid, (int, float)):
            wid = torch.full((m,), float(wid))
        wid = torch.as_tensor(np.asarray(wid) if not torch.is_tensor(wid) else wid, dtype=torch.float32)
        nrm = None
        if self.root_normals is not None:
            nrm = torch.as_tensor(np.asarray(self.root_normals) if not torch.is_tensor(self.root_normals)
                                  else self.root_normals, dtype=torch.float32)
            nrm = nrm / nrm.norm(dim=1, keepdim=True).clamp(min=1e-9)
        return pts, col, wid, nrm


@dataclass(frozen=True)
class RenderConfig:
    """Renderer settings.

    res: output size (square). ssaa: supersampling factor (the scene is drawn at res·ssaa and box-filtered).
    shadow_res: key-light shadow-map size. mesh_under_fur: albedo multiplier of the mesh when strands are drawn
    over it (the mesh stands for the dense under-coat, which is darker than the tips). grain: std of the sensor
    noise added to the final sRGB image (0 = none).
    """

    res: int = 256
    ssaa: int = 2
    shadow_res: int = 256
    mesh_under_fur: float = 0.8
    grain: float = 0.008
    contact_height: float = 0.12
    """metres: geometry this close to the ground casts the dark contact shadow"""
    ao_strength: float = 0.55
    """screen-space ambient occlusion of the mesh: how dark a pixel deeper than its surroundings gets (0 = off)"""
    ao_radius: float = 0.04
    """fraction of the image over which the AO compares depths"""
    dof_blur_px: tuple[float, float] = (0.0, 0.0)
    """background blur (depth of field), Gaussian sigma in output pixels, drawn per render from the seed"""
    jpeg_quality: tuple[int, int] = (0, 0)
    """JPEG round trip of the final image, quality drawn per render from the seed ((0, 0) = none)"""
    strand: StrandRaster = field(default_factory=StrandRaster)
    hair: HairShading = field(default_factory=HairShading)


@dataclass
class RenderResult:
    """rgb: float32 [R,R,3] sRGB in [0,1]; mask: float32 [R,R] animal alpha in [0,1] (mesh ∪ fur coverage);
    depth: float32 [R,R] camera depth of the mesh in metres (inf where no mesh is visible)."""

    rgb: np.ndarray
    mask: np.ndarray
    depth: np.ndarray

    def rgb_uint8(self) -> np.ndarray:
        return np.clip(np.rint(self.rgb * 255.0), 0, 255).astype(np.uint8)

    def mask_uint8(self) -> np.ndarray:
        return np.clip(np.rint(self.mask * 255.0), 0, 255).astype(np.uint8)

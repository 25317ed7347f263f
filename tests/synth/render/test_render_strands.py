"""Strand drawing: coverage ≈ width × length, depth test against the mesh, front-to-back compositing."""
import numpy as np
import pytest
import torch

from animallift.synth.render.camera import Camera
from animallift.synth.render.shading import HairShading, Lighting
from animallift.synth.render.strands import StrandRaster, render_strands

torch.set_num_threads(1)
RES = 64
CAM = Camera(0.0, 0.0, 4.0, 30.0, (0.0, 0.0, 0.0))  # at +X looking −X; image right = +Y, image down = −Z
FLAT = Lighting(key_intensity=0.0, ambient=1.0, sky_color=(1, 1, 1), ground_color=(1, 1, 1))
NO_DARK = HairShading(primary_strength=0, secondary_strength=0, root_darkening=1.0)


def _strand(x, z=0.0, y0=-0.6, y1=0.6, p=8, slope=0.0):
    """A strand in the depth plane X = x crossing the image from left to right (rising by `slope` per unit)."""
    y = np.linspace(y0, y1, p)
    return np.stack([np.full(p, x), y, z + slope * y], 1)


def _draw(points, colors, widths, mesh_depth=None, cfg=StrandRaster()):
    pts = torch.tensor(np.asarray(points), dtype=torch.float32)
    m, p = pts.shape[:2]
    depth = torch.full((RES, RES), float("inf")) if mesh_depth is None else mesh_depth
    nrm = torch.tensor([[1.0, 0.0, 0.0]]).expand(m, 3)
    return render_strands(pts, torch.tensor(colors, dtype=torch.float32), torch.tensor(widths), nrm, CAM, RES,
                          depth, FLAT, torch.ones(m, p), NO_DARK, cfg)


@pytest.mark.parametrize("width_px", [0.8, 2.5])
@pytest.mark.parametrize("slope", [0.0, 0.6, 1.0])
def test_coverage_matches_width_times_length(width_px, slope):
    f = CAM.focal_px(RES)
    w = width_px * 4.0 / f  # metres at distance 4
    pts = _strand(0.0, slope=slope)[None]
    rgb, trans = _draw(pts, [[1.0, 1.0, 1.0]], [w])
    length_px = 1.2 * np.hypot(1.0, slope) * f / 4.0
    covered = (1 - trans).sum().item()
    # nearest-pixel splatting: a sample run split between two pixels over-counts a little (≤ ~20 %)
    assert covered == pytest.approx(width_px * length_px, rel=0.25)
    # premultiplied colour of a white strand under unit ambient equals its coverage
    assert torch.allclose(rgb[..., 0], 1 - trans, atol=1e-4)


def test_strand_behind_mesh_is_hidden():
    depth = torch.full((RES, RES), float("inf"))
    depth[:, : RES // 2] = 3.5  # an opaque surface over the left half of the image, 3.5 m away
    w = 1.5 * 4.0 / CAM.focal_px(RES)
    _, behind = _draw(_strand(-0.5)[None], [[1.0, 1.0, 1.0]], [w], depth)  # 4.5 m: behind the surface
    _, front = _draw(_strand(1.0)[None], [[1.0, 1.0, 1.0]], [w], depth)  # 3.0 m: in front
    assert (1 - behind[:, : RES // 2]).max().item() == 0.0
    assert (1 - behind[:, RES // 2 + 2:]).sum().item() > 5
    assert (1 - front[:, : RES // 2]).sum().item() > 5


def test_front_strand_composited_over_back_strand():
    w = 4.0 * 4.0 / CAM.focal_px(RES)  # 4 px wide: nearly opaque
    pts = np.stack([_strand(-0.3), _strand(0.3)])  # back strand first in the list
    rgb, trans = _draw(pts, [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]], [w, w])
    c = RES // 2
    col = rgb[c - 1: c + 2, c].mean(0)
    assert col[0] > 0.8 and col[1] < 0.15  # the near red strand hides the green one
    assert trans[c, c].item() < 0.05


def test_thin_strands_fade_instead_of_aliasing():
    f = CAM.focal_px(RES)
    thin = 0.1 * 4.0 / f  # 0.1 px: widened to min_width_px and made transparent
    _, trans = _draw(_strand(0.0)[None], [[1.0, 1.0, 1.0]], [thin])
    covered = (1 - trans).sum().item()
    assert covered == pytest.approx(0.1 * 1.2 * f / 4.0, rel=0.3)
    assert (1 - trans).max().item() < 0.3

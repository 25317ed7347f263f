"""Rasteriser: silhouette area, depth order, perspective-correct UVs, texture lookup."""
import math

import numpy as np
import pytest
import torch
import trimesh

from animallift.synth.render.camera import Camera
from animallift.synth.render.raster import interpolate, rasterize, sample_texture

torch.set_num_threads(1)


def _screen(cam, verts, res):
    xy, z = cam.project(np.asarray(verts, np.float64), res)
    return torch.from_numpy(np.concatenate([xy, z[:, None]], 1).astype(np.float32))


def _square(x, half=0.5):
    """Axis-aligned square in the plane X = x (faces the camera at +X looking −X), two triangles."""
    v = np.array([[x, -half, -half], [x, half, -half], [x, half, half], [x, -half, half]], np.float64)
    return v, np.array([[0, 1, 2], [0, 2, 3]], np.int64)


def test_sphere_silhouette_area_matches_analytic():
    res, d, r = 128, 3.0, 0.5
    m = trimesh.creation.icosphere(subdivisions=4, radius=r)
    cam = Camera(0.0, 0.0, d, 40.0, (0.0, 0.0, 0.0))
    fr = rasterize(_screen(cam, m.vertices, res), torch.from_numpy(m.faces), res, res)
    rp = cam.focal_px(res) * math.tan(math.asin(r / d))
    assert abs(fr.mask.sum().item() - math.pi * rp * rp) / (math.pi * rp * rp) < 0.02
    assert fr.depth[res // 2, res // 2].item() == pytest.approx(d - r, abs=2e-3)
    assert torch.isinf(fr.depth[0, 0]) and fr.face[0, 0].item() == -1


def test_square_area_and_chunking_is_exact():
    res, d = 64, 4.0
    cam = Camera(0.0, 0.0, d, 30.0, (0.0, 0.0, 0.0))
    v, f = _square(0.0)
    s = _screen(cam, v, res)
    a = rasterize(s, torch.from_numpy(f), res, res)
    side = cam.focal_px(res) * 1.0 / d
    assert abs(a.mask.sum().item() - side * side) <= 4 * side  # ± one pixel row around the border
    b = rasterize(s, torch.from_numpy(f), res, res, max_candidates=37)  # many tiny chunks
    assert torch.equal(a.face, b.face) and torch.equal(a.depth, b.depth)


@pytest.mark.parametrize("order", [(0, 1), (1, 0)])
def test_nearer_triangle_wins_whatever_the_order(order):
    res = 48
    cam = Camera(0.0, 0.0, 5.0, 30.0, (0.0, 0.0, 0.0))
    near_v, f = _square(0.5)
    far_v, _ = _square(-0.5, half=0.8)
    meshes = [(near_v, f), (far_v, f)]
    v = np.concatenate([meshes[order[0]][0], meshes[order[1]][0]])
    faces = np.concatenate([meshes[order[0]][1], meshes[order[1]][1] + 4])
    fr = rasterize(_screen(cam, v, res), torch.from_numpy(faces), res, res)
    near_ids = {0, 1} if order[0] == 0 else {2, 3}
    c = res // 2
    assert fr.face[c, c].item() in near_ids
    assert fr.depth[c, c].item() == pytest.approx(4.5, abs=1e-3)
    # the larger far square shows around the near one
    ring = fr.face[c, c - 12].item()  # far square spans ±13 px, near one ±10 px
    assert ring >= 0 and ring not in near_ids


def test_perspective_correct_uv_on_tilted_plane():
    res = 64
    cam = Camera(0.0, 0.0, 2.0, 50.0, (0.0, 0.0, 0.0))
    # ground-like quad tilted strongly away from the camera; uv = (y, x) mapped to [0,1]
    v = np.array([[1.0, -0.5, -0.3], [1.0, 0.5, -0.3], [-3.0, 0.5, 0.3], [-3.0, -0.5, 0.3]])
    f = np.array([[0, 1, 2], [0, 2, 3]], np.int64)
    uv = np.stack([v[:, 1] + 0.5, (v[:, 0] + 3.0) / 4.0], 1).astype(np.float32)
    uvf = f  # separate index buffers are tested below
    fr = rasterize(_screen(cam, v, res), torch.from_numpy(f), res, res)
    got = interpolate(fr, torch.from_numpy(uvf), torch.from_numpy(uv))
    pos = interpolate(fr, torch.from_numpy(f), torch.from_numpy(v.astype(np.float32)))
    m = fr.mask
    expect_v = (pos[..., 0] + 3.0) / 4.0
    assert m.sum() > 200
    assert torch.allclose(got[..., 1][m], expect_v[m], atol=2e-3)
    # the 3D point recovered from depth lies on the ray through the pixel centre
    eye, d = cam.rays(res)
    ray_pt = eye + d * (fr.depth.numpy()[..., None] / (d @ cam.rotation()[2])[..., None])
    assert np.allclose(ray_pt[m.numpy()], pos.numpy()[m.numpy()], atol=2e-3)


def test_separate_uv_faces_index_buffer():
    res = 32
    cam = Camera(0.0, 0.0, 3.0, 30.0, (0.0, 0.0, 0.0))
    v, f = _square(0.0)
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [9, 9]], np.float32)[[4, 0, 1, 2, 3]]  # uv index = pos + 1
    fr = rasterize(_screen(cam, v, res), torch.from_numpy(f), res, res)
    a = interpolate(fr, torch.from_numpy(f + 1), torch.from_numpy(uv))
    b = interpolate(fr, torch.from_numpy(f), torch.from_numpy(uv[1:]))
    assert torch.allclose(a, b)


def test_texture_lookup_follows_uv_convention():
    tex = torch.zeros((4, 8, 3))
    tex[0, 0] = torch.tensor([1.0, 0.0, 0.0])  # row 0 = top = v near 1
    tex[3, 7] = torch.tensor([0.0, 0.0, 1.0])
    uv = torch.tensor([[(0 + 0.5) / 8, 1 - (0 + 0.5) / 4], [(7 + 0.5) / 8, 1 - (3 + 0.5) / 4], [0.5, 0.5]])
    out = sample_texture(tex, uv)
    assert torch.allclose(out[0], torch.tensor([1.0, 0.0, 0.0]))
    assert torch.allclose(out[1], torch.tensor([0.0, 0.0, 1.0]))
    assert torch.allclose(out[2], torch.zeros(3))
    # halfway between two texel centres → average
    mid = sample_texture(tex, torch.tensor([[1.0 / 8, 1 - 0.5 / 4]]))
    assert torch.allclose(mid[0], torch.tensor([0.5, 0.0, 0.0]))

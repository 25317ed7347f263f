"""read_asset inverts write_asset; the fur carries rest positions and the coat colour at its roots."""
import numpy as np
import pytest
from pxr import Usd, UsdGeom

from animallift.fur.root_color import root_colors, root_colors_linear, sample_texture
from animallift.fur.surface import locate_uv, reroot, surface_points
from animallift.imaging import srgb_decode
from animallift.usd.asset import write_asset
from animallift.usd.frame import points_to_usd
from animallift.usd.read import read_asset

from usd_helpers import asset_kwargs


def test_sample_texture_hits_texel_centres_and_blends_between():
    tex = np.arange(4 * 4 * 3, dtype=np.float32).reshape(4, 4, 3) / 48.0
    centres = np.array([[(1 + 0.5) / 4, 1 - (2 + 0.5) / 4]])          # texel (row 2, col 1)
    assert np.allclose(sample_texture(tex, centres), tex[2, 1])
    between = np.array([[(1 + 1.0) / 4, 1 - (2 + 0.5) / 4]])           # halfway to col 2
    assert np.allclose(sample_texture(tex, between), 0.5 * (tex[2, 1] + tex[2, 2]))
    u8 = (tex * 255).round().astype(np.uint8)
    assert np.allclose(root_colors(u8, centres), u8[2, 1] / 255.0)


@pytest.mark.parametrize("up", ["Y", "Z"])
def test_round_trip(tmp_path, template_animal, template, up):
    from animallift.fur.strand_rebuild import rebuild_strands, root_skin_weights
    from animallift.usd.toy import toy_fur_maps
    a = template_animal
    off, den, mask = toy_fur_maps(24, 5, seed=1)
    s = rebuild_strands(template.uv_cell_lookup(24), a.vertices, a.faces, off, den, mask & template.uv_mask(24),
                        uv=a.uv, uv_faces=a.uv_faces)
    skin = root_skin_weights(s.face, s.bary, a.faces, a.skin_indices, a.skin_weights, num_joints=35)
    w = write_asset(tmp_path / "a.usdc", **asset_kwargs(a, s, skin), up_axis=up, custom_data={"species": "cat"})
    r = read_asset(w.path)
    assert r.up_axis == up and r.species == "cat"
    assert np.allclose(r.vertices, a.vertices, atol=1e-6) and np.allclose(r.joints, a.joints, atol=1e-6)
    assert np.array_equal(r.faces, a.faces) and np.array_equal(r.uv_faces, a.uv_faces) and np.allclose(r.uv, a.uv)
    assert np.array_equal(r.skin_indices, a.skin_indices) and np.allclose(r.skin_weights, a.skin_weights, atol=1e-6)
    assert np.allclose(r.strands.points, s.points, atol=1e-6) and np.array_equal(r.strands.child_count, s.child_count)
    # (face, bary) recovered from the root UV reproduce the roots
    roots = surface_points(r.vertices, r.faces, r.strands.face, r.strands.bary)
    assert np.abs(roots - s.points[:, 0]).max() < 1e-5
    assert np.array_equal(r.root_skin[0], skin[0]) and np.allclose(r.root_skin[1], skin[1], atol=1e-6)

    stage = Usd.Stage.Open(str(w.path))
    fur = UsdGeom.BasisCurves(stage.GetPrimAtPath("/Animal/Fur"))
    rest = UsdGeom.PrimvarsAPI(fur.GetPrim()).GetPrimvar("rest")
    assert rest.GetInterpolation() == "vertex"
    assert np.allclose(np.asarray(rest.Get()), points_to_usd(s.points.reshape(-1, 3), up), atol=1e-6)
    dc = fur.GetDisplayColorPrimvar()
    assert dc.GetInterpolation() == "uniform"
    # the coat colour at each root, from the texture file as written (8-bit), decoded to linear
    want = srgb_decode(root_colors(r.texture, s.root_uv))
    assert np.allclose(np.asarray(dc.Get()), want, atol=1e-6)
    assert np.allclose(np.asarray(dc.Get()), root_colors_linear(r.texture, s.root_uv), atol=1e-6)


def test_locate_uv_flags_points_off_the_charts(template):
    face, bary, found = locate_uv(template.uv, template.uv_faces, np.array([[0.999, 0.999], [-0.5, -0.5]]))
    assert not found[1] and np.allclose(bary.sum(1), 1)


def test_reroot_keeps_length_and_identity(template):
    rng = np.random.default_rng(0)
    face = rng.integers(0, len(template.faces), 50)
    bary = rng.dirichlet(np.ones(3), 50).astype(np.float32)
    roots = surface_points(template.vertices, template.faces, face, bary)
    pts = roots[:, None] + np.cumsum(rng.normal(0, 0.01, (50, 4, 3)), axis=1)
    pts = np.concatenate([roots[:, None], pts], 1).astype(np.float32)
    assert np.allclose(reroot(pts, face, bary, template.faces, template.vertices, template.vertices), pts, atol=1e-6)
    bigger = template.vertices * 1.3
    moved = reroot(pts, face, bary, template.faces, template.vertices, bigger)
    seg = lambda p: np.linalg.norm(np.diff(p, axis=1), axis=2)
    assert np.allclose(seg(moved), seg(pts), atol=1e-6)
    assert np.allclose(moved[:, 0], surface_points(bigger, template.faces, face, bary), atol=1e-6)

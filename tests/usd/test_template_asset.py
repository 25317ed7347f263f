"""The real canonical template through strand rebuild and USD export (the path the pipeline takes)."""
import numpy as np
import pytest
from pxr import Usd, UsdSkel

from animallift.canon.lbs import lbs_np
from animallift.fur.strand_rebuild import rebuild_strands, root_skin_weights
from animallift.fur.uv_lookup import uv_cell_lookup
from animallift.usd.asset import write_asset
from animallift.usd.toy import toy_fur_maps
from animallift.usd.validate import validate_asset

RES, S = 48, 8


@pytest.fixture(scope="module")
def fur(template):
    offsets, density, mask = toy_fur_maps(RES, S, seed=3)
    strands = rebuild_strands(template.uv_cell_lookup(RES), template.vertices, template.faces, offsets, density,
                              mask & template.uv_mask(RES), uv=template.uv, uv_faces=template.uv_faces)
    skin = root_skin_weights(strands.face, strands.bary, template.faces, template.skin_indices,
                             template.skin_weights, num_joints=35)
    return strands, skin


def test_template_lookup_agrees_with_the_reference_rasteriser(template):
    face, bary, valid = template.uv_cell_lookup(RES)
    ref_face, ref_bary, ref_valid = uv_cell_lookup(template.uv, template.uv_faces, RES)
    assert (valid == ref_valid).mean() > 0.99
    both = valid & ref_valid
    # the same texel must land on the same surface point (face ids may differ on shared edges)
    p = np.einsum("rck,rckd->rcd", bary, template.vertices[template.faces[np.maximum(face, 0)]])
    q = np.einsum("rck,rckd->rcd", ref_bary, template.vertices[template.faces[np.maximum(ref_face, 0)]])
    assert np.linalg.norm(p - q, axis=-1)[both].max() < 1e-4


def test_template_asset_is_clean_and_skins_like_lbs(tmp_path, template, fur):
    strands, skin = fur
    assert len(strands) > 500
    pose = np.zeros((2, 35, 3))
    pose[1, 25:32, 2] = 0.25                   # curl the tail
    pose[1, 7, 1] = -0.4                       # lift a front leg
    w = write_asset(tmp_path / "template.usdc", vertices=template.vertices, faces=template.faces, uv=template.uv,
                    uv_faces=template.uv_faces, joints=template.joints, skin_indices=template.skin_indices,
                    skin_weights=template.skin_weights, texture=np.full((32, 32, 3), 0.6, np.float32),
                    normals=template.vertex_normals(), strands=strands, root_skin=skin, pose=pose)
    assert validate_asset(w.path, expect_targets=("Body", "Fur")) == []
    stage = Usd.Stage.Open(str(w.path))
    assert UsdSkel.BakeSkinning(stage.Traverse())
    got = np.array(stage.GetPrimAtPath("/Animal/Body").GetAttribute("points").Get(2))
    want = lbs_np(template.vertices, template.dense_weights(), template.joints, pose[1])
    c = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], dtype=np.float32)
    assert np.abs(got - want @ c.T).max() < 1e-5

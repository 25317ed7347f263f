"""Real-client test: the exported asset imports in Blender (bpy in its own venv: it pins numpy<2).

Build that venv once with `bash tests/usd/make_blender_venv.sh` (→ .venv-blender, ~1 GB). Run with
`pytest -m blender tests/usd/test_blender_import.py`; BLENDER_PYTHON=/path/to/python picks another interpreter.
"""
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from animallift.canon.lbs import lbs_np, sparse_to_dense_weights
from animallift.canon.skeleton import JOINT_NAMES
from animallift.usd.asset import write_asset

from animallift.fur.strand_rebuild import rebuild_strands, root_skin_weights
from animallift.usd.toy import toy_fur_maps

from usd_helpers import FUR_RES, STRAND_POINTS, asset_kwargs

pytestmark = pytest.mark.blender
ROOT = Path(__file__).resolve().parents[2]
BLENDER_PY = Path(os.environ.get("BLENDER_PYTHON", ROOT / ".venv-blender" / "bin" / "python"))
CHECK = Path(__file__).with_name("blender_check.py")


@pytest.fixture(scope="module")
def blender_python():
    if not BLENDER_PY.exists():
        pytest.skip(f"Blender venv missing at {BLENDER_PY}: run `bash tests/usd/make_blender_venv.sh` to build it")
    return BLENDER_PY


def _import_in_blender(blender_python, asset, out, frames=(1, 5)):
    proc = subprocess.run([str(blender_python), str(CHECK), str(asset), str(out), *map(str, frames)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(out.read_text())


@pytest.mark.parametrize("body, suffix", [("toy", ".usdc"), ("toy", ".usdz"), ("template", ".usdc")])
def test_blender_imports_rig_mesh_material_and_hair(request, tmp_path, blender_python, tail_wag, body, suffix):
    if body == "toy":
        animal, strands, root_skin = (request.getfixturevalue(n) for n in ("animal", "strands", "root_skin"))
    else:
        animal = request.getfixturevalue("template_animal")
        offsets, density, mask = toy_fur_maps(FUR_RES, STRAND_POINTS, seed=0)
        lookup = request.getfixturevalue("template").uv_cell_lookup(FUR_RES)   # the template's own lookup
        strands = rebuild_strands(lookup, animal.vertices, animal.faces, offsets, density, mask,
                                  uv=animal.uv, uv_faces=animal.uv_faces)
        root_skin = root_skin_weights(strands.face, strands.bary, animal.faces, animal.skin_indices,
                                      animal.skin_weights, num_joints=35)
    pose, trans = tail_wag
    w = write_asset(tmp_path / f"cat{suffix}", **asset_kwargs(animal, strands, root_skin), pose=pose, trans=trans)
    rep = _import_in_blender(blender_python, w.path, tmp_path / "report.json")
    types = {o["name"]: o["type"] for o in rep["objects"]}
    # an armature with the 35 SMAL bones, named by joint (path leaf)
    assert sorted(b for b, _ in rep["bones"]) == sorted(JOINT_NAMES)
    assert dict(rep["bones"])["Tail2"] == "Tail1" and rep["action"] is not None
    # the mesh, deformed by that armature
    body = rep["body"]
    assert body["vertices"] == len(animal.vertices)
    assert ["ARMATURE", rep["armature"]] in body["modifiers"]
    assert body["uv_layers"] == ["st"] and body["materials"] == ["BodyMat"]
    f1, f5 = np.array(body["frames"]["1"]), np.array(body["frames"]["5"])
    assert np.abs(f5 - f1).max() > 0.05
    # Blender's world is Z-up = our canonical frame: its skinning must equal lbs_np on the rest mesh
    dense = sparse_to_dense_weights(animal.skin_indices, animal.skin_weights)
    for frame, got in ((1, f1), (5, f5)):
        want = lbs_np(animal.vertices, dense, animal.joints, pose[frame - 1], trans[frame - 1])
        assert np.abs(got - want).max() < 1e-5, frame   # measured 6e-8
    # the textured material: an image texture node, with an existing (or packed) file, feeding the shader
    tex = [n for n in body["material_nodes"] if n["type"] == "TEX_IMAGE"]
    assert tex and tex[0]["exists"] and tex[0]["linked"] and tex[0]["size"] == list(animal.texture.shape[1::-1])
    # a hair curves object with the root-UV attribute
    hair = rep["hair"]
    assert types[hair["name"]] == "CURVES"
    assert hair["curves"] == len(strands) and hair["points"] == len(strands) * STRAND_POINTS
    assert hair["attributes"]["surface_uv_coordinate"] == ["CURVE", "FLOAT2"]
    assert hair["attributes"]["child_count"][0] == "CURVE"
    assert np.allclose(hair["root_uv_first"], strands.root_uv[0], atol=1e-6)
    assert hair["radius_range"][1] == pytest.approx(strands.widths.max() / 2, rel=1e-3)  # radius = width / 2

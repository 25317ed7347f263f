"""`pipeline animate` and `pipeline pose`: new asset dirs whose USD animation skins body and fur together
(usd-core's UsdSkel.BakeSkinning is the reference), inputs untouched, bad pose files rejected in one line."""
import json
import re
import shutil

import numpy as np
import pytest
from pxr import Usd, UsdSkel

from animallift.anim.gaits import gait_period
from animallift.anim.rig import Rig
from animallift.usd.read import read_asset
from animallift.usd.skin_check import bake_and_measure
from animallift.usd.validate import validate_asset

from asset_fixtures import snapshot


def _check_follow(layer, frames):
    stage = Usd.Stage.Open(str(layer))
    assert stage.GetStartTimeCode() == 1 and stage.GetEndTimeCode() == frames
    assert stage.GetTimeCodesPerSecond() == 24
    src = UsdSkel.BindingAPI(stage.GetPrimAtPath("/Animal/Skel")).GetAnimationSourceRel().GetTargets()
    assert len(src) == 1 and stage.GetPrimAtPath(src[0]).IsA(UsdSkel.Animation)
    assert validate_asset(layer, expect_targets=("Body", "Fur")) == []
    check = bake_and_measure(layer)                        # the middle frame
    assert check.time == float((1 + frames) // 2)
    assert check.body_moved > 0.05                          # the body really moves
    assert check.percentile(99) < 1e-3                      # fur roots stay on the skinned surface (1 mm)
    return check


def test_animate_walk(tmp_path, asset_dir, cli):
    before = snapshot(asset_dir)
    code, out, err = cli("animate", asset_dir, "--clip", "walk", "-o", tmp_path / "walk")
    assert code == 0, err
    layer = tmp_path / "walk" / "animal.usdc"
    frames = int(re.search(r"walk\s+(\d+) frames", out).group(1))
    # two cycles of a walk whose period follows this body's legs (1.0 s for the 0.43 m template legs)
    rig = Rig.from_sparse(*[getattr(read_asset(asset_dir / "animal.usdc"), k)
                            for k in ("vertices", "joints", "skin_indices", "skin_weights")])
    assert frames == round(2 * gait_period("walk", rig) * 24) and layer.is_file()
    check = _check_follow(layer, frames)
    print(f"walk: body moved {check.body_moved:.3f} m, root distance p50 {check.percentile(50):.2e} "
          f"p99 {check.percentile(99):.2e} max {check.root_distance.max():.2e} m")
    assert snapshot(asset_dir) == before                    # the input is never touched
    assert json.loads((tmp_path / "walk" / "provenance.json").read_text())["clips"] == ["walk"]
    assert json.loads((tmp_path / "walk" / "asset.json").read_text())["species"] == "dog"
    # same command → same bytes
    assert cli("animate", asset_dir, "--clip", "walk", "-o", tmp_path / "again")[0] == 0
    assert (tmp_path / "again" / "animal.usdc").read_bytes() == layer.read_bytes()


def test_animate_several_clips_switch_by_variant(tmp_path, asset_dir, cli):
    code, _, err = cli("animate", asset_dir, "--clip", "trot", "--clip", "sit-down", "--seconds", "1",
                       "-o", tmp_path / "two")
    assert code == 0, err
    stage = Usd.Stage.Open(str(tmp_path / "two" / "animal.usdc"))
    vset = stage.GetDefaultPrim().GetVariantSets().GetVariantSet("clip")
    assert sorted(vset.GetVariantNames()) == ["sit_down", "trot"] and vset.GetVariantSelection() == "trot"
    rel = UsdSkel.BindingAPI(stage.GetPrimAtPath("/Animal/Skel")).GetAnimationSourceRel()
    assert [t.name for t in rel.GetTargets()] == ["trot"]
    vset.SetVariantSelection("sit_down")
    assert [t.name for t in rel.GetTargets()] == ["sit_down"]


def test_animate_in_place_keeps_the_body_on_the_spot_and_extents_follow_the_body(tmp_path, asset_dir, cli):
    from animallift.anim.clip_checks import check_clip

    assert cli("animate", asset_dir, "--clip", "trot", "-o", tmp_path / "moving")[0] == 0
    assert cli("animate", asset_dir, "--clip", "trot", "--in-place", "-o", tmp_path / "still")[0] == 0
    moving = read_asset(tmp_path / "moving" / "animal.usdc").clips[0]
    still = read_asset(tmp_path / "still" / "animal.usdc").clips[0]
    assert moving.trans[-1, 0] - moving.trans[0, 0] > 0.3                  # root motion is the default
    assert np.abs(still.trans[:, :2] - still.trans[:1, :2]).max() < 1e-6   # in place: no horizontal travel
    assert np.allclose(still.trans[:, 2], moving.trans[:, 2]) and np.array_equal(still.pose, moving.pose)
    assert json.loads((tmp_path / "still" / "provenance.json").read_text())["in_place"] is True
    for d in ("moving", "still"):
        r = check_clip(tmp_path / d / "animal.usdc", samples=200)
        assert r.extent_out == 0.0 and r.sign_flips == 0 and r.lowest > -0.005, r.row()
    stage = Usd.Stage.Open(str(tmp_path / "moving" / "animal.usdc"))
    ext = stage.GetPrimAtPath("/Animal/Body").GetAttribute("extent")
    assert ext.GetNumTimeSamples() == moving.frames                     # one extent per frame


def test_animate_list_and_errors(tmp_path, asset_dir, cli):
    code, out, _ = cli("animate", asset_dir, "--clip", "list")
    assert code == 0 and all(n in out for n in ("walk", "trot", "gallop", "idle", "sit_down", "lie_down"))
    code, _, err = cli("animate", asset_dir, "--clip", "moonwalk", "-o", tmp_path / "x")
    assert code == 2 and "unknown clip 'moonwalk'" in err and not (tmp_path / "x").exists()
    code, _, err = cli("animate", tmp_path / "nowhere", "--clip", "walk")
    assert code == 2 and "does not exist" in err
    code, _, err = cli("animate", asset_dir, "--clip", "walk", "-o", asset_dir)
    assert code == 2 and "is the input asset dir" in err


def test_pose_twelve_random_smal_poses(tmp_path, asset_dir, cli):
    rng = np.random.default_rng(7)
    poses = rng.normal(0.0, 0.3, (12, 35, 3)).astype(np.float32)
    trans = rng.normal(0.0, 0.05, (12, 3)).astype(np.float32)
    np.savez(tmp_path / "poses.npz", poses=poses, trans=trans)
    code, out, err = cli("pose", asset_dir, "--smal", tmp_path / "poses.npz", "-o", tmp_path / "posed")
    assert code == 0, err
    layer = tmp_path / "posed" / "animal.usdc"
    check = _check_follow(layer, 12)
    print(f"12 random poses: body moved {check.body_moved:.3f} m, root distance p99 {check.percentile(99):.2e} m")
    # the file's poses come back (rotation by rotation) from the layer
    from scipy.spatial.transform import Rotation
    from animallift.usd.read import read_asset
    clip = read_asset(layer).clips[0]
    assert clip.name == "poses" and clip.frames == 12
    got = Rotation.from_rotvec(clip.pose.reshape(-1, 3)).as_matrix()
    want = Rotation.from_rotvec(poses.reshape(-1, 3)).as_matrix()
    assert np.abs(got - want).max() < 1e-5 and np.abs(clip.trans - trans).max() < 1e-6


def test_pose_single_pose_and_rotation_matrices(tmp_path, asset_dir, cli):
    from scipy.spatial.transform import Rotation
    pose = np.zeros((35, 3), np.float32)
    pose[25, 2] = 0.8                                        # Tail1 yaw
    np.savez(tmp_path / "one.npz", poses=pose)
    assert cli("pose", asset_dir, "--smal", tmp_path / "one.npz", "-o", tmp_path / "one")[0] == 0
    mats = Rotation.from_rotvec(np.tile(pose, (2, 1, 1)).reshape(-1, 3)).as_matrix().reshape(2, 35, 3, 3)
    np.savez(tmp_path / "mats.npz", poses=mats)
    code, out, err = cli("pose", asset_dir, "--smal", tmp_path / "mats.npz", "--ground", "-o", tmp_path / "mats")
    assert code == 0 and "2 frames" in out, err


@pytest.mark.parametrize("arrays, message", [
    ({"pose": np.zeros((35, 3))}, "no 'poses' array .found pose"),
    ({"poses": np.zeros((4, 34, 3))}, r"shape \(4, 34, 3\), expected \[T,35,3\]"),
    ({"poses": np.full((2, 35, 3), np.nan)}, "NaN or infinite"),
    ({"poses": np.zeros((3, 35, 3)), "trans": np.zeros((2, 3))}, r"'trans' has shape \(2, 3\), expected \[3, 3\]"),
    ({"poses": np.full((1, 35, 3), 90.0)}, "expected radians"),
    ({"poses": np.full((1, 35, 3, 3), 2.0)}, "not rotation matrices"),
])
def test_pose_file_errors_are_one_line(tmp_path, asset_dir, cli, arrays, message):
    np.savez(tmp_path / "bad.npz", **arrays)
    code, _, err = cli("pose", asset_dir, "--smal", tmp_path / "bad.npz", "-o", tmp_path / "out")
    assert code == 2 and len(err.strip().splitlines()) == 1
    import re
    assert re.search(message, err), err
    assert not (tmp_path / "out").exists()


def test_pose_file_not_npz_or_pickled(tmp_path, asset_dir, cli):
    (tmp_path / "p.json").write_text("{}")
    code, _, err = cli("pose", asset_dir, "--smal", tmp_path / "p.json")
    assert code == 2 and "must be an .npz" in err
    np.savez(tmp_path / "obj.npz", poses=np.array([{"a": 1}], dtype=object))
    code, _, err = cli("pose", asset_dir, "--smal", tmp_path / "obj.npz")
    assert code == 2 and "pickled" in err
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    code, _, err = cli("pose", asset_dir, "--smal", tmp_path / "junk.npz")
    assert code == 2 and "not a readable .npz" in err


def test_a_folder_of_the_users_is_never_written_into(tmp_path, asset_dir, cli):
    """-o naming a folder that holds files of the user's (or another asset's) is refused in one line and left as it
    was; a derived dir written before (its provenance.json) is rewritten in place."""
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "asset.json").write_text("the user's own notes")
    before = snapshot(mine)
    code, _, err = cli("animate", asset_dir, "--clip", "walk", "--seconds", "0.5", "-o", mine)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "new or empty -o OUT_DIR" in err
    assert snapshot(mine) == before
    other = tmp_path / "other_run"  # another photo's `pipeline run` output: its report.json would lie
    shutil.copytree(asset_dir, other)
    code, _, err = cli("animate", asset_dir, "--clip", "walk", "--seconds", "0.5", "-o", other)
    assert code == 2 and "already holds files this command did not write" in err
    again = tmp_path / "walk"
    assert cli("animate", asset_dir, "--clip", "walk", "--seconds", "0.5", "-o", again)[0] == 0
    assert cli("animate", asset_dir, "--clip", "trot", "--seconds", "0.5", "-o", again)[0] == 0
    assert json.loads((again / "provenance.json").read_text())["clips"] == ["trot"]


def test_animate_keeps_the_photo_clip(tmp_path, cli):
    """An asset from `pipeline run` carries the `photo` clip (the pose fitted to the photo, issue 23): animate adds
    its clips beside it, binds the first new clip, and the photo pose comes back unchanged (at the new fps)."""
    from animallift.usd.animal import PHOTO_CLIP, photo_clip

    from asset_fixtures import make_asset_dir

    pose = np.zeros((35, 3), np.float32)
    pose[1, 1], pose[16, 1] = 0.2, -0.4                              # a bent spine and a front leg
    src = make_asset_dir(tmp_path / "src", clips=(photo_clip(pose, np.array([0.0, 0.0, 0.05])),))
    assert [c.name for c in read_asset(src / "animal.usdc").clips] == [PHOTO_CLIP]
    code, _, err = cli("animate", src, "--clip", "walk", "--seconds", "0.5", "--fps", "30", "-o", tmp_path / "a")
    assert code == 0, err
    out = read_asset(tmp_path / "a" / "animal.usdc")
    assert [c.name for c in out.clips] == ["walk", PHOTO_CLIP]        # the bound clip first
    photo = out.clips[1]
    assert photo.frames == 1 and photo.fps == 30
    np.testing.assert_allclose(photo.pose[0], pose, atol=1e-5)
    np.testing.assert_allclose(photo.trans[0], [0.0, 0.0, 0.05], atol=1e-6)
    stage = Usd.Stage.Open(str(tmp_path / "a" / "animal.usdc"))
    assert stage.GetDefaultPrim().GetVariantSets().GetVariantSet("clip").GetVariantSelection() == "walk"
    assert validate_asset(tmp_path / "a" / "animal.usdc", expect_targets=("Body", "Fur")) == []

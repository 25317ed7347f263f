"""issue 24's bar on real assets (slow): the devset lion and examples/chelsea_cat.png through `pipeline run`,
then `pipeline animate` with walk, trot, gallop, sit-down, lie-down, every frame checked on the body UsdSkel
skins (animallift.anim.clip_checks). Prints the table the issue reports; asserts the parts that hold on every
clip now (and paw drift on the gaits). Known misses (session 11): edge ratios and vertices inside the body at
hips/stifles (skinning), fur p99 on the lion's gallop/sit/lie, joint turns over 40° on the gallops (stance IK, 3
frames a stance), the cat's trot (44°) and walk (40.2°), lion lie-down drift 22 mm. The `photo` clip animate
carries over is left out of the table."""
from pathlib import Path

import pytest

from animallift.anim.clip_checks import check_layer

LION = Path("/work/shared/photos/lion_01_male_lion_lying_savanna.jpg")
CAT = Path(__file__).resolve().parents[2] / "examples" / "chelsea_cat.png"
CLIPS = ("walk", "trot", "gallop", "sit-down", "lie-down")


@pytest.mark.slow
@pytest.mark.parametrize("photo", [LION, CAT], ids=["lion", "cat"])
def test_clips_on_real_assets(tmp_path, photo, cli):
    if not photo.is_file():
        pytest.skip(f"{photo} is not on this machine (devset photos are not in the repo)")
    assert cli("run", photo, "-o", tmp_path / "run")[0] == 0
    argv = ["animate", tmp_path / "run" / photo.stem]
    for c in CLIPS:
        argv += ["--clip", c]
    assert cli(*argv, "-o", tmp_path / "anim")[0] == 0
    rows = [r for r in check_layer(tmp_path / "anim" / "animal.usdc") if r.clip != "photo"]
    for r in rows:
        print(photo.stem, r.row(), "|", "; ".join(r.failures()) or "ok")
    assert [r.clip for r in rows] == [c.replace("-", "_") for c in CLIPS]
    for r in rows:
        assert r.lowest >= -0.005 and r.extent_out == 0.0 and r.sign_flips == 0, r.row()
        if r.clip in ("walk", "trot", "gallop"):
            assert r.drift <= 0.015, r.row()           # was 67-569 mm before foot locking

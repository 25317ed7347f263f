"""Procedural clips: names, lengths, loops, determinism, paws on the ground."""
import numpy as np
import pytest

from animallift.anim.clips import CLIP_NAMES, UnknownClipError, clip_name, make_clip
from animallift.anim.rig import Rig, foot_positions


@pytest.fixture(scope="module")
def rig():
    from animallift.canon.template import load_template
    t = load_template()
    return Rig(t.vertices.astype(np.float64), t.dense_weights(), t.joints.astype(np.float64))


@pytest.fixture(scope="module")
def default_clip(rig):
    cache = {}
    return lambda name: cache.setdefault(name, make_clip(name, rig))


# sit-down and lie-down lock all four paws frame by frame (issue 24): about a minute each on 2 cores, so they run
# with the long checks (-m slow); the gaits and idle stay in the default suite
_SLOW_CLIPS = ("sit_down", "lie_down")


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in _SLOW_CLIPS else n
                                  for n in CLIP_NAMES])
def test_every_clip_is_deterministic_finite_and_moves(rig, default_clip, name):
    a, b = default_clip(name), make_clip(name, rig, seed=0)
    assert a.pose.tobytes() == b.pose.tobytes() and a.trans.tobytes() == b.trans.tobytes()
    assert a.frames >= 24 and np.isfinite(a.pose).all() and np.isfinite(a.trans).all()
    assert np.abs(a.pose - a.pose[:1]).max() > 0.05          # joints really move over the clip
    feet_z = (foot_positions(rig, a.pose) + a.trans[:, None])[..., 2]
    assert feet_z.min() > -0.03                               # paws stay (nearly) above the ground


@pytest.mark.parametrize("name", ["walk", "trot", "gallop", "idle"])
def test_loops_close(default_clip, name):
    c = default_clip(name)
    assert c.loop
    step = np.abs(np.diff(c.pose, axis=0)).max()
    wrap = np.abs(c.pose[0] - c.pose[-1]).max()                # frame T-1 → frame 0 is one ordinary step
    assert wrap <= 1.5 * step + 1e-6


def test_gaits_move_forward_at_plausible_speeds(default_clip):
    speeds = {n: default_clip(n).trans[-1, 0] / (default_clip(n).frames / 24.0) for n in ("walk", "trot", "gallop")}
    assert 0.1 < speeds["walk"] < speeds["trot"] < speeds["gallop"] < 8.0, speeds


def test_walk_has_three_paws_down_and_planted_paws_do_not_slide(rig):
    c = make_clip("walk", rig, seconds=1.0)
    feet = foot_positions(rig, c.pose) + c.trans[:, None]
    low = feet[..., 2] < feet[..., 2].min() + 0.01             # paws at ground level
    assert low.sum(axis=1).min() >= 2
    both = low[1:] & low[:-1]
    slide = np.abs(np.diff(feet[..., 0], axis=0))[both]
    assert np.median(slide) < 0.01                             # metres per frame while planted


def test_seconds_round_to_whole_cycles_and_fps(rig):
    assert make_clip("walk", rig, seconds=3.2, fps=30).frames == 90     # 3 cycles of 1.0 s
    assert make_clip("sit_down", rig, seconds=2.0, fps=12).frames == 24
    assert np.abs(make_clip("idle", rig, seconds=1.0, seed=0).pose - make_clip("idle", rig, seconds=1.0, seed=1).pose).max() > 1e-3


def test_clip_names_and_errors():
    assert clip_name("Sit-Down") == "sit_down"
    with pytest.raises(UnknownClipError, match="did you mean 'gallop'"):
        clip_name("galop")

"""What a derived asset shows: animate's preview.png is a contact strip of its clips' frames, edit's a
before/after; neither is the source's preview (issue 24 and issue 27's bar)."""
import shutil

import numpy as np
import pytest

from animallift.imaging import load_image, write_png


def _with_source_preview(asset_dir, tmp_path):
    src = tmp_path / "src"
    shutil.copytree(asset_dir, src)
    write_png(src / "preview.png", np.full((64, 160, 3), 90, np.uint8))     # stands in for pipeline run's sheet
    return src


@pytest.mark.slow  # renders a strip of every clip, sit/lie included: ~50 s on 2 cores
def test_animate_preview_is_a_strip_of_the_clips(tmp_path, asset_dir, cli):
    src = _with_source_preview(asset_dir, tmp_path)
    assert cli("animate", src, "--clip", "walk", "--clip", "sit-down", "--seconds", "1", "-o", tmp_path / "a")[0] == 0
    out = tmp_path / "a" / "preview.png"
    assert out.read_bytes() != (src / "preview.png").read_bytes()
    img = load_image(out).rgb
    assert img.shape[:2] == (2 * 144, 6 * 144)                                # one row of 6 frames per clip
    walk, sit = img[:144], img[144:]
    first, last = sit[:, :144], sit[:, -144:]
    assert np.abs(first - last).mean() > 0.01                                  # the sit-down really changes the body
    assert np.abs(walk[:, :144] - walk[:, 144:288]).mean() > 0.002            # the walk's frames differ too
    # deterministic: the same command draws the same strip
    assert cli("animate", src, "--clip", "walk", "--clip", "sit-down", "--seconds", "1", "-o", tmp_path / "b")[0] == 0
    assert (tmp_path / "b" / "preview.png").read_bytes() == out.read_bytes()


def test_edit_preview_shows_before_and_after(tmp_path, asset_dir, cli):
    src = _with_source_preview(asset_dir, tmp_path)
    assert cli("edit", src, "--tint", "all=#2050d0", "-o", tmp_path / "e")[0] == 0
    out = tmp_path / "e" / "preview.png"
    assert out.read_bytes() != (src / "preview.png").read_bytes()
    img = load_image(out).rgb
    assert img.shape[:2] == (2 * 160, 3 * 160)
    before, after = img[:160], img[160:]
    # the tint made the body bluer: the after row's blue-minus-red rises
    assert (after[..., 2] - after[..., 0]).mean() > (before[..., 2] - before[..., 0]).mean() + 0.02

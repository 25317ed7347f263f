"""The devset bars of issues 10 and 11, as a user meets them: all 20 real photos of ../shared/photos in ONE
`pipeline run`, then the species in each asset.json and the coat colour of each texture.

Slow (a few minutes on 2 cores) and only where the research-only devset lies beside the checkout (CI has it).
"""
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
PHOTOS = ROOT.parent / "shared" / "photos"

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not (PHOTOS / "COATS.tsv").is_file(), reason="devset ../shared/photos not here")]


@pytest.fixture(scope="module")
def devset_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("devset")
    env = {**os.environ, "OMP_NUM_THREADS": "2"}
    proc = subprocess.run([sys.executable, "-m", "animallift.cli", "run", str(PHOTOS), "-o", str(tmp / "out"),
                           "--artifacts", str(tmp / "artifacts")], cwd=ROOT, capture_output=True, text=True,
                          env=env, timeout=1800)
    assert proc.returncode == 0, proc.stderr[-2000:]
    with open(PHOTOS / "COATS.tsv") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    return tmp / "out", rows


def _texture(out: Path, stem: str) -> np.ndarray:
    from animallift.imaging import load_image

    tex = sorted((out / stem / "textures").glob("*.png"))
    assert tex, f"{stem}: no texture"
    return load_image(tex[0]).rgb


def test_species_right_for_18_of_20(devset_run):
    out, rows = devset_run
    right = [json.loads((out / Path(r["filename"]).stem / "asset.json").read_text())["species"] == r["species"]
             for r in rows]
    assert len(right) == 20 and sum(right) >= 18, sum(right)


def test_coat_colour_right_for_14_of_17_and_textures_differ(devset_run):
    from animallift.canon.template import load_template
    from animallift.photo.coat_colour import coat_class_passes, nearest_coat_class
    from animallift.photo.colour import srgb_to_lab

    out, rows = devset_run
    texs, passes = [], []
    for r in rows:
        tex = _texture(out, Path(r["filename"]).stem)
        occ = load_template().uv_mask(tex.shape[0])
        texs.append(tex[occ])
        if r["ambiguous"] == "0":
            passes.append(coat_class_passes(nearest_coat_class(np.median(srgb_to_lab(tex[occ]), axis=0)), r["coat"]))
    assert len(passes) == 17 and sum(passes) >= 14, sum(passes)
    diffs = [np.abs(texs[i] - texs[j]).mean() for i in range(len(texs)) for j in range(i + 1, len(texs))]
    assert np.mean(diffs) >= 0.08, np.mean(diffs)


def test_coat_exact_median_delta_e_and_the_wrong_species_warn(devset_run):
    """Issue 23: the salient mask + colour constancy + the breed prior on near-grey coats give 12/17 exact, 17/17
    right-or-neighbour, median ΔE00 8.96 (before: 8/17, 12.9; without the breed prior 10/17, 8.78); the two
    wrong species (spectacled bear, far black cat) come with a warning."""
    from animallift.photo.check import asset_coats

    out, _ = devset_run
    got = asset_coats(out, PHOTOS / "COATS.tsv")
    assert got["exact"] >= 12 and got["passes"] >= 14 and got["median_de00"] <= 9.0, got
    warned = {r["photo"] for r in got["rows"] if r["warnings"]}
    assert {"bear_02_spectacled_bear_sitting", "cat_02_black_cat_small_in_field"} <= warned, warned
    assert len(warned) <= 5, warned

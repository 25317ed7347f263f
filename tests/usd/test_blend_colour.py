"""The .blend of `pipeline blend` shows the albedo's colours as painted (view transform Standard, sRGB texture),
not through Blender's default AgX tone curve (runs with `pytest -m blender`; needs .venv-blender:
`bash tests/usd/make_blender_venv.sh`)."""
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from animallift.usd.asset import write_asset
from animallift.usd.blend import REPO_VENV, BlendOptions, build_blend

from usd_helpers import asset_kwargs

CHECK = Path(__file__).with_name("blend_colour_check.py")


@pytest.mark.blender
def test_the_blend_shows_the_texture_colours_as_painted(tmp_path, template_animal, template):
    python = Path(os.environ.get("ANIMALLIFT_BLENDER_PYTHON", REPO_VENV))
    if not python.exists():
        pytest.skip("Blender venv missing: run `bash tests/usd/make_blender_venv.sh`")
    from animallift.imaging import load_image

    d = tmp_path / "asset"
    write_asset(d / "animal.usdc", **asset_kwargs(template_animal, None))
    rep = build_blend(d, tmp_path / "a.blend", BlendOptions(), python=python)
    assert rep.get("view_transform") == "Standard", rep.get("view_transform")
    proc = subprocess.run([str(python), str(CHECK), str(tmp_path / "a.blend"), str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    colour = json.loads((tmp_path / "colour.json").read_text())
    assert colour["view_transform"] == "Standard" and colour["look"] == "None", colour
    assert colour["exposure"] == 0.0 and colour["gamma"] == 1.0 and colour["display_device"] == "sRGB", colour
    assert colour["textures"] and set(colour["textures"].values()) == {"sRGB"}, colour
    painted = load_image(next((d / "textures").glob("*.png"))).rgb
    shown = load_image(tmp_path / "shown.png").rgb[..., :3]
    occ = template.uv_mask(painted.shape[0])
    assert shown.shape == painted.shape and np.abs(shown - painted)[occ].max() <= 1.5 / 255   # the same texels

"""asset_ablation: each variant changes the one factor it names (texture, strands, both for the tail tuft) and
leaves the rest of the asset as it was; bench_asset_realism --ablate tables p(true species) per variant."""
import json
import sys

import numpy as np
import pytest

from bench_loader import ROOT, load_bench
from tests.anim.asset_fixtures import make_asset_dir

sys.path.insert(0, str(ROOT / "benchmarks"))


@pytest.fixture(scope="module")
def asset(tmp_path_factory):
    from animallift.usd.asset_dir import open_asset_dir

    d = make_asset_dir(tmp_path_factory.mktemp("abl") / "out" / "leo", species="lion", seed=0)
    return open_asset_dir(d)


def _lengths(strands):
    pts = np.asarray(strands.points, np.float64)
    return np.linalg.norm(np.diff(pts, axis=1), axis=2).sum(axis=1)


def _ids():
    from animallift.canon.template import load_template
    from animallift.synth import groom_fields as gf

    t = load_template()
    return t, gf


def test_each_variant_changes_only_its_factor(asset):
    from asset_ablation import _coat_texels, _strand_weight, ablate

    t, gf = _ids()
    tex = np.asarray(asset.texture, np.float32)
    coat = _coat_texels(t, tex.shape[0])
    assert ablate(asset, "base", t) is asset
    assert ablate(asset, "no_fur", t).strands is None
    u = np.asarray(ablate(asset, "uniform_texture", t).texture)
    assert np.ptp(u[coat], axis=0).max() < 1e-5 and np.abs(u[~coat] - tex[~coat]).max() == 0
    assert np.ptp(tex[coat], axis=0).max() > 0.1
    mane = _strand_weight(t, asset.strands, gf.mane_weight(t))
    grown = _lengths(ablate(asset, "mane_long", t).strands) / _lengths(asset.strands)
    assert np.allclose(grown, 1.0 + 0.6 * mane, rtol=1e-4) and grown.max() > 1.3 and grown.min() < 1.01
    d = ablate(asset, "mane_dark", t)
    assert np.array_equal(np.asarray(d.strands.points), np.asarray(asset.strands.points))
    w = gf.bake(t, tex.shape[0], gf.mane_weight(t), fill=0.0)
    from animallift.photo.colour import srgb_to_lab

    on = coat & (np.nan_to_num(w) > 0.9)
    body = coat & (np.nan_to_num(w) == 0)
    # the mane is the body's median darkened by the measured ΔL*; the body is untouched
    assert np.median(srgb_to_lab(np.asarray(d.texture)[on].astype(np.float64))[:, 0]) < \
        np.median(srgb_to_lab(tex[body].astype(np.float64))[:, 0]) - 12
    assert np.abs(np.asarray(d.texture)[body] - tex[body]).max() == 0
    tuft = ablate(asset, "tail_tuft", t)
    longer = _lengths(tuft.strands) / _lengths(asset.strands)
    assert set(np.round(np.unique(longer), 3)) <= {1.0, 3.0} and (longer > 2).any()
    with pytest.raises(ValueError, match="unknown ablation variant"):
        ablate(asset, "stripes", t)


def test_ablate_mode_tables_every_variant(tmp_path):
    bench = load_bench("bench_asset_realism")
    out = tmp_path / "out"
    make_asset_dir(out / "leo", species="lion", seed=0)
    make_asset_dir(out / "rex", species="dog", seed=1)
    js, sheet = tmp_path / "a.json", tmp_path / "a.png"
    assert bench.main([str(out), "--views", "1", "--res", "64", "--children", "200", "--ablate", "base,no_fur",
                       "--only", "leo", "--json", str(js), "--sheet", str(sheet)]) == 0
    rep = json.loads(js.read_text())
    assert list(rep["table"]) == ["leo"] and set(rep["table"]["leo"]) == {"base", "no_fur"}
    assert all(0 <= p <= 1 for p in rep["table"]["leo"].values()) and sheet.stat().st_size > 0
    assert bench.main([str(out), "--ablate", "stripes"]) == 2
    assert bench.main([str(out), "--ablate", "base", "--only", "zz"]) == 2

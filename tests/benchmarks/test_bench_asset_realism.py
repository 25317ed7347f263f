"""bench_asset_realism: every asset dir of a run folder rendered and classified, the species to name taken from a
labels TSV when the photo is known, one line and exit 2 for a folder without assets or bad views."""
import json

from bench_loader import load_bench
from tests.anim.asset_fixtures import make_asset_dir


def _bench():
    return load_bench("bench_asset_realism")


def test_renders_and_scores_every_asset_per_renderer(tmp_path):
    bench = _bench()
    out = tmp_path / "out"
    make_asset_dir(out / "rex", species="dog", seed=0)
    make_asset_dir(out / "tom", species="cat", seed=3, fur_seed=5)
    (out / "not_an_asset").mkdir()
    js, sheet = tmp_path / "r.json", tmp_path / "r.png"
    assert bench.main([str(out), "--views", "0,3", "--res", "64", "--children", "300", "--json", str(js),
                       "--sheet", str(sheet)]) == 0
    rep = json.loads(js.read_text())
    assert [(r["asset"], r["renderer"]) for r in rep["rows"]] == [
        ("rex", "ours_view0"), ("rex", "ours_view3"), ("tom", "ours_view0"), ("tom", "ours_view3")]
    assert {r["species"] for r in rep["rows"]} == {"dog", "cat"} and {r["species_from"] for r in rep["rows"]} == {"asset"}
    for s in rep["summary"].values():
        assert s["n"] == 2 and set(s["per_species"]) == {"cat", "dog"} and 0 <= s["accuracy"] <= 1
        assert 0 <= s["mean_p_true"] <= 1
    assert sheet.stat().st_size > 0
    # the same asset, the same bytes
    again = bench.render_ours(out / "rex", [0], 64, 300)[0]
    assert (again == bench.render_ours(out / "rex", [0], 64, 300)[0]).all() and again.shape == (64, 64, 3)


def test_the_photo_label_wins_over_the_built_species(tmp_path):
    bench = _bench()
    d = make_asset_dir(tmp_path / "out" / "lion_01_x", species="dog", seed=0)
    (d / "report.json").write_text(json.dumps({"image": "/photos/lion_01_x.jpg"}))
    tsv = tmp_path / "labels.tsv"
    tsv.write_text("filename\tspecies\tcoat\nlion_01_x.jpg\tlion\tgolden\n")
    assert bench.expected_species(d, bench.read_labels(tsv)) == ("lion", "label")
    assert bench.expected_species(d, {}) == ("dog", "asset")


def test_bad_input_is_one_line(tmp_path, capsys):
    bench = _bench()
    (tmp_path / "empty").mkdir()
    assert bench.main([str(tmp_path / "empty")]) == 2
    assert "holds no asset dirs" in capsys.readouterr().err
    make_asset_dir(tmp_path / "out" / "rex", species="dog", seed=0)
    assert bench.main([str(tmp_path / "out"), "--views", "7"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--views takes turntable indices 0..5" in err[0]

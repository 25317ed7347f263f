"""bench_realism: the blur diagnostic (renders and devset photos, one row per group and blur sigma) and the
accuracy by pose and framing."""
import numpy as np

from bench_loader import load_bench


def _bench():
    return load_bench("bench_realism")


def test_blur_table_rows_per_group_and_sigma(tmp_path, monkeypatch):
    from animallift.synth.datagen_io import write_image

    bench = _bench()
    rng = np.random.default_rng(0)
    # a wide photo (padded to a square, not cropped) and a dog photo: non-dog rows hold the cat alone
    write_image(tmp_path / "cat_01_test.png", rng.integers(0, 255, (40, 80, 3), dtype=np.uint8))
    write_image(tmp_path / "dog_01_test.png", rng.integers(0, 255, (64, 64, 3), dtype=np.uint8))
    monkeypatch.setattr(bench, "PHOTOS", tmp_path)
    padded = bench._devset_photos(64, "pad")
    assert [sp for sp, _ in padded] == ["cat", "dog"] and padded[0][1].shape == (64, 64, 3)
    assert np.allclose(padded[0][1][:8], 0.5, atol=0.02)  # the wide photo sits on the grey canvas

    render = rng.integers(0, 255, (64, 64, 3), dtype=np.uint8)
    table = bench.blur_table([(0, "fox", "red_fox", render, 0.0, None)], [4.0], 64)
    groups = [(r["images"], r["n"], r["blur_sigma_px"]) for r in table]
    assert groups == [("renders", 1, 0.0), ("renders", 1, 4.0), ("devset photos", 2, 0.0), ("devset photos", 2, 4.0),
                      ("devset photos, non-dog", 1, 0.0), ("devset photos, non-dog", 1, 4.0)]
    # blurring changes what the classifier sees
    r0, r4 = table[0]["mean_p_true"], table[1]["mean_p_true"]
    assert all(0.0 <= r["accuracy"] <= 1.0 for r in table) and r0 != r4


def test_blur_table_without_devset_has_render_rows_only(tmp_path, monkeypatch):
    bench = _bench()
    monkeypatch.setattr(bench, "PHOTOS", tmp_path / "missing")
    render = np.full((32, 32, 3), 128, np.uint8)
    table = bench.blur_table([(0, "cat", "tabby", render, 0.0, None)], [2.0], 32)
    assert [r["images"] for r in table] == ["renders", "renders"]


def test_group_accuracy_by_pose():
    bench = _bench()
    rows = [{"species": "cat", "predicted": "cat", "p_true": 0.9, "pose": "stand"},
            {"species": "cat", "predicted": "dog", "p_true": 0.1, "pose": "stand"},
            {"species": "lion", "predicted": "dog", "p_true": 0.2, "pose": "lie_sternal"}]
    g = bench.group_accuracy(rows, "pose")
    assert list(g) == ["lie_sternal", "stand"]
    assert g["stand"] == {"n": 2, "accuracy": 0.5, "mean_p_true": 0.5}
    assert g["lie_sternal"]["accuracy"] == 0.0 and g["lie_sternal"]["n"] == 1

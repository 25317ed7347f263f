"""The eval sheet names its columns and rows; the tables show only the columns that were measured and notes
only about those."""
import numpy as np

from animallift.evaluate.report import markdown_report, sheet_image
from animallift.evaluate.suite import EvalResult


def test_sheet_labels_columns_and_rows():
    tiles = [[np.full((40, 40, 3), 128, np.uint8)] * 3 for _ in range(2)]
    plain = sheet_image(tiles, size=40)
    labelled = sheet_image(tiles, size=40, header=["photo", "input", "view"], labels=["a.jpg  cat / tabby", "b"])
    assert labelled.shape[0] == plain.shape[0] + 14 + 2 * 14  # a header line, a label line per row
    assert (labelled[:14].max(-1) < 80).any() and (labelled[14 + 4:14 + 4 + 14, :120].max(-1) < 80).any()
    assert not (plain.max(-1) < 80).any()


def test_photo_table_shows_only_measured_columns():
    res = EvalResult(summary=[{"method": "model", "condition": "photo", "n": 1, "sample": "a.jpg", "niqe": 5.1,
                               "cat_agree": 0.5}], unavailable={"lpips": "unavailable: no weights",
                                                                "fid_clip": "unavailable: no weights"})
    md = markdown_report(res, "photos")
    assert "niqe" in md and "lpips" not in md and "unavailable" not in md.lower()
    assert "CD-L1" not in md and "L1-Hair" not in md and "NIQE" in md  # notes only about columns shown
    res.summary[0]["lpips"] = "unavailable"  # a dataset table marks the column: then its reason is listed
    assert "- `lpips`: unavailable: no weights" in markdown_report(res, "data")


def test_photo_label_names_the_recognised_species_and_breed():
    from animallift.evaluate.suite import _photo_label
    from animallift.recognize.recognition import SPECIES, Recognition

    from animallift.canon.breeds import load_breeds

    table = load_breeds()
    breeds = np.zeros(len(table), np.float32)
    k = next(i for i, b in enumerate(table) if b.species == "cat")
    breeds[k] = 1.0
    rec = Recognition(np.eye(len(SPECIES), dtype=np.float32)[SPECIES.index("cat")], breeds,
                      np.arange(5, dtype=np.int64), np.full(5, 0.2, np.float32), np.float32(0.9),
                      np.array([0, 0, 10, 10], np.int64), np.array([0, 0, 10, 10], np.float32),
                      np.zeros((10, 10), np.uint8), False, np.float32(0.25))
    label = _photo_label("a.jpg", rec)
    assert label.startswith(f"a.jpg  cat / {table[k].id}")

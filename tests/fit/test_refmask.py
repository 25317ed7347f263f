"""Hand-traced reference masks: polygon rasterisation, the photo-hash check, malformed files."""
import json

import numpy as np
import pytest

from animallift.errors import InputError
from animallift.fit.refmask import load_reference_mask, polygon_raster, read_reference
from animallift.imaging import file_digest


def test_polygon_raster_takes_pixel_centres():
    m = polygon_raster(np.array([[2, 1], [6, 1], [6, 4], [2, 4]]), 8, 6)
    assert m.sum() == 4 * 3  # columns 2..5, rows 1..3: the centres (c + .5, r + .5) inside the square
    assert m[1, 2] and m[3, 5] and not m[0, 2] and not m[1, 6] and not m[4, 3]


def _write(tmp_path, photo_bytes=b"not really a jpeg", **over):
    photo = tmp_path / "cat_99_test.jpg"
    photo.write_bytes(photo_bytes)
    d = {"photo": photo.name, "sha256": file_digest(photo), "image_size": [10, 8],
         "add": [[[0, 0], [10, 0], [10, 8], [0, 8]]], "subtract": [[[4, 2], [8, 2], [8, 6], [4, 6]]]}
    d.update(over)
    folder = tmp_path / "masks"
    folder.mkdir(exist_ok=True)
    (folder / "cat_99_test.json").write_text(json.dumps(d))
    return photo, folder


def test_add_minus_subtract(tmp_path):
    photo, folder = _write(tmp_path)
    m = load_reference_mask(folder, photo)
    assert m.shape == (8, 10) and m.dtype == bool
    assert m.sum() == 80 - 16 and not m[3, 5] and m[0, 0]


def test_missing_file_is_none(tmp_path):
    photo, folder = _write(tmp_path)
    assert load_reference_mask(folder, tmp_path / "dog_00_other.jpg") is None


def test_hash_mismatch_is_refused(tmp_path):
    photo, folder = _write(tmp_path)
    photo.write_bytes(b"an edited picture")
    with pytest.raises(InputError, match="sha256"):
        load_reference_mask(folder, photo)


def test_malformed_polygon_is_refused(tmp_path):
    photo, folder = _write(tmp_path, add=[[[0, 0], [1, 1]]])
    with pytest.raises(InputError, match="not a reference-mask file"):
        read_reference(folder / "cat_99_test.json")


def test_devset_masks_are_well_formed():
    """Every committed devset mask parses, covers a plausible share of its frame, and names its photo."""
    from pathlib import Path

    folder = Path(__file__).resolve().parents[2] / "benchmarks" / "devset_masks"
    files = sorted(folder.glob("*.json"))
    assert len(files) == 20
    for f in files:
        ref = read_reference(f)
        assert ref.photo.rsplit(".", 1)[0] == f.stem and len(ref.sha256) == 64
        share = ref.raster().mean()
        assert 0.01 < share < 0.95, (f.name, share)

"""benchmarks/photos: MANIFEST.tsv and the folder agree byte for byte (sha256), every photo has its source,
licence and view recorded, and none comes from a repository issue 22 reserves for blind evaluation."""
import csv
import hashlib
from pathlib import Path

PHOTOS = Path(__file__).resolve().parents[2] / "benchmarks" / "photos"
COLUMNS = ["filename", "species", "view_pose", "source_repo", "path_in_repo", "commit", "git_blob", "sha256",
           "original", "author_and_licence"]
SPECIES = {"dog", "cat", "fox", "wolf", "bear", "lion"}
RESERVED = {"EliSchwartz/imagenet-sample-images", "udacity/AIPND-revision", "raivathg/bear_classifier",
            "AxelSundling/rovdjur", "BVLC/caffe", "open-mmlab/mmpose", "microsoft/CameraTraps", "pytorch/hub",
            "pjreddie/darknet", "turingschool-examples/hang-in-there-boilerplate", "udacity/dog-project",
            "wiktoriamiich/AnimalRecognitionNN", "Isaac-Fate/deep-dream"}
MAX_BYTES = 300_000  # keeps the repository small; larger originals are downscaled and say so


def _rows() -> list[dict]:
    with (PHOTOS / "MANIFEST.tsv").open(newline="") as f:
        reader = csv.DictReader(f, delimiter="\t")
        assert reader.fieldnames == COLUMNS
        return list(reader)


def test_manifest_matches_the_files():
    rows = _rows()
    names = [r["filename"] for r in rows]
    assert len(names) == len(set(names)), "a photo is listed twice"
    on_disk = {p.name for p in PHOTOS.iterdir() if p.is_file() and p.name not in ("MANIFEST.tsv", "README.md")}
    assert on_disk == set(names), f"unlisted: {sorted(on_disk - set(names))}, missing: {sorted(set(names) - on_disk)}"
    for r in rows:
        data = (PHOTOS / r["filename"]).read_bytes()
        assert hashlib.sha256(data).hexdigest() == r["sha256"], r["filename"]
        assert len(data) <= MAX_BYTES, r["filename"]


def test_every_photo_records_source_licence_and_view():
    for r in _rows():
        assert all(r[c].strip() for c in COLUMNS), r["filename"]
        assert r["species"] in SPECIES and r["filename"].startswith(r["species"] + "_"), r["filename"]
        assert r["source_repo"] not in RESERVED, r["filename"]
        assert len(r["commit"]) == 40 and len(r["git_blob"]) == 40 and len(r["sha256"]) == 64, r["filename"]
        assert any(k in r["author_and_licence"] for k in ("CC", "Unsplash License", "Public domain")), r["filename"]
        downscaled = "downscaled" in r["author_and_licence"]
        # a byte-for-byte copy has the git blob id of its own bytes; a downscaled one keeps the original's id
        data = (PHOTOS / r["filename"]).read_bytes()
        blob = hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()
        assert (blob == r["git_blob"]) != downscaled, r["filename"]

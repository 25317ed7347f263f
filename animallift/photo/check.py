"""Check the photo mask and coat descriptor: mask IoU on synthetic renders (exact masks), the devset coat-class
check from the descriptor alone, and the inspection sheets.

    python -m animallift.photo.check --photos ../shared/photos --synthetic /tmp/synth --out /tmp

writes OUT/mask_sheet.png, OUT/coat_sheet.png (devset photos: research use only, keep them out of the repo)
and OUT/photo_check.json, and prints a summary. ``--synthetic`` takes a ``pipeline datagen`` folder.
"""
from __future__ import annotations

import argparse
import csv
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from animallift.photo.coat_colour import (COAT_CLASSES, CoatDescriptor, coat_class_distances, coat_class_passes, coat_descriptor,
                                          nearest_coat_class)
from animallift.photo.mask import AnimalMask, MaskConfig, animal_mask

PHOTO_SUFFIXES = (".jpg", ".jpeg", ".png", ".tif", ".tiff", ".webp", ".exr")


def iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of ``a > 0.5`` and ``b > 0.5`` (1.0 when both are empty)."""
    a, b = a > 0.5, b > 0.5
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 1.0


def synthetic_iou(dataset: Path, limit: int, config: MaskConfig = MaskConfig()) -> dict:
    """animal_mask on the first ``limit`` samples of a datagen folder (alpha withheld) vs their exact masks."""
    from animallift.imaging import load_image

    rows = []
    for sample in sorted((dataset / "samples").iterdir())[:limit]:
        rgb = load_image(sample / "image.png").rgb
        truth = load_image(sample / "mask.png").rgb[..., 0]
        t0 = time.perf_counter()
        got = animal_mask(rgb, config=config)
        rows.append({"id": sample.name, "iou": iou(got.mask, truth), "seconds": time.perf_counter() - t0,
                     "source": got.source, "confidence": got.confidence})
    ious = np.array([r["iou"] for r in rows])
    return {"n": len(rows), "mean_iou": float(ious.mean()), "median_iou": float(np.median(ious)),
            "p10_iou": float(np.percentile(ious, 10)), "share_above_0.8": float((ious > 0.8).mean()),
            "mean_seconds": float(np.mean([r["seconds"] for r in rows[1:]] or [0])), "samples": rows}


@dataclass(frozen=True)
class PhotoResult:
    name: str
    rgb: np.ndarray
    found: AnimalMask
    descriptor: CoatDescriptor
    mask_seconds: float
    descriptor_seconds: float


def read_coats(path: Path) -> dict[str, tuple[str, bool]]:
    """COATS.tsv -> {filename: (coat class, ambiguous)}."""
    with open(path, newline="") as f:
        return {r["filename"]: (r["coat"], r["ambiguous"] == "1") for r in csv.DictReader(f, delimiter="\t")}


def run_photos(folder: Path, config: MaskConfig = MaskConfig()) -> list[PhotoResult]:
    """Mask and descriptor of every photo in ``folder`` (sorted by name)."""
    from animallift.imaging import load_image

    out = []
    for path in sorted(p for p in folder.iterdir() if p.suffix.lower() in PHOTO_SUFFIXES):
        img = load_image(path)
        t0 = time.perf_counter()
        found = animal_mask(img.rgb, alpha=img.mask, config=config)
        t1 = time.perf_counter()
        desc = coat_descriptor(img.rgb, found.mask, head_xy=found.head_xy)
        out.append(PhotoResult(path.name, img.rgb, found, desc, t1 - t0, time.perf_counter() - t1))
    return out


def coat_table(results: list[PhotoResult], coats: dict[str, tuple[str, bool]]) -> list[dict]:
    rows = []
    for r in results:
        label, ambiguous = coats.get(r.name, (None, True))
        pred = nearest_coat_class(r.descriptor.median_lab)
        d = coat_class_distances(r.descriptor.median_lab)
        rows.append({"photo": r.name, "label": label, "ambiguous": ambiguous, "nearest": pred,
                     "passes": bool(label and coat_class_passes(pred, label)),
                     "median_lab": [round(float(v), 1) for v in r.descriptor.median_lab],
                     "median_rgb255": [int(round(v * 255)) for v in r.descriptor.median_rgb],
                     "de00_to_label": round(float(d[COAT_CLASSES.index(label)]), 1)
                     if label in COAT_CLASSES else None,
                     "mask_source": r.found.source, "mask_confidence": round(r.found.confidence, 3),
                     "mask_share": round(float((r.found.mask > 0.5).mean()), 3),
                     "mask_seconds": round(r.mask_seconds, 3), "descriptor_seconds": round(r.descriptor_seconds, 3)})
    return rows


def main(argv=None) -> int:
    import torch

    from animallift.imaging import write_png
    from animallift.photo.sheet import SheetItem, make_sheet

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--photos", type=Path, help="folder of photos (optionally with COATS.tsv)")
    ap.add_argument("--synthetic", type=Path, help="a pipeline datagen folder (exact masks)")
    ap.add_argument("--limit", type=int, default=60, help="synthetic samples to score")
    ap.add_argument("--out", type=Path, default=Path("/tmp"), help="where the sheets and the json go")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    report: dict = {}
    if args.synthetic:
        syn = synthetic_iou(args.synthetic, args.limit)
        report["synthetic"] = syn
        print(f"synthetic: n={syn['n']} mean IoU {syn['mean_iou']:.3f} median {syn['median_iou']:.3f} "
              f"p10 {syn['p10_iou']:.3f} >0.8: {syn['share_above_0.8']:.0%}  {syn['mean_seconds']:.3f} s/image")
    if args.photos:
        results = run_photos(args.photos)
        coats_path = args.photos / "COATS.tsv"
        coats = read_coats(coats_path) if coats_path.is_file() else {}
        rows = coat_table(results, coats)
        report["photos"] = rows
        for row in rows:
            print(f"{row['photo'][:44]:44s} {row['mask_source']:7s} conf {row['mask_confidence']:.2f} "
                  f"share {row['mask_share']:.2f} label {row['label']!s:7s} nearest {row['nearest']:7s} "
                  f"{'PASS' if row['passes'] else 'fail'}{' (ambiguous)' if row['ambiguous'] else ''} "
                  f"{row['mask_seconds']:.2f}s")
        clear = [r for r in rows if r["label"] and not r["ambiguous"]]
        if clear:
            n_pass = sum(r["passes"] for r in clear)
            report["coat_pass_unambiguous"] = [n_pass, len(clear)]
            print(f"coat class from the descriptor: {n_pass}/{len(clear)} unambiguous photos pass")
        by_name = {r["photo"]: r for r in rows}
        mask_items = [SheetItem(r.name, r.rgb, r.found.mask, head_xy=r.found.head_xy,
                                notes=(f"{r.found.source} conf {r.found.confidence:.2f}",)) for r in results]
        write_png(args.out / "mask_sheet.png", make_sheet(mask_items))
        coat_items = [SheetItem(r.name, r.rgb, r.found.mask, head_xy=r.found.head_xy, descriptor=r.descriptor,
                                notes=(f"label {by_name[r.name]['label']} -> {by_name[r.name]['nearest']} "
                                       f"{'PASS' if by_name[r.name]['passes'] else 'fail'}",
                                       "palette | median dorsal ventral head")) for r in results]
        write_png(args.out / "coat_sheet.png", make_sheet(coat_items))
    (args.out / "photo_check.json").write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

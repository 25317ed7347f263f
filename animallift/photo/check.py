"""Check the photo mask and coat descriptor: mask IoU on synthetic renders (exact masks), the devset coat-class
check from the descriptor alone, and the inspection sheets.

    python -m animallift.photo.check --photos ../shared/photos --synthetic /tmp/synth --out /tmp
    python -m animallift.photo.check --photos ../shared/photos --assets RUN_OUT      # the assets' textures

writes OUT/mask_sheet.png, OUT/coat_sheet.png (devset photos: research use only, keep them out of the repo)
and OUT/photo_check.json, and prints a summary. ``--synthetic`` takes a ``pipeline datagen`` folder (both mask
methods are scored); ``--assets`` the ``-o`` folder of a ``pipeline run`` over the photos: the coat check of
../shared/photos/README.md on each asset's texture (its median CIELAB over the UV-occupied texels), with the
nearest class exactly the label, right-or-neighbour, and the CIEDE2000 to the label's reference, and the species
of each asset.json against MANIFEST.tsv / COATS.tsv.
"""
from __future__ import annotations

import argparse
import csv
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from animallift.photo.coat_colour import (COAT_CLASSES, CoatDescriptor, coat_class_distances, coat_class_passes,
                                          coat_descriptor, nearest_coat_class)
from animallift.photo.colour import lab_to_srgb
from animallift.photo.mask import AnimalMask, MaskConfig, animal_mask

PHOTO_SUFFIXES = (".jpg", ".jpeg", ".png", ".tif", ".tiff", ".webp", ".exr")


def iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of ``a > 0.5`` and ``b > 0.5`` (1.0 when both are empty)."""
    a, b = a > 0.5, b > 0.5
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 1.0


def asset_coats(assets: Path, coats_tsv: Path) -> dict:
    """The devset coat and species check on the assets of one ``pipeline run`` (``assets``/STEM/asset.json and
    STEM/textures/*.png) against COATS.tsv -> {"rows": [...], "exact", "passes", "unambiguous", "median_de00",
    "species_right", "n"}; exact/passes/median ΔE over the unambiguous photos."""
    from animallift.imaging import load_image

    with open(coats_tsv, newline="") as f:
        labels = list(csv.DictReader(f, delimiter="\t"))
    rows = []
    for r in labels:
        stem = Path(r["filename"]).stem
        info = json.loads((assets / stem / "asset.json").read_text())
        tex = load_image(sorted((assets / stem / "textures").glob("*.png"))[0]).rgb
        rows.append({"photo": stem, **texture_coat(tex, r["coat"], r["ambiguous"] == "1"),
                     "species": info["species"], "species_label": r["species"],
                     "warnings": info.get("warnings", [])})
    return {**coat_summary(rows), "species_right": sum(r["species"] == r["species_label"] for r in rows)}


def texture_coat(tex: np.ndarray, label: str, ambiguous: bool) -> dict:
    """The devset coat check of one texture (float [H,W,3] sRGB in [0,1], the contracts' UV layout) against its
    COATS.tsv ``label``: its median CIELAB over the UV-occupied texels, the nearest class, exact / passes, ΔE00
    to the label's reference and the median's sRGB (0–255)."""
    from animallift.canon.template import load_template
    from animallift.photo.colour import srgb_to_lab

    lab = np.median(srgb_to_lab(tex[load_template().uv_mask(tex.shape[0])].astype(np.float64)), axis=0)
    nearest = nearest_coat_class(lab)
    return {"label": label, "ambiguous": ambiguous, "nearest": nearest, "exact": nearest == label,
            "passes": coat_class_passes(nearest, label),
            "de00": round(float(coat_class_distances(lab)[COAT_CLASSES.index(label)]), 2),
            "texture_rgb255": [int(round(v * 255)) for v in lab_to_srgb(lab)]}


def coat_summary(rows: list[dict]) -> dict:
    """{"rows", "n", "unambiguous", "exact", "passes", "median_de00"} of :func:`texture_coat` rows; the counts
    and the median over the unambiguous ones."""
    clear = [r for r in rows if not r["ambiguous"]]
    return {"rows": rows, "n": len(rows), "unambiguous": len(clear), "exact": sum(r["exact"] for r in clear),
            "passes": sum(r["passes"] for r in clear),
            "median_de00": round(float(np.median([r["de00"] for r in clear])), 2) if clear else None}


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
    ap.add_argument("--assets", type=Path, help="the -o folder of a pipeline run over --photos: coat check of "
                                                "the textures")
    ap.add_argument("--out", type=Path, default=Path("/tmp"), help="where the sheets and the json go")
    args = ap.parse_args(argv)
    if args.assets and not args.photos:
        # the coat labels (COATS.tsv) live beside the photos the run was made from
        ap.error("--assets needs --photos FOLDER (the photos the run was made from, with their COATS.tsv)")
    torch.set_num_threads(1)
    args.out.mkdir(parents=True, exist_ok=True)
    report: dict = {}
    if args.synthetic:
        for method in ("grabcut", "salient"):
            syn = synthetic_iou(args.synthetic, args.limit, MaskConfig(method=method))
            report[f"synthetic_{method}"] = syn
            print(f"synthetic {method}: n={syn['n']} mean IoU {syn['mean_iou']:.3f} median {syn['median_iou']:.3f} "
                  f"p10 {syn['p10_iou']:.3f} >0.8: {syn['share_above_0.8']:.0%}  {syn['mean_seconds']:.3f} s/image")
    if args.assets:
        got = asset_coats(args.assets, args.photos / "COATS.tsv")
        report["assets"] = got
        for r in got["rows"]:
            print(f"{r['photo'][:44]:44s} {r['species']:5s} label {r['label']:7s} texture {r['nearest']:7s} "
                  f"{'EXACT' if r['exact'] else 'pass ' if r['passes'] else 'FAIL '} ΔE {r['de00']:5.1f} "
                  f"{'(ambiguous)' if r['ambiguous'] else ''} {len(r['warnings'])} warning(s)")
        print(f"coat exact {got['exact']}/{got['unambiguous']}, right-or-neighbour {got['passes']}/"
              f"{got['unambiguous']}, median ΔE00 {got['median_de00']}; species {got['species_right']}/{got['n']}")
        (args.out / "photo_check.json").write_text(json.dumps(report, indent=1))
        return 0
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

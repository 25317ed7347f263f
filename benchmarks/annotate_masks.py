"""Views for tracing the devset's reference masks by hand (benchmarks/devset_masks/README.md).

    annotate_masks.py grid PHOTO [--crop X0,Y0,X1,Y1] [--step N]   the photo with a labelled pixel grid
    annotate_masks.py init PHOTO                                   a JSON file with the photo's hash and size
    annotate_masks.py overlay PHOTO [--crop ...]                   the traced polygons over the photo
    annotate_masks.py sheet                                        all traced overlays on one sheet
Grid labels and JSON vertices are pixels of the upright photo (as animallift.imaging.load_image returns it).
Pictures go to benchmarks/out/annot/ (git-ignored: the photos are research-use only).
"""
from __future__ import annotations

import argparse
import os
import json
from pathlib import Path

import cv2
import numpy as np

PHOTOS = Path(os.environ.get("ANIMALLIFT_DEVSET", "/work/shared/photos"))  # the devset (research use only)
MASKS = Path(__file__).parent / "devset_masks"
OUT = Path(__file__).parent / "out" / "annot"


def _photo(name: str) -> Path:
    hits = sorted(p for p in PHOTOS.iterdir() if p.stem == name or p.stem.startswith(name + "_"))
    if len(hits) != 1:
        raise SystemExit(f"{name}: {len(hits)} photos match in {PHOTOS}")
    return hits[0]


def _view(rgb: np.ndarray, crop, step: int | None, display: int = 1000) -> np.ndarray:
    h, w = rgb.shape[:2]
    x0, y0, x1, y1 = crop or (0, 0, w, h)
    img = np.ascontiguousarray(rgb[y0:y1, x0:x1])
    s = display / max(x1 - x0, y1 - y0)
    img = cv2.resize(img, (round((x1 - x0) * s), round((y1 - y0) * s)), interpolation=cv2.INTER_AREA if s < 1
                     else cv2.INTER_CUBIC)
    img = (np.clip(img, 0, 1) * 255).astype(np.uint8)[..., ::-1].copy()  # BGR for cv2
    step = step or max(10, int(round(max(x1 - x0, y1 - y0) / 20 / 10)) * 10)
    for x in range((x0 // step + 1) * step, x1, step):
        X = round((x - x0) * s)
        cv2.line(img, (X, 0), (X, img.shape[0] - 1), (0, 255, 255) if x % (5 * step) == 0 else (0, 200, 0), 1)
        cv2.putText(img, str(x), (X + 2, 12), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 255, 255), 1)
        cv2.putText(img, str(x), (X + 2, img.shape[0] - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 255, 255), 1)
    for y in range((y0 // step + 1) * step, y1, step):
        Y = round((y - y0) * s)
        cv2.line(img, (0, Y), (img.shape[1] - 1, Y), (0, 255, 255) if y % (5 * step) == 0 else (0, 200, 0), 1)
        cv2.putText(img, str(y), (2, Y - 2), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 255, 255), 1)
        cv2.putText(img, str(y), (img.shape[1] - 30, Y - 2), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 255, 255), 1)
    return img, (x0, y0, s)


def _overlay(name: str, crop=None, step=None, grid=True) -> np.ndarray:
    from animallift.fit.refmask import read_reference
    from animallift.imaging import load_image

    photo = _photo(name)
    rgb = load_image(photo).rgb
    ref = read_reference(MASKS / f"{photo.stem}.json")
    m = ref.raster()
    tinted = rgb.copy()
    tinted[m] = 0.55 * tinted[m] + 0.45 * np.array([1.0, 0.0, 1.0])
    img, (x0, y0, s) = _view(tinted, crop, step if grid else 10 ** 9)
    for polys, col in ((ref.add, (0, 0, 255)), (ref.subtract, (255, 128, 0))):
        for p in polys:
            q = np.round((p - [x0, y0]) * s).astype(np.int32)
            cv2.polylines(img, [q], True, col, 1)
    return img


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cmd", choices=["grid", "init", "overlay", "sheet"])
    ap.add_argument("photo", nargs="?")
    ap.add_argument("--crop", type=lambda s: tuple(int(v) for v in s.split(",")), default=None)
    ap.add_argument("--step", type=int, default=None)
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if args.cmd == "sheet":
        tiles = []
        for j in sorted(MASKS.glob("*.json")):
            t = _overlay(j.stem, grid=False)
            t = cv2.resize(t, (360, round(360 * t.shape[0] / t.shape[1])) if t.shape[1] >= t.shape[0]
                           else (round(360 * t.shape[1] / t.shape[0]), 360), interpolation=cv2.INTER_AREA)
            tile = np.full((380, 360, 3), 40, np.uint8)
            tile[20:20 + t.shape[0], :t.shape[1]] = t
            cv2.putText(tile, j.stem[:40], (2, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (255, 255, 255), 1)
            tiles.append(tile)
        while len(tiles) % 5:
            tiles.append(np.full((380, 360, 3), 40, np.uint8))
        rows = [np.concatenate(tiles[i:i + 5], 1) for i in range(0, len(tiles), 5)]
        out = OUT / "sheet.png"
        cv2.imwrite(str(out), np.concatenate(rows, 0))
        print(out)
        return
    photo = _photo(args.photo)
    if args.cmd == "init":
        from animallift.imaging import file_digest
        from animallift.imaging import load_image

        h, w = load_image(photo).rgb.shape[:2]
        path = MASKS / f"{photo.stem}.json"
        if path.exists():
            raise SystemExit(f"{path} exists")
        path.write_text(json.dumps({"photo": photo.name, "sha256": file_digest(photo), "image_size": [w, h],
                                    "add": [], "subtract": []}, indent=1) + "\n")
        print(path)
        return
    if args.cmd == "grid":
        from animallift.imaging import load_image

        img, _ = _view(load_image(photo).rgb, args.crop, args.step)
    else:
        img = _overlay(photo.stem, args.crop, args.step)
    tag = "" if args.crop is None else "_" + "_".join(map(str, args.crop))
    out = OUT / f"{photo.stem}_{args.cmd}{tag}.png"
    cv2.imwrite(str(out), img)
    print(out)


if __name__ == "__main__":
    main()

"""Realism report: does the frozen ImageNet classifier believe our renders?

    .venv/bin/python benchmarks/bench_realism.py [--n 120] [--seed 99] [--workers 1]
                                                 [--crop] [--sheet benchmarks/out/realism_sheet.png] [--docs-sheet PATH]

Builds samples 0..n-1 of ``pipeline datagen --n N --seed S`` in memory (the same ``build_sample`` calls, so the
renders are byte-identical to a dataset build with the default DatagenConfig), runs the lead's recognizer
classifier (:func:`animallift.recognize.classifier.imagenet_probabilities`, whole frame + mirror, no crop) and
sums its classes per species (:func:`animallift.recognize.species_map.species_scores`). Reports species accuracy
overall and per species, the mean animal mass and probability on the true species, the confusion matrix and
the CPU seconds per sample.

``--blur 2,4`` adds a diagnostic: the same accuracy with the renders *and* the devset photos (whole frame, resized
to the render size) blurred by a Gaussian of each sigma (pixels at the render size), so "how much fine detail
does the classifier use on photos, and do our renders carry any" is one table.

``--crop`` adds the pipeline's second view (the square crop around the render's mask; the bar is on the whole
frame). ``--sheet`` draws renders beside the devset photos (../shared/photos, research-only: benchmarks/out/ is
git-ignored); ``--docs-sheet`` draws renders only (safe for docs/).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PHOTOS = ROOT.parent / "shared" / "photos"


def _render_range(args) -> list[tuple[int, str, str, np.ndarray, float]]:
    """Worker: render samples ``indices`` of the build (seed); returns (index, species, breed, rgb uint8, cpu s,
    animal box x0, y0, x1, y1 of the render's mask, pose name, camera framing)."""
    indices, seed = args
    import torch

    torch.set_num_threads(1)
    from animallift.synth import datagen_io as io
    from animallift.synth.datagen import DatagenConfig, build_sample, default_parts, sample_seed

    cfg = DatagenConfig(seed=seed, write_depth=False)
    parts = default_parts()
    split_map = io.split_of(io.breed_splits(parts.breeds()))
    out = []
    for i in indices:
        t0 = time.process_time()
        s = build_sample(i, sample_seed(seed, i), cfg, split_map, parts)
        ys, xs = np.nonzero(np.asarray(s["mask"]) > 127)
        box = (int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1) if len(xs) else None
        meta = s["meta"]
        out.append((i, meta["species"], meta["breed"], s["image"], time.process_time() - t0, box,
                    meta["pose_name"], meta["camera"].get("framing", "full")))
    return out


def render_samples(n: int, seed: int, workers: int):
    chunks = [list(range(n))[k::max(workers, 1)] for k in range(max(workers, 1))]
    if workers <= 1:
        rows = _render_range((chunks[0], seed))
    else:
        with ProcessPoolExecutor(workers) as ex:
            rows = [r for part in ex.map(_render_range, [(c, seed) for c in chunks]) for r in part]
    return sorted(rows, key=lambda r: r[0])


def classify(rgb_u8: np.ndarray, box=None):
    """(species probabilities [6], animal mass, top ImageNet class) of one render; ``box`` (the animal's mask
    box, or None): also classify the square crop around it, as the pipeline's recognizer does."""
    from animallift.recognize.classifier import imagenet_probabilities
    from animallift.recognize.recognition import RecognizeConfig, square_box
    from animallift.recognize.species_map import species_scores

    crop = None if box is None else tuple(int(v) for v in square_box(box, RecognizeConfig().margin))
    probs = imagenet_probabilities(rgb_u8.astype(np.float32) / 255.0, crop_box=crop)
    scores, mass = species_scores(probs)
    return scores, mass, int(np.argmax(probs))


def group_accuracy(rows: list[dict], key: str) -> dict[str, dict]:
    """Species accuracy and mean p(true) of the report rows grouped by ``key`` (e.g. "pose", "framing"): which
    poses and shots the classifier disbelieves, sorted by group name."""
    groups: dict[str, list[dict]] = {}
    for r in rows:
        groups.setdefault(str(r[key]), []).append(r)
    return {k: {"n": len(v), "accuracy": float(np.mean([r["predicted"] == r["species"] for r in v])),
                "mean_p_true": float(np.mean([r["p_true"] for r in v]))} for k, v in sorted(groups.items())}


def _devset_photos(res: int, frame: str) -> list[tuple[str, np.ndarray]]:
    """(species, float32 [res,res,3]) of every devset photo that loads; ``frame`` "crop": the centred square
    (the sheet's panels), "pad": the whole frame on a grey square canvas (what the classifier sees in the
    blur table, aspect kept)."""
    from animallift.imaging import load_image
    from animallift.synth.datagen_sheet import resize

    out = []
    for p in sorted(PHOTOS.glob("*.jp*g")) + sorted(PHOTOS.glob("*.png")):
        try:
            img = np.asarray(load_image(p).rgb, np.float32)
        except Exception:
            continue
        h, w = img.shape[:2]
        if frame == "crop":
            s = min(h, w)
            img = img[(h - s) // 2:(h - s) // 2 + s, (w - s) // 2:(w - s) // 2 + s]
        else:
            s = max(h, w)
            pad = np.full((s, s, 3), 0.5, np.float32)
            pad[(s - h) // 2:(s - h) // 2 + h, (s - w) // 2:(s - w) // 2 + w] = img
            img = pad
        out.append((p.name.split("_")[0], resize(img, res)))
    return out


def blur_table(renders, sigmas: list[float], res: int) -> list[dict]:
    """Species accuracy and mean p(true) of the renders and the devset photos (all / non-dog) at each blur sigma
    (0 = as is). Photos missing (a clone without ../shared/photos): render rows only."""
    from scipy import ndimage

    from animallift.canon.morphology import SPECIES

    groups = {"renders": [(x[1], x[3].astype(np.float32) / 255.0) for x in renders]}
    photos = _devset_photos(res, "pad")
    if photos:
        groups["devset photos"] = photos
        groups["devset photos, non-dog"] = [x for x in photos if x[0] != "dog"]
    table = []
    for name, items in groups.items():
        for sigma in [0.0] + sigmas:
            right, p_true = [], []
            for sp, img in items:
                x = ndimage.gaussian_filter(img, (sigma, sigma, 0)) if sigma > 0 else img
                scores, _, _ = classify(np.clip(np.round(x * 255.0), 0, 255).astype(np.uint8))
                right.append(SPECIES[int(np.argmax(scores))] == sp)
                p_true.append(float(scores[SPECIES.index(sp)]))
            table.append({"images": name, "n": len(items), "blur_sigma_px": sigma,
                          "accuracy": float(np.mean(right)), "mean_p_true": float(np.mean(p_true))})
    return table


def write_sheet(path: Path, renders, species_order, per_species: int, res: int, photos: bool) -> None:
    """A grid: one row per species, ``per_species`` renders, then (``photos``) that species' devset photos."""
    from animallift.synth.datagen_io import to_uint8, write_image
    from animallift.synth.datagen_sheet import resize

    photo_rows = {}
    if photos:
        for sp, img in _devset_photos(res, "crop"):
            photo_rows.setdefault(sp, []).append(img)
    cols = per_species + (max((len(v) for v in photo_rows.values()), default=0) if photos else 0)
    sheet = np.ones((len(species_order) * res, cols * res, 3), np.float32)
    for r, sp in enumerate(species_order):
        imgs = [resize(x[3].astype(np.float32) / 255.0, res) for x in renders if x[1] == sp][:per_species]
        imgs += photo_rows.get(sp, []) if photos else []
        for c, img in enumerate(imgs[:cols]):
            sheet[r * res:(r + 1) * res, c * res:(c + 1) * res] = img[..., :3]
        if photos and per_species < cols:  # a white bar between renders and photos
            sheet[r * res:(r + 1) * res, per_species * res:per_species * res + 3] = 1.0
    path.parent.mkdir(parents=True, exist_ok=True)
    write_image(path, to_uint8(sheet))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=120)
    ap.add_argument("--seed", type=int, default=99)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--sheet", default=str(ROOT / "benchmarks/out/realism_sheet.png"))
    ap.add_argument("--docs-sheet", default="")
    ap.add_argument("--json", default=str(ROOT / "benchmarks/out/realism.json"))
    ap.add_argument("--crop", action="store_true",
                    help="also classify the crop around the render's mask (the pipeline's recognizer view); the "
                         "issue-14 bar is on the whole frame alone (default)")
    ap.add_argument("--blur", default="",
                    help="comma-separated Gaussian sigmas (px at the render size): also classify the renders and the "
                         "devset photos blurred by each (a diagnostic of how much fine detail the classifier reads)")
    a = ap.parse_args(argv)

    import torch

    torch.set_num_threads(1)
    from animallift.canon.morphology import SPECIES

    t0 = time.perf_counter()
    renders = render_samples(a.n, a.seed, a.workers)
    t_render = time.perf_counter() - t0
    rows = []
    for i, sp, breed, rgb, cpu, box, pose, framing in renders:
        scores, mass, top = classify(rgb, box if a.crop else None)
        rows.append({"index": i, "species": sp, "breed": breed, "predicted": SPECIES[int(np.argmax(scores))],
                     "p_true": float(scores[SPECIES.index(sp)]), "mass": mass, "top_class": top, "cpu_s": cpu,
                     "pose": pose, "framing": framing})
    right = [r["predicted"] == r["species"] for r in rows]
    per = {}
    for sp in SPECIES:
        rs = [r for r in rows if r["species"] == sp]
        per[sp] = {"n": len(rs), "accuracy": float(np.mean([r["predicted"] == sp for r in rs])) if rs else float("nan"),
                   "predicted": {s: sum(r["predicted"] == s for r in rs) for s in SPECIES}}
    report = {"n": a.n, "seed": a.seed, "crop": bool(a.crop), "accuracy": float(np.mean(right)), "per_species": per,
              "mean_mass": float(np.mean([r["mass"] for r in rows])),
              "mean_p_true": float(np.mean([r["p_true"] for r in rows])),
              "cpu_s_per_sample": float(np.mean([r["cpu_s"] for r in rows])),
              "wall_s_render": t_render, "by_pose": group_accuracy(rows, "pose"),
              "by_framing": group_accuracy(rows, "framing"), "rows": rows}
    print(f"species accuracy {report['accuracy']:.1%} on {a.n} renders (seed {a.seed}); "
          f"mean animal mass {report['mean_mass']:.2f}; mean p(true species) {report['mean_p_true']:.3f}; "
          f"CPU s/sample (build_sample) {report['cpu_s_per_sample']:.2f}{'; whole frame + mask crop' if a.crop else ''}")
    for sp in SPECIES:
        p = per[sp]
        conf = " ".join(f"{s}:{k}" for s, k in p["predicted"].items() if k)
        pt = np.mean([r["p_true"] for r in rows if r["species"] == sp]) if p["n"] else float("nan")
        print(f"  {sp:5s} n={p['n']:3d} acc={p['accuracy']:.0%} p(true)={pt:.3f}  -> {conf}")
    for key in ("by_framing", "by_pose"):
        print(f"  {key.replace('_', ' ')}: " + ", ".join(f"{k} {g['accuracy']:.0%} (n={g['n']})"
                                                          for k, g in report[key].items()))
    if a.blur:
        report["blur"] = blur_table(renders, [float(v) for v in a.blur.split(",") if v.strip()],
                                    int(renders[0][3].shape[0]) if renders else 256)
        for r in report["blur"]:
            print(f"  blur {r['blur_sigma_px']:3.1f} px  {r['images']:24s} n={r['n']:3d} acc={r['accuracy']:.0%} "
                  f"p(true)={r['mean_p_true']:.3f}")
    if a.json:
        Path(a.json).parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(a.json).with_suffix(".tmp")
        tmp.write_text(json.dumps(report, indent=1))
        os.replace(tmp, a.json)
    if a.sheet:
        write_sheet(Path(a.sheet), renders, SPECIES, 6, 160, photos=True)
        print(f"sheet (renders | devset photos, research-only): {a.sheet}")
    if a.docs_sheet:
        write_sheet(Path(a.docs_sheet), renders, SPECIES, 8, 160, photos=False)
        print(f"renders-only sheet: {a.docs_sheet}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Species bases against real silhouettes (issue 22): per photo a camera + standing pose fit of the species base,
its hard silhouette IoU per photo and per species, and the joint fit of one shape correction per species.

    .venv/bin/python benchmarks/bench_base_fit.py [--photos DIR ...] [--extra PATH:SPECIES ...]
        [--species dog,bear] [--steps 150] [--uncorrected] [--write] [--json benchmarks/out/base_fit.json]
        [--sheet benchmarks/out/base_fit_sheet.png]
    .venv/bin/python benchmarks/bench_base_fit.py --species-sheet docs/model/species_sheet.png

Photos: every DIR's MANIFEST.tsv rows (columns filename, species, view_pose) whose view_pose says "side" and not
lying or sitting, plus each --extra photo. Masks: the project's own (recognize's salient U²-Net-p mask), cached
under benchmarks/out/base_fit/masks/ (uint8 npz) (git-ignored: devset photos are research-use only); look at the sheet.
"Before" is the species base (preset of the species' default breed, as committed; ``--uncorrected``: without its
shipped silhouette correction, the base the correction was fitted from); the joint fit
(animallift/fit/base_fit.py) then finds one correction of the base's body keys for all of a species' photos
under the figure penalty, and "after" refits every photo to base + correction with the same fitter settings.
``--write`` stores the corrections in animallift/canon/silhouette_bases.yaml (which the morphology adds to every
breed of the species; then run `pipeline precompute`). Results go to benchmarks/RESULTS.md by hand.
"""
from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
_POSE_OUT = ("lying", "sitting", "lie", "sit", "hidden")  # a mask without legs would shorten them


def photo_list(dirs: list[Path], extra: list[str]) -> list[tuple[Path, str]]:
    """[(photo path, species)] of the side-view standing rows of each dir's MANIFEST.tsv, then the extras."""
    out = []
    for d in dirs:
        manifest = d / "MANIFEST.tsv"
        if not manifest.is_file():
            continue
        with open(manifest, newline="") as fh:
            for r in csv.DictReader(fh, delimiter="\t"):
                pose = (r.get("view_pose") or r.get("view") or "").lower()
                if "side" in pose and not any(w in pose for w in _POSE_OUT) and (d / r["filename"]).is_file():
                    out.append((d / r["filename"], r["species"]))
    for e in extra:
        path, species = e.rsplit(":", 1)
        out.append((Path(path), species))
    return out


def load_mask(path: Path, cache: Path) -> tuple[np.ndarray, np.ndarray]:
    """(rgb float [H,W,3], mask float32 [H,W]) of a photo; the mask from the cache when there."""
    from animallift.fit.base_fit import photo_mask
    from animallift.imaging import load_image

    rgb = load_image(path).rgb
    f = cache / (path.stem + ".npz")  # uint8 levels, no colour management between the fit and the cache
    if f.is_file():
        with np.load(f, allow_pickle=False) as z:
            m = z["mask"].astype(np.float32) / 255.0
        if m.shape == rgb.shape[:2]:
            return rgb, m
    m = np.rint(np.clip(photo_mask(rgb), 0.0, 1.0) * 255.0).astype(np.uint8)
    cache.mkdir(parents=True, exist_ok=True)
    tmp = f.with_name(f.stem + ".tmp.npz")
    np.savez_compressed(tmp, mask=m)
    tmp.replace(f)
    m = m.astype(np.float32) / 255.0
    return rgb, m


def _tile(rgb, mask, template, coeffs, fit, title, note):
    from animallift.fit.overlay import draw_fit, posed_vertices
    from animallift.photo.sheet import SheetItem

    v, j = template.shape(coeffs)
    world = posed_vertices(template, v, j, fit.pose, fit.trans)
    img = draw_fit(np.asarray(rgb, np.float32), world, template.faces, fit.K, fit.world_to_camera)
    return SheetItem(title=title[:30], rgb=img, mask=(mask > 0.5 * max(float(mask.max()), 1e-6)).astype(np.float32),
                     notes=(note,))


def _regions(template, c0, res, masks) -> dict:
    """{"frozen"|"free": {region: (too big, too small)}} means over the photos at the joint fit's end states."""
    from animallift.canon.lbs import lbs_np
    from animallift.fit.base_fit import region_disagreement

    out = {}
    for label, coeffs, views in (("frozen", c0, res.joint_views[0]), ("free", c0 + res.delta, res.joint_views[1])):
        v, j = template.shape(coeffs)
        w = template.dense_weights()
        per = [region_disagreement(template, lbs_np(v, w, j, pose), fit.K, M, m)
               for (pose, M), fit, m in zip(views, res.before, masks)]
        out[label] = {k: tuple(round(float(np.mean([p[k][i] for p in per])), 4) for i in (0, 1)) for k in per[0]}
    return out


def species_base(species: str, uncorrected: bool) -> np.ndarray:
    """The species base [K]: the shipped preset, or (``uncorrected``) its figure fit without the silhouette
    correction (what the correction was fitted from)."""
    from animallift.canon import silhouette_bases
    from animallift.canon.morphology import _DEFAULT, fit_breed, preset

    if not uncorrected:
        return preset(species)
    keep = silhouette_bases.corrections
    silhouette_bases.corrections = lambda: {}
    try:
        return fit_breed(_DEFAULT[species])
    finally:
        silhouette_bases.corrections = keep


def draw_species_sheet(path: Path) -> None:
    """Each species' default breed (preset) in side, front and three-quarter view, one scale (docs/model/)."""
    from animallift.canon.morphology import _DEFAULT, SPECIES, preset
    from animallift.canon.preview import sheet
    from animallift.canon.template import load_template

    t = load_template()
    names = {"dog": "Labrador", "cat": "tabby", "fox": "red fox", "wolf": "timber wolf", "bear": "brown bear",
             "lion": "lion"}
    meshes = [(t.shape(preset(s))[0], t.faces) for s in SPECIES]
    sheet(meshes, [f"{s} ({names.get(s, _DEFAULT[s])})" for s in SPECIES], views=("side", "front", "three_quarter"),
          path=path, common_scale=False)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--photos", type=Path, nargs="*", default=[ROOT / "benchmarks" / "photos"])
    ap.add_argument("--extra", nargs="*", default=[], help="PATH:SPECIES photos besides the manifests")
    ap.add_argument("--species", default="", help="comma-separated subset (default: every species with photos)")
    ap.add_argument("--steps", type=int, default=150, help="joint-fit steps")
    ap.add_argument("--fit-steps", type=int, default=None, help="per-photo fitter steps (default: the fitter's)")
    ap.add_argument("--figures", type=float, default=None, help="figure-penalty weight (default: BaseFitConfig's)")
    ap.add_argument("--uncorrected", action="store_true",
                    help="start from the species bases without their shipped silhouette correction")
    ap.add_argument("--before-only", action="store_true", help="only the per-photo fits of the base")
    ap.add_argument("--write", action="store_true", help="store the corrections in canon/silhouette_bases.yaml")
    ap.add_argument("--json", type=Path, default=ROOT / "benchmarks" / "out" / "base_fit.json")
    ap.add_argument("--sheet", type=Path, default=ROOT / "benchmarks" / "out" / "base_fit_sheet.png")
    ap.add_argument("--species-sheet", type=Path, default=None,
                    help="only draw the species sheet (each species' default breed, as committed) here")
    args = ap.parse_args()
    if args.species_sheet is not None:
        draw_species_sheet(args.species_sheet)
        print(f"wrote {args.species_sheet}")
        return

    import torch

    torch.set_num_threads(1)
    from dataclasses import replace

    from animallift.canon.morphology import SPECIES
    from animallift.canon.template import load_template
    from animallift.fit.base_fit import BaseFitConfig, fit_species_base, fit_views, with_steps
    from animallift.imaging import write_png
    from animallift.photo.sheet import make_sheet

    t = load_template()
    cfg = with_steps(BaseFitConfig(), args.steps, args.fit_steps)
    if args.figures is not None:
        cfg = replace(cfg, figures=args.figures)
    photos = photo_list(args.photos, args.extra)
    wanted = [s for s in args.species.split(",") if s] or list(SPECIES)
    cache = ROOT / "benchmarks" / "out" / "base_fit" / "masks"
    report: dict = {"config": {"steps": cfg.steps, "fit_steps": cfg.fit.steps, "figures": cfg.figures,
                               "ridge": cfg.ridge, "estimate_weight": cfg.estimate_weight, "keys": list(cfg.keys)},
                    "species": {}}
    items = []
    for sp in wanted:
        mine = [(p, s) for p, s in photos if s == sp]
        if not mine:
            continue
        loaded = [load_mask(p, cache) for p, _ in mine]
        masks = [m for _, m in loaded]
        c0 = species_base(sp, args.uncorrected)
        t0 = time.process_time()
        if args.before_only:
            before, after, res = fit_views(masks, t, c0, sp, cfg.fit), None, None
        else:
            res = fit_species_base(masks, t, c0, sp, cfg)
            before, after = res.before, res.after
        rows = []
        for k, ((p, _), fb) in enumerate(zip(mine, before)):
            row = {"photo": p.name, "before": round(fb.iou, 4)}
            if after is not None:
                row["after"] = round(after[k].iou, 4)
                row["joint_frozen"], row["joint_free"] = res.joint_iou[0][k], res.joint_iou[1][k]
            rows.append(row)
            print(f"{sp:5s} {p.name:45s} " + " ".join(f"{a}={b:.3f}" for a, b in row.items() if a != "photo"),
                  flush=True)
        entry = {"photos": rows, "before": round(float(np.mean([r["before"] for r in rows])), 4),
                 "cpu_seconds": round(time.process_time() - t0, 1)}
        if res is not None:
            entry["after"] = round(float(np.mean([r["after"] for r in rows])), 4)
            from animallift.canon.shape_space import SHAPE_KEY_NAMES

            entry["delta"] = {k: round(float(res.delta[SHAPE_KEY_NAMES.index(k)]), 4) for k in res.keys}
            entry["figure_change"] = res.figure_change
            entry["loss"] = [round(res.loss[0], 4), round(res.loss[-1], 4)]
            entry["joint_iou"] = [round(float(np.mean(x)), 4) for x in res.joint_iou]
        print(f"{sp:5s} mean " + " ".join(f"{k}={entry[k]:.3f}" for k in ("before", "after") if k in entry)
              + f"  ({entry['cpu_seconds']} s CPU)", flush=True)
        if res is not None:
            print(f"      joint fit from the before fits, same steps: shape frozen {entry['joint_iou'][0]:.3f}, "
                  f"correction free {entry['joint_iou'][1]:.3f}")
            print("      delta " + " ".join(f"{k}={v:+.2f}" for k, v in entry["delta"].items() if abs(v) >= 0.05))
        if res is not None:
            entry["regions"] = _regions(t, c0, res, masks)
            for label, reg in entry["regions"].items():
                print(f"      {label:8s} too big / too small (of the mask's area): "
                      + "  ".join(f"{k} {a:.3f}/{b:.3f}" for k, (a, b) in reg.items()))
        report["species"][sp] = entry
        for k, ((p, _), (rgb, m)) in enumerate(zip(mine, loaded)):
            items.append(_tile(rgb, m, t, c0, before[k], f"{sp} before {p.stem}", f"IoU {before[k].iou:.2f}"))
            if after is not None:
                items.append(_tile(rgb, m, t, c0 + res.delta, after[k], f"{sp} after {p.stem}",
                                   f"IoU {after[k].iou:.2f}"))
    if not report["species"]:
        raise SystemExit("no side-view standing photos found; pass --photos DIR (with MANIFEST.tsv) or --extra")
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(report, indent=1))
    if items:
        write_png(args.sheet, make_sheet(items, columns=4, tile=280))
    print(f"wrote {args.json} and {args.sheet}")
    if args.write:
        from animallift.canon.silhouette_bases import write_corrections

        write_corrections({sp: e["delta"] for sp, e in report["species"].items() if "delta" in e},
                          {sp: [r["photo"] for r in e["photos"]] for sp, e in report["species"].items()})


if __name__ == "__main__":
    main()

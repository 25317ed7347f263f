"""Asset realism: does the frozen ImageNet classifier name the species of the assets ``pipeline run`` made?

    .venv/bin/python benchmarks/bench_asset_realism.py OUT [--labels ../shared/photos/COATS.tsv]
        [--views 1] [--res 320] [--children 40000] [--cycles --samples 64] [--json PATH] [--sheet PATH]
        [--only PREFIX,...] [--ablate all | VARIANT,...]

``bench_realism`` asks it of our training renders; this asks it of what a user gets. Every asset dir under OUT
(``pipeline run`` output: animal.usdc + asset.json) is rendered

* by our renderer as the training renders are drawn (the asset's guides plus child strands interpolated from
  them by the datagen code, ``--children`` of them; turntable views ``--views`` of the preview's camera ring,
  its lighting and studio backdrop), and
* with ``--cycles``: by Blender Cycles through ``pipeline blend --render`` (the same asset in Blender: hair bound
  to the body, Blender's own children and Principled Hair shading; needs bpy, tests/usd/make_blender_venv.sh),

and each render is classified like a photo (whole frame + mirror, ImageNet classes summed per species). The
species to name is the photo's true one from ``--labels`` (a TSV with ``filename`` and ``species`` columns, the
devset's COATS.tsv) where given, else the species the asset was built as (asset.json). So the same assets give
one number per renderer: how much of the gap is the renderer and how much the asset itself.

``--ablate``: each asset is rendered once per variant of ``asset_ablation.py`` (one factor changed: no fur, a
uniform or measured lion coat colour, the mane darkened or lengthened, a tail tuft, longer fur) and the JSON
tables p(true species) per asset and variant: what short of the body makes a render read as its species.
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))


def asset_dirs(out: Path) -> list[Path]:
    """The asset dirs directly under ``out`` (those holding animal.usdc and asset.json), sorted by name."""
    return sorted(d for d in out.iterdir() if d.is_dir() and (d / "animal.usdc").is_file()
                  and (d / "asset.json").is_file())


def read_labels(path: Path | None) -> dict[str, str]:
    """{image file stem: species} of a TSV with ``filename`` and ``species`` columns ({} without one)."""
    if path is None:
        return {}
    with open(path, newline="") as fh:
        return {Path(r["filename"]).stem: r["species"] for r in csv.DictReader(fh, delimiter="\t")}


def expected_species(asset_dir: Path, labels: dict[str, str]) -> tuple[str, str]:
    """(species to name, where it came from: "label" or "asset"): the photo's label when ``labels`` knows the
    photo (report.json's image), else the species the asset was built as."""
    built = json.loads((asset_dir / "asset.json").read_text())["species"]
    report = asset_dir / "report.json"
    if labels and report.is_file():
        stem = Path(json.loads(report.read_text()).get("image", "")).stem
        if stem in labels:
            return labels[stem], "label"
    return built, "asset"


def render_ours(asset_dir: Path, views: list[int], res: int, children: int, seed: int = 0) -> list[np.ndarray]:
    """uint8 [res,res,3] renders of the asset by our renderer, one per turntable view index (0..5)."""
    from animallift.usd.asset_dir import open_asset_dir

    return render_asset(open_asset_dir(asset_dir), views, res, children, seed)


def render_asset(a, views: list[int], res: int, children: int, seed: int = 0) -> list[np.ndarray]:
    """:func:`render_ours` of an opened asset (:class:`~animallift.usd.animal.AnimalAsset`), so the ablation
    can render a changed copy."""
    from animallift.fur.root_color import root_colors
    from animallift.synth.datagen import DatagenConfig, _render_strands, pixel_footprint
    from animallift.synth.render.camera import turntable_cameras
    from animallift.synth.render.render import render_turntable
    from animallift.synth.render.scene import Strands

    tex = np.asarray(a.texture, dtype=np.float32)
    strands = None
    if a.strands is not None and len(a.strands):
        s = a.strands
        cfg = DatagenConfig(child_strands=children)
        guides = np.asarray(s.points, np.float32)
        # the datagen rule: thinned children widen, but never past one pixel of this turntable at the root
        cam = turntable_cameras(np.concatenate([np.asarray(a.vertices, np.float64), guides.reshape(-1, 3)]))[0]
        pts, col, wid = _render_strands(guides, root_colors(tex, s.root_uv),
                                        np.maximum(np.asarray(s.child_count, np.float64), 0.0), cfg,
                                        np.random.default_rng(seed), pixel_m=pixel_footprint(cam, res))
        strands = Strands(points=pts, colors=col, widths=wid)
    rgb = render_turntable(a.vertices, a.faces, a.uv, a.uv_faces, tex, strands, res=res, ssaa=2)
    return [np.clip(np.rint(rgb[v] * 255.0), 0, 255).astype(np.uint8) for v in views]


def render_cycles(asset_dir: Path, res: int, samples: int, python: Path) -> np.ndarray:
    """uint8 [res,res,3]: Blender Cycles' check frame of the asset (``pipeline blend --render``)."""
    from animallift.imaging import load_image
    from animallift.usd.blend import BlendOptions, build_blend

    with tempfile.TemporaryDirectory(prefix="asset-realism-") as tmp:
        png = Path(tmp) / "frame.png"
        build_blend(asset_dir, Path(tmp) / "animal.blend",
                    BlendOptions(render=png, render_res=(res, res), render_samples=samples), python=python)
        rgb = load_image(png).rgb
    return np.clip(np.rint(rgb * 255.0), 0, 255).astype(np.uint8)


def score(rgb_u8: np.ndarray, species: str) -> dict:
    """{"predicted", "p_true", "top_class"} of one render (bench_realism's classifier and species sums)."""
    from animallift.canon.morphology import SPECIES
    from bench_realism import classify

    scores, _, top = classify(rgb_u8)
    return {"predicted": SPECIES[int(np.argmax(scores))], "p_true": float(scores[SPECIES.index(species)]),
            "top_class": top}


def summarise(rows: list[dict]) -> dict[str, dict]:
    """Per renderer: n, species accuracy, mean p(true species), and both per species."""
    out: dict[str, dict] = {}
    for renderer in sorted({r["renderer"] for r in rows}):
        sel = [r for r in rows if r["renderer"] == renderer]
        per: dict[str, dict] = {}
        for sp in sorted({r["species"] for r in sel}):
            s = [r for r in sel if r["species"] == sp]
            per[sp] = {"n": len(s), "accuracy": float(np.mean([r["predicted"] == sp for r in s])),
                       "mean_p_true": float(np.mean([r["p_true"] for r in s]))}
        out[renderer] = {"n": len(sel), "accuracy": float(np.mean([r["predicted"] == r["species"] for r in sel])),
                         "mean_p_true": float(np.mean([r["p_true"] for r in sel])), "per_species": per}
    return out


def write_sheet(path: Path, images: list[tuple[str, np.ndarray]], columns: int) -> None:
    """The renders in a captioned grid (photo/sheet.make_sheet; the whole frame counts as the animal)."""
    from animallift.imaging import write_png
    from animallift.photo.sheet import SheetItem, make_sheet

    items = [SheetItem(title=caption, rgb=rgb.astype(np.float32) / 255.0, mask=np.ones(rgb.shape[:2], np.float32))
             for caption, rgb in images]
    if items:
        write_png(path, make_sheet(items, columns=columns, tile=images[0][1].shape[0]))


def parse_variants(text: str) -> list[str]:
    """The --ablate list ('all': every variant); InputError naming an unknown one."""
    from animallift.errors import InputError
    from asset_ablation import VARIANTS

    names = list(VARIANTS) if text.strip() == "all" else [v.strip() for v in text.split(",") if v.strip()]
    bad = [v for v in names if v not in VARIANTS]
    if bad:
        raise InputError(f"--ablate: unknown variant {bad[0]!r}; use 'all' or some of {','.join(VARIANTS)}")
    return names


def ablation_table(rows: list[dict]) -> dict[str, dict[str, float]]:
    """{asset: {variant: mean p(true species) over the views}} of the ablation rows."""
    out: dict[str, dict[str, float]] = {}
    for r in rows:
        out.setdefault(r["asset"], {}).setdefault(r["variant"], []).append(r["p_true"])
    return {k: {v: float(np.mean(p)) for v, p in d.items()} for k, d in out.items()}


def run_ablation(dirs: list[Path], labels: dict[str, str], variants: list[str], views: list[int], a) -> int:
    """--ablate: each asset rendered once per variant (asset_ablation.ablate), scored, tabled (json + sheet)."""
    from asset_ablation import ablate

    from animallift.canon.template import load_template
    from animallift.usd.asset_dir import open_asset_dir

    template = load_template()
    rows, images = [], []
    for d in dirs:
        species, source = expected_species(d, labels)
        asset = open_asset_dir(d)
        for variant in variants:
            imgs = render_asset(ablate(asset, variant, template), views, a.res, a.children)
            for v, img in zip(views, imgs):
                r = {"asset": d.name, "species": species, "species_from": source, "variant": variant,
                     "renderer": f"ours_view{v}", **score(img, species)}
                rows.append(r)
                images.append((f"{d.name[:12]} {variant} v{v} -> {r['predicted']} {r['p_true']:.2f}", img))
            print(f"{d.name:45s} {species:5s} {variant:16s} p {np.mean([r['p_true'] for r in rows[-len(views):]]):.3f} "
                  f"({', '.join(r['predicted'] for r in rows[-len(views):])})", flush=True)
    table = ablation_table(rows)
    a.json.parent.mkdir(parents=True, exist_ok=True)
    a.json.write_text(json.dumps({"out": str(a.out), "views": views, "res": a.res, "children": a.children,
                                  "variants": variants, "table": table, "rows": rows}, indent=1) + "\n")
    write_sheet(a.sheet, images, columns=len(views) * min(len(variants), 5))
    print(f"wrote {a.json} and {a.sheet}")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path, help="a `pipeline run` output folder (OUT/<stem>/ asset dirs)")
    ap.add_argument("--labels", type=Path, default=None, help="TSV: filename, species (the photos' true species)")
    ap.add_argument("--views", default="1", help="turntable views of our renderer, comma-separated 0..5")
    ap.add_argument("--res", type=int, default=320)
    ap.add_argument("--children", type=int, default=40_000, help="child strands in our renders (datagen: 40000)")
    ap.add_argument("--cycles", action="store_true", help="also render each asset with Blender Cycles")
    ap.add_argument("--samples", type=int, default=64, help="Cycles samples per pixel")
    ap.add_argument("--ablate", default="", help="ablation mode: comma-separated variants of asset_ablation "
                    "(or 'all'), each asset re-rendered with one factor changed; a table of p(true species)")
    ap.add_argument("--only", default="", help="comma-separated name prefixes of the asset dirs to render")
    ap.add_argument("--json", type=Path, default=ROOT / "benchmarks/out/asset_realism.json")
    ap.add_argument("--sheet", type=Path, default=ROOT / "benchmarks/out/asset_realism.png")
    a = ap.parse_args(argv)

    import torch

    from animallift.errors import InputError

    torch.set_num_threads(1)
    try:
        views = [int(v) for v in a.views.split(",") if v.strip()]
        if not views or any(not 0 <= v < 6 for v in views):
            raise InputError(f"--views takes turntable indices 0..5, got {a.views!r}")
        if not a.out.is_dir() or not asset_dirs(a.out):
            raise InputError(f"{a.out} holds no asset dirs (animal.usdc + asset.json); pass the -o folder of "
                             f"`pipeline run`")
        labels = read_labels(a.labels)
        variants = parse_variants(a.ablate)
        dirs = [d for d in asset_dirs(a.out) if not a.only or d.name.startswith(tuple(a.only.split(",")))]
        if not dirs:
            raise InputError(f"no asset dir under {a.out} starts with {a.only!r} (--only)")
        python = None
        if a.cycles:
            from animallift.usd.blend import find_blender_python

            python = find_blender_python()
    except (InputError, OSError, KeyError) as exc:
        print(f"bench_asset_realism: {exc}", file=sys.stderr)
        return 2
    if variants:
        return run_ablation(dirs, labels, variants, views, a)
    rows, images = [], []
    for d in dirs:
        species, source = expected_species(d, labels)
        renders = [(f"ours_view{v}", img) for v, img in zip(views, render_ours(d, views, a.res, a.children))]
        if python is not None:
            renders.append(("cycles", render_cycles(d, a.res, a.samples, python)))
        for renderer, img in renders:
            r = {"asset": d.name, "species": species, "species_from": source, "renderer": renderer,
                 **score(img, species)}
            rows.append(r)
            images.append((f"{d.name[:18]} {renderer} -> {r['predicted']}", img))
            print(f"{d.name:45s} {species:5s} {renderer:10s} -> {r['predicted']:5s} p {r['p_true']:.2f}",
                  flush=True)
    summary = summarise(rows)
    for renderer, s in summary.items():
        per = ", ".join(f"{sp} {v['accuracy']:.0%} ({v['mean_p_true']:.2f})" for sp, v in s["per_species"].items())
        print(f"{renderer}: {s['accuracy']:.0%} of {s['n']} (mean p {s['mean_p_true']:.3f}); {per}")
    a.json.parent.mkdir(parents=True, exist_ok=True)
    a.json.write_text(json.dumps({"out": str(a.out), "views": views, "res": a.res, "children": a.children,
                                  "cycles_samples": a.samples if a.cycles else None, "summary": summary,
                                  "rows": rows}, indent=1) + "\n")
    write_sheet(a.sheet, images, columns=4 * (len(views) + (1 if a.cycles else 0)))  # 4 assets a row
    print(f"wrote {a.json} and {a.sheet}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

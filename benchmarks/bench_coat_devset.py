"""The devset coat check in seconds: the texture stage's own function rerun on the recognize and geometry
artifacts of an earlier `pipeline run` over the photos, so a change to the photo coat (animallift/coat/*,
animallift/photo/illuminant.py) is scored without rerunning the other stages. Run:
    pipeline run ../shared/photos -o /tmp/out --artifacts /tmp/art          # once
    .venv/bin/python benchmarks/bench_coat_devset.py /tmp/art [--set chroma_keep=0.3 ...] [--out DIR]
Prints one line per photo (label, nearest class, ΔE00 to the label, texture median sRGB, recipe) and the
counts of the coat bar (exact / right-or-neighbour over the unambiguous photos, median ΔE00), the same numbers
as `python -m animallift.photo.check --assets` on a full run's output. ``--set`` overrides texture stage
params (stages/texture.py); ``--out`` also writes each texture (research-use photos: keep it out of the repo).
36 s for the 20 devset photos on the shared 2 cores (load average ~5).
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
from pathlib import Path

import numpy as np

PHOTOS = Path(__file__).resolve().parents[2] / "shared" / "photos"   # beside the checkout, as tests/ expect


def main(argv=None) -> int:
    import torch

    from animallift.coat.photo_coat import PhotoCoatConfig
    from animallift.engine.stage import ImageInput
    from animallift.engine.store import Store
    from animallift.imaging import write_png
    from animallift.photo.check import coat_summary, texture_coat
    from animallift.parts import Geometry
    from animallift.recognize.recognition import Recognition
    from animallift.stages.texture import texture

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("artifacts", type=Path, help="the --artifacts folder of a pipeline run over the photos")
    ap.add_argument("--photos", type=Path, default=PHOTOS, help="the photos' folder with COATS.tsv")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a texture stage param")
    ap.add_argument("--out", type=Path, help="write each texture here as STEM.png")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    fields = {f.name for f in dataclasses.fields(PhotoCoatConfig)}
    over = {}
    for item in args.set:
        name, _, value = item.partition("=")
        if name not in fields:
            ap.error(f"--set {item}: {name!r} is not a texture param ({', '.join(sorted(fields))})")
        try:
            over[name] = json.loads(value)           # numbers, true / false
        except ValueError:
            over[name] = value                       # a word: "none", "fused"
    params = dataclasses.replace(PhotoCoatConfig(), **over)
    with open(args.photos / "COATS.tsv", newline="") as f:
        labels = {r["filename"]: r for r in csv.DictReader(f, delimiter="\t")}
    store = Store(args.artifacts)
    runs = [json.loads(p.read_text()) for p in sorted((args.artifacts / "_runs").glob("*.json"))]
    runs = sorted((r for r in runs if Path(r["image"]).name in labels), key=lambda r: Path(r["image"]).name)
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    for run in runs:
        def artifact(stage, cls):
            entry, why = store.check(stage, run["stages"][stage])
            if entry is None:
                raise SystemExit(f"{run['image']}: no {stage} artifact ({why}); run `pipeline run` first")
            return store.load(entry, cls)   # the stage's typed input (typed stage I/O)

        name = Path(run["image"]).name
        tex = texture(params, image=ImageInput(run["image"], ""), recognize=artifact("recognize", Recognition),
                      geometry=artifact("geometry", Geometry)).rgb.astype(np.float32) / 255.0
        row = {"photo": Path(name).stem, **texture_coat(tex, labels[name]["coat"], labels[name]["ambiguous"] == "1")}
        rows.append(row)
        if args.out:
            write_png(args.out / f"{row['photo']}.png", tex)
        print(f"{row['photo'][:40]:40s} {row['label']:6s} -> {row['nearest']:6s} "
              f"{'EXACT' if row['exact'] else 'pass ' if row['passes'] else 'FAIL '}"
              f"{' (ambiguous)' if row['ambiguous'] else '            '} ΔE00 {row['de00']:5.1f} "
              f"sRGB {tuple(row['texture_rgb255'])}", flush=True)
    got = coat_summary(rows)
    print(f"coat exact {got['exact']}/{got['unambiguous']}, right-or-neighbour {got['passes']}/{got['unambiguous']}, "
          f"median ΔE00 {got['median_de00']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

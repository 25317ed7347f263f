"""``pipeline animate ASSET_DIR --clip NAME``: a new asset dir whose USD carries procedural motion clips."""
from __future__ import annotations

from pathlib import Path

from animallift.argtypes import bounded

MAX_SECONDS = 600.0
"""Longest clip: 10 minutes (at 24 fps 14 400 frames of a 35-joint pose, a few MB of USD)."""
MAX_FPS = 240.0


def register(sub) -> None:
    p = sub.add_parser("animate", help="add motion clips (walk, trot, gallop, idle, sit-down, lie-down) to an asset",
                       description="Write a new asset dir whose animal.usdc has one UsdSkelAnimation per clip, "
                                   "bound to the skeleton (skel:animationSource; the `clip` variant set switches "
                                   "between several). `--clip list` lists the clips.")
    p.add_argument("asset", metavar="ASSET_DIR", help="an OUT/<stem>/ dir written by `pipeline run`")
    p.add_argument("--clip", action="append", required=True, metavar="NAME",
                   help="clip to add (repeatable; the first is bound), or `list`")
    p.add_argument("--seconds", type=bounded(0, MAX_SECONDS, lo_open=True), default=None, metavar="S",
                   help=f"clip length, at most {MAX_SECONDS:g} s (loopable clips round to whole cycles; default "
                        f"per clip)")
    p.add_argument("--fps", type=bounded(0, MAX_FPS, lo_open=True), default=24.0, metavar="F",
                   help=f"frames per second, at most {MAX_FPS:g} (default 24)")
    p.add_argument("--seed", type=int, default=0, help="seed of the clip's random choices (default 0)")
    p.add_argument("--in-place", action="store_true",
                   help="remove the horizontal root motion (the body walks on the spot; default: root motion)")
    p.add_argument("-o", "--out", type=Path, default=None, metavar="OUT_DIR",
                   help="output asset dir (default: ASSET_DIR_<clip>)")
    p.set_defaults(func=main)


def kept_clips(asset, fps: float) -> list:
    """The source's clips that animate carries over: the ``photo`` clip (the pose fitted to the photo, issue 23),
    after the new clips so the first new one stays bound; at the new clips' fps (one asset has one fps, and a
    one-frame pose does not depend on it)."""
    import dataclasses

    from animallift.usd.animal import PHOTO_CLIP

    return [dataclasses.replace(c, fps=float(fps)) for c in asset.clips if c.name == PHOTO_CLIP]


def main(args) -> int:
    from animallift.anim.clips import CLIP_NAMES, DEFAULT_SECONDS, DESCRIPTIONS, clip_name, in_place, make_clip

    if any(c.strip().lower() == "list" for c in args.clip):
        for name in CLIP_NAMES:
            print(f"{name:<9} {DEFAULT_SECONDS[name]:4.2f} s  {DESCRIPTIONS[name]}")
        return 0
    import time

    from animallift.anim.rig import Rig
    from animallift.usd.asset_dir import default_out, open_asset_dir, write_asset_dir

    names = [clip_name(c) for c in args.clip]
    t0 = time.perf_counter()
    asset = open_asset_dir(args.asset)
    rig = Rig.from_sparse(asset.vertices, asset.joints, asset.skin_indices, asset.skin_weights)
    clips = [make_clip(n, rig, seconds=args.seconds, fps=args.fps, seed=args.seed, species=asset.species)
             for n in dict.fromkeys(names)]
    if args.in_place:
        clips = [in_place(c) for c in clips]
    out = args.out or default_out(args.asset, "_".join(dict.fromkeys(names)))
    from animallift.anim.preview import contact_strip

    strip = contact_strip(asset.with_root_skin(), clips)       # preview.png: frames of every clip, not the source's
    layer = write_asset_dir(asset, out, source_dir=args.asset, preview=strip,
                            provenance={"command": "animate", "clips": [c.name for c in clips], "fps": args.fps,
                                        "seconds": args.seconds, "seed": args.seed,
                                        "in_place": bool(args.in_place)}, clips=[*clips, *kept_clips(asset, args.fps)])
    for c in clips:
        print(f"  {c.name:<9} {c.frames:4d} frames at {c.fps:g} fps{' (loop)' if c.loop else ''}")
    print(f"wrote {layer} ({time.perf_counter() - t0:.1f} s)")
    return 0

"""``pipeline blend ASSET_DIR [-o FILE.blend]``: a Blender scene where the fur follows the armature."""
from __future__ import annotations

from pathlib import Path

from animallift.argtypes import bounded


def register(sub) -> None:
    from animallift.usd.blend import BlendOptions

    p = sub.add_parser("blend", help="write a .blend: hair bound to the body (Deform Curves on Surface), "
                                     "children, hair material, one Action per clip",
                       description="Needs bpy in its own venv (build it once with `bash tests/usd/make_blender_venv.sh`, "
                                   "or set ANIMALLIFT_BLENDER_PYTHON). Blender ignores USD skinning on curves, so the "
                                   "hair is re-bound to the body surface; see docs/dcc.md.")
    p.add_argument("asset", metavar="ASSET_DIR", help="an asset dir (from `pipeline run` / `animate` / `pose` / `edit`)")
    p.add_argument("-o", "--out", type=Path, default=None, metavar="FILE.blend",
                   help="output file (default: ASSET_DIR/animal.blend)")
    p.add_argument("--max-children", type=int, default=BlendOptions.max_children, metavar="N",
                   help=f"cap on interpolated child strands (default {BlendOptions.max_children}; above it "
                        "they are thinned evenly and widened to hide as much skin)")
    p.add_argument("--render", type=Path, default=None, metavar="PNG",
                   help="also render a frame with Cycles on the CPU (small: see --res/--samples)")
    p.add_argument("--frame", type=int, default=None, help="frame to render (default: middle of the first clip)")
    p.add_argument("--res", type=bounded(16, 8192, int), nargs=2, default=(480, 320), metavar=("W", "H"),
                   help="render size, 16..8192 each")
    p.add_argument("--samples", type=bounded(1, 4096, int), default=16,
                   help="Cycles samples per pixel, 1..4096 (default 16)")
    p.set_defaults(func=main)


def main(args) -> int:
    from animallift.errors import InputError
    from animallift.usd.asset_dir import find_layer
    from animallift.usd.blend import BlendOptions, build_blend, find_blender_python

    python = find_blender_python()          # fail fast, before reading anything
    layer = find_layer(args.asset)
    out = args.out or layer.with_suffix(".blend")
    if out.suffix.lower() != ".blend":
        raise InputError(f"-o must end in .blend, got {out.name!r}")
    if args.max_children < 0 or args.samples < 1 or min(args.res) < 16:
        raise InputError("--max-children must be ≥ 0, --samples ≥ 1 and --res at least 16 16")
    opts = BlendOptions(max_children=args.max_children, render=args.render, render_frame=args.frame,
                        render_res=tuple(args.res), render_samples=args.samples)
    rep = build_blend(args.asset, out, opts, python=python)
    print(f"  {rep.get('guides', 0)} guides + {rep.get('children', 0)} children bound to the body; "
          f"actions: {', '.join(rep.get('actions', [])) or 'none'}")
    if "importer_action_max_diff" in rep:
        print(f"  first action vs Blender's own USD import: max body difference {rep['importer_action_max_diff']:.2e} m")
    if args.render:
        print(f"  rendered frame {rep['render_frame']} to {args.render} in {rep['render_seconds']:.1f} s")
    print(f"  textures packed into the .blend: {', '.join(rep.get('packed_images', [])) or 'none'}; view transform "
          f"{rep.get('view_transform')} (the texture's colours as painted)")
    print(f"wrote {out} ({rep['seconds']:.1f} s in Blender)")
    return 0
